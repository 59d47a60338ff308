using System;

namespace GeoPose.Core
{
    /// <summary>What <see cref="TrackerGuard.Process"/> made of a raw frame.</summary>
    internal enum GuardVerdict
    {
        /// <summary>Usable (possibly with held trackers substituted).</summary>
        Accepted,
        /// <summary>Not a new moment (time did not advance): nothing to step.</summary>
        Dropped,
        /// <summary>Usable, but continuity broke (teleport, long gap): restart the model's history.</summary>
        Discontinuity,
    }

    /// <summary>
    /// Turns whatever a device delivers into a frame the model can use, without ever throwing.
    /// <list type="bullet">
    /// <item>A tracker is lost when its flag is false, a coordinate is NaN/Inf or absurd, its
    /// quaternion is NaN/Inf or ~zero (non-unit ones are normalised), its pose is repeated bit for
    /// bit for <see cref="PipelineSettings.FrozenFrames"/> frames, or a controller is out of reach of
    /// the HMD. A lost HMD is held where it was last good; a lost controller is held where it was
    /// last good relative to the HMD's heading, so it follows the body. Before anything was good, a
    /// standing default (HMD 1.6 m above the origin) stands in.</item>
    /// <item>A tracker that comes back blends from the held pose to the live one over
    /// <see cref="PipelineSettings.RecoveryBlendFrames"/> frames instead of snapping.</item>
    /// <item>Time: the guard keeps its own monotonic clock, 0 at the first frame, advanced by the raw time deltas. A stamp
    /// that does not advance is dropped (a duplicate) and re-anchors the raw clock, so a clock that
    /// jumps back recovers on the very next frame; after StalledClockFrames such frames, or for a
    /// NaN stamp, the clock advances by NominalFrameSeconds so a broken clock does not freeze the
    /// avatar. A delta over MaxGapSeconds, or an HMD jump over TeleportDistance, is a
    /// discontinuity.</item>
    /// </list>
    /// </summary>
    internal sealed class TrackerGuard
    {
        readonly PipelineSettings _settings;
        readonly TrackerSample[] _lastGood = new TrackerSample[3];
        readonly bool[] _haveGood = new bool[3];
        readonly Vec3[] _relPosition = new Vec3[2];   // controllers relative to the HMD heading
        readonly Quat[] _relRotation = new Quat[2];
        readonly TrackerSample[] _lastRaw = new TrackerSample[3];
        readonly int[] _frozen = new int[3];
        readonly bool[] _wasLost = new bool[3];
        readonly int[] _blendLeft = new int[3];
        readonly TrackerSample[] _lastOut = new TrackerSample[3];
        Vec3 _heading = Vec3.UnitZ;
        double _rawTime, _cleanTime;
        bool _haveTime;
        int _stalled;
        bool _haveRaw;

        /// <summary>Default HMD pose before anything was tracked.</summary>
        public static readonly Vec3 DefaultHeadPosition = new Vec3(0f, 1.6f, 0f);
        /// <summary>Default controller positions relative to the HMD heading, before anything was tracked (arms down).</summary>
        public static readonly Vec3 DefaultLeftOffset = new Vec3(-0.25f, -0.7f, 0.1f), DefaultRightOffset = new Vec3(0.25f, -0.7f, 0.1f);

        /// <summary>Creates a guard with the given settings.</summary>
        public TrackerGuard(PipelineSettings settings)
        {
            _settings = settings ?? new PipelineSettings();
            Reset();
        }

        /// <summary>The guard's clock at the last processed frame, seconds (0 before any).</summary>
        public double Time => _cleanTime;

        /// <summary>Trackers lost in the last processed frame, as bits (1 head, 2 left, 4 right).</summary>
        public int LostMask { get; private set; }

        /// <summary>Forgets all history.</summary>
        public void Reset()
        {
            for (int s = 0; s < 3; s++) { _haveGood[s] = false; _frozen[s] = 0; _wasLost[s] = false; _blendLeft[s] = 0; }
            _relPosition[0] = DefaultLeftOffset; _relPosition[1] = DefaultRightOffset;
            _relRotation[0] = Quat.Identity; _relRotation[1] = Quat.Identity;
            _heading = Vec3.UnitZ;
            _haveTime = false; _haveRaw = false; _stalled = 0;
            _rawTime = 0; _cleanTime = 0;
        }

        /// <summary>
        /// Sanitises one raw frame into clean (finite, unit quaternions, tracked). clean.Time is the
        /// guard's own clock: 0 at the first frame, then the raw deltas (see the class remarks).
        /// </summary>
        public GuardVerdict Process(in TrackerFrame raw, out TrackerFrame clean)
        {
            GuardVerdict verdict = AdvanceClock(raw.Time);
            clean = default(TrackerFrame);
            clean.Time = _cleanTime;
            if (verdict == GuardVerdict.Dropped) return verdict;

            // HMD first: the controllers' fallbacks hang off it.
            TrackerSample head;
            bool headOk = TryAccept(TrackerIndex.Head, raw.Head, out head);
            bool teleport = false;
            if (headOk)
            {
                if (_haveGood[0] && _settings.TeleportDistance > 0f && Vec3.Distance(head.Position, _lastGood[0].Position) > _settings.TeleportDistance) teleport = true; // 0 = off
                _lastGood[0] = head; _haveGood[0] = true;
            }
            else
            {
                head = _haveGood[0] ? _lastGood[0] : new TrackerSample(DefaultHeadPosition, Quat.Identity, true);
            }
            Mat3 heading = Heading(head);
            int lost = headOk ? 0 : 1;
            head = Blend(TrackerIndex.Head, head, headOk, teleport);
            clean.Head = head;

            for (int k = 0; k < 2; k++)
            {
                int s = k + 1;
                TrackerSample c;
                bool ok = TryAccept(s, k == 0 ? raw.Left : raw.Right, out c);
                if (ok && Vec3.Distance(c.Position, head.Position) > _settings.MaxReach) ok = false;
                if (ok)
                {
                    _lastGood[s] = c; _haveGood[s] = true;
                    _relPosition[k] = heading * (c.Position - head.Position);
                    _relRotation[k] = Quat.FromMat3(heading * c.Rotation.ToMat3());
                }
                else
                {
                    lost |= 1 << s;
                    c = new TrackerSample(heading.TransposeMultiply(_relPosition[k]) + head.Position,
                        Quat.FromMat3(heading.TransposeMultiply(_relRotation[k].ToMat3())), true);
                }
                c = Blend(s, c, ok, teleport);
                if (k == 0) clean.Left = c; else clean.Right = c;
            }
            LostMask = lost;
            return teleport || verdict == GuardVerdict.Discontinuity ? GuardVerdict.Discontinuity : GuardVerdict.Accepted;
        }

        // The clean clock starts at 0 and advances by the raw deltas, clamped: a garbage stamp of 1e30
        // must not push it where adding 1/90 s no longer changes a double.
        GuardVerdict AdvanceClock(double t)
        {
            if (!_haveTime)
            {
                _haveTime = true;
                _rawTime = MathUtil.IsFinite(t) ? t : 0.0;
                _cleanTime = 0.0;
                return GuardVerdict.Accepted;
            }
            if (!MathUtil.IsFinite(t))
            {
                _cleanTime += _settings.NominalFrameSeconds;
                return GuardVerdict.Accepted;
            }
            double dt = t - _rawTime;
            _rawTime = t;
            if (!(dt > 0.0))
            {
                if (++_stalled < _settings.StalledClockFrames) return GuardVerdict.Dropped;
                _cleanTime += _settings.NominalFrameSeconds;
                return GuardVerdict.Accepted;
            }
            _stalled = 0;
            if (dt > _settings.MaxGapSeconds)
            {
                // The history restarts anyway; how long the gap was does not matter.
                _cleanTime += _settings.MaxGapSeconds;
                return GuardVerdict.Discontinuity;
            }
            _cleanTime += dt;
            return GuardVerdict.Accepted;
        }

        bool TryAccept(int s, in TrackerSample raw, out TrackerSample accepted)
        {
            accepted = raw;
            bool repeated = _haveRaw && raw.Position.Equals(_lastRaw[s].Position) &&
                raw.Rotation.X == _lastRaw[s].Rotation.X && raw.Rotation.Y == _lastRaw[s].Rotation.Y &&
                raw.Rotation.Z == _lastRaw[s].Rotation.Z && raw.Rotation.W == _lastRaw[s].Rotation.W;
            _frozen[s] = repeated ? _frozen[s] + 1 : 0;
            _lastRaw[s] = raw;
            if (s == 2) _haveRaw = true;

            if (!raw.Tracked || _frozen[s] >= _settings.FrozenFrames) return false;
            Vec3 p = raw.Position;
            float lim = _settings.MaxCoordinate;
            if (!p.IsFinite || Math.Abs(p.X) > lim || Math.Abs(p.Y) > lim || Math.Abs(p.Z) > lim) return false;
            // A device that reports exactly the tracking origin has no pose yet (XR runtimes do so
            // on their first frames while flagging it tracked); no real HMD or controller sits there.
            if (p.X == 0f && p.Y == 0f && p.Z == 0f) return false;
            Quat q;
            if (!Quat.TryNormalize(raw.Rotation, out q)) return false;
            accepted = new TrackerSample(p, q, true);
            return true;
        }

        // The HMD's heading as a rotation (rows x, y, z of the frame it faces): the same rule as the
        // avatar frame, including its fallbacks, so a held controller turns with the body.
        Mat3 Heading(in TrackerSample head)
        {
            AvatarFrame f = AvatarFrame.Solve(head.Position, head.Rotation, head.Position, head.Position, _heading);
            _heading = f.Forward;
            return f.M;
        }

        TrackerSample Blend(int s, TrackerSample target, bool live, bool snap)
        {
            if (snap) _blendLeft[s] = 0;
            else if (live && _wasLost[s]) _blendLeft[s] = Math.Max(1, _settings.RecoveryBlendFrames);
            _wasLost[s] = !live;
            TrackerSample o = target;
            if (_blendLeft[s] > 0 && live)
            {
                // Close 1/remaining of the gap each frame: reaches the live pose in exactly N frames.
                float a = 1f / _blendLeft[s];
                o = new TrackerSample(Vec3.Lerp(_lastOut[s].Position, target.Position, a),
                    Quat.Slerp(_lastOut[s].Rotation, target.Rotation, a), true);
                _blendLeft[s]--;
            }
            _lastOut[s] = o;
            return o;
        }
    }
}
