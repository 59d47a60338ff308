using System;
using GeoPose.Core;

namespace GeoPose.Replay
{
    /// <summary>
    /// A plausible tracker stream for tests and benchmarks that must not depend on the bundled
    /// recording: a person of 1.75 m turning slowly, bobbing and swinging both arms, at any rate with
    /// optional time jitter.
    /// </summary>
    public static class SyntheticMotion
    {
        /// <summary>The trackers at time t (seconds); phase shifts the motion (different avatars).</summary>
        public static TrackerFrame At(double t, float phase = 0f)
        {
            float a = (float)t + phase;
            float yaw = 25f * MathF.Sin(0.4f * a);
            Quat body = Quat.AngleAxis(yaw, Vec3.UnitY);
            Quat head = body * Quat.AngleAxis(10f * MathF.Sin(1.3f * a), Vec3.UnitX);
            Vec3 root = new Vec3(0.3f * MathF.Sin(0.25f * a), 0f, 0.2f * MathF.Cos(0.2f * a));
            Vec3 headP = root + new Vec3(0f, 1.62f + 0.02f * MathF.Sin(4f * a), 0f);
            float swing = 0.25f * MathF.Sin(2.2f * a);
            Vec3 left = root + body * new Vec3(-0.32f, 0.95f + 0.05f * MathF.Cos(2.2f * a), swing);
            Vec3 right = root + body * new Vec3(0.32f, 0.95f - 0.05f * MathF.Cos(2.2f * a), -swing);
            Quat lq = body * Quat.AngleAxis(60f * MathF.Sin(2.2f * a), Vec3.UnitX) * Quat.AngleAxis(-70f, Vec3.UnitZ);
            Quat rq = body * Quat.AngleAxis(-60f * MathF.Sin(2.2f * a), Vec3.UnitX) * Quat.AngleAxis(70f, Vec3.UnitZ);
            return new TrackerFrame(t, new TrackerSample(headP, head), new TrackerSample(left, lq), new TrackerSample(right, rq));
        }

        /// <summary>count frames at rateHz starting at t0, each stamp jittered by up to jitter seconds (seeded).</summary>
        public static TrackerFrame[] Stream(int count, double rateHz, double jitter = 0.0, int seed = 1, float phase = 0f, double t0 = 0.0)
        {
            var rng = new Random(seed);
            var f = new TrackerFrame[count];
            for (int i = 0; i < count; i++)
            {
                double t = t0 + i / rateHz + (i > 0 ? (rng.NextDouble() * 2 - 1) * jitter : 0);
                f[i] = At(t, phase);
            }
            return f;
        }
    }
}
