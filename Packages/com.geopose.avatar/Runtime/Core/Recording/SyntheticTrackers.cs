using System;

namespace GeoPose.Core
{
    /// <summary>
    /// The one made-up tracker motion of the repository (tests, benchmarks, the multiplayer sample
    /// when it has no recording): a person of about 1.75 m standing, swaying and turning slowly,
    /// bobbing, the arms swinging with the hands hanging down. Smooth and known at any time, so
    /// tests can compare a resampled stream with the exact motion. Not real motion: judge quality
    /// on recordings.
    /// </summary>
    internal static class SyntheticTrackers
    {
        /// <summary>
        /// The left controller's rotation hanging down: the tracker convention's identity is the T-pose
        /// hand along the arm (left hand towards -X, conventions.md), and a roll of +90 degrees about
        /// +Z turns -X into -Y; 70 degrees leaves the hand slightly out from the body.
        /// </summary>
        public static readonly Quat LeftHandDown = Quat.AngleAxis(70f, Vec3.UnitZ);

        /// <summary>The right controller's: the mirror, -70 degrees about +Z (+X towards -Y).</summary>
        public static readonly Quat RightHandDown = Quat.AngleAxis(-70f, Vec3.UnitZ);

        /// <summary>The trackers at time <paramref name="t"/> (seconds); <paramref name="phase"/> shifts the motion in time (several avatars).</summary>
        public static TrackerFrame At(double t, float phase = 0f)
        {
            float a = (float)t + phase;
            Quat body = Quat.AngleAxis(25f * MathF.Sin(0.4f * a), Vec3.UnitY);
            Quat head = body * Quat.AngleAxis(10f * MathF.Sin(1.3f * a), Vec3.UnitX);
            var root = new Vec3(0.3f * MathF.Sin(0.25f * a), 0f, 0.2f * MathF.Cos(0.2f * a));
            Vec3 headP = root + new Vec3(0f, 1.62f + 0.02f * MathF.Sin(4f * a), 0f);
            float swing = 0.25f * MathF.Sin(2.2f * a); // forward/back along the body's z
            Vec3 left = root + body * new Vec3(-0.32f, 0.95f + 0.05f * MathF.Cos(2.2f * a), swing);
            Vec3 right = root + body * new Vec3(0.32f, 0.95f - 0.05f * MathF.Cos(2.2f * a), -swing);
            // the swing pitches each hanging hand about the body's x
            Quat lq = body * Quat.AngleAxis(-40f * MathF.Sin(2.2f * a), Vec3.UnitX) * LeftHandDown;
            Quat rq = body * Quat.AngleAxis(40f * MathF.Sin(2.2f * a), Vec3.UnitX) * RightHandDown;
            return new TrackerFrame(t, new TrackerSample(headP, head), new TrackerSample(left, lq), new TrackerSample(right, rq));
        }

        /// <summary>
        /// <paramref name="count"/> frames at <paramref name="rateHz"/> from <paramref name="t0"/>,
        /// each stamp after the first moved by up to <paramref name="jitter"/> seconds (seeded).
        /// </summary>
        public static TrackerFrame[] Stream(int count, double rateHz, double jitter = 0.0, int seed = 1, float phase = 0f, double t0 = 0.0)
        {
            if (count < 0) throw new ArgumentOutOfRangeException(nameof(count), count, "not negative");
            if (!(rateHz > 0)) throw new ArgumentOutOfRangeException(nameof(rateHz), rateHz, "positive");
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
