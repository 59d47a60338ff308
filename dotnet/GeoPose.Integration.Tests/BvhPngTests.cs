using System;
using System.IO;
using System.IO.Compression;
using GeoPose.Core;
using GeoPose.Replay;
using NUnit.Framework;

namespace GeoPose.Integration.Tests
{
    /// <summary>The demo's outputs: a BVH that an independent reader + FK turns back into the same positions, and a valid PNG.</summary>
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

        [Test]
        public void Crc32_KnownVector() => Assert.That(PngEncoder.Crc32(System.Text.Encoding.ASCII.GetBytes("123456789")) ^ 0xFFFFFFFFu, Is.EqualTo(0xCBF43926u));

        [Test]
        public void Png_DecodesBackToThePixels()
        {
            var c = new Canvas(7, 5, (1, 2, 3));
            c.Set(3, 2, (200, 100, 50));
            byte[] png = PngEncoder.Encode(c.Width, c.Height, c.Rgb);
            Assert.That(png[1] == 'P' && png[2] == 'N' && png[3] == 'G');
            // IHDR at 8; IDAT follows (length at 33)
            int len = (png[33] << 24) | (png[34] << 16) | (png[35] << 8) | png[36];
            Assert.That(System.Text.Encoding.ASCII.GetString(png, 37, 4), Is.EqualTo("IDAT"));
            using var z = new ZLibStream(new MemoryStream(png, 41, len), CompressionMode.Decompress);
            var raw = new MemoryStream(); z.CopyTo(raw);
            byte[] rows = raw.ToArray();
            Assert.That(rows.Length, Is.EqualTo(5 * (7 * 3 + 1)));
            int o = 2 * (7 * 3 + 1) + 1 + 3 * 3;
            Assert.That(new[] { rows[o], rows[o + 1], rows[o + 2] }, Is.EqualTo(new byte[] { 200, 100, 50 }));
            Assert.That(new[] { rows[1], rows[2], rows[3] }, Is.EqualTo(new byte[] { 1, 2, 3 }));
        }
    }
}
