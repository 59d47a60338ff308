using System;
using NUnit.Framework;

namespace GeoPose.Core.Tests
{
    public class ForwardKinematicsTests
    {
        [Test]
        public void TwoBoneChain_ByHand()
        {
            // root at (1,0,0) yawed +90 (x -> -z); joint a: offset (1,0,0), local +90 about Z (x -> y, y -> -x);
            // end b: offset (0,1,0).
            // p_a = (1,0,0) + Yaw90 (1,0,0) = (1,0,-1).
            // R_a = Yaw90 RotZ90; R_a (0,1,0) = Yaw90 (-1,0,0) = (0,0,1); p_b = (1,0,0).
            var s = new Skeleton(new[] { "root", "a", "b" }, new[] { -1, 0, 1 },
                new[] { Vec3.Zero, new Vec3(1, 0, 0), new Vec3(0, 1, 0) }, 2);
            var locals = new[] { Mat3.Identity, Quat.AngleAxis(90f, Vec3.UnitZ).ToMat3() };
            var globals = new Mat3[2];
            var pos = new Vec3[3];
            Mat3 root = TestMath.Yaw(90f).ToMat3();
            ForwardKinematics.Solve(s, new Vec3(1, 0, 0), root, locals, globals, pos);
            Assert.That(TestMath.MaxAbsDiff(pos[0], new Vec3(1, 0, 0)), Is.LessThan(1e-6f));
            Assert.That(TestMath.MaxAbsDiff(pos[1], new Vec3(1, 0, -1)), Is.LessThan(1e-6f));
            Assert.That(TestMath.MaxAbsDiff(pos[2], new Vec3(1, 0, 0)), Is.LessThan(1e-6f));
            Assert.That(Mat3.MaxAbsDiff(globals[1], root * locals[1]), Is.LessThan(1e-6f));
        }

        [Test]
        public void RestPose_CanonicalHmdPointIsAt1_6m()
        {
            Skeleton s = Skeleton.Canonical();
            var locals = new Mat3[18]; for (int i = 0; i < 18; i++) locals[i] = Mat3.Identity;
            var g = new Mat3[18]; var p = new Vec3[22];
            // default skeleton: pelvis 0.100 + 0.405 + 0.434 + 0.027 = 0.966 above the toes; head
            // 0.123 + 0.132 + 0.112 + 0.093 + 0.091 = 0.551 above the pelvis; HMD 0.08 above the head
            ForwardKinematics.Solve(s, new Vec3(0, 0.966f, 0), Mat3.Identity, locals, g, p);
            Vec3 hmd = p[5] + g[5] * new Vec3(0f, 0.08f, 0.10f);
            Assert.That(hmd.Y, Is.EqualTo(1.597f).Within(1e-5f));
            Assert.That(p[20].Y, Is.EqualTo(0f).Within(1e-5f), "toes on the floor");
            Assert.That(p[18].X, Is.LessThan(0f), "left wrist is on -X");
        }
    }
}
