using System;

namespace GeoPose.Core.Tests
{
    /// <summary>A known, smooth tracker motion and jittered time stamps to sample it at.</summary>
    static class TestMotion
    {
        /// <summary>
        /// The exact tracker frame at time t: Runtime/Core's <see cref="SyntheticTrackers"/> (the one
        /// made-up motion of the repository); phase shifts the motion for several avatars.
        /// </summary>
        public static TrackerFrame At(double t, float phase = 0f) => SyntheticTrackers.At(t, phase);

        /// <summary>
        /// Time stamps of a headset at rateHz with +-jitter seconds of jitter and a dropProbability
        /// of losing a frame, starting at t0, over count frames.
        /// </summary>
        public static double[] Stamps(int count, double rateHz, double jitter, double dropProbability, int seed, double t0 = 1.0)
        {
            var rng = new Random(seed);
            var ts = new double[count];
            double nominal = t0;
            for (int i = 0; i < count; i++)
            {
                do { nominal += 1.0 / rateHz; } while (rng.NextDouble() < dropProbability);
                ts[i] = nominal + (rng.NextDouble() * 2 - 1) * jitter;
                if (i > 0 && ts[i] <= ts[i - 1]) ts[i] = ts[i - 1] + 1e-4;
            }
            return ts;
        }
    }
}
