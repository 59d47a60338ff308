using System;
using System.Diagnostics;
using System.IO;
using System.Text.Json;
using GeoPose.Core;
using GeoPose.Replay;
using NUnit.Framework;

namespace GeoPose.Integration.Tests
{
    /// <summary>
    /// The real headset recording in ../shared/recordings (Quest 2 + Touch, Beat Saber, 90 Hz; no
    /// ground truth) replayed with the component's defaults, both modes, against the product's
    /// targets for a player who stands: feet still, on the floor and not lifting, a lower body no
    /// more jittery than three times the HMD, eyes on the HMD without flicker, hands on their
    /// controllers, no NaN. Targets the driver does not reach yet are bounded at what it reaches and
    /// named so. The keys are also checked against the outside tool ../shared/tools/bvh_stability.py
    /// run on the replay's BVH. Fails under CI=true when the recording is missing.
    /// </summary>
    [TestFixture]
    public class RealRecordingTests
    {
        const string Name = "beatsaber-quest2.csv.gz";
        static readonly string[] Modes = { "streaming", "windowed" };
        static ReplayCli.Outcome _run;
        static string _dir;

        internal static string Recording => Path.GetFullPath(Path.Combine(RepoPaths.Root, "..", "shared", "recordings", Name));

        /// <summary>The recording's path; a missing one fails under CI=true and skips the fixture elsewhere.</summary>
        internal static string RequireRecording()
        {
            if (!File.Exists(Recording))
            {
                string why = Recording + " is missing (the project's real recordings live in ../shared/recordings)";
                if (string.Equals(Environment.GetEnvironmentVariable("CI")?.Trim(), "true", StringComparison.OrdinalIgnoreCase)) Assert.Fail(why);
                Assert.Ignore(why);
            }
            return Recording;
        }

        [OneTimeSetUp]
        public void Replay()
        {
            RequireRecording();
            _dir = ReplayCli.TempDir("real");
            _run = ReplayCli.Run(_dir, "replay", Recording, "--out", _dir, "--no-compare", "--no-pictures", "--no-warmup", "--quiet");
        }

        [OneTimeTearDown]
        public void Cleanup() => ReplayCli.Cleanup(_dir);

        static JsonElement Mode(string mode)
        {
            Assert.That(_run.Summary, Is.Not.Null, "no summary.json\n" + _run);
            ReplayCli.AssertCleanMessage(_run);
            JsonElement m = _run.Mode(mode);
            TestContext.WriteLine(mode + ": " + m.GetRawText().Replace("\n", " "));
            return m;
        }

        static double Num(JsonElement m, string key)
        {
            JsonElement v = m.GetProperty(key);
            Assert.That(v.ValueKind, Is.EqualTo(JsonValueKind.Number), key + " is " + v.ValueKind);
            return v.GetDouble();
        }

        [TestCaseSource(nameof(Modes))]
        public void WhileStillTheFeetStayOnTheFloor(string mode)
        {
            JsonElement m = Mode(mode);
            Assert.That(Num(m, "still_fraction"), Is.GreaterThan(0.5), "the player stands most of the time");
            Assert.That(Num(m, "foot_speed_while_still_m_per_s"), Is.LessThanOrEqualTo(0.05));
            Assert.That(Num(m, "lower_body_jitter_m_per_s3"), Is.LessThanOrEqualTo(3 * Num(m, "hmd_jitter_m_per_s3")));
        }

        [TestCaseSource(nameof(Modes))]
        public void WhileStillTheSolesAreInContact(string mode) =>
            Assert.That(Num(Mode(mode), "foot_contact_fraction_while_still"), Is.GreaterThanOrEqualTo(0.95));

        // The target: at most 1 lift a minute (windowed made 1.05 before a turn was counted from
        // the heading the body had when the foot landed)
        [TestCaseSource(nameof(Modes))]
        public void WhileStillTheFeetRarelyLift(string mode) =>
            Assert.That(Num(Mode(mode), "foot_lifts_per_min_while_still"), Is.LessThanOrEqualTo(1.0));

        [TestCaseSource(nameof(Modes))]
        public void TheEyesAndHandsStayOnTheirTrackers(string mode)
        {
            JsonElement m = Mode(mode);
            Assert.That(m.GetProperty("nan_frames").GetInt64(), Is.EqualTo(0));
            Assert.That(Num(m, "head_to_hmd_error_mean_m"), Is.LessThanOrEqualTo(0.01));
            Assert.That(Num(m, "head_to_hmd_error_flicker_m"), Is.LessThanOrEqualTo(0.001));
            Assert.That(Num(m, "hand_to_controller_error_mean_m"), Is.LessThanOrEqualTo(0.01));
        }

        // No target: the legs show the network's standing posture on a rig as tall as the player
        // (36 / 37 deg); bounded at what the driver shows so that a change that bends them further
        // is seen (a rig sized by its rest pose stood them at about 10-20 deg, its eyes below the HMD)
        [TestCaseSource(nameof(Modes))]
        public void WhileStillTheKneesBendNoFurther(string mode) =>
            Assert.That(Num(Mode(mode), "knee_bend_while_still_deg"), Is.LessThanOrEqualTo(40));

        // The outside tool on the replay's BVH and the recording: as it is for the still fraction and
        // the HMD's jitter (from the recording alone); its rot('Y', a) turns by -a, so the lower
        // body's numbers come from a copy with that one sign fixed (in a temporary folder).
        [Test]
        public void TheStillnessKeysAgreeWithTheOutsideTool()
        {
            string tool = Path.GetFullPath(Path.Combine(RepoPaths.Root, "..", "shared", "tools", "bvh_stability.py"));
            if (!File.Exists(tool)) Assert.Fail(tool + " is missing");
            JsonElement m = Mode("streaming");
            string bvh = m.GetProperty("bvh").GetString();
            string source = File.ReadAllText(tool);
            const string wrong = "R[:, j, k] = -s; R[:, k, j] = s";
            Assert.That(source, Does.Contain(wrong), "the tool's rot() changed: check whether its Y sign is fixed and drop the patched copy");
            string fixedTool = Path.Combine(_dir, "bvh_stability_fixed_y.py");
            File.WriteAllText(fixedTool, source.Replace(wrong, wrong + "\n    if axis == 'Y': R[:, j, k], R[:, k, j] = s, -s"));
            JsonElement asIs = RunTool(tool, bvh), fixedY = RunTool(fixedTool, bvh);
            TestContext.WriteLine("tool as it is: " + asIs.GetRawText() + "\ntool with rot('Y') fixed: " + fixedY.GetRawText());
            Assert.That(Num(m, "still_fraction"), Is.EqualTo(asIs.GetProperty("still_fraction").GetDouble()).Within(0.02));
            Assert.That(Num(m, "hmd_jitter_m_per_s3"), Is.EqualTo(asIs.GetProperty("hmd_jitter").GetDouble()).Within(0.35 * asIs.GetProperty("hmd_jitter").GetDouble()));
            double feet = fixedY.GetProperty("foot_speed_still_mean_m_per_s").GetDouble();
            Assert.That(Num(m, "foot_speed_while_still_m_per_s"), Is.EqualTo(feet).Within(0.01 + 0.2 * feet));
            double lower = fixedY.GetProperty("lower_body_jitter").GetDouble();
            Assert.That(Num(m, "lower_body_jitter_m_per_s3"), Is.EqualTo(lower).Within(0.35 * lower));
        }

        static JsonElement RunTool(string tool, string bvh)
        {
            var psi = new ProcessStartInfo("/usr/bin/python3") { RedirectStandardOutput = true, RedirectStandardError = true, UseShellExecute = false };
            psi.ArgumentList.Add(tool); psi.ArgumentList.Add(bvh); psi.ArgumentList.Add(Recording);
            using var p = Process.Start(psi);
            string stdout = p.StandardOutput.ReadToEnd(), stderr = p.StandardError.ReadToEnd();
            p.WaitForExit();
            Assert.That(p.ExitCode, Is.EqualTo(0), tool + " failed:\n" + stderr);
            return JsonDocument.Parse(stdout).RootElement.Clone();
        }
    }

    /// <summary>The per-frame measures for real recordings on hand-built motions whose answers are arithmetic.</summary>
    [TestFixture]
    public class FrameMeasuresTests
    {
        [Test]
        public void TheJerkOfACubicIsSix()
        {
            var j = new JerkMeter(1);
            var pts = new Vec3[1];
            double t = 0;
            for (int i = 0; i < 50; i++)
            {
                t += 0.01 + 0.004 * (i % 3);   // uneven steps
                pts[0] = new Vec3((float)(t * t * t), 0f, 0f);
                j.Add(t, pts);
            }
            Assert.That(j.Mean.Value, Is.EqualTo(6.0).Within(0.05));
        }

        [Test]
        public void StillnessFootSpeedLiftsContactAndFlicker()
        {
            RigDescription rig = RigDescription.Canonical();
            var m = new FrameMeasures(rig, 1.0 / 90);
            var o = new RigPose(rig);
            int lAnkle = rig.BoneOf(16);
            // 2 s: the HMD still for the first second, then moving at 1 m/s; the left ankle slides at
            // 0.1 m/s in the first second; the left sole rises 8 cm once (frames 40-50) while still;
            // the eye error alternates 1 and 2 mm
            for (int i = 0; i < 180; i++)
            {
                double time = i / 90.0;
                Vec3 hmd = new Vec3(i < 90 ? 0f : (float)(time - 1.0), 1.7f, 0f);
                o.Positions[lAnkle] = new Vec3(i < 90 ? (float)(0.1 * time) : 0.1f, 0.08f, 0f);
                float lSole = i >= 40 && i < 50 ? 0.08f : 0f;
                m.Add(o, hmd, i % 2 == 0 ? 0.001 : 0.002, lSole, 0.0, time, true);
            }
            // still: frames 1-89 (frame 0 has no speed yet), and frames 90-94 of the walk, until its
            // path over the last quarter second passes 0.2 m/s x 0.25 s = 5 cm (1.1 cm a frame)
            Assert.That(m.StillFraction.Value, Is.EqualTo(94.0 / 180).Within(1e-9));
            Assert.That(m.FootSpeedWhileStill.Value, Is.EqualTo(0.1 * 89 / (2 * 94)).Within(0.002), "0.1 m/s for 89 frames, the right foot still: the two feet's mean");
            Assert.That(m.FootContactFractionWhileStill.Value, Is.EqualTo(1.0), "the lower sole (the right) stays down");
            Assert.That(m.FootLiftsPerMinuteWhileStill.Value, Is.EqualTo(1 / (94 / 90.0 / 60)).Within(0.5), "one lift in 94 still frames");
            Assert.That(m.HeadErrorFlicker.Value, Is.EqualTo(0.001).Within(1e-9));
        }
    }
}
