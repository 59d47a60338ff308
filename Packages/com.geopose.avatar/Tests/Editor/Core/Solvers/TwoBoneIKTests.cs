using System;
using GeoPose.Core;
using NUnit.Framework;

namespace GeoPose.Core.Tests.Solvers
{
    // Golden values are geometric facts (bone lengths are kept, a reachable target is reached,
    // the middle joint lands on the hint's side), checked independently of the solver's steps.
    public class TwoBoneIKTests
    {
        static Vec3 Apply(Quat rootDelta, Quat midDelta, Vec3 root, Vec3 mid, Vec3 tip, out Vec3 newMid)
        {
            newMid = root + rootDelta * (mid - root);
            return newMid + (rootDelta * midDelta) * (tip - mid);
        }

        [Test]
        public void ReachableTargetIsReachedAndBonesKeepTheirLength()
        {
            var root = new Vec3(0f, 1.4f, 0f);
            var mid = new Vec3(0.3f, 1.4f, 0f);
            var tip = new Vec3(0.55f, 1.4f, 0f);
            var target = new Vec3(0.2f, 1.1f, 0.25f);
            var hint = new Vec3(0.2f, 1.0f, -0.3f);
            Assert.That(TwoBoneIK.Solve(root, mid, tip, target, hint, out var rd, out var md), Is.True);
            Vec3 newTip = Apply(rd, md, root, mid, tip, out var newMid);
            Assert.That(Vec3.Distance(newTip, target), Is.LessThan(1e-4f));
            Assert.That(Vec3.Distance(newMid, root), Is.EqualTo(0.3f).Within(1e-4f));
            Assert.That(Vec3.Distance(newTip, newMid), Is.EqualTo(0.25f).Within(1e-4f));
        }

        [Test]
        public void MiddleJointBendsTowardsTheHint()
        {
            var root = Vec3.Zero;
            var mid = new Vec3(0f, -0.4f, 0f);
            var tip = new Vec3(0f, -0.8f, 0f); // straight leg
            var target = new Vec3(0f, -0.6f, 0f);
            var hint = new Vec3(0f, -0.4f, 1f); // knee forward
            Assert.That(TwoBoneIK.Solve(root, mid, tip, target, hint, out var rd, out var md), Is.True);
            Apply(rd, md, root, mid, tip, out var newMid);
            Assert.That(newMid.Z, Is.GreaterThan(0.2f));
            Assert.That(Math.Abs(newMid.X), Is.LessThan(1e-3f));
        }

        [Test]
        public void UnreachableTargetStretchesTowardsIt()
        {
            var root = Vec3.Zero;
            var mid = new Vec3(0.3f, 0f, 0f);
            var tip = new Vec3(0.3f, -0.3f, 0f);
            var target = new Vec3(0f, 0f, 2f);
            Assert.That(TwoBoneIK.Solve(root, mid, tip, target, new Vec3(0f, -1f, 0f), out var rd, out var md), Is.True);
            Vec3 newTip = Apply(rd, md, root, mid, tip, out _);
            // The chain stretches straight at the target; the solver clamps the reach 0.1 mm short of
            // 0.6 m (so the bend stays defined), which is all it misses by.
            Assert.That(Vec3.Distance(newTip, new Vec3(0f, 0f, 0.6f)), Is.LessThan(2e-4f));
        }

        [Test]
        public void DegenerateInputGivesIdentityAndNoNaN()
        {
            var nan = new Vec3(float.NaN, 0f, 0f);
            Assert.That(TwoBoneIK.Solve(Vec3.Zero, Vec3.Zero, Vec3.UnitX, Vec3.UnitY, Vec3.UnitZ, out var rd, out var md), Is.False);
            Assert.That(rd.IsFinite && md.IsFinite, Is.True);
            Assert.That(TwoBoneIK.Solve(Vec3.Zero, Vec3.UnitX, 2f * Vec3.UnitX, nan, Vec3.UnitZ, out rd, out md), Is.False);
            Assert.That(rd.W, Is.EqualTo(1f));
            // target on the root: clamped to the shortest reach, still finite
            Assert.That(TwoBoneIK.Solve(Vec3.Zero, Vec3.UnitX, 2f * Vec3.UnitX, Vec3.Zero, Vec3.UnitZ, out rd, out md), Is.True);
            Assert.That(rd.IsFinite && md.IsFinite, Is.True);
        }
    }

    public class SolverMathTests
    {
        [Test]
        public void FromToMapsTheDirectionIncludingOpposites()
        {
            var pairs = new[]
            {
                (Vec3.UnitX, Vec3.UnitY), (Vec3.UnitZ, new Vec3(1f, 1f, 1f)), (Vec3.UnitX, -Vec3.UnitX),
                (Vec3.UnitY, -Vec3.UnitY), (new Vec3(0.3f, -0.2f, 0.9f), new Vec3(0.3f, -0.2f, 0.9f)),
            };
            foreach (var (a, b) in pairs)
            {
                Vec3 r = SolverMath.FromTo(a, b) * SolverMath.NormalizeOr(a, Vec3.Zero);
                Assert.That(Vec3.Distance(r, SolverMath.NormalizeOr(b, Vec3.Zero)), Is.LessThan(1e-4f), a + " -> " + b);
            }
            Assert.That(SolverMath.FromTo(Vec3.Zero, Vec3.UnitX).W, Is.EqualTo(1f));
        }

        [Test]
        public void SmoothingAlphaIsOneWithoutSmoothingAndMonotonic()
        {
            Assert.That(SolverMath.SmoothingAlpha(1f / 60f, 0f), Is.EqualTo(1f));
            Assert.That(SolverMath.SmoothingAlpha(0f, 0.1f), Is.EqualTo(0f));
            float a1 = SolverMath.SmoothingAlpha(1f / 60f, 0.05f), a2 = SolverMath.SmoothingAlpha(1f / 30f, 0.05f);
            Assert.That(a1, Is.GreaterThan(0f).And.LessThan(a2));
            // Two steps of dt equal one of 2 dt: the filter does not depend on the frame rate.
            Assert.That(1f - (1f - a1) * (1f - a1), Is.EqualTo(a2).Within(1e-5f));
        }
    }

    public class RetargetMathTests
    {
        [Test]
        public void IdentityCanonicalRotationGivesTheRigRestPose()
        {
            Quat root = Quat.AngleAxis(30f, Vec3.UnitY);
            Quat bone = Quat.AngleAxis(-90f, Vec3.UnitZ) * Quat.AngleAxis(15f, Vec3.UnitX); // any rig axes
            Quat rest = RetargetMath.RestRelative(root, bone);
            Quat world = RetargetMath.BoneWorld(root, Quat.Identity, rest);
            Assert.That(Quat.AngleDeg(world, bone), Is.LessThan(0.1f)); // degrees; float acos near 1 resolves ~0.03
        }

        [Test]
        public void CanonicalYawTurnsTheBoneAboutWorldUp()
        {
            Quat bone = Quat.AngleAxis(-90f, Vec3.UnitZ);
            Quat rest = RetargetMath.RestRelative(Quat.Identity, bone);
            Quat yaw = Quat.AngleAxis(90f, Vec3.UnitY);
            Quat world = RetargetMath.BoneWorld(Quat.Identity, yaw, rest);
            Assert.That(Quat.AngleDeg(world, yaw * bone), Is.LessThan(0.1f)); // degrees; float acos near 1 resolves ~0.03
            Assert.That(Quat.AngleDeg(RetargetMath.CanonicalFromBone(Quat.Identity, world, rest), yaw), Is.LessThan(0.1f)); // degrees; float acos near 1 resolves ~0.03
        }
    }

    public class HeightCalibrationTests
    {
        [Test]
        public void StandingLevelHeadCalibratesAfterSettling()
        {
            var c = new HeightCalibration(1.6f);
            Assert.That(c.InputScale, Is.EqualTo(1f));
            Assert.That(c.AddSample(1.76f, Vec3.UnitZ, 1f / 60f), Is.True, "the first level sample is used provisionally");
            Assert.That(c.InputScale, Is.EqualTo(1.6f / 1.76f).Within(1e-5f));
            for (int i = 0; i < 20; i++) Assert.That(c.AddSample(1.76f + 0.01f * (i % 2), Vec3.UnitZ, 1f / 60f), Is.False, "1 cm of bobbing moves nothing");
            Assert.That(c.IsCalibrated, Is.False, "not yet settled");
            Assert.That(c.UserEyeHeight, Is.EqualTo(1.76f));
            for (int i = 0; i < 40; i++) c.AddSample(1.76f, Vec3.UnitZ, 1f / 60f);
            Assert.That(c.IsCalibrated, Is.True);
            Assert.That(c.InputScale, Is.EqualTo(1.6f / 1.76f).Within(1e-5f));
        }

        [Test]
        public void LookingDownOrCrouchingDoesNotShrinkAndBadInputIsIgnored()
        {
            var c = new HeightCalibration(1.6f);
            Assert.That(c.Calibrate(1.7f), Is.True);
            for (int i = 0; i < 120; i++) c.AddSample(1.2f, Vec3.UnitZ, 1f / 60f);
            for (int i = 0; i < 120; i++) c.AddSample(1.9f, new Vec3(0f, -1f, 0.2f), 1f / 60f);
            c.AddSample(float.NaN, Vec3.UnitZ, 1f / 60f);
            Assert.That(c.UserEyeHeight, Is.EqualTo(1.7f));
            Assert.That(c.Calibrate(5f), Is.False);
            Assert.That(() => new HeightCalibration(0f), Throws.InstanceOf<ArgumentOutOfRangeException>());
        }

        static void Hold(HeightCalibration c, float height, float seconds)
        {
            for (int i = 0; i < seconds * 60; i++) c.AddSample(height, Vec3.UnitZ, 1f / 60f);
        }

        [TestCase(0.79f, HeightCalibration.MinEyeHeight), TestCase(2.38f, HeightCalibration.MaxEyeHeight)]
        public void AnEyeHeightOutsideTheRange_IsClampedToItAndReported(float measured, float drawn)
        {
            var c = new HeightCalibration(1.573f);
            Hold(c, measured, 1f);
            Assert.That(c.IsCalibrated, Is.True, "not left at the training height");
            Assert.That(c.UserEyeHeight, Is.EqualTo(drawn));
            Assert.That(c.IsClamped, Is.True);
            Assert.That(c.MeasuredEyeHeight, Is.EqualTo(measured));
        }

        [Test]
        public void AClampedCrouchingStart_GivesWayToStandingUp()
        {
            var c = new HeightCalibration(1.573f);
            Hold(c, 0.7f, 1f);
            Assert.That(c.IsClamped, Is.True);
            Hold(c, 1.62f, 1f);
            Assert.That(c.UserEyeHeight, Is.EqualTo(1.62f));
            Assert.That(c.IsClamped, Is.False);
            Hold(c, 0.3f, 1f);   // lying down: not an eye height at all
            Assert.That(c.UserEyeHeight, Is.EqualTo(1.62f));
            c.Reset();
            Assert.That(c.IsClamped || c.IsCalibrated, Is.False);
        }
    }
}
