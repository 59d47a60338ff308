#if GEOPOSE_INFERENCE_ENGINE || GEOPOSE_SENTIS
using System;
using GeoPose.Core;
using UnityEngine;

namespace GeoPose.Avatar
{
    /// <summary>When <see cref="GeoPoseAvatar"/> reads the trackers and drives the rig.</summary>
    public enum UpdateTiming
    {
        /// <summary>
        /// LateUpdate (default): after the Animator and after TrackedPoseDriver's Update, so the
        /// written bones win and everything later in the frame (physics queries, networking, the
        /// recorder) sees this frame's body.
        /// </summary>
        LateUpdate,
        /// <summary>
        /// Application.onBeforeRender: the freshest HMD/controller poses (TrackedPoseDriver updates
        /// again there), one frame less latency for what is rendered, but it runs after every
        /// script's LateUpdate, so other scripts see the previous frame's body.
        /// </summary>
        BeforeRender,
    }

    /// <summary>Which implementation runs the network.</summary>
    public enum PoseBackend
    {
        /// <summary>
        /// Unity's Inference Engine / Sentis on the .onnx graphs (default): Burst-compiled CPU
        /// kernels or GPUCompute, in every player.
        /// </summary>
        InferenceEngine,
        /// <summary>
        /// Runtime/Core's ManagedPoseModel on geopose-weights.bytes: plain C#, no inference package
        /// needed at run time. Fast where System.Numerics vectors are hardware-accelerated (a .NET /
        /// CoreCLR host such as a dedicated server); Unity's Mono and IL2CPP run them as ordinary
        /// structs, so measure it in your player before choosing it there.
        /// </summary>
        Managed,
    }

    /// <summary>
    /// A full body for the user from the HMD and two controllers, on any Humanoid rig. This
    /// component only wires the life cycle: the tracker source gives poses in tracking space,
    /// Runtime/Core's <see cref="PosePipeline"/> runs the model (<see cref="InferencePoseModel"/>, or
    /// <see cref="ManagedPoseModel"/> with <see cref="PoseBackend.Managed"/>),
    /// and an <see cref="IPoseRetargeter"/> (default <see cref="HumanoidRetargeter"/>) writes the bones.
    /// Put the rig in T-pose (facing its +Z) when the component first enables: that pose is the
    /// retargeting reference.
    /// </summary>
    [AddComponentMenu("GeoPose/GeoPose Avatar")]
    [DisallowMultipleComponent]
    [DefaultExecutionOrder(100)]
    public sealed class GeoPoseAvatar : MonoBehaviour
    {
        /// <summary>The Humanoid rig to drive.</summary>
        [Tooltip("The Humanoid rig to drive.")]
        public Animator animator;

        /// <summary>The models and their constants.</summary>
        [Tooltip("The models and their constants: a GeoPose Resource Set asset (the inspector creates 'Assets/GeoPose Resources.asset' from the package's models).")]
        public GeoPoseResourceSet resources;

        /// <summary>Where the HMD and controller poses come from.</summary>
        [Tooltip("Where the HMD and controller poses come from.")]
        public GeoPoseTrackerSource trackerSource;

        /// <summary>Streaming (default: one LSTM step per tick, state carried) or windowed (35 frames rerun every tick from a zero state); the shipped network is trained for both (truncated BPTT).</summary>
        [Tooltip("Streaming: one LSTM step per 60 Hz tick, state carried (default, about 1/35 of the compute). Windowed: the last 35 frames rerun from a zero state every tick. One network, trained for both.")]
        public PoseModelKind mode = PoseModelKind.Streaming;

        /// <summary>Which implementation runs the network (same network and results either way).</summary>
        [Tooltip("Inference Engine (default): Unity's runtime on the .onnx models. Managed: plain C# on geopose-weights.bytes (fast on .NET hosts with SIMD; measure it under Mono/IL2CPP).")]
        public PoseBackend backend = PoseBackend.InferenceEngine;

        /// <summary>Inference Engine device. Never GPUPixel (no LSTM there).</summary>
        [Tooltip("CPU (default, allocation-free) or GPUCompute. Inference Engine backend only.")]
        public InferenceDevice device = InferenceDevice.CPU;

        /// <summary>When the frame is processed.</summary>
        [Tooltip("LateUpdate (default) or just before rendering.")]
        public UpdateTiming updateTiming = UpdateTiming.LateUpdate;

        /// <summary>Measure the user's standing eye height automatically.</summary>
        [Tooltip("Measure the user's standing eye height automatically while they stand and look ahead.")]
        public bool autoCalibrateHeight = true;

        /// <summary>Robustness and smoothing (Runtime/Core).</summary>
        public PipelineSettings pipeline = new PipelineSettings();

        /// <summary>IK, foot lock, floor clamp.</summary>
        public RigOptions rig = new RigOptions();

        /// <summary>Device-to-tracker rotations.</summary>
        public DeviceOffsets deviceOffsets = new DeviceOffsets();

        PosePipeline _pipeline;
        HeightCalibration _height;
        IPoseRetargeter _retargeter;
        ITrackerSource _source;
        TrackerFrame _frame, _scaled;
        bool _subscribed, _loggedError;
        double _lastTime = double.NaN;

        /// <summary>The latest pose in tracking space at training scale (null before the first enable).</summary>
        public AvatarPose Pose => _pipeline?.Pose(0);

        /// <summary>The latest tracker frame in tracking space (device offsets applied, user scale).</summary>
        public TrackerFrame LastTrackers => _frame;

        /// <summary>The height calibration (null before the first enable).</summary>
        public HeightCalibration Height => _height;

        /// <summary>True while the model and the rig are ready and frames are processed.</summary>
        public bool IsRunning => _pipeline != null && _retargeter != null && _retargeter.IsReady;

        /// <summary>Why the component is not running (null when it is).</summary>
        public string Problem { get; private set; }

        /// <summary>The tracker source in use: the inspector's, or one set from code (a plain C# source).</summary>
        public ITrackerSource Source
        {
            get => _source ?? trackerSource;
            set => _source = value;
        }

        /// <summary>The retargeter (default: <see cref="HumanoidRetargeter"/> on <see cref="animator"/>). Set before enabling to replace it.</summary>
        public IPoseRetargeter Retargeter
        {
            get => _retargeter;
            set { _retargeter = value; if (_retargeter != null && !_retargeter.IsReady) _retargeter.CaptureRestPose(); }
        }

        void Reset()
        {
            animator = GetComponent<Animator>();
            trackerSource = GetComponent<GeoPoseTrackerSource>();
        }

        void OnEnable()
        {
            Problem = Initialize();
            if (Problem != null)
            {
                Debug.LogWarning("GeoPoseAvatar on '" + name + "' is not running: " + Problem, this);
                return;
            }
            // Always subscribed, so switching updateTiming in Play mode takes effect at once.
            Application.onBeforeRender += OnBeforeRender;
            _subscribed = true;
        }

        void OnDisable()
        {
            if (_subscribed) { Application.onBeforeRender -= OnBeforeRender; _subscribed = false; }
            _pipeline?.Dispose(); // owns the model: disposes the worker and its tensors
            _pipeline = null;
        }

        string Initialize()
        {
            if (animator == null) animator = GetComponent<Animator>();
            if (animator == null) return "no Animator";
            if (resources == null) return "no GeoPoseResourceSet assigned";
            var asset = resources.ModelFor(mode);
            if (backend == PoseBackend.InferenceEngine && asset == null) return "the resource set has no " + mode + " model";
            if (backend == PoseBackend.Managed && resources.managedWeights == null) return "the resource set has no managed weights (geopose-weights.bytes)";
            if (Source == null) return "no tracker source";
            if (_retargeter == null)
            {
                var humanoid = new HumanoidRetargeter(animator, rig);
                humanoid.CaptureRestPose(); // first enable only: later enables keep the T-pose reference
                _retargeter = humanoid;
                if (!humanoid.IsReady) { _retargeter = null; return humanoid.Problem; }
            }
            if (_height == null)
            {
                try { _height = new HeightCalibration(resources.trainingEyeHeight); }
                catch (ArgumentOutOfRangeException e) { return e.Message; }
            }
            try
            {
                IPoseModel model = backend == PoseBackend.Managed
                    ? new ManagedPoseModel(resources.ManagedWeights(), mode, 1)
                    : new InferencePoseModel(asset, mode, device, 1, resources.window);
                _pipeline = new PosePipeline(model, Skeleton.Canonical(), 1, pipeline, ownsModel: true);
            }
            catch (Exception e)
            {
                return "the model could not be loaded: " + e.Message;
            }
            _lastTime = double.NaN;
            return null;
        }

        void LateUpdate()
        {
            if (updateTiming == UpdateTiming.LateUpdate) Step();
        }

        void OnBeforeRender()
        {
            if (updateTiming == UpdateTiming.BeforeRender) Step();
        }

        /// <summary>Processes one frame now (called by the chosen update timing; public for tests and custom loops).</summary>
        public void Step()
        {
            if (!IsRunning) return;
            var source = Source;
            if (source == null) return;
            try
            {
                if (!source.TryGetFrame(ref _frame)) return; // a user's source may throw too
                if (source.ReportsDevicePoses) deviceOffsets.Apply(ref _frame);
                float dt = double.IsNaN(_lastTime) ? 0f : (float)(_frame.Time - _lastTime);
                _lastTime = _frame.Time;
                if (autoCalibrateHeight && _frame.Head.Tracked)
                    _height.AddSample(_frame.Head.Position.Y, _frame.Head.Rotation * Vec3.UnitZ, dt);
                float s = _height.InputScale;
                _scaled = _frame;
                _scaled.Head.Position = _frame.Head.Position * s;
                _scaled.Left.Position = _frame.Left.Position * s;
                _scaled.Right.Position = _frame.Right.Position * s;
                AvatarPose pose = _pipeline.Push(in _scaled);
                var input = new RetargetInput
                {
                    Pose = pose,
                    Trackers = _frame,
                    TrackingSpace = source.TrackingSpace,
                    UserScale = 1f / s,
                    RigScale = _retargeter.RigEyeHeight / _height.TrainingEyeHeight,
                    DeltaTime = dt > 0f && dt < 1f ? dt : 0f,
                };
                _retargeter.Apply(in input);
            }
            catch (Exception e)
            {
                // A frame never throws into the player loop; log once, keep the last pose.
                if (!_loggedError) { Debug.LogException(e, this); _loggedError = true; }
            }
        }

        /// <summary>Sets the user's standing eye height from the HMD now (the user stands straight, looking ahead). Returns false when implausible.</summary>
        public bool CalibrateHeight()
        {
            if (_height == null) return false;
            return _height.Calibrate(_frame.Head.Position.Y);
        }

        /// <summary>Sets the user's standing eye height explicitly, metres.</summary>
        public bool CalibrateHeight(float eyeHeight) => _height != null && _height.Calibrate(eyeHeight);

        /// <summary>Forgets the height calibration.</summary>
        public void ResetHeight() => _height?.Reset();

        /// <summary>Re-captures the rig's current pose as its T-pose reference.</summary>
        public void CaptureRestPose() => _retargeter?.CaptureRestPose();
    }
}
#endif
