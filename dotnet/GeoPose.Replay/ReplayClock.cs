using GeoPose.Core;

namespace GeoPose.Replay
{
    /// <summary>
    /// The replay's real-time clock over raw recording stamps: starts at 0 and advances by each
    /// positive step up to the gap limit; a step that does not advance (repeat, backwards jump,
    /// unreadable stamp) adds nothing, and a longer gap counts as one nominal frame (it is cut out,
    /// as the pipeline restarts there). Velocities, jitter, the BVH's frame times and the plots use
    /// this time.
    /// </summary>
    public sealed class ReplayClock
    {
        readonly double _maxGap, _nominal;
        double _last = double.NaN;

        /// <summary>Creates a clock with the pipeline's gap limit and nominal frame interval.</summary>
        public ReplayClock(double maxGapSeconds, double nominalFrameSeconds)
        {
            _maxGap = maxGapSeconds; _nominal = nominalFrameSeconds;
        }

        /// <summary>Seconds since the first frame.</summary>
        public double Now { get; private set; }
        /// <summary>The last step, seconds (0 when it did not advance).</summary>
        public double Step { get; private set; }
        /// <summary>Gaps cut so far.</summary>
        public long GapsCut { get; private set; }

        /// <summary>Advances by one input stamp; returns whether time moved forward.</summary>
        public bool Advance(double stamp)
        {
            Step = 0;
            if (!MathUtil.IsFinite(stamp)) return false;
            if (double.IsNaN(_last)) { _last = stamp; return false; }
            double dt = stamp - _last;
            _last = stamp;
            if (!(dt > 0)) return false;
            if (dt > _maxGap) { dt = _nominal; GapsCut++; }
            Now += dt;
            Step = dt;
            return true;
        }
    }
}
