using System;
using NUnit.Framework;

namespace GeoPose.Core.Tests
{
    public class SixDTests
    {
        [Test]
        public void Encode_IsTheFirstTwoColumns()
        {
            var m = new Mat3(1, 2, 3, 4, 5, 6, 7, 8, 9);
            var d = new float[6];
            SixD.Encode(m, d);
            Assert.That(d, Is.EqualTo(new float[] { 1, 4, 7, 2, 5, 8 }));
        }

        [Test]
        public void RoundTrip_RandomRotations()
        {
            var rng = new Random(3);
            var d = new float[6];
            float worst = 0f;
            for (int i = 0; i < 2000; i++)
            {
                Mat3 r = TestMath.RandomRotation(rng).ToMat3();
                SixD.Encode(r, d);
                worst = Math.Max(worst, Mat3.MaxAbsDiff(SixD.Decode(d), r));
            }
            Assert.That(worst, Is.LessThan(1e-5f));
        }

        [Test]
        public void Decode_GramSchmidtOfSkewedInput_ByHand()
        {
            // a1 = (2,0,0) -> b1 = x; a2 = (1,3,0) -> b2 = y; b3 = x cross y = z.
            Mat3 r = SixD.Decode(new float[] { 2, 0, 0, 1, 3, 0 });
            Assert.That(Mat3.MaxAbsDiff(r, Mat3.Identity), Is.LessThan(1e-6f));
        }

        [Test]
        public void Decode_DegenerateInputs_AreValidRotations()
        {
            float[][] cases =
            {
                new float[] { 0, 0, 0, 0, 0, 0 },
                new float[] { 1, 0, 0, 2, 0, 0 },          // a2 parallel to a1
                new float[] { 0, 1, 0, 0, -3, 0 },         // antiparallel, along the first fallback axis
                new float[] { 0, 0, 0, 0, 1, 0 },          // a1 zero
                new float[] { float.NaN, 0, 0, 0, 1, 0 },
                new float[] { 1, float.PositiveInfinity, 0, 0, 1, 0 },
                new float[] { 1e-30f, 0, 0, 0, 1e-30f, 0 },
                new float[] { 3e38f, 3e38f, 3e38f, 1, 0, 0 },
            };
            foreach (var c in cases)
            {
                Mat3 r = SixD.Decode(c);
                Assert.That(r.IsFinite, Is.True, string.Join(",", c));
                Assert.That(TestMath.IsRotation(r, 1e-5f), Is.True, string.Join(",", c));
            }
        }
    }
}
