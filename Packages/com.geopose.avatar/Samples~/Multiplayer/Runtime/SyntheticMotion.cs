using GeoPose.Core;

namespace GeoPose.Avatar.Samples.Multiplayer
{
    /// <summary>
    /// The loopback's stand-in when no recording is bundled or assigned, so the sample always runs:
    /// Runtime/Core's <see cref="SyntheticTrackers"/> (the package's one made-up motion), one phase
    /// per simulated player. Not real motion: use the bundled recordings to judge quality.
    /// </summary>
    public static class SyntheticMotion
    {
        /// <summary>Frames at <paramref name="rateHz"/> for <paramref name="seconds"/>, phase-shifted by <paramref name="seed"/>.</summary>
        public static TrackerFrame[] Make(int seed, double seconds = 20, double rateHz = 72) =>
            SyntheticTrackers.Stream((int)(seconds * rateHz), rateHz, phase: seed * 1.7f);
    }
}
