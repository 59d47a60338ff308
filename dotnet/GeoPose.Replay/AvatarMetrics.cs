using System;
using System.Collections.Generic;
using GeoPose.Core;

namespace GeoPose.Replay
{
    /// <summary>
    /// The replay summary's measures of the avatar as the user sees it, accumulated frame by frame in
    /// constant memory (a recording of any length). Targets (the HMD's eye point, the wrist each
    /// controller implies) and the eye point are recomputed here from the tracker frame, the rig
    /// description and the settings, not read from the solver. Definitions: tracker-formats.md
    /// "Replay summary".
    /// </summary>
    public sealed class AvatarMetrics
    {
        /// <summary>A sole within this of the floor (either side) is in contact, metres.</summary>
        public const double ContactDistance = 0.02;
        /// <summary>Standing: the HMD moves slower than this horizontally over <see cref="StandingWindow"/>, m/s.</summary>
        public const double StandingSpeed = 0.2;
        /// <summary>Window of the standing speed, seconds.</summary>
        public const double StandingWindow = 0.25;
        /// <summary>Standing: the HMD is at least this fraction of the calibrated eye height (not crouching).</summary>
        public const double StandingHeightFraction = 0.85;
        const int Reservoir = 1 << 16;

        readonly RigDescription _rig;
        readonly RigSettings _settings;
        readonly int _head, _lHand, _rHand, _lAnkle, _rAnkle, _hips;
        readonly int[] _body;
        readonly bool[] _aboveFeet;
        readonly Vec3[] _bodyNow;
        readonly JerkMeter _jerk;
        // HMD samples of the last StandingWindow seconds
        readonly Queue<(double t, Vec3 p)> _hmd = new Queue<(double, Vec3)>();
        Vec3 _prevL, _prevR; bool _prevLContact, _prevRContact, _hasPrev; double _prevTime;
        readonly List<double> _ms = new List<double>();
        readonly Random _rng = new Random(7);

        /// <summary>One frame's measures as <see cref="Add"/> computed them; NaN where not measured.</summary>
        public struct FrameValues
        {
            /// <summary>Each sole's height above the floor, metres.</summary>
            public double LeftSole, RightSole;
            /// <summary>Eye point to the HMD, each hand to its wrist target, metres.</summary>
            public double EyeError, LeftHandError, RightHandError;
            /// <summary>Whether the frame counts as standing.</summary>
            public bool Standing;
            /// <summary>What the errors are measured against: the HMD and each wrist target at the rig's height.</summary>
            public Vec3 EyeTarget, LeftWristTarget, RightWristTarget;

            /// <summary>Nothing measured.</summary>
            public static FrameValues None => new FrameValues
            {
                LeftSole = double.NaN, RightSole = double.NaN, EyeError = double.NaN, LeftHandError = double.NaN, RightHandError = double.NaN,
                EyeTarget = NaN3, LeftWristTarget = NaN3, RightWristTarget = NaN3,
            };
        }

        static readonly Vec3 NaN3 = new Vec3(float.NaN, float.NaN, float.NaN);

        /// <summary>The last frame's measures (the summary's sums are of these).</summary>
        public FrameValues Last = FrameValues.None;

        /// <summary>Frames measured.</summary>
        public long Frames;
        /// <summary>Frames with a non-finite value anywhere in the output (rig or canonical pose).</summary>
        public long NanFrames;
        /// <summary>Frames whose model pose was held.</summary>
        public long HeldFrames;
        double _handSum, _handMax; long _handN;
        double _headSum, _headMax; long _headN;
        long _contact; double _lowestSum, _lowestMin = double.PositiveInfinity, _bodyBelowMax;
        double _skateSum; long _skateN;
        long _pelvisBelowHead;
        double _pelvisSum, _pelvisMin = double.PositiveInfinity, _pelvisMax = double.NegativeInfinity;
        long _standing, _standingContact; double _standingLowestSum;
        double _msSum; long _msN;
        // the same after the eye height was first calibrated (before it the rig has the training size)
        bool _calibrated;
        double _handSumC, _headSumC, _standingLowestSumC; long _handNC, _headNC, _standingC, _standingContactC;

        /// <summary>Replay time at which the eye height was first calibrated, seconds (NaN: never).</summary>
        public double CalibratedAt = double.NaN;
        /// <summary>Hand error mean over frames after calibration, metres.</summary>
        public double? HandErrorMeanCalibrated => Mean(_handSumC, _handNC);
        /// <summary>Head error mean over frames after calibration, metres.</summary>
        public double? HeadErrorMeanCalibrated => Mean(_headSumC, _headNC);
        /// <summary>Standing frames after calibration.</summary>
        public long StandingFramesCalibrated => _standingC;
        /// <summary>Foot contact over standing frames after calibration.</summary>
        public double? StandingFootContactFractionCalibrated => Mean(_standingContactC, _standingC);
        /// <summary>Lowest foot point mean over standing frames after calibration, metres.</summary>
        public double? StandingLowestFootPointMeanCalibrated => Mean(_standingLowestSumC, _standingC);

        /// <summary>Measures avatars of this rig solved with these settings; framePeriod: the display's frame time for <see cref="Still"/> (NaN: the replay clock as it is).</summary>
        public AvatarMetrics(RigDescription rig, RigSettings settings, double framePeriod = double.NaN)
        {
            _rig = rig; _settings = settings;
            _head = rig.BoneOf(5); _lHand = rig.BoneOf(RigDescription.LeftHandSlot); _rHand = rig.BoneOf(RigDescription.RightHandSlot);
            _lAnkle = rig.BoneOf(16); _rAnkle = rig.BoneOf(17); _hips = rig.Hips;
            var body = new List<int>();
            for (int b = 0; b < rig.BoneCount; b++) if (rig.UnderHips[b]) body.Add(b);
            _body = body.ToArray();
            _aboveFeet = RigSolver.BodyBones(rig);     // the joints the floor clamp keeps up besides the soles
            _bodyNow = new Vec3[_body.Length];
            _jerk = new JerkMeter(_body.Length);
            Still = new FrameMeasures(rig, framePeriod);
        }

        /// <summary>The measures for real recordings (stillness, eye flicker), fed by <see cref="Add"/>.</summary>
        public readonly FrameMeasures Still;

        /// <summary>
        /// Adds one output frame. time: the replay clock (seconds); advanced: whether it moved since
        /// the last frame (derivatives skip frames that did not); trackers: the driver's tracker frame
        /// (tracking space, user scale); userEyeHeight / inputScale: the calibration now; truth: the
        /// ground truth's 22 canonical points at this frame (null: none).
        /// </summary>
        public void Add(RigPose o, AvatarPose canonical, in TrackerFrame trackers, float userEyeHeight, float inputScale,
                        double time, bool advanced, double frameSeconds, bool calibrated = false, Vec3[] truth = null)
        {
            Frames++;
            Last = FrameValues.None;
            if (calibrated && double.IsNaN(CalibratedAt)) CalibratedAt = time;
            _calibrated = calibrated;
            AddTime(frameSeconds);
            if (canonical != null && canonical.Held) HeldFrames++;
            if (!Finite(o) || (canonical != null && !AllFinite(canonical.Positions)))
            {
                NanFrames++;
                _hasPrev = false; _jerk.Break(); Still.Break();
                return;
            }
            float f = o.Scale;
            float floor = _settings.FloorHeight;
            float heightMap = o.HeightMap;   // the solve's (1 when the rig is scaled to the user)
            Vec3[] p = o.Positions;

            // head: the rig's eye point (head bone plus its eye offset at the rig's scale) vs the HMD
            double headError = double.NaN;
            if (o.HeadTracked)
            {
                Quat headFrame = o.Rotations[_head] * _rig.RestRotation(_head).Conjugate;
                Vec3 eye = p[_head] + headFrame * (_rig.EyeOffset * f);
                Vec3 hmd = MapHeight(trackers.Head.Position, floor, heightMap);
                double e = Vec3.Distance(eye, hmd);
                Last.EyeError = e; Last.EyeTarget = hmd; headError = e;
                _headSum += e; _headN++; _headMax = Math.Max(_headMax, e);
                if (_calibrated) { _headSumC += e; _headNC++; }
            }
            // hands: the wrist each controller implies (its tracked point minus the controller-to-wrist
            // distance along the T-pose hand, at the user's scale) vs the rig's hand bone
            float toWrist = _settings.ControllerToWrist / inputScale;
            Hand(o.LeftTracked, trackers.Left, -toWrist, p[_lHand], floor, heightMap, ref Last.LeftHandError, ref Last.LeftWristTarget);
            Hand(o.RightTracked, trackers.Right, toWrist, p[_rHand], floor, heightMap, ref Last.RightHandError, ref Last.RightWristTarget);

            // feet: each sole is its ankle bone minus the rig's rest ankle height (at the rig's scale)
            double ankle = _rig.AnkleHeight * f;
            double lSole = p[_lAnkle].Y - ankle - floor, rSole = p[_rAnkle].Y - ankle - floor;
            double lowest = Math.Min(lSole, rSole);
            Last.LeftSole = lSole; Last.RightSole = rSole;
            bool contact = Math.Abs(lowest) <= ContactDistance;
            if (contact) _contact++;
            _lowestSum += lowest; _lowestMin = Math.Min(_lowestMin, lowest);
            _bodyBelowMax = Math.Max(_bodyBelowMax, RigSolver.BodyBelowFloor(p, _aboveFeet, floor));
            bool lC = Math.Abs(lSole) <= ContactDistance, rC = Math.Abs(rSole) <= ContactDistance;
            if (_hasPrev && time > _prevTime)
            {
                double dt = time - _prevTime;
                if (lC && _prevLContact) { _skateSum += Horizontal(p[_lAnkle] - _prevL) / dt; _skateN++; }
                if (rC && _prevRContact) { _skateSum += Horizontal(p[_rAnkle] - _prevR) / dt; _skateN++; }
            }
            if (!_hasPrev || time > _prevTime)
            {
                _prevL = p[_lAnkle]; _prevR = p[_rAnkle]; _prevLContact = lC; _prevRContact = rC; _prevTime = time; _hasPrev = true;
            }

            double pelvis = p[_hips].Y - floor;
            _pelvisSum += pelvis; _pelvisMin = Math.Min(_pelvisMin, pelvis); _pelvisMax = Math.Max(_pelvisMax, pelvis);
            if (p[_hips].Y < p[_head].Y) _pelvisBelowHead++;

            // standing: the HMD slow over the last quarter second and near the standing eye height
            if (trackers.Head.Tracked && trackers.Head.Position.IsFinite)
            {
                _hmd.Enqueue((time, trackers.Head.Position));
                while (_hmd.Count > 1 && time - _hmd.Peek().t > StandingWindow) _hmd.Dequeue();
                var (t0, p0) = _hmd.Peek();
                double span = time - t0;
                bool slow = span >= 0.5 * StandingWindow && Horizontal(trackers.Head.Position - p0) / span < StandingSpeed;
                bool tall = trackers.Head.Position.Y - floor >= StandingHeightFraction * userEyeHeight;
                if (slow && tall)
                {
                    Last.Standing = true;
                    _standing++;
                    _standingLowestSum += lowest;
                    if (contact) _standingContact++;
                    if (_calibrated)
                    {
                        _standingC++;
                        _standingLowestSumC += lowest;
                        if (contact) _standingContactC++;
                    }
                }
            }

            // jitter: third derivative of the body bones' positions over real time
            if (advanced || _jerk.Empty)
            {
                for (int i = 0; i < _body.Length; i++) _bodyNow[i] = p[_body[i]];
                _jerk.Add(time, _bodyNow);
            }
            bool hmdOk = trackers.Head.Tracked && trackers.Head.Position.IsFinite;
            Still.Add(o, hmdOk ? trackers.Head.Position : (Vec3?)null, headError, lSole, rSole, time, advanced, truth);
        }

        void Hand(bool tracked, TrackerSample c, float signedToWrist, Vec3 hand, float floor, float heightMap, ref double error, ref Vec3 target)
        {
            if (!tracked || !Quat.TryNormalize(c.Rotation, out Quat r)) return;
            Vec3 wrist = MapHeight(c.Position - r * new Vec3(signedToWrist, 0f, 0f), floor, heightMap);
            double e = Vec3.Distance(hand, wrist);
            error = e; target = wrist;
            _handSum += e; _handN++; _handMax = Math.Max(_handMax, e);
            if (_calibrated) { _handSumC += e; _handNC++; }
        }

        void AddTime(double seconds)
        {
            double ms = seconds * 1000.0;
            _msSum += ms; _msN++;
            if (_ms.Count < Reservoir) _ms.Add(ms);
            else { long k = (long)(_rng.NextDouble() * _msN); if (k < Reservoir) _ms[(int)k] = ms; }
        }

        static Vec3 MapHeight(Vec3 v, float floor, float heightMap) => new Vec3(v.X, floor + (v.Y - floor) * heightMap, v.Z);
        static double Horizontal(Vec3 d) => Math.Sqrt((double)d.X * d.X + (double)d.Z * d.Z);
        static bool AllFinite(Vec3[] v) { foreach (var x in v) if (!x.IsFinite) return false; return true; }
        static bool Finite(RigPose o)
        {
            if (!AllFinite(o.Positions) || !o.HipsPosition.IsFinite || !o.EyePoint.IsFinite || !MathUtil.IsFinite(o.Scale)) return false;
            foreach (var q in o.Rotations) if (!q.IsFinite) return false;
            return true;
        }

        static double? Mean(double sum, long n) => n > 0 ? sum / n : (double?)null;

        /// <summary>Mean hand-to-controller-target distance over tracked hand samples, metres (null: none).</summary>
        public double? HandErrorMean => Mean(_handSum, _handN);
        /// <summary>Largest hand error, metres.</summary>
        public double? HandErrorMax => _handN > 0 ? _handMax : (double?)null;
        /// <summary>Mean eye-point-to-HMD distance over tracked frames, metres.</summary>
        public double? HeadErrorMean => Mean(_headSum, _headN);
        /// <summary>Largest head error, metres.</summary>
        public double? HeadErrorMax => _headN > 0 ? _headMax : (double?)null;
        /// <summary>Fraction of measured frames with the lower sole within 2 cm of the floor.</summary>
        public double? FootContactFraction => Mean(_contact, Finite());
        /// <summary>Mean signed height of the lower sole above the floor, metres.</summary>
        public double? LowestFootPointMean => Mean(_lowestSum, Finite());
        /// <summary>Deepest the lower sole went below the floor, metres (0 if never).</summary>
        public double? FloorPenetrationMax => Finite() > 0 ? Math.Max(0, -_lowestMin) : (double?)null;
        /// <summary>Deepest any joint above the feet (hips, spine, head, arms, knees) went below the floor, metres (0 if never).</summary>
        public double? BodyFloorPenetrationMax => Finite() > 0 ? _bodyBelowMax : (double?)null;
        /// <summary>Mean horizontal speed of a sole while it stays in contact, m/s.</summary>
        public double? FootSkate => Mean(_skateSum, _skateN);
        /// <summary>Fraction of frames with the hips below the head bone.</summary>
        public double? PelvisBelowHeadFraction => Mean(_pelvisBelowHead, Finite());
        /// <summary>Hips height above the floor: mean, min, max.</summary>
        public (double? mean, double? min, double? max) PelvisHeight => Finite() > 0 ? (_pelvisSum / Finite(), _pelvisMin, _pelvisMax) : (null, null, null);
        /// <summary>Jitter of the body bones, m/s^3 (null with fewer than four advancing frames).</summary>
        public double? Jitter => _jerk.Mean;
        /// <summary>Frames judged standing.</summary>
        public long StandingFrames => _standing;
        /// <summary>Foot contact over standing frames.</summary>
        public double? StandingFootContactFraction => Mean(_standingContact, _standing);
        /// <summary>Lowest foot point mean over standing frames, metres.</summary>
        public double? StandingLowestFootPointMean => Mean(_standingLowestSum, _standing);
        /// <summary>Mean driver time per frame, milliseconds.</summary>
        public double? MsMean => Mean(_msSum, _msN);
        /// <summary>A percentile (0-100) of the driver time per frame, milliseconds (from a bounded sample).</summary>
        public double? MsPercentile(double pct)
        {
            if (_ms.Count == 0) return null;
            var s = _ms.ToArray();
            Array.Sort(s);
            int k = (int)Math.Ceiling(pct / 100.0 * s.Length) - 1;
            return s[Math.Clamp(k, 0, s.Length - 1)];
        }

        long Finite() => Frames - NanFrames;
    }
}
