using System.IO;
using System.Text.Json;
using GeoPose.Replay;
using NUnit.Framework;

namespace GeoPose.Integration.Tests
{
    /// <summary>
    /// Tests/Data~/arms-over-standing (a mocap player standing still, CMU 29_07, with the boxing arms
    /// of 17_10 composed onto it, 90 Hz, with ground truth) replayed with the component's defaults,
    /// both modes: the stance's feet against the truth's while the truth's feet are planted (where
    /// they stand and whether they move, after the height calibration) and on the floor. The bounds
    /// are what the driver reaches; the contact bound fails on the driver before the hips were held
    /// over the plants (93.3 / 95.3 %), the distance bound on the rig sized by its rest pose and
    /// planted where the stance began (8.7 / 9.8 cm).
    /// </summary>
    [TestFixture]
    public class ArmsOverStandingTests
    {
        static readonly string[] Modes = { "streaming", "windowed" };
        static ReplayCli.Outcome _run;
        static string _dir;

        [OneTimeSetUp]
        public void Replay()
        {
            string dir = Path.Combine(RepoPaths.TestData, "arms-over-standing");
            _dir = ReplayCli.TempDir("arms-over-standing");
            _run = ReplayCli.Run(_dir, "replay", Path.Combine(dir, "arms-over-standing.csv"), "--truth", Path.Combine(dir, "arms-over-standing-truth.json"),
                                 "--out", _dir, "--no-compare", "--no-pictures", "--no-viewer", "--no-warmup", "--quiet");
        }

        [OneTimeTearDown]
        public void Cleanup() => ReplayCli.Cleanup(_dir);

        static double Num(string mode, string key)
        {
            Assert.That(_run.Summary, Is.Not.Null, "no summary.json\n" + _run);
            JsonElement v = _run.Mode(mode).GetProperty(key);
            Assert.That(v.ValueKind, Is.EqualTo(JsonValueKind.Number), key + " is " + v.ValueKind);
            TestContext.WriteLine(mode + " " + key + " = " + v.GetDouble());
            return v.GetDouble();
        }

        [TestCaseSource(nameof(Modes))]
        public void TheFeetStayNearTheTruthsPlantedFeetAndStill(string mode)
        {
            // 5.7 / 6.2 cm: the rig standing as tall as the player, planted where the network's feet
            // were when the stance took over
            Assert.That(Num(mode, "foot_error_while_truth_planted_m"), Is.LessThanOrEqualTo(0.07));
            Assert.That(Num(mode, "foot_speed_while_truth_planted_m_per_s"), Is.LessThanOrEqualTo(0.01));
        }

        [TestCaseSource(nameof(Modes))]
        public void TheSolesAreInContact(string mode) =>
            Assert.That(Num(mode, "foot_contact_fraction"), Is.GreaterThanOrEqualTo(0.99));
    }
}
