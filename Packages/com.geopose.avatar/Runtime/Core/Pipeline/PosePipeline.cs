using System;

namespace GeoPose.Core
{
    /// <summary>Counters of what a <see cref="PosePipeline"/> absorbed; for logs and tests.</summary>
    public struct PipelineStats
    {
        /// <summary>Model invocations (one per Update that had ticks for windowed; one per tick round for streaming).</summary>
        public long ModelCalls;
        /// <summary>Input frames whose time did not advance.</summary>
        public long DroppedFrames;
        /// <summary>Teleports, long gaps and clock restarts that restarted an avatar's history.</summary>
        public long Discontinuities;
        /// <summary>Steps that kept the previous pose because the model's output was unusable.</summary>
        public long HeldSteps;
        /// <summary>Exceptions thrown by the model backend (caught; the pose is held).</summary>
        public long ModelErrors;
        /// <summary>Input frames with at least one tracker treated as lost.</summary>
        public long FramesWithLostTrackers;
        /// <summary>Queued ticks dropped, oldest first, because more than a window of them arrived between two Updates.</summary>
        public long DroppedTicks;
    }

    /// <summary>
    /// The per-frame runtime for N avatars sharing one model: push each avatar's tracker frame
    /// (<see cref="Submit"/>), then <see cref="Update"/> once per rendered frame. Update steps the model
    /// for every 60 Hz tick that elapsed, in one batched call for all avatars (the multiplayer path),
    /// decodes Y through the avatar frame and FK and writes each avatar's <see cref="AvatarPose"/> in
    /// tracking space. Bad input never throws and never produces NaN (see <see cref="TrackerGuard"/>);
    /// an unusable model output holds the last good pose. Allocation-free after construction.
    /// The pipeline does not own the model unless ownsModel is set.
    /// </summary>
    public sealed class PosePipeline : IDisposable
    {
        readonly IPoseModel _model;
        readonly bool _ownsModel;
        readonly Skeleton _skeleton;
        readonly PipelineSettings _settings;
        readonly AvatarSlot[] _slots;
        readonly bool _windowed;
        readonly float[] _x, _y;
        readonly float[] _features;                          // one frame's X: the model's FeatureSize
        readonly TrackerFrame[] _incoming = new TrackerFrame[ModelShape.Window];
        readonly Mat3[] _locals;
        readonly StreamingState _state;
        PipelineStats _stats;
        bool _disposed;

        /// <summary>Creates a pipeline for avatarCount avatars on one model (its Kind decides windowed or streaming).</summary>
        public PosePipeline(IPoseModel model, Skeleton skeleton, int avatarCount = 1, PipelineSettings settings = null, bool ownsModel = false)
        {
            _model = model ?? throw new ArgumentNullException(nameof(model));
            _skeleton = skeleton ?? throw new ArgumentNullException(nameof(skeleton));
            if (skeleton.RotationJointCount != CanonicalSkeleton.RotationJointCount)
                throw new ArgumentException("the model predicts " + CanonicalSkeleton.RotationJointCount + " rotation joints; the skeleton has " + skeleton.RotationJointCount, nameof(skeleton));
            if (avatarCount < 1) throw new ArgumentOutOfRangeException(nameof(avatarCount));
            _settings = settings ?? new PipelineSettings();
            _ownsModel = ownsModel;
            _windowed = model.Kind == PoseModelKind.Windowed;
            ModelConstants constants = model.Constants ?? throw new ArgumentException("the model reports no constants", nameof(model));
            _features = new float[constants.FeatureSize];
            _slots = new AvatarSlot[avatarCount];
            for (int i = 0; i < avatarCount; i++) _slots[i] = new AvatarSlot(_settings, skeleton, constants, _windowed);
            _x = new float[avatarCount * _features.Length * (_windowed ? ModelShape.Window : 1)];
            _y = new float[avatarCount * ModelShape.OutputSize];
            _locals = new Mat3[skeleton.RotationJointCount];
            if (!_windowed) _state = new StreamingState(avatarCount);
        }

        /// <summary>Number of avatars (the model's batch).</summary>
        public int AvatarCount => _slots.Length;
        /// <summary>The skeleton poses are built on.</summary>
        public Skeleton Skeleton => _skeleton;
        /// <summary>Counters so far.</summary>
        public PipelineStats Stats => _stats;

        /// <summary>The latest pose of an avatar (the rest pose until its first step). Overwritten by Update.</summary>
        public AvatarPose Pose(int avatar) => _slots[avatar].Pose;

        /// <summary>An avatar's input clock at its latest submitted frame, seconds (the clock <see cref="AvatarPose.Time"/> is on).</summary>
        public double InputTime(int avatar) => _slots[avatar].Guard.Time;

        /// <summary>
        /// Queues one avatar's tracker frame (time in seconds, any rate). Never throws for bad data.
        /// At most a window of ticks (35, 0.58 s) waits for Update: beyond that the oldest are
        /// dropped (<see cref="PipelineStats.DroppedTicks"/>), since the windowed model reads only the
        /// newest window and a streaming model is better off late than replaying a stale backlog.
        /// </summary>
        public void Submit(int avatar, in TrackerFrame frame)
        {
            AvatarSlot slot = _slots[avatar];
            TrackerFrame clean;
            GuardVerdict v = slot.Guard.Process(frame, out clean);
            if (v == GuardVerdict.Dropped) { _stats.DroppedFrames++; return; }
            if (slot.Guard.LostMask != 0) _stats.FramesWithLostTrackers++;
            if (v == GuardVerdict.Discontinuity)
            {
                _stats.Discontinuities++;
                slot.Resampler.Reset();
                slot.TickCount = 0;
                slot.Restart = true;
            }
            bool gap;
            int n = slot.Resampler.Push(clean, _incoming, out gap);
            if (gap)
            {
                slot.Ticks[0] = _incoming[0];
                slot.TickCount = 1;
                slot.Restart = true;
                _stats.Discontinuities++;
                return;
            }
            int overflow = slot.TickCount + n - slot.Ticks.Length;
            if (overflow > 0)
            {
                Array.Copy(slot.Ticks, overflow, slot.Ticks, 0, slot.TickCount - overflow);
                slot.TickCount -= overflow;
                _stats.DroppedTicks += overflow;
            }
            Array.Copy(_incoming, 0, slot.Ticks, slot.TickCount, n);
            slot.TickCount += n;
        }

        /// <summary>
        /// Restarts an avatar's model history at its next tick (streaming: a zero state; windowed:
        /// the window refilled), keeping its clock and guard: for when the input's meaning changed,
        /// such as a new height calibration (the history holds the old scale).
        /// </summary>
        public void Restart(int avatar)
        {
            AvatarSlot slot = _slots[avatar];
            slot.Restart = true;
        }

        /// <summary>Submit for avatar 0 followed by Update: the single-player path. Returns avatar 0's pose.</summary>
        public AvatarPose Push(in TrackerFrame frame)
        {
            Submit(0, frame);
            Update();
            return _slots[0].Pose;
        }

        /// <summary>Steps the model for all queued ticks of all avatars and refreshes their poses. Returns model calls made.</summary>
        public int Update()
        {
            if (_disposed) return 0;
            return _windowed ? UpdateWindowed() : UpdateStreaming();
        }

        int UpdateWindowed()
        {
            bool any = false;
            int frameFloats = ModelShape.Window * _features.Length;
            for (int b = 0; b < _slots.Length; b++)
            {
                AvatarSlot slot = _slots[b];
                for (int k = 0; k < slot.TickCount; k++)
                {
                    FeaturesOf(slot, k, _features);
                    if (slot.Restart) { slot.History.Fill(_features); }
                    else slot.History.Push(_features);
                    slot.Restart = false;
                }
                if (slot.TickCount > 0) any = true;
                slot.History.CopyTo(new Span<float>(_x, b * frameFloats, frameFloats));
            }
            if (!any) return 0;
            bool ok = true;
            try { _model.RunWindowed(_slots.Length, _x, _y); }
            catch (Exception) { ok = false; _stats.ModelErrors++; }
            _stats.ModelCalls++;
            for (int b = 0; b < _slots.Length; b++)
            {
                AvatarSlot slot = _slots[b];
                if (slot.TickCount == 0) continue;
                bool restarted = slot.ResetFiltersPending;
                Emit(slot, ok, new ReadOnlySpan<float>(_y, b * ModelShape.OutputSize, ModelShape.OutputSize), restarted);
                slot.TickCount = 0;
            }
            return 1;
        }

        int UpdateStreaming()
        {
            int rounds = 0;
            for (int b = 0; b < _slots.Length; b++) rounds = Math.Max(rounds, _slots[b].TickCount);
            int fs = _features.Length;
            for (int r = 0; r < rounds; r++)
            {
                for (int b = 0; b < _slots.Length; b++)
                {
                    AvatarSlot slot = _slots[b];
                    if (r >= slot.TickCount) continue;   // padding row: output ignored, state not committed
                    if (slot.Restart) _state.Reset(b);
                    FeaturesOf(slot, r, new Span<float>(_x, b * fs, fs));   // reads Restart: filters restart too
                    slot.Restart = false;
                }
                bool ok = true;
                try { _model.RunStreaming(_slots.Length, _x, _state.H, _state.C, _y, _state.HOut, _state.COut); }
                catch (Exception) { ok = false; _stats.ModelErrors++; }
                _stats.ModelCalls++;
                for (int b = 0; b < _slots.Length; b++)
                {
                    AvatarSlot slot = _slots[b];
                    if (r >= slot.TickCount) continue;
                    if (ok && StateFinite(b)) _state.Commit(b);
                    else { _state.Reset(b); }
                    if (r == slot.TickCount - 1)
                        Emit(slot, ok, new ReadOnlySpan<float>(_y, b * ModelShape.OutputSize, ModelShape.OutputSize), slot.ResetFiltersPending);
                }
            }
            for (int b = 0; b < _slots.Length; b++) _slots[b].TickCount = 0;
            return rounds;
        }

        bool StateFinite(int b)
        {
            int n = _state.Batch;
            for (int l = 0; l < ModelShape.Layers; l++)
            {
                int o = (l * n + b) * ModelShape.Hidden;
                if (!MathUtil.AllFinite(new ReadOnlySpan<float>(_state.HOut, o, ModelShape.Hidden)) ||
                    !MathUtil.AllFinite(new ReadOnlySpan<float>(_state.COut, o, ModelShape.Hidden))) return false;
            }
            return true;
        }

        void FeaturesOf(AvatarSlot slot, int k, Span<float> dst)
        {
            if (slot.Restart) { slot.ResetFiltersPending = true; slot.InputFilter.Reset(); slot.Input.Reset(); }
            TrackerFrame tick = slot.Ticks[k];
            if (_settings.InputSmoothing)
            {
                // The model and its avatar frame read the filtered trackers; the caller's rig keeps the raw ones.
                // Ticks are 60 Hz apart; the first after a reset passes unchanged whatever dt says.
                tick = slot.InputFilter.Filter(tick, (float)(tick.Time - slot.LastTickTime),
                    _settings.InputSmoothingMinCutoffHz, _settings.InputSmoothingBeta, _settings.InputSmoothingDerivativeCutoffHz);
            }
            else slot.InputFilter.Reset();   // switched on later, it starts from the live trackers
            AvatarFrame frame = AvatarFrame.Solve(tick, slot.Forward);
            slot.Forward = frame.Forward;
            slot.LastFrame = frame;
            slot.LastTickTime = tick.Time;
            slot.Input.Write(tick, frame, dst);
        }

        void Emit(AvatarSlot slot, bool modelOk, ReadOnlySpan<float> y, bool restarted)
        {
            slot.ResetFiltersPending = false;
            AvatarPose pose = slot.Pose;
            double time = slot.LastTickTime;
            float dt = slot.HasStepped ? (float)(time - slot.LastStepTime) : 0f;
            if (!modelOk || !AllFinite(y)) { pose.Held = true; _stats.HeldSteps++; return; }

            Vec3 p; Mat3 r;
            PoseDecoder.DecodeRoot(y, slot.LastFrame, out p, out r);
            PoseDecoder.DecodeLocals(y, _skeleton.RotationJointCount, _locals);
            if (_settings.Smoothing)
            {
                if (restarted || !slot.HasStepped) slot.ResetFilters();
                float mc = _settings.SmoothingMinCutoffHz, beta = _settings.SmoothingBeta, dc = _settings.SmoothingDerivativeCutoffHz;
                p = slot.PelvisFilter.Filter(p, dt, mc, beta, dc);
                r = slot.RotationFilters[0].Filter(Quat.FromMat3(r), dt, mc, beta, dc).ToMat3();
                for (int j = 1; j < _locals.Length; j++)
                    _locals[j] = slot.RotationFilters[j].Filter(Quat.FromMat3(_locals[j]), dt, mc, beta, dc).ToMat3();
            }
            ForwardKinematics.Solve(_skeleton, p, r, _locals, pose.GlobalMatrices, pose.Positions);
            for (int i = 0; i < pose.Positions.Length; i++)
            {
                if (!pose.Positions[i].IsFinite)
                {
                    // Finite but absurd outputs can overflow in FK: restore the previous pose from its rotations.
                    RebuildFromQuaternions(pose);
                    pose.Held = true; _stats.HeldSteps++;
                    return;
                }
            }
            for (int j = 0; j < pose.GlobalRotations.Length; j++) pose.GlobalRotations[j] = Quat.FromMat3(pose.GlobalMatrices[j]);
            pose.PelvisPosition = pose.Positions[0];
            pose.PelvisRotation = pose.GlobalRotations[0];
            pose.Time = time;
            pose.Steps++;
            pose.Held = false;
            slot.LastStepTime = time;
            slot.HasStepped = true;
        }

        void RebuildFromQuaternions(AvatarPose pose)
        {
            for (int j = 0; j < pose.GlobalRotations.Length; j++) pose.GlobalMatrices[j] = pose.GlobalRotations[j].ToMat3();
            for (int j = 0; j < _locals.Length; j++)
            {
                int parent = _skeleton.Parent(j);
                _locals[j] = parent < 0 ? Mat3.Identity : pose.GlobalMatrices[parent].TransposeMultiply(pose.GlobalMatrices[j]);
            }
            ForwardKinematics.Solve(_skeleton, pose.PelvisPosition, pose.GlobalMatrices[0], _locals, pose.GlobalMatrices, pose.Positions);
        }

        static bool AllFinite(ReadOnlySpan<float> y) => MathUtil.AllFinite(y);

        /// <summary>Disposes the model if this pipeline owns it.</summary>
        public void Dispose()
        {
            if (_disposed) return;
            _disposed = true;
            if (_ownsModel) _model.Dispose();
        }
    }
}
