using GeoPose.Core;
using UnityEngine;
#if GEOPOSE_INFERENCE_ENGINE
using Unity.InferenceEngine;
#elif GEOPOSE_SENTIS
using Unity.Sentis;
#endif

namespace GeoPose.Avatar
{
    /// <summary>
    /// The model files (keijiro-style resource set). The inspector creates one, "Assets/GeoPose
    /// Resources.asset", pointing at Runtime/Models/. The .onnx fields exist only with an inference
    /// package (Inference Engine or Sentis). The weights file is needed with every backend: it
    /// carries the constants the network was trained with (<see cref="Constants"/>).
    /// </summary>
    [CreateAssetMenu(fileName = "GeoPoseResourceSet", menuName = "GeoPose/Resource Set")]
    public sealed class GeoPoseResourceSet : ScriptableObject
    {
#if GEOPOSE_INFERENCE_ENGINE || GEOPOSE_SENTIS
        /// <summary>geopose-windowed.onnx: x [B, 35, X] -> y [B, 111] (X: the tracker columns and the heading history, from the weights file's constants).</summary>
        [Tooltip("geopose-windowed.onnx (x [B,35,X] -> y [B,111]): the Windowed mode's model (Inference Engine backend).")]
        public ModelAsset windowedModel;

        /// <summary>geopose-streaming.onnx: x [B, X], h, c [9, B, 100] -> y, h_out, c_out.</summary>
        [Tooltip("geopose-streaming.onnx (x [B,X], h/c [9,B,100] -> y, h_out, c_out): the Streaming mode's model (Inference Engine backend).")]
        public ModelAsset streamingModel;
#endif

        /// <summary>
        /// geopose-weights.bytes: the same network as plain float32 tensors, for the
        /// <see cref="PoseBackend.Managed"/> backend (Runtime/Core's ManagedPoseModel), and the
        /// model's constants for every backend.
        /// </summary>
        [Tooltip("geopose-weights.bytes: the network for the Managed (plain C#) backend, and the model's constants (training eye height, window, rate, skeleton) for every backend.")]
        public TextAsset managedWeights;

        /// <summary>geopose-controller-prior.csv: the training trackers' hand rotations by hand position, for the Auto controller offsets.</summary>
        [Tooltip("geopose-controller-prior.csv: what the Auto controller offsets are fitted against (written with the models).")]
        public TextAsset controllerPrior;

        PoseWeights _weights;
        TextAsset _weightsFrom;
        ControllerPrior _prior;
        TextAsset _priorFrom;

        /// <summary>The parsed <see cref="controllerPrior"/>, read once per asset; null when none is assigned. Throws InvalidDataException naming the asset's line when it is not a prior.</summary>
        public ControllerPrior ControllerPrior()
        {
            if (controllerPrior == null) return null;
            if (_prior == null || _priorFrom != controllerPrior)
            {
                _prior = Core.ControllerPrior.Parse(controllerPrior.text, controllerPrior.name);
                _priorFrom = controllerPrior;
            }
            return _prior;
        }

        /// <summary>
        /// The parsed <see cref="managedWeights"/>, read once per asset and shared by every avatar
        /// that uses this resource set. Throws InvalidDataException naming the asset when the file is
        /// not a weights file; null when none is assigned.
        /// </summary>
        public PoseWeights ManagedWeights()
        {
            if (managedWeights == null) return null;
            if (_weights == null || _weightsFrom != managedWeights)
            {
                _weights = PoseWeights.Parse(managedWeights.bytes, managedWeights.name);
                _weightsFrom = managedWeights;
            }
            return _weights;
        }

        /// <summary>
        /// The constants the network was trained with (training eye height, window, rate, tracker
        /// and rest offsets), from <see cref="managedWeights"/>; null when none is assigned.
        /// </summary>
        public ModelConstants Constants() => ManagedWeights()?.Constants;

#if GEOPOSE_INFERENCE_ENGINE || GEOPOSE_SENTIS
        /// <summary>The model asset for a mode (null when not assigned).</summary>
        public ModelAsset ModelFor(PoseModelKind kind) => kind == PoseModelKind.Streaming ? streamingModel : windowedModel;
#endif
    }
}
