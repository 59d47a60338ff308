using System;
using NUnit.Framework;

namespace GeoPose.Core.Tests
{
    public class MathTests
    {
        [Test]
        public void AllFinite_FindsOneBadValueAnywhere_VectorPartAndTail()
        {
            foreach (int n in new[] { 0, 1, 7, 8, 100, 1803 })
            {
                var v = new float[n];
                for (int i = 0; i < n; i++) v[i] = 1e30f * ((i % 3) - 1);   // huge but finite
                Assert.That(MathUtil.AllFinite(v), Is.True, "all finite, n = " + n);
                foreach (float bad in new[] { float.NaN, float.PositiveInfinity, float.NegativeInfinity })
                    for (int at = 0; at < n; at += Math.Max(1, n / 5))
                    {
                        float keep = v[at];
                        v[at] = bad;
                        Assert.That(MathUtil.AllFinite(v), Is.False, bad + " at " + at + " of " + n);
                        v[at] = keep;
                    }
            }
        }

        [Test]
        public void QuatToMat3_MatchesHandDerivedYaw90()
        {
            // Unity: a +90 deg rotation about +Y turns forward (+Z) to right (+X).
            Quat q = TestMath.Yaw(90f);
            Vec3 v = q * Vec3.UnitZ;
            Assert.That(TestMath.MaxAbsDiff(v, Vec3.UnitX), Is.LessThan(1e-6f));
            Vec3 r = q * Vec3.UnitX;
            Assert.That(TestMath.MaxAbsDiff(r, -Vec3.UnitZ), Is.LessThan(1e-6f));
        }

        [Test]
        public void HamiltonProduct_ComposesLikeMatrices()
        {
            var rng = new Random(1);
            for (int i = 0; i < 200; i++)
            {
                Quat a = TestMath.RandomRotation(rng), b = TestMath.RandomRotation(rng);
                Assert.That(Mat3.MaxAbsDiff((a * b).ToMat3(), a.ToMat3() * b.ToMat3()), Is.LessThan(1e-5f));
            }
        }

        [Test]
        public void QuatFromMat3_RoundTripsEveryBranch()
        {
            var rng = new Random(2);
            for (int i = 0; i < 1000; i++)
            {
                Quat q = TestMath.RandomRotation(rng);
                Quat back = Quat.FromMat3(q.ToMat3());
                Assert.That(Quat.AngleDeg(q, back), Is.LessThan(0.05f));
            }
            Quat flip = Quat.AngleAxis(180f, Vec3.UnitX);
            Assert.That(Quat.AngleDeg(flip, Quat.FromMat3(flip.ToMat3())), Is.LessThan(0.05f));
        }

        [Test]
        public void Normalize_DegenerateQuaternions_GiveIdentityAndFalse()
        {
            Quat u;
            Assert.That(Quat.TryNormalize(new Quat(0, 0, 0, 0), out u), Is.False);
            Assert.That(u.W, Is.EqualTo(1f));
            Assert.That(Quat.TryNormalize(new Quat(float.NaN, 0, 0, 1), out u), Is.False);
            Assert.That(Quat.TryNormalize(new Quat(float.PositiveInfinity, 0, 0, 1), out u), Is.False);
            Assert.That(Quat.TryNormalize(new Quat(0, 0, 0, 3f), out u), Is.True);
            Assert.That(u.W, Is.EqualTo(1f).Within(1e-6f));
        }

        [Test]
        public void Slerp_EndsAndMidpoint()
        {
            Quat a = Quat.Identity, b = TestMath.Yaw(90f);
            Assert.That(Quat.AngleDeg(Quat.Slerp(a, b, 0f), a), Is.LessThan(0.05f));
            Assert.That(Quat.AngleDeg(Quat.Slerp(a, b, 1f), b), Is.LessThan(0.05f));
            Assert.That(Quat.AngleDeg(Quat.Slerp(a, b, 0.5f), TestMath.Yaw(45f)), Is.LessThan(0.05f));
            // The shorter arc even when the quaternions sit in opposite hemispheres.
            Quat nb = new Quat(-b.X, -b.Y, -b.Z, -b.W);
            Assert.That(Quat.AngleDeg(Quat.Slerp(a, nb, 0.5f), TestMath.Yaw(45f)), Is.LessThan(0.05f));
        }

        [Test]
        public void CrossOfUpAndForward_IsRight()
        {
            Assert.That(TestMath.MaxAbsDiff(Vec3.Cross(Vec3.UnitY, Vec3.UnitZ), Vec3.UnitX), Is.EqualTo(0f));
        }
    }
}
