using System;
using System.IO;
using GeoPose.Core;
using GeoPose.Replay;
using NUnit.Framework;

namespace GeoPose.Integration.Tests
{
    /// <summary>The replay's outputs: BVH files that an independent reader + FK turns back into the same positions (at the input's rate), and the PNGs.</summary>
    public class BvhPngTests
    {
        [TestCase(PoseModelKind.Streaming)]
        [TestCase(PoseModelKind.Windowed)]
        public void Bvh_ReparsedFk_ReproducesPipelinePositions_Within1mm(PoseModelKind kind)
        {
            var skeleton = Skeleton.Canonical();
            var frames = SyntheticMotion.Stream(240, 60);
            var r = ReplayRunner.Run(kind, skeleton, frames);
            string path = Path.Combine(Path.GetTempPath(), "geopose-bvh-" + Guid.NewGuid().ToString("N") + ".bvh");
            try
            {
                BvhWriter.Write(path, skeleton, r.Positions, r.Rotations);
                var bvh = BvhFile.Parse(path);
                Assert.That(bvh.Motion.Count, Is.EqualTo(r.Frames));
                Assert.That(bvh.FrameTime, Is.EqualTo(1.0 / 60).Within(1e-6));
                // map canonical points to BVH nodes: joints by name, end points as their parent's End Site
                var node = new int[skeleton.PointCount];
                for (int j = 0; j < skeleton.PointCount; j++)
                {
                    node[j] = j < skeleton.RotationJointCount ? bvh.IndexOf(skeleton.Name(j)) : bvh.IndexOf(skeleton.Name(skeleton.Parent(j)) + "/End");
                    Assert.That(node[j], Is.GreaterThanOrEqualTo(0), skeleton.Name(j) + " missing in the BVH");
                }
                double worst = 0;
                for (int t = 0; t < r.Frames; t++)
                {
                    double[][] p = bvh.PositionsAt(t);
                    for (int j = 0; j < skeleton.PointCount; j++)
                    {
                        Vec3 u = r.Positions[t][j];
                        double[] b = p[node[j]];
                        // BVH is right-handed: z back to Unity's by negating it
                        double d = Math.Sqrt(Sq(b[0] - u.X) + Sq(b[1] - u.Y) + Sq(-b[2] - u.Z));
                        worst = Math.Max(worst, d);
                    }
                }
                TestContext.WriteLine(kind + ": max |FK(parsed BVH) - pipeline| = " + (worst * 1000).ToString("F4") + " mm over " + r.Frames + " frames");
                Assert.That(worst, Is.LessThan(1e-3));
            }
            finally { File.Delete(path); }
        }

        [Test]
        public void EulerZxy_RoundTrips_IncludingNearGimbal()
        {
            var rng = new Random(3);
            for (int i = 0; i < 2000; i++)
            {
                var q = new Quat((float)rng.NextDouble() - 0.5f, (float)rng.NextDouble() - 0.5f, (float)rng.NextDouble() - 0.5f, (float)rng.NextDouble() - 0.5f).Normalized;
                if (i < 20) q = Quat.AngleAxis(90f - 0.01f * i, Vec3.UnitX) * Quat.AngleAxis(30f, Vec3.UnitY);
                Mat3 m = q.ToMat3();
                Vec3 e = BvhWriter.EulerZxyDeg(m);
                Mat3 back = (Quat.AngleAxis(e.Z, Vec3.UnitZ) * Quat.AngleAxis(e.X, Vec3.UnitX) * Quat.AngleAxis(e.Y, Vec3.UnitY)).ToMat3();
                Assert.That(Mat3.MaxAbsDiff(m, back), Is.LessThan(2e-3), "case " + i);
            }
        }

        static double Sq(double x) => x * x;

        [TestCase(PoseModelKind.Streaming, 120.0)]
        [TestCase(PoseModelKind.Windowed, 72.0)]
        public void RigBvh_ReparsedFk_ReproducesTheDriversRig_Within1mm_AtTheInputRate(PoseModelKind kind, double rate)
        {
            // the avatar as the driver solves it (IK, feet, calibration), written at the input's rate
            var rig = RigDescription.Canonical();
            var frames = SyntheticMotion.Stream(180, rate);
            string path = Path.Combine(Path.GetTempPath(), "geopose-rigbvh-" + Guid.NewGuid().ToString("N") + ".bvh");
            var poses = new System.Collections.Generic.List<Vec3[]>();
            var scales = new System.Collections.Generic.List<float>();
            try
            {
                using (var model = ReplayRunner.Open(Backends.Managed, kind))
                using (var driver = new AvatarDriver(model, rig, new AvatarDriverSettings { ApplyDeviceOffsets = false }))
                using (var w = new RigBvhWriter(path, rig, rate))
                {
                    var clock = new ReplayClock(0.5, 1.0 / 72);
                    foreach (var f in frames)
                    {
                        RigPose p = driver.Step(in f);
                        clock.Advance(f.Time);
                        long before = w.Frames;
                        w.Sample(clock.Now, p);
                        for (long k = before; k < w.Frames; k++) { poses.Add((Vec3[])p.Positions.Clone()); scales.Add(p.Scale); }
                    }
                    Assert.That(w.Finish(), Is.EqualTo(frames.Length));
                }
                var bvh = BvhFile.Parse(path);
                Assert.That(bvh.FrameTime, Is.EqualTo(1.0 / rate).Within(1e-8), "Frame Time is the input's");
                Assert.That(bvh.Motion.Count, Is.EqualTo(frames.Length));
                var node = new int[rig.BoneCount];
                for (int b = 0; b < rig.BoneCount; b++) { node[b] = bvh.IndexOf(rig.Name(b)); Assert.That(node[b], Is.GreaterThanOrEqualTo(0), rig.Name(b)); }
                // BVH bone lengths are constant (the rig at its final scale): frames before the
                // calibration settled the scale have other lengths and are not compared
                double worst = 0;
                int compared = 0;
                for (int t = 0; t < bvh.Motion.Count; t++)
                {
                    if (Math.Abs(scales[t] - scales[scales.Count - 1]) > 1e-6f) continue;
                    compared++;
                    double[][] p = bvh.PositionsAt(t);
                    for (int b = 0; b < rig.BoneCount; b++)
                    {
                        Vec3 u = poses[t][b];
                        double[] q = p[node[b]];
                        worst = Math.Max(worst, Math.Sqrt(Sq(q[0] - u.X) + Sq(q[1] - u.Y) + Sq(-q[2] - u.Z)));
                    }
                }
                TestContext.WriteLine(kind + " at " + rate + " Hz: max |FK(parsed BVH) - driver's rig| = " + (worst * 1000).ToString("F4") + " mm over " + compared + " of " + bvh.Motion.Count + " frames (the rest before the scale settled)");
                Assert.That(compared, Is.GreaterThan(bvh.Motion.Count / 2));
                Assert.That(worst, Is.LessThan(1e-3));
            }
            finally { File.Delete(path); }
        }

        [Test]
        public void Pictures_AreWrittenAsPng()
        {
            var rig = RigDescription.Canonical();
            var plots = new ReplayPlots(10, 3);
            var pose = new RigPose(rig);
            for (int i = 0; i < 10; i++) plots.Add(i / 60.0, pose, rig.Hips, 0f, 1.6, 0.0, 0.001, double.NaN, 0.002, null);
            string dir = Path.Combine(Path.GetTempPath(), "geopose-png-" + Guid.NewGuid().ToString("N"));
            Directory.CreateDirectory(dir);
            try
            {
                plots.SaveTimeline(Path.Combine(dir, "t.png"), "test");
                plots.SaveStrip(Path.Combine(dir, "s.png"), "test", rig, null);
                foreach (string f in new[] { "t.png", "s.png" })
                {
                    byte[] b = File.ReadAllBytes(Path.Combine(dir, f));
                    Assert.That(b.Length, Is.GreaterThan(1000));
                    Assert.That(new[] { b[0], b[1], b[2], b[3] }, Is.EqualTo(new byte[] { 0x89, (byte)'P', (byte)'N', (byte)'G' }), f);
                }
            }
            finally { Directory.Delete(dir, true); }
        }
    }
}
