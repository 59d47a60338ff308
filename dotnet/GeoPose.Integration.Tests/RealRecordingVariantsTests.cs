using System;
using System.Collections.Generic;
using System.Diagnostics;
using System.IO;
using System.Text.Json;
using GeoPose.Replay;
using NUnit.Framework;

namespace GeoPose.Integration.Tests
{
    /// <summary>
    /// The real headset recording as other setups would have recorded the same session
    /// (`geopose variants`, Training~/geopose/variants.py: a tracking space turned and moved, a shorter and a taller player,
    /// noisier tracking, a 72 Hz clock), replayed with the component's defaults: the real-recording
    /// targets must hold on each, so that they are not a property of the one file they were measured
    /// on. Fails under CI=true when the recording is missing.
    /// </summary>
    [TestFixture]
    public class RealRecordingVariantsTests
    {
        static readonly string[] Variants = { "turned", "shorter", "taller", "noisier", "72hz" };
        static readonly string[] Modes = { "streaming", "windowed" };
        static readonly Dictionary<string, ReplayCli.Outcome> Runs = new Dictionary<string, ReplayCli.Outcome>();
        static string _dir;

        static string Recording => RealRecordingTests.Recording;

        [OneTimeSetUp]
        public void WriteVariants()
        {
            RealRecordingTests.RequireRecording();
            _dir = ReplayCli.TempDir("variants");
            var psi = new ProcessStartInfo("/usr/bin/python3")
            {
                RedirectStandardOutput = true, RedirectStandardError = true, UseShellExecute = false,
                WorkingDirectory = Path.Combine(RepoPaths.Root, "Packages", "com.geopose.avatar", "Training~"),
            };
            foreach (string arg in new[] { "-m", "geopose", "variants", "--recording", Recording, "--out", _dir }) psi.ArgumentList.Add(arg);
            using var p = Process.Start(psi);
            string stdout = p.StandardOutput.ReadToEnd(), stderr = p.StandardError.ReadToEnd();
            p.WaitForExit();
            Assert.That(p.ExitCode, Is.EqualTo(0), "geopose variants failed:\n" + stderr);
            Assert.That(stdout.Split('\n', StringSplitOptions.RemoveEmptyEntries), Is.EqualTo(Variants), "the variants the tool writes");
        }

        [OneTimeTearDown]
        public void Cleanup() => ReplayCli.Cleanup(_dir);

        static ReplayCli.Outcome Run(string variant)
        {
            if (Runs.TryGetValue(variant, out var r)) return r;
            string input = variant == "as recorded" ? Recording : Path.Combine(_dir, variant + ".csv");
            string outDir = Path.Combine(_dir, "out-" + variant.Replace(' ', '-'));
            r = ReplayCli.Run(outDir, "replay", input, "--out", outDir, "--no-compare", "--no-pictures", "--no-viewer", "--no-warmup", "--quiet");
            Assert.That(r.Summary, Is.Not.Null, variant + ": no summary.json\n" + r);
            ReplayCli.AssertCleanMessage(r);
            return Runs[variant] = r;
        }

        static double Num(JsonElement m, string key) => m.GetProperty(key).GetDouble();

        [TestCaseSource(nameof(Variants))]
        public void TheRealRecordingTargetsHold(string variant)
        {
            var r = Run(variant);
            foreach (string mode in Modes)
            {
                JsonElement m = r.Mode(mode);
                TestContext.WriteLine(variant + ", " + mode + ": " + m.GetRawText().Replace("\n", " "));
                string at = variant + ", " + mode + ": ";
                Assert.That(m.GetProperty("nan_frames").GetInt64(), Is.EqualTo(0), at + "NaN frames");
                Assert.That(Num(m, "still_fraction"), Is.GreaterThan(0.25), at + "the player stands much of the time");
                Assert.That(Num(m, "foot_speed_while_still_m_per_s"), Is.LessThanOrEqualTo(0.05), at + "feet while still, m/s");
                Assert.That(Num(m, "foot_lifts_per_min_while_still"), Is.LessThanOrEqualTo(1.0), at + "lifts per minute while still");
                Assert.That(Num(m, "foot_contact_fraction_while_still"), Is.GreaterThanOrEqualTo(0.95), at + "contact while still");
                Assert.That(Num(m, "lower_body_jitter_m_per_s3"), Is.LessThanOrEqualTo(3 * Num(m, "hmd_jitter_m_per_s3")), at + "lower-body jitter");
                Assert.That(Num(m, "head_to_hmd_error_mean_m"), Is.LessThanOrEqualTo(0.01), at + "eyes to the HMD, m");
                Assert.That(Num(m, "head_to_hmd_error_flicker_m"), Is.LessThanOrEqualTo(0.001), at + "eye flicker, m");
                Assert.That(Num(m, "hand_to_controller_error_mean_m"), Is.LessThanOrEqualTo(0.01), at + "hands, m");
            }
        }

        // A tracking space faces and sits wherever the headset was started: the body in it is the same.
        // Float rounding elsewhere in the space can tip a step decision of the stance, which moves the
        // lower body's jerk a few percent either way (1008 to 1058 m/s^3 for moves of 1 to 12 m),
        // hence the tolerances.
        [Test]
        public void InATurnedAndMovedTrackingSpaceTheBodyIsTheSame()
        {
            foreach (string mode in Modes)
            {
                JsonElement a = Run("as recorded").Mode(mode), b = Run("turned").Mode(mode);
                Assert.That(Num(b, "still_fraction"), Is.EqualTo(Num(a, "still_fraction")).Within(1e-3), mode);
                Assert.That(Num(b, "foot_contact_fraction_while_still"), Is.EqualTo(Num(a, "foot_contact_fraction_while_still")).Within(0.005), mode);
                Assert.That(Num(b, "foot_lifts_per_min_while_still"), Is.EqualTo(Num(a, "foot_lifts_per_min_while_still")).Within(0.3), mode);
                Assert.That(Num(b, "knee_bend_while_still_deg"), Is.EqualTo(Num(a, "knee_bend_while_still_deg")).Within(1.0), mode);
                Assert.That(Num(b, "lower_body_jitter_m_per_s3"), Is.EqualTo(Num(a, "lower_body_jitter_m_per_s3")).Within(0.12 * Num(a, "lower_body_jitter_m_per_s3")), mode);
                Assert.That(Num(b, "head_to_hmd_error_mean_m"), Is.EqualTo(Num(a, "head_to_hmd_error_mean_m")).Within(1e-4), mode);
            }
        }
    }
}
