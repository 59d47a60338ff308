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
        /// kernels or GPUCompute, in every player. Needs com.unity.ai.inference or com.unity.sentis.
        /// </summary>
        InferenceEngine,
        /// <summary>
        /// Runtime/Core's ManagedPoseModel on geopose-weights.bytes: plain C#, no inference package
        /// needed. Fast where System.Numerics vectors are hardware-accelerated (a .NET / CoreCLR host
        /// such as a dedicated server); Unity's Mono and IL2CPP run them as ordinary structs, so
        /// measure it in your player before choosing it there.
        /// </summary>
        Managed,
    }

    /// <summary>
    /// A full body for the user from the HMD and two controllers, on any Humanoid rig. This
    /// component only wires the life cycle: it reads the tracker source, calls Runtime/Core's
    /// <see cref="AvatarDriver"/> (calibration, scaling, the model, smoothing and the retarget solve:
    /// head on the HMD, hands on the controllers, feet on the floor) and writes the result onto the
    /// rig's Transforms through an <see cref="IPoseRetargeter"/> (default <see cref="HumanoidRetargeter"/>).
    /// The rig's rest pose comes from its Avatar's human description, whatever pose it is in.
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
        [Tooltip("Inference Engine (default): Unity's runtime on the .onnx models (needs the Inference Engine or Sentis package). Managed: plain C# on geopose-weights.bytes, no package needed (fast on .NET hosts with SIMD; measure it under Mono/IL2CPP).")]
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

        /// <summary>The input guard and the output smoothing.</summary>
        [Tooltip("The input guard (teleports, lost and frozen trackers, broken clocks) and the output smoothing.")]
        public PipelineOptions pipeline = new PipelineOptions();

        /// <summary>How the rig follows the trackers: scale, IK, ground contact, foot lock, floor.</summary>
        [Tooltip("How the rig follows the trackers: scale to the user, head and arm IK, ground contact, foot lock, floor.")]
        public RigOptions rig = new RigOptions();

        /// <summary>Device-to-tracker rotations.</summary>
        [Tooltip("Device-to-tracker rotations, applied when the source reports raw device poses.")]
        public DeviceOffsets deviceOffsets = new DeviceOffsets();

        readonly AvatarDriverSettings _settings = new AvatarDriverSettings();
        AvatarDriver _driver;
        IPoseRetargeter _retargeter;
        ITrackerSource _source;
        TrackerFrame _frame;
        bool _subscribed, _loggedError, _enabled;

        /// <summary>The driver (null while not running): calibration, model, solve.</summary>
        public AvatarDriver Driver => _driver;

        /// <summary>The latest canonical pose in tracking space at the training scale (null while not running).</summary>
        public AvatarPose Pose => _driver?.CanonicalPose(0);

        /// <summary>The latest solved rig pose in tracking space (null while not running).</summary>
        public RigPose RigPose => _driver?.Output(0);

        /// <summary>The latest tracker frame in tracking space (device offsets applied, user scale).</summary>
        public TrackerFrame LastTrackers => _driver != null ? _driver.Trackers(0) : _frame;

        /// <summary>The height calibration (null while not running).</summary>
        public HeightCalibration Height => _driver?.Height(0);

        /// <summary>
        /// Why the avatar is not at the user's size (null when it is): the measured eye height lies
        /// outside the supported range and the avatar is drawn at the nearest supported height.
        /// </summary>
        public string HeightWarning
        {
            get
            {
                HeightCalibration h = Height;
                if (h == null || !h.IsClamped) return null;
                return "the user's eye height measured " + h.MeasuredEyeHeight.ToString("0.00") + " m, outside the supported " + HeightCalibration.MinEyeHeight + "-" +
                       HeightCalibration.MaxEyeHeight + " m: the avatar is drawn at " + h.UserEyeHeight.ToString("0.00") + " m (a child or a very tall player, or the floor set wrong?)";
            }
        }

        bool _heightClamped;

        /// <summary>True while the model and the rig are ready and frames are processed.</summary>
        public bool IsRunning => _driver != null && _retargeter != null;

        /// <summary>Why the component is not running (null when it is).</summary>
        public string Problem { get; private set; }

        /// <summary>
        /// The tracker source in use: one set from code (a plain C# source or a component), else the
        /// inspector's. A destroyed component counts as none (Unity's null check, which a plain
        /// interface comparison would bypass).
        /// </summary>
        public ITrackerSource Source
        {
            get
            {
                if (IsAlive(_source)) return _source;
                return trackerSource != null ? trackerSource : null;
            }
            set => _source = value;
        }

        /// <summary>True for a live source: a destroyed UnityEngine.Object compares equal to null only through its own operator.</summary>
        public static bool IsAlive(object source)
        {
            if (source is UnityEngine.Object o) return o != null;
            return source != null;
        }

        /// <summary>The retargeter (default: <see cref="HumanoidRetargeter"/> on <see cref="animator"/>). Set before enabling to replace it.</summary>
        public IPoseRetargeter Retargeter
        {
            get => _retargeter;
            set => _retargeter = value;
        }

        void Reset()
        {
            animator = GetComponent<Animator>();
            trackerSource = GetComponent<GeoPoseTrackerSource>();
        }

        void OnEnable()
        {
            _enabled = true;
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
            _enabled = false;
            if (_subscribed) { Application.onBeforeRender -= OnBeforeRender; _subscribed = false; }
            _driver?.Dispose(); // owns the model: disposes the worker and its tensors
            _driver = null;
        }

        // Inspector edits in Play mode reach the running driver (it reads its settings every frame).
        void OnValidate()
        {
            if (_driver == null) return;
            string problem = ApplySettings();
            if (problem != null) Debug.LogWarning("GeoPoseAvatar on '" + name + "': " + problem + " (kept the previous value)", this);
        }

        // Copies the Inspector's values into the driver's settings when they are all valid.
        string ApplySettings()
        {
            var check = new AvatarDriverSettings();
            pipeline.CopyTo(check.Pipeline);
            rig.CopyTo(check.Rig);
            deviceOffsets.CopyTo(check.DeviceOffsets);
            check.TrainingEyeHeight = resources != null ? resources.trainingEyeHeight : _settings.TrainingEyeHeight;
            string problem = check.Validate();
            if (problem != null) return problem;
            pipeline.CopyTo(_settings.Pipeline);
            rig.CopyTo(_settings.Rig);
            deviceOffsets.CopyTo(_settings.DeviceOffsets);
            _settings.AutoCalibrateHeight = autoCalibrateHeight;
            return null;
        }

        string Initialize()
        {
            if (animator == null) animator = GetComponent<Animator>();
            if (animator == null) return "no Animator";
            if (resources == null) return "no GeoPoseResourceSet assigned";
            if (Source == null) return "no tracker source";
            if (_driver != null) { _driver.Dispose(); _driver = null; }
            if (_settings.Pipeline == null) return "internal: no pipeline settings";
            _settings.TrainingEyeHeight = resources.trainingEyeHeight;
            string problem = ApplySettings();
            if (problem != null) return problem;
            if (_retargeter == null)
            {
                var humanoid = new HumanoidRetargeter(animator);
                if (humanoid.Rig == null) return humanoid.Problem;
                _retargeter = humanoid;
            }
            if (_retargeter.Rig == null) return _retargeter.Problem ?? "the retargeter has no rig";
            IPoseModel model;
            try
            {
                model = CreateModel(out problem);
                if (model == null) return problem;
            }
            catch (Exception e)
            {
                return "the model could not be loaded: " + e.Message;
            }
            try
            {
                _driver = new AvatarDriver(model, _retargeter.Rig, _settings, 1, ownsModel: true);
            }
            catch (ArgumentException e)
            {
                model.Dispose();
                return e.Message;
            }
            return null;
        }

        IPoseModel CreateModel(out string problem)
        {
            problem = null;
            if (backend == PoseBackend.Managed)
            {
                if (resources.managedWeights == null) { problem = "the resource set has no managed weights (geopose-weights.bytes)"; return null; }
                return new ManagedPoseModel(resources.ManagedWeights(), mode, 1);
            }
#if GEOPOSE_INFERENCE_ENGINE || GEOPOSE_SENTIS
            var asset = resources.ModelFor(mode);
            if (asset == null) { problem = "the resource set has no " + mode + " model"; return null; }
            return new InferencePoseModel(asset, mode, device, 1, resources.window);
#else
            problem = "the Inference Engine backend needs com.unity.ai.inference (or com.unity.sentis); install it or choose the Managed backend";
            return null;
#endif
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
                _settings.ApplyDeviceOffsets = source.ReportsDevicePoses;
                _settings.AutoCalibrateHeight = autoCalibrateHeight;
                RigPose pose = _driver.Step(in _frame);
                _retargeter.Apply(pose, source.TrackingSpace);
                bool clamped = _driver.Height(0).IsClamped;
                if (clamped && !_heightClamped) Debug.LogWarning("GeoPoseAvatar on '" + name + "': " + HeightWarning, this);
                _heightClamped = clamped;
            }
            catch (Exception e)
            {
                // A frame never throws into the player loop; log once, keep the last pose.
                if (!_loggedError) { Debug.LogException(e, this); _loggedError = true; }
            }
        }

        /// <summary>Sets the user's standing eye height from the HMD now (the user stands straight, looking ahead). Returns false when implausible.</summary>
        public bool CalibrateHeight() => _driver != null && _driver.CalibrateHeight(0);

        /// <summary>Sets the user's standing eye height explicitly, metres. Returns false when implausible.</summary>
        public bool CalibrateHeight(float eyeHeight) => _driver != null && _driver.CalibrateHeight(eyeHeight, 0);

        /// <summary>Forgets the height calibration.</summary>
        public void ResetHeight() => _driver?.Height(0).Reset();

        /// <summary>
        /// Re-reads the rig (its Humanoid definition) and restarts the driver: after the Avatar or
        /// the rig's hierarchy changed. A retargeter set from code is replaced by the default one.
        /// </summary>
        public void RebuildRig()
        {
            _retargeter = null;
            if (!_enabled) return;
            OnDisable();
            OnEnable();
        }
    }
}
