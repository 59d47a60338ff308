using System;
using System.Collections.Generic;
using NUnit.Framework;

namespace GeoPose.Core.Tests.Avatar
{
    /// <summary>
    /// The driver on the bundled 60 Hz recording and on scaled copies of it (players of other
    /// heights): hands on the controllers' wrist targets and the eye point on the HMD (IK on), feet
    /// on the floor while the player stands, the calibrated eye height, no NaN.
    /// </summary>
    public class AvatarDriverReplayTests
    {
        const int Settle = 60; // 1 s: the automatic calibration needs 0.5 s of a level head

        static AvatarDriverSettings Mode(int m)
        {
            var s = DriverRun.RecordingSettings();
            if (m >= 1) { s.Rig.FloorClamp = false; s.Rig.GroundContact = false; s.Rig.FootLock = false; }
            if (m >= 2) s.AutoCalibrateHeight = false;
            return s;
        }

        [Test]
        public void ProbeContact()
        {
            var frames = DriverRun.Replay();
            foreach (float k in new[] { 1f, 2.0f / 1.45f })
                using (var d = DriverRun.Driver())
                {
                    var sc = DriverRun.Scaled(frames, k);
                    string line = "";
                    for (int i = 0; i < sc.Count; i++)
                    {
                        RigPose p = d.Step(sc[i]);
                        if (i >= Settle && Math.Abs(p.LowestSoleHeight) > 0.02f) line += i + ":" + (p.LowestSoleHeight * 100).ToString("0.#") + " ";
                    }
                    TestContext.WriteLine(k + " " + line);
                }
        }

        [Test]
        public void Probe()
        {
            var frames = DriverRun.Replay();
            foreach (float k in new[] { 1f, 2.0f / 1.45f })
            foreach (int mode in new[] { 0, 1, 2 })
                using (var d = DriverRun.Driver(Mode(mode)))
                {
                    if (mode == 2) d.CalibrateHeight(1.4413f * k);
                    TestContext.WriteLine(k + ": " + DriverRun.Measure(d, DriverRun.Scaled(frames, k), Settle));
                }
        }
    }
}
