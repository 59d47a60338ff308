using System;
using NUnit.Framework;

namespace GeoPose.Core.Tests
{
    public class FeaturesTests
    {
        static TrackerFrame RandomFrame(Random rng)
        {
            return new TrackerFrame(0,
                new TrackerSample(new Vec3(0.1f, 1.6f, 0.05f) + TestMath.RandomVec(rng, 0.1f), TestMath.RandomRotation(rng)),
                new TrackerSample(new Vec3(-0.3f, 1.0f, 0.2f) + TestMath.RandomVec(rng, 0.3f), TestMath.RandomRotation(rng)),
                new TrackerSample(new Vec3(0.3f, 1.0f, 0.2f) + TestMath.RandomVec(rng, 0.3f), TestMath.RandomRotation(rng)));
        }

        [Test]
        public void RestPose_TrackerRotationsAreIdentity_PositionsRelativeToFloorOrigin()
        {
            var f = new TrackerFrame(0, new TrackerSample(new Vec3(1f, 1.6f, 2f), Quat.Identity),
                new TrackerSample(new Vec3(0.2f, 1.4f, 2f), Quat.Identity), new TrackerSample(new Vec3(1.8f, 1.4f, 2f), Quat.Identity));
            AvatarFrame a = AvatarFrame.Solve(f, Vec3.UnitZ);
            var x = new float[Features.Size];
            Features.Compute(f, a, x);
            var expected = new float[]
            {
                0f, 1.6f, 0f, 1, 0, 0, 0, 1, 0,
                -0.8f, 1.4f, 0f, 1, 0, 0, 0, 1, 0,
                0.8f, 1.4f, 0f, 1, 0, 0, 0, 1, 0,
            };
            for (int i = 0; i < x.Length; i++) Assert.That(x[i], Is.EqualTo(expected[i]).Within(1e-6f), "x[" + i + "]");
        }

        // The box is taken in the heading axes (conventions.md), so X is invariant under any yaw and
        // floor translation of all trackers; with the paper's world-axis box it would not be.
        [Test]
        public void X_IsInvariantUnderYawAndFloorTranslationOfAllTrackers()
        {
            var rng = new Random(6);
            var x0 = new float[27]; var x1 = new float[27];
            float worst = 0f;
            for (int i = 0; i < 300; i++)
            {
                TrackerFrame f = RandomFrame(rng);
                Quat yaw = TestMath.Yaw((float)rng.NextDouble() * 360f - 180f);
                Vec3 shift = new Vec3((float)rng.NextDouble() * 6f - 3f, 0f, (float)rng.NextDouble() * 6f - 3f);
                TrackerFrame g = f;
                for (int s = 0; s < 3; s++)
                {
                    TrackerSample t = f[s];
                    g[s] = new TrackerSample(yaw * t.Position + shift, yaw * t.Rotation);
                }
                Features.Compute(f, AvatarFrame.Solve(f, Vec3.UnitZ), x0);
                Features.Compute(g, AvatarFrame.Solve(g, Vec3.UnitZ), x1);
                for (int k = 0; k < 27; k++) worst = Math.Max(worst, Math.Abs(x0[k] - x1[k]));
            }
            Assert.That(worst, Is.LessThan(1e-5f));
        }
    

    }
}
