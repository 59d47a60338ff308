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

    /// <summary>Which device-to-tracker offsets <see cref="GeoPoseAvatar"/> gives the controllers (Documentation~/controllers.md).</summary>
    public enum ControllerOffsets
    {
        /// <summary>The convention the tracker source declares (default).</summary>
        FromSource,
        /// <summary>The OpenXR grip pose's, whatever the source says.</summary>
        OpenXrGrip,
        /// <summary>The OpenXR aim pose's, whatever the source says.</summary>
        OpenXrAim,
        /// <summary>Estimated while the user plays (<see cref="ControllerOffsetEstimator"/>), for devices of unknown convention.</summary>
        Auto,
        /// <summary>The Euler angles of <see cref="GeoPoseAvatar.deviceOffsets"/>.</summary>
        Custom,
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

        /// <summary>Solve the rig every display frame between the last two model ticks (one tick late): no 60 Hz cadence on 72-120 Hz displays.</summary>
        [Tooltip("Solve the rig every display frame between the last two 60 Hz model ticks (the body one tick late, head and hands current): no 60 Hz cadence on 72-120 Hz displays.")]
        public bool interpolateTicks = true;

        /// <summary>The input guard and the input and output smoothing.</summary>
        [Tooltip("The input guard (teleports, lost and frozen trackers, broken clocks), the smoothing of the trackers the model reads and of its output.")]
        public PipelineOptions pipeline = new PipelineOptions();

        /// <summary>How the rig follows the trackers: scale, IK, ground contact, foot lock, floor.</summary>
        [Tooltip("How the rig follows the trackers: scale to the user, head and arm IK, ground contact, foot lock, floor.")]
        public RigOptions rig = new RigOptions();

        /// <summary>Which offsets the controllers get: the source's convention (default), a named one, the estimate, or the custom Euler angles.</summary>
        [Tooltip("Controller offsets: From Source (the tracker source's convention, e.g. the OpenXR grip pose), OpenXR grip or aim, Auto (estimated while the user plays: for devices of unknown convention) or Custom (the Euler angles below).")]
        public ControllerOffsets controllers = ControllerOffsets.FromSource;

        /// <summary>Device-to-tracker rotations: the HMD's always, the controllers' with <see cref="ControllerOffsets.Custom"/>.</summary>
        [Tooltip("Device-to-tracker rotations, applied when the source reports device poses: the HMD's always, the controllers' only with Controllers = Custom.")]
        public DeviceOffsets deviceOffsets = new DeviceOffsets();

        readonly AvatarDriverSettings _settings = new AvatarDriverSettings();
        AvatarDriver _driver;
        IPoseRetargeter _retargeter;
        ITrackerSource _source;
        TrackerFrame _frame;
        bool _subscribed, _loggedError, _enabled;
        // The model the driver runs, and whether the Inspector asked for another one in Play mode.
        PoseModelKind _runningMode;
        PoseBackend _runningBackend;
        InferenceDevice _runningDevice;
        bool _modelChangePending;

        /// <summary>The driver (null while not running): calibration, model, solve.</summary>
        public AvatarDriver Driver => _driver;

        /// <summary>The model's latest canonical pose at the training scale, before the retarget solve: not the pose on screen (that is <see cref="RigPose"/>); null while not running.</summary>
        public AvatarPose TrainingScalePose => _driver?.CanonicalPose(0);

        /// <summary>The latest solved rig pose in tracking space (null while not running).</summary>
        public RigPose RigPose => _driver?.Output(0);

        /// <summary>The latest tracker frame in tracking space (device offsets applied, user scale).</summary>
        public TrackerFrame LastTrackers => _driver != null ? _driver.Trackers(0) : _frame;

        /// <summary>The height calibration (null while not running).</summary>
        public HeightCalibration HeightCalibration => _driver?.Height(0);

        /// <summary>
        /// Why the avatar is not at the user's size (null when it is): the measured eye height lies
        /// outside the supported range and the avatar is drawn at the nearest supported height.
        /// </summary>
        public string HeightWarning
        {
            get
            {
                HeightCalibration h = HeightCalibration;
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
        internal static bool IsAlive(object source)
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
            // A new model is built at the next Step, not here: OnValidate runs inside the
            // Inspector's change and on load, where Unity advises against creating objects.
            if (mode != _runningMode || backend != _runningBackend || (backend == PoseBackend.InferenceEngine && device != _runningDevice)) _modelChangePending = true;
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
            string problem = check.Validate();
            if (problem != null) return problem;
            pipeline.CopyTo(_settings.Pipeline);
            rig.CopyTo(_settings.Rig);
            deviceOffsets.CopyTo(_settings.DeviceOffsets);
            _settings.AutoCalibrateHeight = autoCalibrateHeight;
            _settings.InterpolateTicks = interpolateTicks;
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
            string problem = ApplySettings();
            if (problem != null) return problem;
            try { _settings.ControllerPrior = resources.ControllerPrior(); }
            catch (System.IO.InvalidDataException e) { return e.Message; }
            if (controllers == ControllerOffsets.Auto && _settings.ControllerPrior == null)
                return "Controllers = Auto needs the resource set's controller prior (" + ControllerPrior.FileName + ")";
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
            _runningMode = mode; _runningBackend = backend; _runningDevice = device; _modelChangePending = false;
            return null;
        }

        // Applies an Inspector change of mode, backend or device in Play mode: the new model
        // replaces the running one, or the change is refused (the fields go back) and the running
        // model is kept.
        void ApplyModelChange()
        {
            _modelChangePending = false;
            string was = Describe(_runningMode, _runningBackend, _runningDevice), wanted = Describe(mode, backend, device);
            string problem = ModelSwitch.Rebuild(ref _driver, CreateModel, _settings);
            if (problem == null)
            {
                _runningMode = mode; _runningBackend = backend; _runningDevice = device;
                Debug.Log("GeoPoseAvatar on '" + name + "': now running " + wanted + " (was " + was + ")", this);
                return;
            }
            mode = _runningMode; backend = _runningBackend; device = _runningDevice;
            Debug.LogWarning("GeoPoseAvatar on '" + name + "': cannot switch to " + wanted + ": " + problem + "; kept the running " + was, this);
        }

        static string Describe(PoseModelKind mode, PoseBackend backend, InferenceDevice device) =>
            mode + " on " + (backend == PoseBackend.Managed ? "the Managed backend" : "the Inference Engine (" + device + ")");

        IPoseModel CreateModel(out string problem)
        {
            problem = null;
            if (resources.managedWeights == null) { problem = "the resource set has no geopose-weights.bytes (the Managed backend's network and every backend's model constants)"; return null; }
            if (backend == PoseBackend.Managed) return new ManagedPoseModel(resources.ManagedWeights(), mode, 1);
#if GEOPOSE_INFERENCE_ENGINE || GEOPOSE_SENTIS
            var asset = resources.ModelFor(mode);
            if (asset == null) { problem = "the resource set has no " + mode + " model"; return null; }
            return new InferencePoseModel(asset, mode, device, resources.Constants(), 1);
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
                if (_modelChangePending) ApplyModelChange();
                if (!source.TryGetFrame(ref _frame)) return; // a user's source may throw too
                UseControllers(source.Controllers);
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

        // The offsets of the chosen convention, every frame (the source's may change, and the
        // Inspector's choice is live); the custom Euler angles are copied by ApplySettings.
        void UseControllers(ControllerConvention fromSource)
        {
            ControllerConvention c = controllers == ControllerOffsets.OpenXrGrip ? ControllerConvention.OpenXrGrip
                : controllers == ControllerOffsets.OpenXrAim ? ControllerConvention.OpenXrAim
                : controllers == ControllerOffsets.Auto ? ControllerConvention.Auto
                : fromSource;
            bool custom = controllers == ControllerOffsets.Custom;
            _settings.ApplyDeviceOffsets = custom || c != ControllerConvention.Tracker;
            if (!custom) _settings.DeviceOffsets.UseConvention(c);
            _settings.EstimateControllerOffsets = !custom && c == ControllerConvention.Auto && _settings.ControllerPrior != null;
        }

        /// <summary>The Auto convention's estimate (null unless it runs): <see cref="ControllerOffsetEstimator.Offset"/> per hand.</summary>
        public ControllerOffsetEstimator ControllerOffsetEstimate => _settings.EstimateControllerOffsets ? _driver?.ControllerOffsets(0) : null;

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
