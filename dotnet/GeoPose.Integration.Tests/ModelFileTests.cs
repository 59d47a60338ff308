using System;
using System.Collections.Generic;
using System.IO;
using GeoPose.Core;
using GeoPose.OnnxRuntime;
using GeoPose.Replay;
using NUnit.Framework;

namespace GeoPose.Integration.Tests
{
    /// <summary>The shipped model files: metadata that matches conventions.md, and clear errors for bad files.</summary>
    public class ModelFileTests
    {
        [TestCase(PoseModelKind.Windowed, "windowed")]
        [TestCase(PoseModelKind.Streaming, "streaming")]
        public void Metadata_MatchesConventions(PoseModelKind kind, string mode)
        {
            using var m = OrtPoseModel.Load(RepoPaths.ModelFor(kind));
            Assert.That(m.Kind, Is.EqualTo(kind));
            IReadOnlyDictionary<string, string> md = m.Metadata;
            TestContext.WriteLine(m.Path + ": " + string.Join("; ", md));
            Assert.That(md.ContainsKey("geopose.version") && md["geopose.version"].Trim().Length > 0, "geopose.version missing or empty");
            var joints = new string[CanonicalSkeleton.RotationJointCount];
            Array.Copy(CanonicalSkeleton.Names, joints, joints.Length);
            Assert.That(Get(md, "geopose.joints").Split(','), Is.EqualTo(joints), "geopose.joints: the rotation joints in Y order");
            string points;
            if (md.TryGetValue("geopose.points", out points))
                Assert.That(points.Trim().Split(','), Is.EqualTo(CanonicalSkeleton.Names), "geopose.points");
            Assert.That(Get(md, "geopose.sixd"), Is.EqualTo("columns"));
            Assert.That(double.Parse(Get(md, "geopose.rate_hz"), System.Globalization.CultureInfo.InvariantCulture), Is.EqualTo(60.0));
            Assert.That(int.Parse(Get(md, "geopose.window")), Is.EqualTo(ModelShape.Window));
            Assert.That(Get(md, "geopose.mode"), Is.EqualTo(mode));
        }

        [TestCase(PoseModelKind.Windowed)]
        [TestCase(PoseModelKind.Streaming)]
        public void BothModels_SameVersion(PoseModelKind _)
        {
            using var w = OrtPoseModel.Load(RepoPaths.WindowedModel);
            using var s = OrtPoseModel.Load(RepoPaths.StreamingModel);
            Assert.That(Get(s.Metadata, "geopose.version"), Is.EqualTo(Get(w.Metadata, "geopose.version")));
        }

        static string Get(IReadOnlyDictionary<string, string> md, string key)
        {
            string v;
            Assert.That(md.TryGetValue(key, out v), "metadata '" + key + "' missing (has: " + string.Join(", ", md.Keys) + ")");
            return v.Trim();
        }

        [Test]
        public void MissingFile_NamesThePath()
        {
            string p = Path.Combine(Path.GetTempPath(), "geopose-no-such-model-" + Guid.NewGuid().ToString("N") + ".onnx");
            var e = Assert.Throws<FileNotFoundException>(() => OrtPoseModel.Load(p));
            StringAssert.Contains(p, e.Message);
        }

        [Test]
        public void CorruptFile_InvalidData_NamesThePath()
        {
            string p = Path.Combine(Path.GetTempPath(), "geopose-corrupt-" + Guid.NewGuid().ToString("N") + ".onnx");
            try
            {
                byte[] good = File.ReadAllBytes(RepoPaths.StreamingModel);
                File.WriteAllBytes(p, new ReadOnlySpan<byte>(good, 0, good.Length / 3).ToArray());   // truncated
                var e = Assert.Throws<InvalidDataException>(() => OrtPoseModel.Load(p));
                StringAssert.Contains(p, e.Message);
                File.WriteAllText(p, "this is not a model");
                e = Assert.Throws<InvalidDataException>(() => OrtPoseModel.Load(p));
                StringAssert.Contains(p, e.Message);
            }
            finally { File.Delete(p); }
        }

        [Test]
        public void WrongCall_NotSupported_BatchOutOfRange()
        {
            using var w = OrtPoseModel.Load(RepoPaths.WindowedModel, maxBatch: 2);
            var s = new float[ModelShape.StateSize(1)];
            Assert.Throws<NotSupportedException>(() => w.RunStreaming(1, new float[27], s, s, new float[111], s, s));
            Assert.Throws<ArgumentOutOfRangeException>(() => w.RunWindowed(3, new float[3 * 35 * 27], new float[3 * 111]));
            using var st = OrtPoseModel.Load(RepoPaths.StreamingModel);
            Assert.Throws<NotSupportedException>(() => st.RunWindowed(1, new float[35 * 27], new float[111]));
        }
    }
}
