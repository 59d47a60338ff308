using System;

namespace GeoPose.Core
{
    /// <summary>
    /// One-euro filter (Casiez et al. 2012) for positions and rotations: a low-pass whose cutoff
    /// rises with speed, so the output is smooth at rest and lags little in fast motion. Rotations
    /// are filtered by slerp with the same adaptive alpha, their speed being the angular speed.
    /// </summary>
    internal static class OneEuro
    {
        /// <summary>Smoothing factor of a first-order low-pass of cutoffHz over dt seconds.</summary>
        public static float Alpha(float cutoffHz, float dt)
        {
            if (!(dt > 0f) || !(cutoffHz > 0f)) return 1f;
            float tau = 1f / (2f * (float)Math.PI * cutoffHz);
            return 1f / (1f + tau / dt);
        }

        /// <summary>
        /// One step of the adaptive part shared by every one-euro state: low-passes the measured
        /// speed into <paramref name="smoothedSpeed"/> and returns the blend factor for the value.
        /// </summary>
        public static float AdaptiveAlpha(ref float smoothedSpeed, float speed, float dt, float minCutoffHz, float beta, float derivativeCutoffHz)
        {
            smoothedSpeed += Alpha(derivativeCutoffHz, dt) * (speed - smoothedSpeed);
            return Alpha(minCutoffHz + beta * smoothedSpeed, dt);
        }
    }

    /// <summary>One-euro state of a 3-vector.</summary>
    internal struct OneEuroVec3
    {
        Vec3 _value;
        float _speed;
        bool _started;

        /// <summary>Forgets the history: the next sample passes through unchanged.</summary>
        public void Reset() { _started = false; _speed = 0f; }

        /// <summary>Filters x taken dt seconds after the previous sample.</summary>
        public Vec3 Filter(Vec3 x, float dt, float minCutoffHz, float beta, float derivativeCutoffHz)
        {
            if (!_started || !(dt > 0f)) { _value = x; _speed = 0f; _started = true; return x; }
            float a = OneEuro.AdaptiveAlpha(ref _speed, Vec3.Distance(x, _value) / dt, dt, minCutoffHz, beta, derivativeCutoffHz);
            _value = Vec3.Lerp(_value, x, a);
            return _value;
        }
    }

    /// <summary>One-euro state of a rotation (speed in radians per second).</summary>
    internal struct OneEuroQuat
    {
        Quat _value;
        float _speed;
        bool _started;

        /// <summary>Forgets the history: the next sample passes through unchanged.</summary>
        public void Reset() { _started = false; _speed = 0f; }

        /// <summary>Filters q taken dt seconds after the previous sample.</summary>
        public Quat Filter(Quat q, float dt, float minCutoffHz, float beta, float derivativeCutoffHz)
        {
            if (!_started || !(dt > 0f)) { _value = q; _speed = 0f; _started = true; return q; }
            float a = OneEuro.AdaptiveAlpha(ref _speed, Quat.AngleDeg(q, _value) / MathUtil.Rad2Deg / dt, dt, minCutoffHz, beta, derivativeCutoffHz);
            _value = Quat.Slerp(_value, q, a);
            return _value;
        }
    }

    /// <summary>
    /// One-euro states of a frame's three trackers (the pipeline's input smoothing): each position
    /// and each rotation filtered on its own, time and tracking flags passed through.
    /// </summary>
    internal struct OneEuroTrackers
    {
        OneEuroVec3 _headP, _leftP, _rightP;
        OneEuroQuat _headQ, _leftQ, _rightQ;

        /// <summary>Forgets the history: the next frame passes through unchanged.</summary>
        public void Reset()
        {
            _headP.Reset(); _leftP.Reset(); _rightP.Reset();
            _headQ.Reset(); _leftQ.Reset(); _rightQ.Reset();
        }

        /// <summary>Filters frame f taken dt seconds after the previous one.</summary>
        public TrackerFrame Filter(in TrackerFrame f, float dt, float minCutoffHz, float beta, float derivativeCutoffHz)
        {
            TrackerFrame o = f;
            o.Head = Sample(ref _headP, ref _headQ, f.Head, dt, minCutoffHz, beta, derivativeCutoffHz);
            o.Left = Sample(ref _leftP, ref _leftQ, f.Left, dt, minCutoffHz, beta, derivativeCutoffHz);
            o.Right = Sample(ref _rightP, ref _rightQ, f.Right, dt, minCutoffHz, beta, derivativeCutoffHz);
            return o;
        }

        static TrackerSample Sample(ref OneEuroVec3 p, ref OneEuroQuat q, in TrackerSample s, float dt, float mc, float beta, float dc) =>
            new TrackerSample(p.Filter(s.Position, dt, mc, beta, dc), q.Filter(s.Rotation, dt, mc, beta, dc), s.Tracked);
    }
}
