using System;
using System.Collections.Generic;
using GeoPose.Core;

namespace GeoPose.Replay
{
    /// <summary>
    /// Mean norm of the third time derivative of a set of points, m/s^3, fed one sample per
    /// advancing frame (uneven steps: divided differences, f''' ~ 6 f[t0, t1, t2, t3]). A ring of the
    /// last four samples; nothing grows with the recording.
    /// </summary>
    public sealed class JerkMeter
    {
        readonly Vec3[][] _hist = new Vec3[4][];
        readonly double[] _t = new double[4];
        int _count, _head;
        double _sum; long _n;

        /// <summary>A meter for <paramref name="points"/> points per sample.</summary>
        public JerkMeter(int points) { for (int i = 0; i < 4; i++) _hist[i] = new Vec3[points]; }

        /// <summary>Adds the points at time <paramref name="time"/> (seconds, increasing).</summary>
        public void Add(double time, ReadOnlySpan<Vec3> points)
        {
            points.CopyTo(_hist[_head]);
            _t[_head] = time;
            _head = (_head + 1) % 4;
            if (_count < 4) _count++;
            if (_count < 4) return;
            int a = _head, b = (a + 1) % 4, c = (a + 2) % 4, d = (a + 3) % 4;
            double t0 = _t[a], t1 = _t[b], t2 = _t[c], t3 = _t[d];
            if (!(t1 > t0 && t2 > t1 && t3 > t2)) return;
            double sum = 0;
            Vec3[] p0 = _hist[a], p1 = _hist[b], p2 = _hist[c], p3 = _hist[d];
            for (int i = 0; i < p0.Length; i++)
            {
                Vec3 d01 = (p1[i] - p0[i]) * (float)(1 / (t1 - t0)), d12 = (p2[i] - p1[i]) * (float)(1 / (t2 - t1)), d23 = (p3[i] - p2[i]) * (float)(1 / (t3 - t2));
                Vec3 d012 = (d12 - d01) * (float)(1 / (t2 - t0)), d123 = (d23 - d12) * (float)(1 / (t3 - t1));
                sum += 6.0 * ((d123 - d012) * (float)(1 / (t3 - t0))).Length;
            }
            _sum += sum / p0.Length; _n++;
        }

        /// <summary>Forgets the history (a NaN frame or a cut in the clock), keeping the mean so far.</summary>
        public void Break() => _count = 0;

        /// <summary>Whether no sample is held (at the start, after <see cref="Break"/>).</summary>
        public bool Empty => _count == 0;

        /// <summary>The mean so far (null before four advancing samples).</summary>
        public double? Mean => _n > 0 ? _sum / _n : (double?)null;
    }

    /// <summary>
    /// The measures of a real recording, which has no ground truth: how still the avatar's lower
    /// body is while the player's HMD is still, and how steady the eyes sit on the HMD. Fed once per
    /// output frame by <see cref="AvatarMetrics"/>; definitions in tracker-formats.md
    /// ("Measures for real recordings").
    /// </summary>
    public sealed class FrameMeasures
    {
        /// <summary>A sole this far above its planted height is lifted, metres.</summary>
        public const double LiftHeight = 0.05;

        readonly int[] _lower;
        readonly int _lAnkle, _rAnkle, _lHip, _lKnee, _rHip, _rKnee;
        readonly Vec3[] _lowerNow;
        readonly Vec3[] _hmdNow = new Vec3[1];
        readonly JerkMeter _hmdJerk = new JerkMeter(1), _lowerJerk;
        readonly Queue<(double t, double d)> _hmdSteps = new Queue<(double, double)>();
        double _hmdPath;
        bool _has; double _prevTime, _prevClock; Vec3 _prevHmd, _prevL, _prevR; double _prevHeadError = double.NaN;
        double _plantedL, _plantedR; bool _liftedL, _liftedR;
        long _frames, _still, _stillContact, _lifts, _footN, _flickerN;
        double _stillSeconds, _footSum, _flickerSum, _kneeSum, _truthKneeSum;
        long _kneeN, _truthKneeN;

        readonly double _period;
        double _clock;

        /// <summary>
        /// Measures avatars of this rig: the lower body is the hips, both legs and the bones below the
        /// ankles. framePeriod: the display's frame time, seconds; each step of the replay clock is
        /// measured as a whole number of such frames (at least one), as a display shows them, so
        /// that the recording's frame-time jitter is not taken for motion (NaN or 0: the replay clock as it is).
        /// </summary>
        public FrameMeasures(RigDescription rig, double framePeriod)
        {
            _period = framePeriod > 0 ? framePeriod : double.NaN;
            _lAnkle = rig.BoneOf(16); _rAnkle = rig.BoneOf(17);
            _lHip = rig.BoneOf(12); _lKnee = rig.BoneOf(13); _rHip = rig.BoneOf(14); _rKnee = rig.BoneOf(15);
            var lower = new List<int> { rig.Hips };
            for (int slot = 12; slot <= 17; slot++) lower.Add(rig.BoneOf(slot));
            for (int b = 0; b < rig.BoneCount; b++)
                for (int x = rig.Parent(b); x >= 0; x = rig.Parent(x))
                    if (x == _lAnkle || x == _rAnkle) { lower.Add(b); break; }
            _lower = lower.ToArray();
            _lowerNow = new Vec3[_lower.Length];
            _lowerJerk = new JerkMeter(_lower.Length);
        }

        /// <summary>
        /// Adds one output frame. time: the replay clock, seconds; advanced: whether it moved since the
        /// last frame (frames that did not are not measured); hmd: the HMD in tracking space (null: not
        /// tracked); headError: the eye point's distance to the HMD, metres (NaN: not measured);
        /// truth: the ground truth's 22 canonical points at this frame (null: none).
        /// </summary>
        public void Add(RigPose o, Vec3? hmd, double headError, double leftSole, double rightSole, double time, bool advanced, Vec3[] truth = null)
        {
            if (_has && !advanced) return;
            if (!_has) _clock = time;
            else _clock += double.IsNaN(_period) ? time - _prevTime : Math.Max(1.0, Math.Round((time - _prevTime) / _period)) * _period;
            double raw = time;
            time = _clock;
            Vec3[] p = o.Positions;
            for (int i = 0; i < _lower.Length; i++) _lowerNow[i] = p[_lower[i]];
            _lowerJerk.Add(time, _lowerNow);
            if (hmd.HasValue) { _hmdNow[0] = hmd.Value; _hmdJerk.Add(time, _hmdNow); }
            else _hmdJerk.Break();
            _frames++;

            // still: the HMD's horizontal path over the last StandingWindow seconds, per second (the
            // mean of its speed over that window)
            double dt = _has ? time - _prevClock : 0;
            bool still = false;
            if (hmd.HasValue && _has && dt > 0)
            {
                double step = Horizontal(hmd.Value - _prevHmd);
                _hmdSteps.Enqueue((time, step)); _hmdPath += step;
                while (time - _hmdSteps.Peek().t >= AvatarMetrics.StandingWindow) _hmdPath -= _hmdSteps.Dequeue().d;
                still = _hmdPath / AvatarMetrics.StandingWindow < AvatarMetrics.StandingSpeed;
            }
            else { _hmdSteps.Clear(); _hmdPath = 0; }

            if (still)
            {
                _still++;
                _stillSeconds += dt;
                if (Math.Abs(Math.Min(leftSole, rightSole)) <= AvatarMetrics.ContactDistance) _stillContact++;
                _footSum += (Horizontal(p[_lAnkle] - _prevL) + Horizontal(p[_rAnkle] - _prevR)) / dt; _footN += 2;
                _kneeSum += KneeBend(p[_lHip], p[_lKnee], p[_lAnkle]) + KneeBend(p[_rHip], p[_rKnee], p[_rAnkle]); _kneeN += 2;
                if (truth != null && truth.Length == CanonicalSkeleton.PointCount)
                {
                    _truthKneeSum += KneeBend(truth[12], truth[13], truth[16]) + KneeBend(truth[14], truth[15], truth[17]); _truthKneeN += 2;
                }
            }
            Lift(leftSole, ref _plantedL, ref _liftedL, still);
            Lift(rightSole, ref _plantedR, ref _liftedR, still);

            if (!double.IsNaN(headError))
            {
                if (!double.IsNaN(_prevHeadError)) { _flickerSum += Math.Abs(headError - _prevHeadError); _flickerN++; }
                _prevHeadError = headError;
            }
            else _prevHeadError = double.NaN;

            _has = true; _prevTime = raw; _prevClock = time;
            if (hmd.HasValue) _prevHmd = hmd.Value;
            _prevL = p[_lAnkle]; _prevR = p[_rAnkle];
        }

        /// <summary>Forgets the history (a NaN frame): derivatives and still windows restart.</summary>
        public void Break()
        {
            _has = false; _prevHeadError = double.NaN;
            _hmdSteps.Clear(); _hmdPath = 0;
            _lowerJerk.Break(); _hmdJerk.Break();
        }

        // planted height: the sole's height at its last frame in contact with the floor; a lift is a
        // rise of more than LiftHeight above it, counted once until the foot is in contact again
        void Lift(double sole, ref double planted, ref bool lifted, bool still)
        {
            if (Math.Abs(sole) <= AvatarMetrics.ContactDistance) { planted = sole; lifted = false; return; }
            if (!lifted && sole - planted > LiftHeight)
            {
                lifted = true;
                if (still) _lifts++;
            }
        }

        /// <summary>How far a knee is from straight: 180 degrees minus the angle at the knee between the thigh and the shin (0: straight).</summary>
        public static double KneeBend(Vec3 hip, Vec3 knee, Vec3 ankle)
        {
            Vec3 a = hip - knee, b = ankle - knee;
            double la = a.Length, lb = b.Length;
            if (la < 1e-6 || lb < 1e-6) return 0;
            double c = Math.Max(-1.0, Math.Min(1.0, ((double)a.X * b.X + (double)a.Y * b.Y + (double)a.Z * b.Z) / (la * lb)));
            return 180.0 - Math.Acos(c) * (180.0 / Math.PI);
        }

        static double Horizontal(Vec3 d) => Math.Sqrt((double)d.X * d.X + (double)d.Z * d.Z);

        /// <summary>Fraction of measured frames with the HMD still (horizontal speed over <see cref="AvatarMetrics.StandingWindow"/> below <see cref="AvatarMetrics.StandingSpeed"/>).</summary>
        public double? StillFraction => _frames > 0 ? _still / (double)_frames : (double?)null;
        /// <summary>The HMD's jitter, m/s^3.</summary>
        public double? HmdJitter => _hmdJerk.Mean;
        /// <summary>The lower body's jitter (hips, legs, bones below the ankles), m/s^3.</summary>
        public double? LowerBodyJitter => _lowerJerk.Mean;
        /// <summary>Mean horizontal speed of the two ankles while the HMD is still, m/s.</summary>
        public double? FootSpeedWhileStill => _footN > 0 ? _footSum / _footN : (double?)null;
        /// <summary>Sole lifts of more than <see cref="LiftHeight"/> that begin while still, per minute of still time.</summary>
        public double? FootLiftsPerMinuteWhileStill => _stillSeconds > 0 ? _lifts / (_stillSeconds / 60.0) : (double?)null;
        /// <summary>Still frames with the lower sole within <see cref="AvatarMetrics.ContactDistance"/> of the floor.</summary>
        public double? FootContactFractionWhileStill => _still > 0 ? _stillContact / (double)_still : (double?)null;
        /// <summary>Mean <see cref="KneeBend"/> of both knees over still frames, degrees.</summary>
        public double? KneeBendWhileStill => _kneeN > 0 ? _kneeSum / _kneeN : (double?)null;
        /// <summary>The same of the ground truth's knees (canonical points) over the still frames that had one, degrees.</summary>
        public double? TruthKneeBendWhileStill => _truthKneeN > 0 ? _truthKneeSum / _truthKneeN : (double?)null;
        /// <summary>Mean frame-to-frame change of the eye-to-HMD distance, metres.</summary>
        public double? HeadErrorFlicker => _flickerN > 0 ? _flickerSum / _flickerN : (double?)null;
    }
}
