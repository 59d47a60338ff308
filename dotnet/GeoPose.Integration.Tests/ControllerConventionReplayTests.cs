using System;
using System.Collections.Generic;
using System.IO;
using GeoPose.Core;
using GeoPose.Replay;
using NUnit.Framework;

namespace GeoPose.Integration.Tests
{
    /// <summary>
    /// The replay's controller conventions (Documentation~/controllers.md): `--controllers`, a
    /// recording's `# controllers:` line, and the auto estimate on the real headset recording in
    /// ../shared/recordings.
    /// </summary>
    [TestFixture]
    public class ControllerConventionReplayTests
    {
        string _dir;
        [SetUp] public void Make() => _dir = ReplayCli.TempDir("controllers");
        [TearDown] public void Clean() => ReplayCli.Cleanup(_dir);

        static readonly string[] Quick = { "--mode", "streaming", "--no-compare", "--no-pictures", "--no-warmup", "--quiet" };

        static string[] Args(string csv, string outDir, params string[] more)
        {
            var a = new List<string> { "replay", csv, "--out", outDir };
            a.AddRange(Quick);
            a.AddRange(more);
            return a.ToArray();
        }

        [Test]
        public void AnUnknownConvention_IsRefusedNamingTheChoices()
        {
            var r = ReplayCli.Run(null, "replay", RepoPaths.ReplayCsv, "--out", Path.Combine(_dir, "out"), "--controllers", "oculus");
            ReplayCli.AssertCleanMessage(r);
            Assert.That(r.Code, Is.EqualTo(ReplayException.InputError), r.ToString());
            StringAssert.Contains("unknown controller convention 'oculus'", r.Err);
            StringAssert.Contains("openxr-grip", r.Err);
        }

        [Test]
        public void Auto_WithoutThePrior_IsRefusedNamingTheFile()
        {
            string models = Path.Combine(_dir, "models");
            Directory.CreateDirectory(models);
            File.Copy(RepoPaths.Weights, Path.Combine(models, RepoPaths.WeightsFileName));
            var r = ReplayCli.Run(null, Args(RepoPaths.ReplayCsv, Path.Combine(_dir, "out"), "--controllers", "auto", "--models", models));
            ReplayCli.AssertCleanMessage(r);
            Assert.That(r.Code, Is.EqualTo(ReplayException.InputError), r.ToString());
            StringAssert.Contains(ControllerPrior.FileName, r.Err);
        }

        [Test, Timeout(300000)]
        public void AGripRecording_ThatSaysSo_ReplaysAsItsTrackerOriginal()
        {
            // the bundled recording's controllers rewritten as OpenXR grip poses (R_device = R_tracker * O^-1)
            // and declared so: the replay must undo the offsets and give the original's avatar
            var (frames, _) = ReplayParityTests.LoadReplay();
            Quat left = ControllerConventions.LeftOffset(ControllerConvention.OpenXrGrip).Conjugate;
            Quat right = ControllerConventions.RightOffset(ControllerConvention.OpenXrGrip).Conjugate;
            string grip = Path.Combine(_dir, "grip.csv");
            using (var w = TrackerCsvWriter.Create(grip))
            {
                w.WriteControllers(ControllerConvention.OpenXrGrip);
                foreach (TrackerFrame f in frames)
                {
                    TrackerFrame g = f;
                    g.Left.Rotation = f.Left.Rotation * left;
                    g.Right.Rotation = f.Right.Rotation * right;
                    w.WriteFrame(g);
                }
            }
            var original = ReplayCli.Run(Path.Combine(_dir, "a"), Args(RepoPaths.ReplayCsv, Path.Combine(_dir, "a")));
            var declared = ReplayCli.Run(Path.Combine(_dir, "b"), Args(grip, Path.Combine(_dir, "b")));
            var undeclared = ReplayCli.Run(Path.Combine(_dir, "c"), Args(grip, Path.Combine(_dir, "c"), "--controllers", "tracker"));
            foreach (var r in new[] { original, declared, undeclared }) Assert.That(r.Code, Is.EqualTo(0), r.ToString());
            Assert.That(declared.Summary.RootElement.GetProperty("controllers").GetString(), Is.EqualTo("openxr-grip"));
            StringAssert.Contains("replaces it", undeclared.Err);
            foreach (string key in new[] { "head_to_hmd_error_mean_m", "hand_to_controller_error_mean_m", "foot_contact_fraction", "pelvis_height_mean_m" })
            {
                double a = original.Mode("streaming").GetProperty(key).GetDouble(), b = declared.Mode("streaming").GetProperty(key).GetDouble();
                Assert.That(b, Is.EqualTo(a).Within(2e-4), key);
            }
            // read as tracker poses, the grip rotations give another body: the declaration matters
            double pa = original.Mode("streaming").GetProperty("pelvis_height_mean_m").GetDouble();
            double pc = undeclared.Mode("streaming").GetProperty("pelvis_height_mean_m").GetDouble();
            double ha = original.Mode("streaming").GetProperty("head_to_hmd_error_mean_m").GetDouble();
            double hc = undeclared.Mode("streaming").GetProperty("head_to_hmd_error_mean_m").GetDouble();
            Assert.That(Math.Abs(pc - pa) + Math.Abs(hc - ha), Is.GreaterThan(2e-3), "the grip rotations read as trackers should change the avatar");
        }

        static string RealRecording()
        {
            string path = Path.GetFullPath(Path.Combine(RepoPaths.Root, "..", "shared", "recordings", "beatsaber-quest2.csv.gz"));
            if (!File.Exists(path))
            {
                string why = "../shared/recordings/beatsaber-quest2.csv.gz not found";
                if (string.Equals(Environment.GetEnvironmentVariable("CI")?.Trim(), "true", StringComparison.OrdinalIgnoreCase))
                    Assert.Fail(why + " (CI=true: this file is required)");
                Assert.Ignore(why);
            }
            return path;
        }

        // The estimate after the first half of the recording against the final one (the summary's
        // drift). Both hands are measured, both must settle: a bound of 8 deg holds what
        // `--controllers auto` measures on this recording (controllers.md) with a margin, and an
        // estimate that kept moving with the player's moves would exceed it.
        [Test, Timeout(300000)]
        public void Auto_OnTheRealRecording_SettlesAndDoesNotDrift()
        {
            string csv = RealRecording();
            string outDir = Path.Combine(_dir, "real");
            var r = ReplayCli.Run(outDir, Args(csv, outDir, "--controllers", "auto"));
            Assert.That(r.Code, Is.EqualTo(0).Or.EqualTo(ReplayCommand.UnusableInput), r.ToString());
            var s = r.Mode("streaming");
            foreach (string hand in new[] { "left", "right" })
            {
                Assert.That(s.GetProperty("controller_offset_estimated").GetProperty(hand).GetBoolean(), Is.True, hand);
                double drift = s.GetProperty("controller_offset_drift_deg").GetProperty(hand).GetDouble();
                TestContext.WriteLine(hand + ": estimate " + s.GetProperty("controller_offset_estimate_deg").GetProperty(hand) + " deg (Euler), drift " + drift + " deg");
                Assert.That(drift, Is.LessThan(8.0), hand);
            }
            Assert.That(s.GetProperty("nan_frames").GetInt64(), Is.EqualTo(0));
        }
    }
}
