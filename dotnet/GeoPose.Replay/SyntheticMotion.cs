using GeoPose.Core;

namespace GeoPose.Replay
{
    /// <summary>
    /// The harness's name for Runtime/Core's <see cref="SyntheticTrackers"/>, the repository's one
    /// made-up tracker motion (for tests and benchmarks that must not depend on the bundled recording).
    /// </summary>
    public static class SyntheticMotion
    {
        /// <summary>The trackers at time t (seconds); phase shifts the motion (different avatars).</summary>
        public static TrackerFrame At(double t, float phase = 0f) => SyntheticTrackers.At(t, phase);

        /// <summary>count frames at rateHz starting at t0, each stamp jittered by up to jitter seconds (seeded).</summary>
        public static TrackerFrame[] Stream(int count, double rateHz, double jitter = 0.0, int seed = 1, float phase = 0f, double t0 = 0.0) =>
            SyntheticTrackers.Stream(count, rateHz, jitter, seed, phase, t0);
    }
}
