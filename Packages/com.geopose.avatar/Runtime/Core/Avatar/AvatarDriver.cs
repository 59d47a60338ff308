using System;

namespace GeoPose.Core
{
    /// <summary>
    /// The whole per-frame product, engine-free: raw device poses in tracking space (any rate, any
    /// time stamps) -> device offsets -> height calibration -> input scaling to the training eye
    /// height -> <see cref="PosePipeline"/> (guard, resample, model, decode, FK, smoothing) -> the
    /// retarget solve on each avatar's rig (<see cref="RigSolver"/>). Every caller runs this: the
    /// Unity component, the multiplayer sample (N avatars, one batched model call), the replay CLI
    /// and the tests. The engine side only reads trackers and writes the <see cref="RigPose"/> onto
    /// Transforms. Never throws for bad frames, never emits NaN, allocation-free after construction.
    /// </summary>
    public sealed class AvatarDriver : IDisposable
    {
        sealed class Avatar
        {
            public HeightCalibration Height;
            public ControllerOffsetEstimator Offsets;   // the auto convention's, made when first needed
            public RigSolver Solver;
            public RigPose Output;
            public TrackerFrame Trackers;   // offsets applied, user scale, tracking space
            public TrackerFrame Scaled;     // at the training scale, floor at 0
            public double LastTime = double.NaN;
            public float HistoryScale = float.NaN;
            public bool Rescaled;           // a new calibration since the last solve: no tick to blend from
            public double LastSolveTime = double.NaN;
            public bool Pending;
            // the last two model poses and the pose between them the rig is solved on
            public AvatarPose Previous, Latest, Between;
            public long LatestSteps = -1;
        }

        readonly PosePipeline _pipeline;
        readonly Avatar[] _avatars;
        readonly AvatarDriverSettings _settings;

        /// <summary>
        /// Creates a driver for <paramref name="avatarCount"/> avatars sharing one model, all on
        /// <paramref name="rig"/> (each with its own state).
        /// </summary>
        public AvatarDriver(IPoseModel model, RigDescription rig, AvatarDriverSettings settings = null, int avatarCount = 1, bool ownsModel = false)
            : this(model, Repeat(rig, avatarCount), settings, ownsModel) { }

        /// <summary>
        /// Creates a driver for one avatar per rig, sharing one model (one batched call per frame).
        /// Throws ArgumentException naming the bad setting.
        /// </summary>
        public AvatarDriver(IPoseModel model, RigDescription[] rigs, AvatarDriverSettings settings = null, bool ownsModel = false)
        {
            if (model == null) throw new ArgumentNullException(nameof(model));
            if (model.Constants == null) throw new ArgumentException("the model has no constants (IPoseModel.Constants)", nameof(model));
            if (rigs == null || rigs.Length == 0) throw new ArgumentException("at least one rig", nameof(rigs));
            _settings = settings ?? new AvatarDriverSettings();
            string problem = _settings.Validate();
            if (problem != null) throw new ArgumentException("avatar driver settings: " + problem, nameof(settings));
            _avatars = new Avatar[rigs.Length];
            for (int i = 0; i < rigs.Length; i++)
            {
                if (rigs[i] == null) throw new ArgumentNullException(nameof(rigs), "rig " + i + " is null");
                _avatars[i] = new Avatar
                {
                    Height = new HeightCalibration(model.Constants.TrainingEyeHeight),
                    Solver = new RigSolver(rigs[i], _settings.Rig),
                    Output = new RigPose(rigs[i]),
                };
            }
            Skeleton skeleton = model.Constants.Skeleton();
            foreach (Avatar a in _avatars)
            {
                a.Previous = new AvatarPose(skeleton);
                a.Latest = new AvatarPose(skeleton);
                a.Between = new AvatarPose(skeleton);
            }
            _pipeline = new PosePipeline(model, skeleton, rigs.Length, _settings.Pipeline, ownsModel);
        }

        static RigDescription[] Repeat(RigDescription rig, int n)
        {
            if (n < 1) throw new ArgumentOutOfRangeException(nameof(n), n, "avatarCount must be at least 1");
            var rigs = new RigDescription[n];
            for (int i = 0; i < n; i++) rigs[i] = rig;
            return rigs;
        }

        /// <summary>Number of avatars.</summary>
        public int AvatarCount => _avatars.Length;
        /// <summary>The settings (read every frame: change them live, not their objects).</summary>
        public AvatarDriverSettings Settings => _settings;
        /// <summary>The pose pipeline (model, guard, smoothing) shared by all avatars.</summary>
        internal PosePipeline Pipeline => _pipeline;
        /// <summary>What the pipeline did so far (frames, model calls, guard verdicts), for all avatars together.</summary>
        public PipelineStats Stats => _pipeline.Stats;
        /// <summary>The rig an avatar is solved on.</summary>
        public RigDescription Rig(int avatar) => _avatars[avatar].Solver.Rig;
        /// <summary>An avatar's height calibration (explicit <see cref="HeightCalibration.Calibrate"/> and <see cref="HeightCalibration.Reset"/> through it).</summary>
        public HeightCalibration Height(int avatar = 0) => _avatars[avatar].Height;
        /// <summary>An avatar's rig pose as the user sees it (overwritten by <see cref="Update"/>).</summary>
        public RigPose Output(int avatar = 0) => _avatars[avatar].Output;
        /// <summary>An avatar's canonical pose in tracking space at the training scale (the model's output).</summary>
        public AvatarPose CanonicalPose(int avatar = 0) => _pipeline.Pose(avatar);
        /// <summary>An avatar's controller offset estimate (<see cref="AvatarDriverSettings.EstimateControllerOffsets"/>); null before its first frame with the estimate on.</summary>
        public ControllerOffsetEstimator ControllerOffsets(int avatar = 0) => _avatars[avatar].Offsets;
        /// <summary>An avatar's latest tracker frame: device offsets applied, tracking space, the user's scale.</summary>
        public TrackerFrame Trackers(int avatar = 0) => _avatars[avatar].Trackers;

        /// <summary>
        /// Queues one avatar's input frame (raw device poses when <see cref="AvatarDriverSettings.ApplyDeviceOffsets"/>).
        /// Never throws for bad data. Call <see cref="Update"/> once per rendered frame after the submits.
        /// </summary>
        public void Submit(int avatar, in TrackerFrame frame)
        {
            Avatar a = _avatars[avatar];
            a.Trackers = frame;
            float floor = _settings.Rig.FloorHeight;
            double dtRaw = double.IsNaN(a.LastTime) ? 0.0 : frame.Time - a.LastTime;
            if (MathUtil.IsFinite(frame.Time)) a.LastTime = frame.Time;
            float dt = MathUtil.IsFinite(dtRaw) && dtRaw > 0.0 && dtRaw < 1.0 ? (float)dtRaw : 0f;
            if (_settings.ApplyDeviceOffsets)
            {
                DeviceOffsetRotations offsets = _settings.DeviceOffsets;
                if (_settings.EstimateControllerOffsets && _settings.ControllerPrior != null)
                {
                    // the auto convention: the controllers' offsets are estimated, DeviceOffsets' are the start
                    if (a.Offsets == null || a.Offsets.Prior != _settings.ControllerPrior)
                        a.Offsets = new ControllerOffsetEstimator(_settings.ControllerPrior, offsets.Left, offsets.Right);
                    a.Trackers.Head.Rotation = a.Trackers.Head.Rotation * offsets.Head;
                    a.Offsets.Add(in a.Trackers, a.Height.InputScale, dt);
                    a.Offsets.Apply(ref a.Trackers);
                }
                else offsets.Apply(ref a.Trackers);
            }
            TrackerSample head = a.Trackers.Head;
            if (_settings.AutoCalibrateHeight && head.Tracked && head.Position.IsFinite && head.Rotation.IsFinite)
                a.Height.AddSample(head.Position.Y - floor, head.Rotation * Vec3.UnitZ, dt);
            float s = a.Height.InputScale;
            // The model's history was built at the old scale: a new calibration restarts it.
            if (float.IsNaN(a.HistoryScale)) a.HistoryScale = s;
            else if (Math.Abs(s - a.HistoryScale) > 0.005f * a.HistoryScale)
            {
                _pipeline.Restart(avatar);
                a.HistoryScale = s;
                a.Rescaled = true;
            }
            a.Scaled = a.Trackers;
            a.Scaled.Head.Position = ToTraining(a.Trackers.Head.Position, floor, s);
            a.Scaled.Left.Position = ToTraining(a.Trackers.Left.Position, floor, s);
            a.Scaled.Right.Position = ToTraining(a.Trackers.Right.Position, floor, s);
            _pipeline.Submit(avatar, in a.Scaled);
            a.Pending = true;
        }

        static Vec3 ToTraining(Vec3 p, float floor, float s) => new Vec3(p.X * s, (p.Y - floor) * s, p.Z * s);

        /// <summary>Runs the model for every queued tick of every avatar (one batched call per tick) and solves the rigs of the avatars that had input.</summary>
        public void Update()
        {
            long discontinuities = _pipeline.Stats.Discontinuities;
            _pipeline.Update();
            bool restarted = _pipeline.Stats.Discontinuities != discontinuities;
            for (int i = 0; i < _avatars.Length; i++)
            {
                Avatar a = _avatars[i];
                if (!a.Pending) continue;
                a.Pending = false;
                AvatarPose model = _pipeline.Pose(i);
                // The tick before a new calibration is at the old training scale, which is about the
                // tracking origin: blending from it would move the body by the scale change times its
                // distance from the origin.
                bool cut = a.Rescaled || restarted && (model.Time <= a.Latest.Time || model.Time - a.Latest.Time > _settings.Pipeline.MaxGapSeconds);
                a.Rescaled = false;
                if (model.Steps != a.LatestSteps)
                {
                    a.Previous.CopyFrom(cut || a.LatestSteps < 0 ? model : a.Latest);
                    a.Latest.CopyFrom(model);
                    a.LatestSteps = model.Steps;
                }
                AvatarPose pose = _settings.InterpolateTicks ? Interpolate(a, _pipeline.InputTime(i)) : model;
                double dt = double.IsNaN(a.LastSolveTime) ? 0.0 : pose.Time - a.LastSolveTime;
                a.LastSolveTime = pose.Time;
                if (restarted && (dt <= 0.0 || dt > _settings.Pipeline.MaxGapSeconds)) a.Solver.Reset();
                var input = new RigSolveInput
                {
                    Pose = pose,
                    Trackers = a.Trackers,
                    InputScale = a.Height.InputScale,
                    UserEyeHeight = a.Height.UserEyeHeight,
                    TrainingEyeHeight = a.Height.TrainingEyeHeight,
                    DeltaTime = dt > 0.0 && dt < 1.0 ? (float)dt : 0f,
                };
                a.Solver.Solve(in input, a.Output);
            }
        }

        // The rig is shown one model tick late, between the last two ticks, at the display frame's
        // time minus the tick period: on a 72/90/120 Hz display the body then moves every frame
        // instead of holding one frame in three (the model runs at 60 Hz). The head, hands and the
        // eyes' placement still follow this frame's trackers.
        AvatarPose Interpolate(Avatar a, double now)
        {
            AvatarPose p0 = a.Previous, p1 = a.Latest, o = a.Between;
            double period = p1.Time - p0.Time;
            if (!(period > 1e-6) || period > _settings.Pipeline.MaxGapSeconds) return p1;
            float t = (float)Math.Min(1.0, Math.Max(0.0, (now - p1.Time) / period));
            o.PelvisPosition = Vec3.Lerp(p0.PelvisPosition, p1.PelvisPosition, t);
            o.PelvisRotation = Quat.Slerp(p0.PelvisRotation, p1.PelvisRotation, t);
            for (int j = 0; j < o.GlobalRotations.Length; j++)
            {
                o.GlobalRotations[j] = Quat.Slerp(p0.GlobalRotations[j], p1.GlobalRotations[j], t);
                o.GlobalMatrices[j] = o.GlobalRotations[j].ToMat3();
            }
            for (int j = 0; j < o.Positions.Length; j++) o.Positions[j] = Vec3.Lerp(p0.Positions[j], p1.Positions[j], t);
            o.Time = p0.Time + t * period;
            o.Steps = p1.Steps;
            o.Held = p1.Held;
            return o;
        }

        /// <summary>The single-avatar path: <see cref="Submit"/> for avatar 0, then <see cref="Update"/>. Returns avatar 0's rig pose.</summary>
        public RigPose Step(in TrackerFrame frame)
        {
            Submit(0, frame);
            Update();
            return _avatars[0].Output;
        }

        /// <summary>Sets avatar's eye height from its latest HMD height (the user stands straight, looking ahead). False when implausible.</summary>
        public bool CalibrateHeight(int avatar = 0)
        {
            Avatar a = _avatars[avatar];
            return a.Trackers.Head.Position.IsFinite && a.Height.Calibrate(a.Trackers.Head.Position.Y - _settings.Rig.FloorHeight);
        }

        /// <summary>Sets an avatar's standing eye height explicitly, metres. False when implausible.</summary>
        public bool CalibrateHeight(float eyeHeight, int avatar = 0) => _avatars[avatar].Height.Calibrate(eyeHeight);

        /// <summary>Forgets an avatar's calibration and foot locks (a slot handed to a new remote player).</summary>
        public void ResetAvatar(int avatar)
        {
            Avatar a = _avatars[avatar];
            a.Height.Reset();
            a.Solver.Reset();
            a.Offsets?.Reset(_settings.DeviceOffsets.Left, _settings.DeviceOffsets.Right);
            a.LastTime = double.NaN;
            a.LastSolveTime = double.NaN;
            a.HistoryScale = float.NaN;
            a.LatestSteps = -1;
            _pipeline.Restart(avatar);
        }

        /// <summary>Disposes the pipeline (and the model when the driver owns it).</summary>
        public void Dispose() => _pipeline.Dispose();
    }
}
