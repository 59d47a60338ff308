using System;
using System.Collections.Generic;
using System.IO;
using NUnit.Framework;

namespace GeoPose.Core.Tests
{
    // The model's constants travel in its files, and the runtime's own defaults for code that has
    // no model (a rig's eye point, the controller-to-wrist distance, the reference adult) are the
    // shipped model's values. The checksum file is checked by every loader.
    public class ModelConstantsTests
    {
        static PoseWeights Shipped()
        {
            string path = TestData.FindInPackage("Runtime/Models/geopose-weights.bytes");
            if (path == null) TestData.Missing("Runtime/Models/geopose-weights.bytes");
            return PoseWeights.Read(path);
        }

        [Test]
        public void TheShippedWeightsCarryTheTrainingConstants()
        {
            var w = Shipped();
            Assert.That(w.ChecksumFileVerified, Is.True, "Runtime/Models has geopose-models.sha256 listing the weights");
            ModelConstants c = w.Constants;
            TestContext.WriteLine("training eye height " + c.TrainingEyeHeight + " m, window " + c.Window + ", " + c.RateHz + " Hz");
            Assert.That(c.Window, Is.EqualTo(ModelShape.Window));
            Assert.That(c.RateHz, Is.EqualTo(ModelShape.RateHz));
            Assert.That(c.TrainingEyeHeight, Is.InRange(1.4f, 1.8f));
        }

        [Test]
        public void TheRuntimesDefaultsAreTheShippedModelsValues()
        {
            ModelConstants c = Shipped().Constants;
            for (int i = 0; i < CanonicalSkeleton.PointCount; i++)
                Assert.That(CanonicalSkeleton.DefaultOffsets[i], Is.EqualTo(c.RestOffsets[i]), CanonicalSkeleton.Names[i]);
            Assert.That(RigDescription.DefaultEyeOffset, Is.EqualTo(c.HmdOffset));
            float toWrist = new RigSettings().ControllerToWrist;
            Assert.That(c.LeftControllerOffset, Is.EqualTo(new Vec3(-toWrist, 0f, 0f)));
            Assert.That(c.RightControllerOffset, Is.EqualTo(new Vec3(toWrist, 0f, 0f)));
        }

        [Test]
        public void BadValuesAreRefusedByName()
        {
            var good = Values(FakePoseModel.Reference());
            Assert.That(new ModelConstants(good, "m").Mismatch(FakePoseModel.Reference()), Is.Null);
            var v = Copy(good); v["rate_hz"] = new[] { 30f };
            Assert.That(Refused(v), Is.EqualTo("m: model constant rate_hz is 30 Hz; this runtime's pipeline is built for 60"));
            v = Copy(good); v["training_eye_height"] = new[] { 0.2f };
            Assert.That(Refused(v), Is.EqualTo("m: model constant training_eye_height 0.2 m is outside [" + HeightCalibration.MinEyeHeight.ToString("R", System.Globalization.CultureInfo.InvariantCulture) +
                ", " + HeightCalibration.MaxEyeHeight.ToString("R", System.Globalization.CultureInfo.InvariantCulture) + "] m"));
            v = Copy(good); v["hmd_offset"] = new[] { 0f, float.NaN, 0f };
            Assert.That(Refused(v), Is.EqualTo("m: model constant hmd_offset is not finite"));
            v = Copy(good); v["rest_offsets"] = new float[65];
            Assert.That(Refused(v), Is.EqualTo("m: model constant rest_offsets has 65 values, not 66"));
            v = Copy(good); v.Remove("window");
            Assert.That(Refused(v), Does.StartWith("m: model constant window is missing"));
            v = Copy(good); v["window"] = new[] { 35.5f };
            Assert.That(Refused(v), Is.EqualTo("m: model constant window is 35.5, not a whole positive number"));
        }

        [Test]
        public void AHeadingHistoryWidensXAndIsCheckedByName()
        {
            var v = Values(FakePoseModel.Reference());
            v[ModelConstants.HeadingHistoryName] = new[] { 0.5f, 2f };
            var c = new ModelConstants(v, "m");
            Assert.That(c.HeadingHistorySeconds, Is.EqualTo(new[] { 0.5f, 2f }));
            Assert.That(c.FeatureSize, Is.EqualTo(27 + 2 * 2));
            Assert.That(FakePoseModel.Reference().FeatureSize, Is.EqualTo(27), "absent: the tracker columns only");
            Assert.That(c.Mismatch(FakePoseModel.Reference()), Is.EqualTo("heading_history_s is [0.5, 2] in m but [] in stand-in model: the files come from different exports"));
            v[ModelConstants.HeadingHistoryName] = new[] { 0.5f, 0f };
            Assert.That(Refused(v), Is.EqualTo("m: model constant heading_history_s[1] is 0, not a time constant > 0 s"));
            v[ModelConstants.HeadingHistoryName] = new[] { float.NaN };
            Assert.That(Refused(v), Is.EqualTo("m: model constant heading_history_s[0] is NaN, not a time constant > 0 s"));
            var meta = new Dictionary<string, string>();
            foreach (var kv in Values(FakePoseModel.Reference()))
                meta["geopose." + kv.Key] = string.Join(",", Array.ConvertAll(kv.Value, x => ((double)x).ToString("G9", System.Globalization.CultureInfo.InvariantCulture)));
            meta["geopose.window"] = "35";
            meta["geopose.heading_history_s"] = "0.5,2";   // as export writes it
            Assert.That(ModelConstants.FromMetadata(meta, "g.onnx").HeadingHistorySeconds, Is.EqualTo(new[] { 0.5f, 2f }));
        }

        [Test]
        public void TwoExportsAreToldApart()
        {
            var a = FakePoseModel.Reference(1.555f);
            var v = Values(a);
            v["rest_offsets"][3 * 13 + 1] = -0.41f;   // left_knee
            var b = new ModelConstants(v, "other.onnx");
            Assert.That(a.Mismatch(b), Does.StartWith("rest_offsets[left_knee] is (0, -0.405, 0) in stand-in model but (0, -0.41, 0) in other.onnx"));
            Assert.That(a.Mismatch(FakePoseModel.Reference(1.6f)), Does.StartWith("training_eye_height is 1.555 in stand-in model but 1.6"));
        }

        [Test]
        public void MetadataIsParsedAsTheGraphsWriteIt()
        {
            var meta = new Dictionary<string, string>();
            foreach (var kv in Values(FakePoseModel.Reference(1.573f)))
                meta["geopose." + kv.Key] = string.Join(",", Array.ConvertAll(kv.Value, x => ((double)x).ToString("G9", System.Globalization.CultureInfo.InvariantCulture)));
            meta["geopose.window"] = "35";
            var c = ModelConstants.FromMetadata(meta, "g.onnx");
            Assert.That(c.Mismatch(FakePoseModel.Reference(1.573f)), Is.Null);
            meta["geopose.hmd_offset"] = "0,0.08,ten";
            var e = Assert.Throws<InvalidDataException>(() => ModelConstants.FromMetadata(meta, "g.onnx"));
            Assert.That(e.Message, Is.EqualTo("g.onnx: metadata geopose.hmd_offset: 'ten' is not a number"));
        }

        [Test]
        public void TheChecksumFileIsCheckedByTheManagedLoader()
        {
            string shipped = TestData.FindInPackage("Runtime/Models/geopose-weights.bytes");
            if (shipped == null) TestData.Missing("Runtime/Models/geopose-weights.bytes");
            string dir = Path.Combine(Path.GetTempPath(), "geopose-sums-" + Guid.NewGuid().ToString("N"));
            Directory.CreateDirectory(dir);
            try
            {
                string path = Path.Combine(dir, "geopose-weights.bytes");
                File.Copy(shipped, path);
                string sums = Path.Combine(dir, ModelChecksums.FileName);
                string hex = ModelChecksums.Sha256Hex(File.ReadAllBytes(path));
                Assert.That(PoseWeights.Read(path).ChecksumFileVerified, Is.False, "no checksum file: the user's own model");

                File.WriteAllText(sums, hex + "  geopose-weights.bytes\n");
                Assert.That(PoseWeights.Read(path).ChecksumFileVerified, Is.True);

                // weights from another export: a valid file, but not the one the folder lists
                string other = new string('0', 64);
                File.WriteAllText(sums, other + "  geopose-weights.bytes\n");
                var e = Assert.Throws<InvalidDataException>(() => PoseWeights.Read(path));
                Assert.That(e.Message, Is.EqualTo(Path.GetFullPath(path) + ": checksum mismatch: its SHA-256 is " + hex + ", " + sums + " records " + other +
                    ": the model file is damaged or was replaced; export it again with `python3 -m geopose export`"));

                // a line that names the file as a path does not switch the check off
                File.WriteAllText(sums, hex + "  ./geopose-weights.bytes\n");
                e = Assert.Throws<InvalidDataException>(() => PoseWeights.Read(path));
                Assert.That(e.Message, Is.EqualTo(sums + ":1: './geopose-weights.bytes' is not a plain file name (the checksum file lists the files of its own folder)"));

                // a folder with a checksum file trusts only what it lists
                File.WriteAllText(sums, hex + "  geopose-windowed.onnx\n");
                e = Assert.Throws<InvalidDataException>(() => PoseWeights.Read(path));
                Assert.That(e.Message, Does.StartWith(Path.GetFullPath(path) + ": not listed in " + sums));

                // the Editor's import check says the same, and nothing for files that are not models
                Assert.That(ModelChecksums.ProblemOfFile(path), Does.StartWith(Path.GetFullPath(path) + ": not listed in " + sums));
                File.WriteAllText(Path.Combine(dir, "notes.txt"), "not a model");
                Assert.That(ModelChecksums.ProblemOfFile(Path.Combine(dir, "notes.txt")), Is.Null);
                File.WriteAllText(sums, hex + "  geopose-weights.bytes\n");
                Assert.That(ModelChecksums.ProblemOfFile(path), Is.Null);
            }
            finally { Directory.Delete(dir, true); }
        }

        static string Refused(Dictionary<string, float[]> v) =>
            Assert.Throws<InvalidDataException>(() => new ModelConstants(v, "m")).Message;

        static Dictionary<string, float[]> Values(ModelConstants c)
        {
            var rest = new float[3 * CanonicalSkeleton.PointCount];
            for (int i = 0; i < CanonicalSkeleton.PointCount; i++)
            {
                rest[3 * i] = c.RestOffsets[i].X; rest[3 * i + 1] = c.RestOffsets[i].Y; rest[3 * i + 2] = c.RestOffsets[i].Z;
            }
            return new Dictionary<string, float[]>
            {
                ["training_eye_height"] = new[] { c.TrainingEyeHeight }, ["window"] = new float[] { c.Window }, ["rate_hz"] = new float[] { c.RateHz },
                ["hmd_offset"] = V(c.HmdOffset), ["left_controller_offset"] = V(c.LeftControllerOffset),
                ["right_controller_offset"] = V(c.RightControllerOffset), ["rest_offsets"] = rest,
            };
        }

        static Dictionary<string, float[]> Copy(Dictionary<string, float[]> v)
        {
            var c = new Dictionary<string, float[]>();
            foreach (var kv in v) c[kv.Key] = (float[])kv.Value.Clone();
            return c;
        }

        static float[] V(Vec3 v) => new[] { v.X, v.Y, v.Z };
    }
}
