using System;
using GeoPose.Core;
using NUnit.Framework;

namespace GeoPose.Core.Tests
{
    /// <summary>
    /// HeadingHistory against values derived by hand from an exponential average (the same cases as
    /// Training~'s tests/test_heading_history.py): a constant heading, the lag of a steady turn, the
    /// decay after a sudden one, a turned tracking space, and a restart.
    /// </summary>
    public class HeadingHistoryTests
    {
        const float Rate = 60f;

        // the avatar frame facing rot_y(psi) applied to +Z: rows x_a = (cos, 0, -sin), y_a, z_a = (sin, 0, cos)
        static AvatarFrame Facing(double psi)
        {
            float c = (float)Math.Cos(psi), s = (float)Math.Sin(psi);
            return new AvatarFrame(Vec3.Zero, Mat3.FromRows(new Vec3(c, 0f, -s), Vec3.UnitY, new Vec3(s, 0f, c)));
        }

        static double Angle(float[] h, int k) => Math.Atan2(h[2 * k], h[2 * k + 1]);

        [Test]
        public void AConstantHeadingHasNoHistory()
        {
            var hh = new HeadingHistory(new[] { 0.5f, 2f }, Rate);
            var h = new float[hh.Size];
            for (int t = 0; t < 50; t++)
            {
                hh.Write(Facing(0.7), h);
                Assert.That(h, Is.EqualTo(new[] { 0f, 1f, 0f, 1f }).Within(1e-6f));
            }
        }

        [Test]
        public void ASteadyTurnLeavesTheAverageOneTimeConstantBehind()
        {
            // an exponential average of a signal moving at rate w lags it by w * tau once the start has faded
            const double w = 0.2;
            var hh = new HeadingHistory(new[] { 0.5f, 2f }, Rate);
            var h = new float[hh.Size];
            for (int t = 0; t < 30 * 60; t++) hh.Write(Facing(w * t / Rate), h);
            Assert.That(Math.Abs(Angle(h, 0)), Is.EqualTo(w * 0.5).Within(0.02 * w * 0.5));
            Assert.That(Math.Abs(Angle(h, 1)), Is.EqualTo(w * 2.0).Within(0.03 * w * 2.0));
        }

        [Test]
        public void AfterASuddenTurnTheAverageCatchesUpInTimeConstants()
        {
            var hh = new HeadingHistory(new[] { 1f }, Rate);
            var h = new float[hh.Size];
            double turn = 40.0 * Math.PI / 180.0;
            for (int t = 0; t < 60; t++) hh.Write(Facing(0), h);
            var left = new double[240];
            for (int t = 0; t < 240; t++) { hh.Write(Facing(turn), h); left[t] = Math.Abs(Angle(h, 0)) * 180.0 / Math.PI; }
            Assert.That(left[0], Is.EqualTo(40.0).Within(1.0));
            Assert.That(left[60], Is.EqualTo(40.0 * Math.Exp(-1.0)).Within(0.1 * 40.0 * Math.Exp(-1.0)));
            Assert.That(left[239], Is.EqualTo(40.0 * Math.Exp(-239.0 / 60.0)).Within(0.1 * 40.0 * Math.Exp(-239.0 / 60.0)));
        }

        [Test]
        public void ATurnedTrackingSpaceLeavesItAsItIs()
        {
            var a = new HeadingHistory(new[] { 0.5f }, Rate);
            var b = new HeadingHistory(new[] { 0.5f }, Rate);
            var ha = new float[a.Size];
            var hb = new float[b.Size];
            var rng = new Random(4);
            double psi = 0;
            for (int t = 0; t < 300; t++)
            {
                psi += (rng.NextDouble() - 0.5) * 0.1;
                a.Write(Facing(psi), ha);
                b.Write(Facing(psi + 2.1), hb);
                Assert.That(hb, Is.EqualTo(ha).Within(1e-4f), "frame " + t);
            }
        }

        [Test]
        public void ResetStartsFromTheNextHeading()
        {
            var hh = new HeadingHistory(new[] { 2f }, Rate);
            var h = new float[hh.Size];
            for (int t = 0; t < 30; t++) hh.Write(Facing(0), h);
            hh.Reset();
            hh.Write(Facing(1.5), h);
            Assert.That(h, Is.EqualTo(new[] { 0f, 1f }).Within(1e-6f));
        }

        [Test]
        public void BadSettingsAreRefusedByName()
        {
            Assert.That(() => new HeadingHistory(new[] { 0f }, Rate), Throws.TypeOf<ArgumentOutOfRangeException>().With.Message.Contains("time constant 0"));
            Assert.That(() => new HeadingHistory(new[] { 1f }, float.NaN), Throws.TypeOf<ArgumentOutOfRangeException>().With.Message.Contains("rate"));
        }
    }
}
