using System;
using System.Collections.Generic;
using System.IO;
using System.Text.Json;
using GeoPose.Replay;
using NUnit.Framework;

namespace GeoPose.Integration.Tests
{
    /// <summary>
    /// The real-headset-like recordings of Tests/Data~/headset (`make headset-recordings`: one
    /// start-walk clip as players of 1.50 / 1.75 / 2.00 m eye height at 72 / 90 / 120 Hz with frame-time
    /// jitter, a floor calibrated 10 cm low, a zero first frame, the clock stepping back, a grip offset,
    /// both controllers lost for a second) replayed through the replay command with the component's
    /// defaults (calibration and smoothing on, IK and feet on, the rig scaled to the player), both
    /// modes. The thresholds are the product's promise, checked on the summary's keys: no NaN; the
    /// eye height calibrated within the first second and within 3 cm of the player's (from the truth
    /// file, which Python wrote); from then on, while standing, the lower foot on the floor (contact in
    /// at least 80 % of standing frames, mean sole height within 3 cm), hands within 1 cm of their
    /// controllers' wrist targets and eyes within 1 cm of the HMD on average; the BVH's frame time
    /// true to the recording's rate. Before the calibration (about 0.5 s) the rig has the training
    /// size: the all-frames keys, printed here, show what that costs.
    /// </summary>
    [TestFixture]
    public class HeadsetRecordingTests
    {
        public static readonly string[] Recordings =
        {
            "eye150-72hz", "eye175-90hz", "eye200-120hz", "floor-10cm-low", "zero-first-frame", "clock-step-back", "grip-offset", "controllers-lost-1s",
        };
        static readonly string[] Modes = { "streaming", "windowed" };

        static readonly Dictionary<string, ReplayCli.Outcome> Results = new Dictionary<string, ReplayCli.Outcome>();
        static string _root;

        static string Dir => Path.Combine(RepoPaths.TestData, "headset");

        // Tests/Data~/avatar-bounds.json, the bounds every test and the acceptance report share.
        static double Bound(string name, string kind = "max")
        {
            string path = Path.Combine(RepoPaths.TestData, "avatar-bounds.json");
            using (var doc = JsonDocument.Parse(File.ReadAllText(path)))
                return doc.RootElement.GetProperty("bounds").GetProperty(name).GetProperty(kind).GetDouble();
        }

        public static IEnumerable<TestCaseData> Cases()
        {
            foreach (string r in Recordings)
                foreach (string m in Modes)
                    yield return new TestCaseData(r, m).SetName("{m}(" + r + "," + m + ")");
        }

        [OneTimeSetUp]
        public void ReplayAll()
        {
            if (!Directory.Exists(Dir)) Assert.Fail(Dir + " is missing: `make headset-recordings` writes it");
            _root = ReplayCli.TempDir("headset");
            foreach (string r in Recordings)
            {
                string outDir = Path.Combine(_root, r);
                var o = ReplayCli.Run(outDir, "replay", Path.Combine(Dir, r + ".csv"), "--truth", Path.Combine(Dir, r + "-truth.json"), "--out", outDir,
                                      "--no-compare", "--no-pictures", "--no-warmup", "--quiet");
                Results[r] = o;
            }
        }

        [OneTimeTearDown]
        public void Cleanup() => ReplayCli.Cleanup(_root);

        static JsonElement Summary(string recording, string mode, out ReplayCli.Outcome o)
        {
            o = Results[recording];
            Assert.That(o.Summary, Is.Not.Null, "no summary.json for " + recording + "\n" + o);
            ReplayCli.AssertCleanMessage(o);
            return o.Mode(mode);
        }

        static double Num(JsonElement m, string key)
        {
            var v = m.GetProperty(key);
            Assert.That(v.ValueKind, Is.EqualTo(JsonValueKind.Number), key + " is " + v.ValueKind);
            return v.GetDouble();
        }

        static void Log(string recording, string mode, JsonElement m, string keys)
        {
            var parts = new List<string>();
            foreach (string k in keys.Split(',')) parts.Add(k + " = " + m.GetProperty(k));
            TestContext.WriteLine(recording + " " + mode + ": " + string.Join(", ", parts));
        }

        [TestCaseSource(nameof(Cases))]
        public void NoNaN_AndTheReplayRan(string recording, string mode)
        {
            var m = Summary(recording, mode, out var o);
            Assert.That(o.Code, Is.EqualTo(0), o.ToString());
            Assert.That(Num(m, "nan_frames"), Is.EqualTo(0));
            Log(recording, mode, m, "ms_per_frame_mean,held_frames,discontinuities,frames_with_lost_trackers");
        }

        [TestCaseSource(nameof(Cases))]
        public void CalibratedEyeHeight_IsThePlayers(string recording, string mode)
        {
            var m = Summary(recording, mode, out var o);
            double truth = o.Summary.RootElement.GetProperty("truth_eye_height_m").GetDouble();
            double got = Num(m, "calibrated_eye_height_m");
            TestContext.WriteLine(recording + " " + mode + ": calibrated " + got + " m, player " + truth + " m");
            Assert.That(m.GetProperty("eye_height_calibrated").GetBoolean(), Is.True, "the height was never calibrated");
            Assert.That(Num(m, "calibrated_at_s"), Is.LessThanOrEqualTo(1.0), "calibrated within the first second of standing");
            Assert.That(got, Is.EqualTo(truth).Within(Bound("calibrated_eye_height_error_m")));
        }

        [TestCaseSource(nameof(Cases))]
        public void WhileStanding_TheLowerFootIsOnTheFloor(string recording, string mode)
        {
            var m = Summary(recording, mode, out _);
            Log(recording, mode, m, "standing_frames,foot_contact_fraction_standing,lowest_foot_point_mean_standing_m,calibrated_at_s,standing_frames_after_calibration,foot_contact_fraction_standing_after_calibration,lowest_foot_point_mean_standing_after_calibration_m,foot_contact_fraction,lowest_foot_point_mean_m,floor_penetration_max_m,foot_skate_m_per_s");
            Assert.That(Num(m, "standing_frames_after_calibration"), Is.GreaterThanOrEqualTo(30), "the recordings start standing: too few standing frames found");
            Assert.That(Num(m, "foot_contact_fraction_standing_after_calibration"), Is.GreaterThanOrEqualTo(Bound("foot_contact_fraction_standing", "min")), "foot contact while standing");
            Assert.That(Math.Abs(Num(m, "lowest_foot_point_mean_standing_after_calibration_m")), Is.LessThanOrEqualTo(Bound("lowest_sole_mean_standing_m")), "mean lowest foot point while standing (m)");
            Assert.That(Num(m, "floor_penetration_max_m"), Is.LessThanOrEqualTo(Bound("floor_penetration_max_m")), "no sinking, any frame");
        }

        [TestCaseSource(nameof(Cases))]
        public void Hands_OnTheirControllers(string recording, string mode)
        {
            var m = Summary(recording, mode, out _);
            Log(recording, mode, m, "hand_to_controller_error_mean_after_calibration_m,hand_to_controller_error_mean_m,hand_to_controller_error_max_m");
            Assert.That(Num(m, "hand_to_controller_error_mean_after_calibration_m"), Is.LessThanOrEqualTo(Bound("hands_to_controllers_mean_m")));
        }

        [TestCaseSource(nameof(Cases))]
        public void Eyes_OnTheHmd(string recording, string mode)
        {
            var m = Summary(recording, mode, out _);
            Log(recording, mode, m, "head_to_hmd_error_mean_after_calibration_m,head_to_hmd_error_mean_m,head_to_hmd_error_max_m,pelvis_below_head_fraction");
            Assert.That(Num(m, "head_to_hmd_error_mean_after_calibration_m"), Is.LessThanOrEqualTo(Bound("eyes_to_hmd_mean_m")));
            Assert.That(Num(m, "pelvis_below_head_fraction"), Is.EqualTo(1.0));
        }

        [TestCaseSource(nameof(Cases))]
        public void Bvh_FrameTimeIsTheRecordingsRate(string recording, string mode)
        {
            var m = Summary(recording, mode, out var o);
            double rate = o.Summary.RootElement.GetProperty("input_rate_hz").GetDouble();
            double duration = o.Summary.RootElement.GetProperty("duration_s").GetDouble();
            var bvh = BvhFile.Parse(m.GetProperty("bvh").GetString());
            double nominal = Math.Round(rate / 6.0) * 6.0;   // 72, 90, 120: the rates the recordings were made at
            Assert.That(Math.Abs(rate - nominal), Is.LessThan(1.0), "the recording's measured rate");
            TestContext.WriteLine(recording + ": input " + rate.ToString("F2") + " Hz, BVH frame time " + bvh.FrameTime + " s, " + bvh.Motion.Count + " frames for " + duration + " s");
            Assert.That(1.0 / bvh.FrameTime, Is.EqualTo(nominal).Within(1e-3), "BVH rate: the headset's");
            // one sample per frame of the replay clock, which advances about a frame per row (a row whose
            // stamp does not advance adds nothing): the BVH plays the session in real time
            long rows = o.Summary.RootElement.GetProperty("frames").GetInt64();
            Assert.That(bvh.Motion.Count, Is.InRange(rows - 8, rows + 2));
        }
    }
}
