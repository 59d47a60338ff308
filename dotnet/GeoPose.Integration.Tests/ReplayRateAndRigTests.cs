using System;
using System.Collections.Generic;
using System.IO;
using GeoPose.Core;
using GeoPose.Replay;
using NUnit.Framework;

namespace GeoPose.Integration.Tests
{
    /// <summary>
    /// The replay at rates other than 60 Hz and on a rig the user passes: the bundled 60 Hz recording
    /// rewritten at 120 Hz (a midpoint row between every two) still reproduces Python's accuracy,
    /// because the ground truth is compared at the pose's time, not by row index; and `--rig` takes a
    /// BVH's hierarchy and rest pose.
    /// </summary>
    [TestFixture]
    public class ReplayRateAndRigTests
    {
        string _dir;
        [SetUp] public void Make() => _dir = ReplayCli.TempDir("rate");
        [TearDown] public void Clean() => ReplayCli.Cleanup(_dir);

        [Test, Timeout(300000)]
        public void At120Hz_TruthAlignedByTime_ReproducesPython()
        {
            var (frames, truth) = ReplayParityTests.LoadReplay();
            if (!truth.TryExpected(PoseModelKind.Streaming, out var expected)) Assert.Ignore("the truth file has no expected metrics");
            string csv = Path.Combine(_dir, "replay-120hz.csv");
            using (var w = TrackerCsvWriter.Create(csv))
            {
                w.WriteHeader();
                for (int i = 0; i < frames.Count; i++)
                {
                    w.WriteFrame(frames[i]);
                    if (i + 1 < frames.Count) w.WriteFrame(Midpoint(frames[i], frames[i + 1]));
                }
            }
            string outDir = Path.Combine(_dir, "out");
            var r = ReplayCli.Run(outDir, "replay", csv, "--truth", RepoPaths.ReplayTruth, "--out", outDir, "--mode", "streaming",
                                  "--no-calibration", "--no-smoothing", "--no-compare", "--no-pictures", "--no-warmup", "--quiet");
            ReplayCli.AssertCleanMessage(r);
            Assert.That(r.Code, Is.EqualTo(0), r.ToString());
            var s = r.Mode("streaming");
            double mpjpe = s.GetProperty("mpjpe_cm").GetDouble();
            TestContext.WriteLine("120 Hz replay: MPJPE " + mpjpe + " cm vs Python " + expected.MpjpeCm + " cm at 60 Hz; BVH " + s.GetProperty("bvh_rate_hz") + " Hz, " + s.GetProperty("bvh_frames") + " frames");
            Assert.That(mpjpe, Is.EqualTo(expected.MpjpeCm).Within(0.1), "by index it would compare frame 2i with truth i");
            Assert.That(s.GetProperty("bvh_rate_hz").GetDouble(), Is.EqualTo(120.0));
            Assert.That(BvhFile.Parse(s.GetProperty("bvh").GetString()).FrameTime, Is.EqualTo(1.0 / 120).Within(1e-8));
            Assert.That(s.GetProperty("truth_frames_compared").GetInt64(), Is.EqualTo(2 * frames.Count - 1));
        }

        static int FindBone(RigDescription r, string name)
        {
            for (int b = 0; b < r.BoneCount; b++) if (r.Name(b) == name) return b;
            return -1;
        }

        static TrackerFrame Midpoint(TrackerFrame a, TrackerFrame b)
        {
            var m = a;
            m.Time = 0.5 * (a.Time + b.Time);
            for (int s = 0; s < 3; s++)
            {
                TrackerSample x = a[s], y = b[s];
                m[s] = new TrackerSample((x.Position + y.Position) * 0.5f, Quat.Slerp(x.Rotation, y.Rotation, 0.5f), x.Tracked && y.Tracked);
            }
            return m;
        }

        [Test, Timeout(300000)]
        public void RigFromBvh_HierarchyAndRestPose()
        {
            // a rig BVH: the canonical rig written by the replay's own writer (no motion), read back
            var c = RigDescription.Canonical();
            var names = new string[c.BoneCount]; var parents = new int[c.BoneCount]; var pos = new Vec3[c.BoneCount]; var rot = new Quat[c.BoneCount];
            var slots = new int[RigDescription.SlotCount];
            for (int s = 0; s < slots.Length; s++) slots[s] = c.BoneOf(s);
            for (int b = 0; b < c.BoneCount; b++) { names[b] = c.Name(b); parents[b] = c.Parent(b); rot[b] = Quat.Identity; pos[b] = c.RestPosition(b); }
            var tall = new RigDescription(names, parents, pos, rot, slots);
            string rigPath = Path.Combine(_dir, "rig.bvh");
            using (var w = new RigBvhWriter(rigPath, tall, 60)) w.Finish();
            var loaded = BvhRig.Load(rigPath, 1.0, out string note);
            Assert.That(loaded.BoneCount, Is.EqualTo(tall.BoneCount));
            int L(int b) => b < 0 ? -1 : FindBone(loaded, tall.Name(b));   // BVH lists bones depth first
            for (int b = 0; b < tall.BoneCount; b++)
            {
                int lb = L(b);
                Assert.That(lb, Is.GreaterThanOrEqualTo(0), tall.Name(b));
                Assert.That(loaded.Parent(lb), Is.EqualTo(L(tall.Parent(b))), tall.Name(b) + "'s parent");
                Assert.That(Vec3.Distance(loaded.RestPosition(lb) - loaded.RestPosition(L(0)), tall.RestPosition(b) - tall.RestPosition(0)), Is.LessThan(1e-4), tall.Name(b));
            }
            for (int s = 0; s < RigDescription.SlotCount; s++) Assert.That(loaded.BoneOf(s), Is.EqualTo(L(tall.BoneOf(s))), RigDescription.SlotName(s));

            string csv = Path.Combine(_dir, "synthetic.csv");
            using (var w = TrackerCsvWriter.Create(csv)) { w.WriteHeader(); foreach (var f in SyntheticMotion.Stream(180, 90)) w.WriteFrame(in f); }
            string outDir = Path.Combine(_dir, "out");
            var r = ReplayCli.Run(outDir, "replay", csv, "--rig", rigPath, "--out", outDir, "--mode", "streaming", "--no-compare", "--no-warmup", "--quiet");
            ReplayCli.AssertCleanMessage(r);
            Assert.That(r.Code, Is.EqualTo(0), r.ToString());
            Assert.That(r.Summary.RootElement.GetProperty("rig").GetString(), Does.StartWith(rigPath));
            var bvh = BvhFile.Parse(r.Mode("streaming").GetProperty("bvh").GetString());
            Assert.That(bvh.IndexOf("left_wrist"), Is.GreaterThanOrEqualTo(0));
            Assert.That(bvh.FrameTime, Is.EqualTo(1.0 / 90).Within(1e-8));

            // a BVH that is not a rig: named error
            File.WriteAllText(Path.Combine(_dir, "bad.bvh"), "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n}\nMOTION\nFrames: 0\nFrame Time: 0.1\n");
            var bad = ReplayCli.Run(outDir, "replay", csv, "--rig", Path.Combine(_dir, "bad.bvh"), "--out", outDir, "--quiet");
            ReplayCli.AssertCleanMessage(bad);
            Assert.That(bad.Code, Is.EqualTo(2));
            Assert.That(bad.Err, Does.Contain("rig (--rig)"));
        }
    }
}
