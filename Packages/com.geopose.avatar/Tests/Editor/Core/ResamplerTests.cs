using System;
using NUnit.Framework;

namespace GeoPose.Core.Tests
{
    public class ResamplerTests
    {
        [Test]
        public void Uniform60Hz_OneTickPerFrame_AtTheFrameTimes()
        {
            var r = new TrackerResampler();
            var ticks = new TrackerFrame[35];
            bool gap;
            for (int i = 0; i < 100; i++)
            {
                int n = r.Push(TestMotion.At(1.0 + i / 60.0), ticks, out gap);
                Assert.That(n, Is.EqualTo(1));
                Assert.That(gap, Is.False);
                Assert.That(ticks[0].Time, Is.EqualTo(1.0 + i / 60.0).Within(1e-9));
            }
        }

        [Test]
        public void TimeNotAdvancing_EmitsNothing_LongGap_RestartsTheClock()
        {
            var r = new TrackerResampler();
            var ticks = new TrackerFrame[35];
            bool gap;
            Assert.That(r.Push(TestMotion.At(1.0), ticks, out gap), Is.EqualTo(1));
            Assert.That(r.Push(TestMotion.At(1.0), ticks, out gap), Is.EqualTo(0));
            Assert.That(r.Push(TestMotion.At(0.9), ticks, out gap), Is.EqualTo(0));
            Assert.That(r.Push(TestMotion.At(3.0), ticks, out gap), Is.EqualTo(1));
            Assert.That(gap, Is.True);
            Assert.That(ticks[0].Time, Is.EqualTo(3.0));
        }

        [TestCase(90.0, 0.002, 0.05)]
        [TestCase(72.0, 0.002, 0.05)]
        [TestCase(120.0, 0.001, 0.10)]
        public void JitteredHeadsetStream_ReproducesThe60HzFeatures(double rateHz, double jitter, double drop)
        {
            // A known motion sampled the way a headset does (jittered stamps, dropped frames) is put
            // back on the 60 Hz clock; every tick's X is compared with X of the exact motion at that tick.
            double[] stamps = TestMotion.Stamps(5000, rateHz, jitter, drop, seed: 11);
            var r = new TrackerResampler();
            var ticks = new TrackerFrame[35];
            var xs = new float[27]; var xe = new float[27];
            float worstPos = 0f, worstRot = 0f; double sumPos = 0; int count = 0;
            Vec3 fwdS = Vec3.UnitZ, fwdE = Vec3.UnitZ;
            double firstTick = double.NaN;
            foreach (double t in stamps)
            {
                bool gap;
                int n = r.Push(TestMotion.At(t), ticks, out gap);
                Assert.That(gap, Is.False);
                for (int k = 0; k < n; k++)
                {
                    if (double.IsNaN(firstTick)) firstTick = ticks[k].Time;
                    Assert.That(ticks[k].Time, Is.EqualTo(firstTick + count / 60.0).Within(1e-6), "ticks are on the 60 Hz grid");
                    AvatarFrame fs = AvatarFrame.Solve(ticks[k], fwdS); fwdS = fs.Forward;
                    TrackerFrame exact = TestMotion.At(ticks[k].Time);
                    AvatarFrame fe = AvatarFrame.Solve(exact, fwdE); fwdE = fe.Forward;
                    Features.Compute(ticks[k], fs, xs);
                    Features.Compute(exact, fe, xe);
                    for (int s = 0; s < 3; s++)
                    {
                        float dp = 0f;
                        for (int c = 0; c < 3; c++) dp = Math.Max(dp, Math.Abs(xs[s * 9 + c] - xe[s * 9 + c]));
                        worstPos = Math.Max(worstPos, dp); sumPos += dp;
                        Mat3 ms = SixD.Decode(new ReadOnlySpan<float>(xs, s * 9 + 3, 6)), me = SixD.Decode(new ReadOnlySpan<float>(xe, s * 9 + 3, 6));
                        worstRot = Math.Max(worstRot, Mat3.AngleBetweenDeg(ms, me));
                    }
                    count++;
                }
            }
            double seconds = stamps[stamps.Length - 1] - stamps[0];
            TestContext.WriteLine(string.Format(System.Globalization.CultureInfo.InvariantCulture,
                "{0} Hz +-{1} ms jitter, {2:P0} dropped: {3} ticks over {4:F1} s; X position error max {5:F3} mm, mean {6:F4} mm; rotation max {7:F4} deg",
                rateHz, jitter * 1000, drop, count, seconds, worstPos * 1000, sumPos / (3 * count) * 1000, worstRot));
            Assert.That(Math.Abs(count - seconds * 60), Is.LessThanOrEqualTo(2), "60 ticks per second");
            Assert.That(worstPos, Is.LessThan(0.002f), "2 mm");
            Assert.That(worstRot, Is.LessThan(0.5f), "0.5 deg");
        }
    }
}
