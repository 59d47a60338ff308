using System.Text.Json;
using GeoPose.Replay;
using NUnit.Framework;

namespace GeoPose.Integration.Tests
{
    /// <summary>
    /// `make demo`'s replay (the bundled held-out walking trial, Tests/Data~/replay.csv, with its
    /// truth) keeps the foot contact it had before the stance: 90.7 % streaming and 88.0 % windowed
    /// were measured on the driver without the stance and the tick interpolation, and the stance must
    /// not cost a walking player contact. Fails on the stance before its blend kept the network's
    /// lower foot on the floor (87.4 / 85.2 %).
    /// </summary>
    [TestFixture]
    public class DemoFootContactTests
    {
        static ReplayCli.Outcome _run;
        static string _dir;

        [OneTimeSetUp]
        public void Replay()
        {
            _dir = ReplayCli.TempDir("demo");
            _run = ReplayCli.Run(_dir, "--out", _dir, "--no-compare", "--no-pictures", "--no-viewer", "--no-warmup", "--quiet");
        }

        [OneTimeTearDown]
        public void Cleanup() => ReplayCli.Cleanup(_dir);

        [TestCase("streaming", 0.907)]
        [TestCase("windowed", 0.880)]
        public void FootContactAsBeforeTheStance(string mode, double before)
        {
            Assert.That(_run.Summary, Is.Not.Null, "no summary.json\n" + _run);
            JsonElement v = _run.Mode(mode).GetProperty("foot_contact_fraction");
            Assert.That(v.ValueKind, Is.EqualTo(JsonValueKind.Number));
            Assert.That(v.GetDouble(), Is.GreaterThanOrEqualTo(before));
        }
    }
}
