using System;

namespace GeoPose.Core.Tests
{
    /// <summary>A known, smooth tracker motion (a person swaying, turning and waving) and streams of it.</summary>
    static class TestMotion
    {
        /// <summary>The exact tracker frame at time t; phase shifts the motion for several avatars.</summary>
        public static TrackerFrame At(double t, float phase = 0f)
        {
            float tt = (float)t + phase;
            Vec3 head = new Vec3(0.3f * (float)Math.Sin(0.5 * tt) + phase, 1.6f + 0.05f * (float)Math.Sin(2.0 * tt), 0.2f * (float)Math.Cos(0.4 * tt));
            Quat hr = TestMath.Yaw(40f * (float)Math.Sin(0.3 * tt)) * TestMath.Pitch(15f * (float)Math.Sin(1.1 * tt));
            Quat yaw = TestMath.Yaw(40f * (float)Math.Sin(0.3 * tt));
            Vec3 l = head + yaw * new Vec3(-0.3f + 0.1f * (float)Math.Sin(1.7 * tt), -0.5f + 0.15f * (float)Math.Sin(1.3 * tt), 0.25f + 0.1f * (float)Math.Cos(1.5 * tt));
            Vec3 r = head + yaw * new Vec3(0.3f + 0.1f * (float)Math.Cos(1.9 * tt), -0.5f + 0.15f * (float)Math.Cos(1.2 * tt), 0.25f + 0.1f * (float)Math.Sin(1.6 * tt));
            Quat lr = yaw * Quat.AngleAxis(30f * (float)Math.Sin(2.1 * tt), Vec3.UnitX) * Quat.AngleAxis(20f * (float)Math.Sin(1.4 * tt), Vec3.UnitZ);
            Quat rr = yaw * Quat.AngleAxis(25f * (float)Math.Cos(1.8 * tt), Vec3.UnitX) * Quat.AngleAxis(20f * (float)Math.Cos(1.1 * tt), Vec3.UnitY);
            return new TrackerFrame(t, new TrackerSample(head, hr), new TrackerSample(l, lr), new TrackerSample(r, rr));
        }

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
