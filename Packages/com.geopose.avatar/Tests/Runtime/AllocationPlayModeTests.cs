#if GEOPOSE_INFERENCE_ENGINE || GEOPOSE_SENTIS
using System;
using GeoPose.Avatar;
using GeoPose.Core;
using NUnit.Framework;
using UnityEngine;
using UnityEngine.TestTools.Constraints; // the AllocatingGCMemory() extension on Is.Not
using Is = UnityEngine.TestTools.Constraints.Is;
using Object = UnityEngine.Object;
#if GEOPOSE_INFERENCE_ENGINE
using Unity.InferenceEngine;
#elif GEOPOSE_SENTIS
using Unity.Sentis;
#endif

namespace GeoPose.Tests.Unity
{
    /// <summary>
    /// The per-frame path allocates nothing in steady state, measured the way that holds in Unity:
    /// the Test Framework's <c>Is.Not.AllocatingGCMemory()</c>, which counts GC.Alloc profiler
    /// samples on this thread while the delegate runs (GC.GetAllocatedBytesForCurrentThread is not a
    /// reliable measure under Unity's Mono). PlayMode, so GeoPoseAvatar's OnEnable builds its
    /// pipeline, model and retargeter as in a game; frames are stepped directly (Step), many per
    /// test. Covered: InferencePoseModel alone (both graphs), and GeoPoseAvatar end to end (tracker
    /// source, height, PosePipeline, model, retargeter writing the rig) on both backends and graphs.
    /// </summary>
    public class AllocationPlayModeTests
    {
        const string Models = "Packages/com.geopose.avatar/Runtime/Models/";
        const int Warmup = 600, Measured = 300; // frames at 90 Hz: about 6.7 s, then 3.3 s
        const int Windows = 3;

        // A per-frame allocation shows in every measured window; a one-off billed to this thread (on
        // the .NET harness, a tiered-JIT promotion that lands inside the window on a loaded machine;
        // Unity's Mono compiles each method once) in one. So the frames pass when one of three
        // consecutive windows allocates nothing, and a window that needed a retry is reported.
        static void AssertAWindowAllocatesNothing(TestDelegate window, string what)
        {
            for (int w = 1; w < Windows; w++)
            {
                if (!new AllocatingGCMemoryConstraint().ApplyTo(window).IsSuccess)
                {
                    if (w > 1) TestContext.WriteLine(what + ": window " + w + " of " + Windows + " was the first to allocate nothing");
                    return;
                }
            }
            Assert.That(window, Is.Not.AllocatingGCMemory(), what + " (" + Windows + " windows in a row allocated)");
        }

        /// <summary>The shared made-up motion at 90 Hz, produced in place (no allocation per frame).</summary>
        sealed class SyntheticSource : ITrackerSource
        {
            int _frame;
            public Transform TrackingSpace => null;
            public ControllerConvention Controllers => ControllerConvention.Tracker;
            public bool TryGetFrame(ref TrackerFrame frame)
            {
                frame = SyntheticTrackers.At(++_frame / 90.0);
                return true;
            }
        }

        static T Load<T>(string file) where T : Object
        {
#if UNITY_EDITOR
            return UnityEditor.AssetDatabase.LoadAssetAtPath<T>(Models + file);
#else
            return null;
#endif
        }

        static ModelAsset ModelFor(PoseModelKind kind)
        {
            var asset = Load<ModelAsset>(kind == PoseModelKind.Streaming ? "geopose-streaming.onnx" : "geopose-windowed.onnx");
            if (asset == null) Assert.Ignore("Runtime/Models/ has no " + kind + " model (run `make ship`; in a player build the models load through AssetDatabase only in the Editor)");
            return asset;
        }

        static PoseWeights Weights()
        {
            var bytes = Load<TextAsset>("geopose-weights.bytes");
            if (bytes == null) Assert.Ignore("Runtime/Models/ has no geopose-weights.bytes (run `make ship`)");
            return PoseWeights.Parse(bytes.bytes, bytes.name);
        }

        [TestCase(PoseModelKind.Streaming)]
        [TestCase(PoseModelKind.Windowed)]
        public void InferencePoseModelRunsAllocateNothing(PoseModelKind kind)
        {
            using (var model = new InferencePoseModel(ModelFor(kind), kind, InferenceDevice.CPU, Weights().Constants))
            {
                var x = new float[model.Constants.FeatureSize * (kind == PoseModelKind.Windowed ? ModelShape.Window : 1)];
                var h = new float[ModelShape.StateSize(1)];
                var c = new float[ModelShape.StateSize(1)];
                var y = new float[ModelShape.OutputSize];
                var h2 = new float[h.Length];
                var c2 = new float[c.Length];
                for (int i = 0; i < x.Length; i++) x[i] = 0.01f * (i % 7);
                void Run()
                {
                    if (kind == PoseModelKind.Windowed) model.RunWindowed(1, x, y);
                    else model.RunStreaming(1, x, h, c, y, h2, c2);
                }
                for (int i = 0; i < 50; i++) Run(); // first calls create the batch's tensors
                AssertAWindowAllocatesNothing(() => { for (int i = 0; i < 100; i++) Run(); }, kind + ": 100 calls after 50");
                foreach (float v in y) Assert.That(float.IsNaN(v) || float.IsInfinity(v), Is.False);
            }
        }

        [Test]
        public void InferencePoseModelNeedsTheModelsConstants()
        {
            var asset = ModelFor(PoseModelKind.Windowed);
            Assert.Throws<ArgumentNullException>(() => new InferencePoseModel(asset, PoseModelKind.Windowed, InferenceDevice.CPU, null));
        }

        [TestCase(PoseBackend.InferenceEngine, PoseModelKind.Streaming)]
        [TestCase(PoseBackend.InferenceEngine, PoseModelKind.Windowed)]
        [TestCase(PoseBackend.Managed, PoseModelKind.Streaming)]
        [TestCase(PoseBackend.Managed, PoseModelKind.Windowed)]
        public void GeoPoseAvatarFramesAllocateNothing(PoseBackend backend, PoseModelKind kind)
        {
            var resources = ScriptableObject.CreateInstance<GeoPoseResourceSet>();
            Animator rig = null;
            try
            {
                if (backend == PoseBackend.InferenceEngine)
                {
                    if (kind == PoseModelKind.Streaming) resources.streamingModel = ModelFor(kind);
                    else resources.windowedModel = ModelFor(kind);
                }
                // every backend: the weights file carries the model's constants
                resources.managedWeights = Load<TextAsset>("geopose-weights.bytes");
                if (resources.managedWeights == null) Assert.Ignore("Runtime/Models/ has no geopose-weights.bytes (run `make ship`)");
                rig = ProceduralHumanoid.Build("Allocation Test Rig");
                rig.gameObject.SetActive(false); // configure before OnEnable
                var avatar = rig.gameObject.AddComponent<GeoPoseAvatar>();
                avatar.animator = rig;
                avatar.resources = resources;
                avatar.backend = backend;
                avatar.mode = kind;
                avatar.Source = new SyntheticSource();
                rig.gameObject.SetActive(true);
                Assert.That(avatar.Problem, Is.Null);
                Assert.That(avatar.IsRunning, Is.True);

                for (int i = 0; i < Warmup; i++) avatar.Step();
                AssertAWindowAllocatesNothing(() => { for (int i = 0; i < Measured; i++) avatar.Step(); },
                    backend + " " + kind + ": " + Measured + " frames after " + Warmup);
                Vector3 hips = rig.GetBoneTransform(HumanBodyBones.Hips).position;
                Assert.That(float.IsNaN(hips.x + hips.y + hips.z), Is.False);
            }
            finally
            {
                if (rig != null) Object.DestroyImmediate(rig.gameObject);
                Object.DestroyImmediate(resources);
            }
        }
    }
}
#endif
