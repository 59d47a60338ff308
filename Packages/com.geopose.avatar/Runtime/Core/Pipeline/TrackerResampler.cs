using System;

namespace GeoPose.Core
{
    /// <summary>
    /// Puts irregular tracker frames (real headsets: 72-120 Hz, jittered, dropped frames) onto the
    /// model's fixed 60 Hz clock.
    /// <para>
    /// Design: the clock's ticks are t0 + k / 60, t0 being the first frame's time. When a frame at
    /// time t arrives, every tick in (t_prev, t] is emitted, each interpolated between the two frames
    /// that bracket it: positions linearly, rotations by slerp. So a tick is never extrapolated and is
    /// at most one input interval old (the model is up to ~8-14 ms behind the newest sample, never
    /// ahead of it); a 90 Hz stream gives 2 ticks every 3 frames, a 120 Hz stream one every other
    /// frame. A gap longer than the tick buffer (a pause, a lost focus) is not bridged by an invented
    /// straight line: the clock restarts at the new frame and the caller is told (gap = true) so it
    /// can restart the model's history. Frames whose time does not advance emit nothing.
    /// Measured in the tests: a 90 Hz jittered, dropped-frame stream of a known motion reproduces the
    /// 60 Hz features within a few millimetres.
    /// </para>
    /// </summary>
    internal sealed class TrackerResampler
    {
        readonly double _period;
        TrackerFrame _prev;
        double _nextTick;
        bool _started;

        /// <summary>Creates a resampler for a clock of rateHz (the model's 60 by default).</summary>
        public TrackerResampler(double rateHz = ModelShape.RateHz)
        {
            if (!(rateHz > 0)) throw new ArgumentOutOfRangeException(nameof(rateHz));
            _period = 1.0 / rateHz;
        }

        /// <summary>Tolerance on tick times, seconds.</summary>
        public const double TickSlackSeconds = 1e-6;

        /// <summary>Seconds between ticks.</summary>
        public double Period => _period;

        /// <summary>Forgets the clock; the next frame starts a new one.</summary>
        public void Reset() { _started = false; }

        /// <summary>
        /// Feeds one frame (poses already sanitised, time finite) and writes the ticks it completes
        /// into ticks (their Time is the tick time); returns how many. gap is true when the clock
        /// restarted because more ticks were due than ticks can hold (the one tick emitted is then the
        /// new frame itself).
        /// </summary>
        public int Push(in TrackerFrame frame, Span<TrackerFrame> ticks, out bool gap)
        {
            gap = false;
            double t = frame.Time;
            if (!_started || !MathUtil.IsFinite(_nextTick))
            {
                return Restart(frame, ticks);
            }
            double t0 = _prev.Time;
            if (!(t > t0)) return 0;
            // A microsecond of slack: a 60 Hz stream's stamps summed in floating point land a hair
            // before the tick they mean, which would otherwise shift every tick by a whole frame.
            double te = t + TickSlackSeconds;
            if (te < _nextTick) { _prev = frame; return 0; }

            double due = Math.Floor((te - _nextTick) / _period) + 1.0;
            if (due > ticks.Length)
            {
                gap = true;
                return Restart(frame, ticks);
            }
            int n = (int)due;
            double span = t - t0;
            for (int k = 0; k < n; k++)
            {
                double tick = _nextTick + k * _period;
                float a = (float)((tick - t0) / span);
                if (a > 1f) a = 1f; else if (a < 0f) a = 0f;
                ticks[k] = Interpolate(_prev, frame, a, tick);
            }
            _nextTick += n * _period;
            _prev = frame;
            return n;
        }

        int Restart(in TrackerFrame frame, Span<TrackerFrame> ticks)
        {
            _started = true;
            _prev = frame;
            _nextTick = frame.Time + _period;
            if (ticks.Length == 0) return 0;
            ticks[0] = frame;
            return 1;
        }

        /// <summary>The frame between a and b at fraction t (positions lerp, rotations slerp), stamped time.</summary>
        public static TrackerFrame Interpolate(in TrackerFrame a, in TrackerFrame b, float t, double time)
        {
            return new TrackerFrame(time, Lerp(a.Head, b.Head, t), Lerp(a.Left, b.Left, t), Lerp(a.Right, b.Right, t));
        }

        static TrackerSample Lerp(in TrackerSample a, in TrackerSample b, float t) =>
            new TrackerSample(Vec3.Lerp(a.Position, b.Position, t), Quat.Slerp(a.Rotation, b.Rotation, t),
                t < 0.5f ? a.Tracked : b.Tracked);
    }
}
