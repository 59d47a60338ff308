using System;
using GeoPose.Core;

namespace GeoPose.Avatar.Samples.Multiplayer
{
    /// <summary>
    /// Tracker frames of a person walking slowly on a circle and waving, made up from sines: the
    /// loopback's stand-in when no recording is bundled or assigned, so the sample always runs.
    /// Not real motion: use the bundled recordings to judge quality.
    /// </summary>
    public static class SyntheticMotion
    {
        /// <summary>Frames at <paramref name="rateHz"/> for <paramref name="seconds"/>, phase-shifted by <paramref name="seed"/>.</summary>
        public static TrackerFrame[] Make(int seed, double seconds = 20, double rateHz = 72)
        {
            int n = (int)(seconds * rateHz);
            var frames = new TrackerFrame[n];
            double phase = seed * 1.7;
            for (int i = 0; i < n; i++)
            {
                double t = i / rateHz;
                double a = 0.25 * t + phase;                    // around a 1 m circle, ~25 s a lap
                var centre = new Vec3((float)Math.Sin(a), 0f, (float)Math.Cos(a));
                float yaw = (float)(a * 180.0 / Math.PI + 90.0); // facing along the circle
                Quat heading = Quat.AngleAxis(yaw, Vec3.UnitY);
                float bob = 0.02f * (float)Math.Sin(t * 2 * Math.PI * 1.8);
                var head = new TrackerSample(centre + new Vec3(0f, 1.62f + bob, 0f), heading * Quat.AngleAxis(5f * (float)Math.Sin(t), Vec3.UnitX));
                float wave = (float)Math.Sin(t * 2 * Math.PI * 0.5 + phase);
                Vec3 left = centre + heading * new Vec3(-0.25f, 0.95f, 0.15f);
                Vec3 right = centre + heading * new Vec3(0.3f, 1.1f + 0.35f * Math.Max(0f, wave), 0.25f);
                // T-pose tracker convention: identity = hand along the arm (conventions.md); Rz(+90) hangs the left hand down, Rz(-90) the right
                var l = new TrackerSample(left, heading * Quat.AngleAxis(70f, Vec3.UnitZ));
                var r = new TrackerSample(right, heading * Quat.AngleAxis(-70f + 100f * Math.Max(0f, wave), Vec3.UnitZ));
                frames[i] = new TrackerFrame(t, head, l, r);
            }
            return frames;
        }
    }
}
