using System;
using NUnit.Framework;

namespace GeoPose.Core.Tests
{
    /// <summary>
    /// The one-euro filter of the pipeline's input and output smoothing (at the model's 60 Hz; here
    /// with min cutoff 4 Hz, beta 0.7, derivative cutoff 1 Hz) against values derived by hand:
    /// <list type="bullet">
    /// <item>alpha(f) = 1 / (1 + tau / dt), tau = 1 / (2 pi f). At 4 Hz and dt = 1/60: tau = 39.789 ms,
    /// alpha = 0.295218.</item>
    /// <item>Step from 0 to 1 with beta = 0 (a plain first-order low-pass): y_n = 1 - (1 - alpha)^n,
    /// so y_1 = 0.295218, y_5 = 0.826111.</item>
    /// <item>Ramp x = v t in steady state: with lag L = x - y, y_n = y_(n-1) + a (x_n - y_(n-1)) gives
    /// L = (1 - a) v dt / a. With beta = 0 that is v tau: the lag in time is tau, 39.789 ms.</item>
    /// <item>With beta = 0.7 the filter's speed (|x_n - y_(n-1)| / dt, low-passed) settles at
    /// (L + v dt) / dt = v / a, so a solves a = alpha(4 + 0.7 v / a): at v = 1 m/s, a = 0.379640 and
    /// L = 27.235 mm (27.2 ms); at 2 m/s, a = 0.431404, L = 43.934 mm (22.0 ms): faster motion, less lag.</item>
    /// <item>White noise of deviation sigma through the beta = 0 low-pass: variance a / (2 - a) sigma^2,
    /// deviation 0.41614 sigma.</item>
    /// </list>
    /// </summary>
    public class OneEuroFilterTests
    {
        const float Dt = 1f / 60f, MinCutoff = 4f, Beta = 0.7f, DCutoff = 1f;

        static Vec3 Unit(Vec3 v) => v * (1f / v.Length);

        [Test]
        public void AlphaOfAFirstOrderLowPass()
        {
            Assert.That(OneEuro.Alpha(MinCutoff, Dt), Is.EqualTo(0.295218f).Within(1e-6f));
            Assert.That(OneEuro.Alpha(MinCutoff, 0f), Is.EqualTo(1f)); // no time: pass through
            Assert.That(OneEuro.Alpha(0f, Dt), Is.EqualTo(1f));
        }

        [Test]
        public void StepResponseWithoutTheSpeedTerm()
        {
            var f = new OneEuroVec3();
            Assert.That(f.Filter(Vec3.Zero, Dt, MinCutoff, 0f, DCutoff).X, Is.EqualTo(0f)); // first sample passes
            float y1 = f.Filter(new Vec3(1f, 0f, 0f), Dt, MinCutoff, 0f, DCutoff).X;
            Assert.That(y1, Is.EqualTo(0.295218f).Within(1e-5f));
            float y = y1;
            for (int i = 2; i <= 5; i++) y = f.Filter(new Vec3(1f, 0f, 0f), Dt, MinCutoff, 0f, DCutoff).X;
            Assert.That(y, Is.EqualTo(0.826111f).Within(1e-5f));
        }

        [Test]
        public void ConstantInputIsReturnedExactly()
        {
            var f = new OneEuroVec3();
            var q = new OneEuroQuat();
            var p = new Vec3(0.3f, 0.9f, -1.2f);
            Quat r = Quat.AngleAxis(37f, Unit(new Vec3(0.2f, 1f, 0.1f)));
            for (int i = 0; i < 100; i++)
            {
                Assert.That(Vec3.Distance(f.Filter(p, Dt, MinCutoff, Beta, DCutoff), p), Is.EqualTo(0f));
                Assert.That(Quat.AngleDeg(q.Filter(r, Dt, MinCutoff, Beta, DCutoff), r), Is.LessThan(1e-3f));
            }
        }

        static float SteadyRampLag(float speed, float beta)
        {
            var f = new OneEuroVec3();
            float lag = 0f;
            for (int i = 0; i < 600; i++) // 10 s: the derivative low-pass (1 Hz) has long settled
            {
                float x = speed * i * Dt;
                lag = x - f.Filter(new Vec3(x, 0f, 0f), Dt, MinCutoff, beta, DCutoff).X;
            }
            return lag;
        }

        [Test]
        public void RampLagIsTauWithoutTheSpeedTerm()
        {
            Assert.That(SteadyRampLag(1f, 0f), Is.EqualTo(0.039789f).Within(2e-5f));
        }

        [Test]
        public void RampLagWithThePipelineDefaultsShrinksWithSpeed()
        {
            float lag1 = SteadyRampLag(1f, Beta), lag2 = SteadyRampLag(2f, Beta);
            Assert.That(lag1, Is.EqualTo(0.027235f).Within(5e-5f), "1 m/s");
            Assert.That(lag2, Is.EqualTo(0.043934f).Within(5e-5f), "2 m/s");
            Assert.That(lag2 / 2f, Is.LessThan(lag1), "time lag 22.0 ms at 2 m/s < 27.2 ms at 1 m/s");
        }

        [Test]
        public void RotationsLagLikePositions()
        {
            // the same ramp as an angle about a fixed axis: 1 rad/s with the defaults lags 0.027235 rad
            var q = new OneEuroQuat();
            Vec3 axis = Unit(new Vec3(0.3f, 1f, -0.2f));
            float lagDeg = 0f;
            for (int i = 0; i < 600; i++)
            {
                float angle = i * Dt * MathUtil.Rad2Deg; // degrees at 1 rad/s
                Quat x = Quat.AngleAxis(angle, axis);
                lagDeg = Quat.AngleDeg(x, q.Filter(x, Dt, MinCutoff, Beta, DCutoff));
            }
            Assert.That(lagDeg / MathUtil.Rad2Deg, Is.EqualTo(0.027235f).Within(2e-4f));
        }

        [Test]
        public void NoiseAtRestIsReducedAsALowPassPredicts()
        {
            // beta = 0: output deviation 0.41614 sigma (a / (2 - a) of the variance), here within 5 %
            var rng = new Random(5);
            var f = new OneEuroVec3();
            double sumIn = 0, sumOut = 0;
            const int n = 40000;
            for (int i = 0; i < n; i++)
            {
                // Box-Muller, sigma 1 cm
                double g = Math.Sqrt(-2 * Math.Log(1 - rng.NextDouble())) * Math.Cos(2 * Math.PI * rng.NextDouble()) * 0.01;
                float y = f.Filter(new Vec3((float)g, 0f, 0f), Dt, MinCutoff, 0f, DCutoff).X;
                if (i < 100) continue;
                sumIn += g * g; sumOut += (double)y * y;
            }
            double ratio = Math.Sqrt(sumOut / sumIn);
            Assert.That(ratio, Is.EqualTo(0.41614).Within(0.41614 * 0.05));
        }
    }
}
