using System;
using NUnit.Framework;

namespace GeoPose.Core.Tests
{
    public class AvatarFrameTests
    {
        static readonly Vec3 Left = new Vec3(-0.3f, 1.0f, 0.2f), Right = new Vec3(0.3f, 1.0f, 0.2f), Head = new Vec3(0f, 1.6f, 0f);

        static void AssertIsFrame(AvatarFrame f)
        {
            Assert.That(f.Origin.IsFinite && f.M.IsFinite, Is.True);
            Assert.That(TestMath.IsRotation(f.M, 1e-5f), Is.True);
            Assert.That(f.Origin.Y, Is.EqualTo(0f));
            Assert.That(f.Forward.Y, Is.EqualTo(0f));
        }

        [Test]
        public void Identity_OriginIsFloorUnderAabbCentre()
        {
            AvatarFrame f = AvatarFrame.Solve(Head, Quat.Identity, Left, Right, Vec3.UnitZ);
            AssertIsFrame(f);
            // AABB: x in [-0.3, 0.3], z in [0, 0.2] -> centre (0, *, 0.1).
            Assert.That(TestMath.MaxAbsDiff(f.Origin, new Vec3(0f, 0f, 0.1f)), Is.LessThan(1e-7f));
            Assert.That(Mat3.MaxAbsDiff(f.M, Mat3.Identity), Is.LessThan(1e-7f));
        }

        [Test]
        public void Origin_IsTheBoxCentreInTheHeadingAxes()
        {
            // Facing +X (yaw 90): heading axes x_a = -Z, z_a = +X. Trackers at world (0,1.6,0),
            // (1,1,1), (0.5,1,-1): in heading coords (x_a = -z, z_a = x): (0,0), (-1,1), (1,0.5);
            // box centre (0, 0.5) -> world x = 0.5 z_a + 0 x_a = (0.5, 0, 0).
            AvatarFrame f = AvatarFrame.Solve(Head, TestMath.Yaw(90f), new Vec3(1f, 1f, 1f), new Vec3(0.5f, 1f, -1f), Vec3.UnitZ);
            Assert.That(TestMath.MaxAbsDiff(f.Origin, new Vec3(0.5f, 0f, 0f)), Is.LessThan(1e-6f));
        }

        [Test]
        public void HeadYawed90_FacesPlusX_RightIsMinusZ()
        {
            AvatarFrame f = AvatarFrame.Solve(Head, TestMath.Yaw(90f), Left, Right, Vec3.UnitZ);
            AssertIsFrame(f);
            Assert.That(TestMath.MaxAbsDiff(f.M.Row(2), Vec3.UnitX), Is.LessThan(1e-6f));
            Assert.That(TestMath.MaxAbsDiff(f.M.Row(0), -Vec3.UnitZ), Is.LessThan(1e-6f));
            Assert.That(TestMath.MaxAbsDiff(f.M.Row(1), Vec3.UnitY), Is.EqualTo(0f));
        }

        [Test]
        public void HeadPitched_KeepsHeadingOfTheYaw()
        {
            AvatarFrame f = AvatarFrame.Solve(Head, TestMath.Yaw(30f) * TestMath.Pitch(60f), Left, Right, Vec3.UnitZ);
            AssertIsFrame(f);
            Assert.That(TestMath.MaxAbsDiff(f.Forward, TestMath.Yaw(30f) * Vec3.UnitZ), Is.LessThan(1e-5f));
        }

        [TestCase(0f)]
        [TestCase(90f)]
        [TestCase(-135f)]
        public void LookingStraightDown_FallsBackToHeadUp(float yaw)
        {
            // Pitch +90 about +X looks at the floor; the head's up then points where the body faces.
            AvatarFrame f = AvatarFrame.Solve(Head, TestMath.Yaw(yaw) * TestMath.Pitch(90f), Left, Right, new Vec3(0.6f, 0f, -0.8f));
            AssertIsFrame(f);
            Assert.That(TestMath.MaxAbsDiff(f.Forward, TestMath.Yaw(yaw) * Vec3.UnitZ), Is.LessThan(1e-5f));
        }

        [TestCase(0f)]
        [TestCase(-60f)]
        public void LookingStraightUp_FallsBackToMinusHeadUp(float yaw)
        {
            AvatarFrame f = AvatarFrame.Solve(Head, TestMath.Yaw(yaw) * TestMath.Pitch(-90f), Left, Right, new Vec3(0.6f, 0f, -0.8f));
            AssertIsFrame(f);
            Assert.That(TestMath.MaxAbsDiff(f.Forward, TestMath.Yaw(yaw) * Vec3.UnitZ), Is.LessThan(1e-5f));
        }

        [Test]
        public void NoUsableAxis_FallsBackToPreviousHeading_ThenPlusZ()
        {
            var zero = new Mat3(0, 0, 0, 0, 0, 0, 0, 0, 0);
            Vec3 prev = new Vec3(0.6f, 0f, -0.8f);
            AvatarFrame f = AvatarFrame.Solve(Head, zero, Left, Right, prev);
            AssertIsFrame(f);
            Assert.That(TestMath.MaxAbsDiff(f.Forward, prev), Is.LessThan(1e-6f));
            AvatarFrame g = AvatarFrame.Solve(Head, zero, Left, Right, new Vec3(float.NaN, 0f, 0f));
            AssertIsFrame(g);
            Assert.That(TestMath.MaxAbsDiff(g.Forward, Vec3.UnitZ), Is.EqualTo(0f));
        }

        [Test]
        public void NeverNaN_ForRandomAndNearVerticalHeads()
        {
            var rng = new Random(4);
            Vec3 prev = Vec3.UnitZ;
            for (int i = 0; i < 20000; i++)
            {
                Quat q = i % 2 == 0 ? TestMath.RandomRotation(rng)
                    : TestMath.Yaw((float)rng.NextDouble() * 360f) * TestMath.Pitch(90f + (float)(rng.NextDouble() - 0.5) * 0.2f);
                AvatarFrame f = AvatarFrame.Solve(TestMath.RandomVec(rng, 3f), q, TestMath.RandomVec(rng, 3f), TestMath.RandomVec(rng, 3f), prev);
                Assert.That(TestMath.IsRotation(f.M, 1e-4f), Is.True);
                prev = f.Forward;
            }
        }

        [Test]
        public void WorldToAvatarToWorld_RoundTrips()
        {
            var rng = new Random(5);
            for (int i = 0; i < 500; i++)
            {
                AvatarFrame f = AvatarFrame.Solve(TestMath.RandomVec(rng, 3f), TestMath.RandomRotation(rng), TestMath.RandomVec(rng, 3f), TestMath.RandomVec(rng, 3f), Vec3.UnitZ);
                Vec3 p = TestMath.RandomVec(rng, 5f);
                Mat3 r = TestMath.RandomRotation(rng).ToMat3();
                Assert.That(TestMath.MaxAbsDiff(f.PointToWorld(f.PointToAvatar(p)), p), Is.LessThan(1e-5f));
                Assert.That(Mat3.MaxAbsDiff(f.RotationToWorld(f.RotationToAvatar(r)), r), Is.LessThan(1e-5f));
            }
        }
    }
}
