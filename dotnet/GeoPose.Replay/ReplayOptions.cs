using System.Collections.Generic;
using GeoPose.Core;

namespace GeoPose.Replay
{
    /// <summary>What one replay run does (the command line of `GeoPose.Demo replay`, or a test's).</summary>
    public sealed class ReplayOptions
    {
        /// <summary>The tracker CSV (plain or gzip).</summary>
        public string Recording;
        /// <summary>Output folder (created; must not be a file).</summary>
        public string OutDir;
        /// <summary>Optional ground truth (replay-truth.json as `geopose recording` writes it).</summary>
        public string TruthPath;
        /// <summary>Folder of the models (default: the package's Runtime/Models).</summary>
        public string ModelDir;
        /// <summary>Backend whose results are written: "managed" or "onnxruntime".</summary>
        public string Backend = Backends.Managed;
        /// <summary>Also run the other backend in lockstep and report the difference and its time.</summary>
        public bool Compare = true;
        /// <summary>Modes to replay, in order.</summary>
        public List<PoseModelKind> Modes = new List<PoseModelKind> { PoseModelKind.Streaming, PoseModelKind.Windowed };
        /// <summary>A BVH file whose hierarchy and rest pose is the rig (null: the canonical skeleton, or the truth's).</summary>
        public string RigPath;
        /// <summary>Metres per unit of the rig BVH (0: recognised from its height).</summary>
        public double RigUnit;
        /// <summary>Output smoothing as the component ships it (on); off turns the input smoothing off too.</summary>
        public bool Smoothing = true;
        /// <summary>Input smoothing (the component's default: off).</summary>
        public bool InputSmoothing = new PipelineSettings().InputSmoothing;
        /// <summary>Automatic height calibration as the component ships it (on).</summary>
        public bool Calibration = true;
        /// <summary>An explicit eye height, metres (the API call); NaN: none.</summary>
        public float EyeHeight = float.NaN;
        /// <summary>Arm IK (on).</summary>
        public bool ArmIK = true;
        /// <summary>Ground contact, foot lock and floor clamp (on).</summary>
        public bool Feet = true;
        /// <summary>The stance's still feet asked for (on; <see cref="StanceOn"/> says whether they run).</summary>
        public bool Stance = true;
        /// <summary>Whether the stance runs: asked for, and the feet on.</summary>
        public bool StanceOn => Feet && Stance;
        /// <summary>Scale the rig to the user (on, the component's default).</summary>
        public bool ScaleRigToUser = true;
        /// <summary>The controller convention of the recording's hand rotations (--controllers); null: the one its
        /// <c># controllers:</c> line declares, else <see cref="ControllerConvention.Tracker"/>.</summary>
        public ControllerConvention? Controllers;
        /// <summary>The prior of the auto convention, read from the model folder by the command.</summary>
        public ControllerPrior ControllerPrior;
        /// <summary>The floor's height in tracking space, metres.</summary>
        public float FloorHeight;
        /// <summary>BVH sample rate, Hz (0: the recording's rate).</summary>
        public double BvhRate;
        /// <summary>Warm the code up before timing (JIT, ONNX Runtime's first calls).</summary>
        public bool Warmup = true;
        /// <summary>Write the PNGs.</summary>
        public bool Pictures = true;
        /// <summary>Write viewer.html.</summary>
        public bool Viewer = true;
        /// <summary>Folder of the viewer's template, script and npm install (null: dotnet/GeoPose.Viewer).</summary>
        public string ViewerDir;
        /// <summary>Seconds between progress lines on the error stream (0: none).</summary>
        public double ProgressSeconds = 2.0;
        /// <summary>Longest line read from the recording, characters.</summary>
        public int MaxLineChars = CappedLineReader.DefaultMaxLineChars;
    }
}
