using System;
using NUnit.Framework;

namespace GeoPose.Core.Tests
{
    public class PoseDecoderTests
    {
        static float[] RestY(Vec3 pelvisA)
        {
            var y = new float[111];
            y[0] = pelvisA.X; y[1] = pelvisA.Y; y[2] = pelvisA.Z;
            for (int j = 0; j < 18; j++) { int o = 3 + j * 6; y[o] = 1; y[o + 4] = 1; }
            return y;
        }

        [Test]
        public void RestY_InYawedShiftedFrame_IsTheRestSkeletonCarriedToWorld()
        {
            Skeleton s = Skeleton.Canonical();
            var frame = new AvatarFrame(new Vec3(1f, 0f, 2f), TestMath.Yaw(90f).ToMat3().Transposed);
            float[] y = RestY(new Vec3(0f, 0.92f, 0f));
            var locals = new Mat3[18]; var g = new Mat3[18]; var p = new Vec3[22];
            PoseDecoder.Decode(y, frame, s, locals, g, p);
            // Pelvis: M^T p_a + a.
            Assert.That(TestMath.MaxAbsDiff(p[0], new Vec3(1f, 0.92f, 2f)), Is.LessThan(1e-6f));
            // Every global rotation is the frame's yaw; left wrist sits along the yawed -X axis.
            for (int j = 0; j < 18; j++) Assert.That(Mat3.MaxAbsDiff(g[j], TestMath.Yaw(90f).ToMat3()), Is.LessThan(1e-6f));
            // pelvis to left wrist in the default skeleton: spine1..3 and the collar up, shoulder,
            // elbow and wrist along -X, spine1's 0.027 forward
            Vec3 expectedLeftWrist = new Vec3(1f, 0.92f, 2f) + TestMath.Yaw(90f) * new Vec3(-0.218f - 0.283f - 0.186f, 0.123f + 0.132f + 0.112f + 0.002f, 0.027f);
            Assert.That(TestMath.MaxAbsDiff(p[18], expectedLeftWrist), Is.LessThan(1e-5f));
        }

        [Test]
        public void ElbowBent90_MovesOnlyTheWrist()
        {
            Skeleton s = Skeleton.Canonical();
            float[] y = RestY(new Vec3(0f, 0.92f, 0f));
            // Local of left_elbow (index 8): +90 about +Y, which turns -X (the forearm) to +Z.
            Mat3 bend = TestMath.Yaw(90f).ToMat3();
            SixD.Encode(bend, new Span<float>(y, 9 + 7 * 6, 6));
            var locals = new Mat3[18]; var g = new Mat3[18]; var p = new Vec3[22];
            PoseDecoder.Decode(y, AvatarFrame.Identity, s, locals, g, p);
            Vec3 elbow = p[8];
            Assert.That(TestMath.MaxAbsDiff(p[18] - elbow, new Vec3(0f, 0f, 0.186f)), Is.LessThan(1e-5f)); // the forearm's 0.186
            Assert.That(TestMath.MaxAbsDiff(p[19], new Vec3(0.218f + 0.283f + 0.186f, 0.92f + 0.369f, 0.027f)), Is.LessThan(1e-5f));
        }
    }
}
