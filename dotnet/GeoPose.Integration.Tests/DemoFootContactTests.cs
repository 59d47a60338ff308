using System.Text.Json;
using GeoPose.Replay;
using NUnit.Framework;

namespace GeoPose.Integration.Tests
{
    /// <summary>
    /// `make demo`'s replay (the bundled held-out walking trial, Tests/Data~/replay.csv, with its
    /// truth): the stance must not cost a walking player foot contact, so with it the lower sole is
    /// on the floor in at least as many frames as with the network's feet alone (`--no-stance`, the
    /// same network and replay). Failed on the stance before its blend kept the network's lower foot
    /// on the floor (87.4 / 85.2 % against 90.7 / 88.0 % without the stance).
    /// </summary>
    [TestFixture]
    public class DemoFootContactTests
    {
        static ReplayCli.Outcome _run, _without;
        static string _dir, _dirWithout;

        [OneTimeSetUp]
        public void Replay()
        {
            _dir = ReplayCli.TempDir("demo");
            _run = ReplayCli.Run(_dir, "--out", _dir, "--no-compare", "--no-pictures", "--no-viewer", "--no-warmup", "--quiet");
            _dirWithout = ReplayCli.TempDir("demo-no-stance");
            _without = ReplayCli.Run(_dirWithout, "--out", _dirWithout, "--no-stance", "--no-compare", "--no-pictures", "--no-viewer", "--no-warmup", "--quiet");
        }

        [OneTimeTearDown]
        public void Cleanup() { ReplayCli.Cleanup(_dir); ReplayCli.Cleanup(_dirWithout); }

        [TestCase("streaming")]
        [TestCase("windowed")]
        public void FootContactAsWithoutTheStance(string mode)
        {
            Assert.That(_run.Summary, Is.Not.Null, "no summary.json\n" + _run);
            Assert.That(_without.Summary, Is.Not.Null, "no summary.json\n" + _without);
            double with = Contact(_run, mode), without = Contact(_without, mode);
            Assert.That(with, Is.GreaterThanOrEqualTo(without), "contact with the stance vs the network's feet alone");
        }

        static double Contact(ReplayCli.Outcome run, string mode)
        {
            JsonElement v = run.Mode(mode).GetProperty("foot_contact_fraction");
            Assert.That(v.ValueKind, Is.EqualTo(JsonValueKind.Number));
            return v.GetDouble();
        }
    }
}
