using System;
using System.Collections.Generic;
using System.IO;
using GeoPose.Core;
using GeoPose.OnnxRuntime;
using GeoPose.Replay;
using NUnit.Framework;

namespace GeoPose.Integration.Tests
{
    // The hostile model-file corpus on the ONNX side, and the two backends' agreement probe.
    // Damaged files are built here in a temporary folder; each case is time-bound.
    [Timeout(300000)]
    public class ModelIntegrityTests
    {
        string _dir;

        [SetUp]
        public void MakeFolder() { _dir = Path.Combine(Path.GetTempPath(), "geopose-integrity-" + Guid.NewGuid().ToString("N")); Directory.CreateDirectory(_dir); }

        [TearDown]
        public void RemoveFolder() { try { Directory.Delete(_dir, true); } catch (IOException) { } }

        // A minimal ONNX protobuf written by hand (ModelProto.ir_version, .graph.initializer): one
        // float tensor "name" [n] stored as raw_data, independent of the scanner under test.
        static byte[] TinyOnnx(string name, params float[] values)
        {
            var tensor = new List<byte> { 0x08, (byte)values.Length, 0x10, 0x01, 0x42, (byte)name.Length };
            tensor.AddRange(System.Text.Encoding.ASCII.GetBytes(name));
            tensor.Add(0x4A); tensor.Add((byte)(values.Length * 4));
            foreach (float v in values) tensor.AddRange(BitConverter.GetBytes(v));
            var graph = new List<byte> { 0x2A, (byte)tensor.Count };
            graph.AddRange(tensor);
            var model = new List<byte> { 0x08, 0x08, 0x3A, (byte)graph.Count };
            model.AddRange(graph);
            return model.ToArray();
        }

        [Test]
        public void TheShippedModels_MatchTheirChecksums_AndTheirInitializersAreSane()
        {
            foreach (PoseModelKind kind in new[] { PoseModelKind.Windowed, PoseModelKind.Streaming })
            {
                string path = RepoPaths.ModelFor(kind);
                using (var m = OrtPoseModel.Load(path))
                    Assert.That(m.ChecksumVerified, Is.True, path);
                var (maxAbs, tensors) = ModelIntegrity.CheckInitializers(path, File.ReadAllBytes(path));
                TestContext.WriteLine(Path.GetFileName(path) + ": " + tensors + " float initializers, max |w| " + maxAbs);
                Assert.That(tensors, Is.GreaterThan(9), "the LSTM units' weights are initializers");
                Assert.That(maxAbs * 100f, Is.LessThan(ModelIntegrity.MaxAbsWeight));
            }
        }

        [Test]
        public void ANaNOrAHugeValueInAnInitializer_IsRefusedByName_BeforeOnnxRuntimeLoadsIt()
        {
            string nan = Path.Combine(_dir, "nan.onnx");
            File.WriteAllBytes(nan, TinyOnnx("units.0.lstm.W", 0.5f, float.NaN, 0.25f));
            var e = Assert.Throws<InvalidDataException>(() => OrtPoseModel.Load(nan));
            Assert.That(e.Message, Is.EqualTo(nan + ": initializer 'units.0.lstm.W'[1] is NaN: a damaged model (export refuses non-finite weights)"));
            string huge = Path.Combine(_dir, "huge.onnx");
            File.WriteAllBytes(huge, TinyOnnx("final.0.weight", 0.5f, 0.1f, -3.5e37f));
            e = Assert.Throws<InvalidDataException>(() => OrtPoseModel.Load(huge));
            Assert.That(e.Message, Is.EqualTo(huge + ": initializer 'final.0.weight'[2] is -3.5E+37, beyond +-10000: not a trained weight (a damaged file or a diverged checkpoint)"));
            string scaled = Path.Combine(_dir, "scaled.onnx");
            File.WriteAllBytes(scaled, TinyOnnx("b", 0.5e30f, 1e30f));
            e = Assert.Throws<InvalidDataException>(() => OrtPoseModel.Load(scaled));
            Assert.That(e.Message, Does.StartWith(scaled + ": initializer 'b'[0] is 5E+29, beyond +-10000"));
            Assert.That(ModelIntegrity.CheckInitializers("ok.onnx", TinyOnnx("w", 1f, -2f)), Is.EqualTo((2f, 1)));
        }

        [Test]
        public void ADamagedCopyNextToTheChecksumFile_IsRefused_ATruncatedOneToo()
        {
            string name = RepoPaths.ModelFileName(PoseModelKind.Windowed);
            byte[] good = File.ReadAllBytes(RepoPaths.WindowedModel);
            File.Copy(Path.Combine(RepoPaths.Models, ModelChecksums.FileName), Path.Combine(_dir, ModelChecksums.FileName));
            string path = Path.Combine(_dir, name);
            byte[] bad = (byte[])good.Clone();
            bad[bad.Length / 2] ^= 0x01;
            File.WriteAllBytes(path, bad);
            var e = Assert.Throws<InvalidDataException>(() => OrtPoseModel.Load(path));
            Assert.That(e.Message, Is.EqualTo(path + ": checksum mismatch: its SHA-256 is " + ModelChecksums.Sha256Hex(bad) + ", " +
                Path.Combine(_dir, ModelChecksums.FileName) + " records " + ModelChecksums.Sha256Hex(good) + ": the model file is damaged or was replaced; " +
                "export it again with `python3 -m geopose export`"));
            var cut = new byte[good.Length - 1000];
            Array.Copy(good, cut, cut.Length);
            File.WriteAllBytes(path, cut);
            e = Assert.Throws<InvalidDataException>(() => OrtPoseModel.Load(path));
            Assert.That(e.Message, Does.StartWith(path + ": checksum mismatch: its SHA-256 is " + ModelChecksums.Sha256Hex(cut)));
            File.WriteAllBytes(path, good);
            using (var m = OrtPoseModel.Load(path)) Assert.That(m.ChecksumVerified, Is.True);
        }

        [Test]
        public void AMalformedChecksumFile_IsANamedError_AFileItDoesNotListIsRefused()
        {
            string sums = Path.Combine(_dir, ModelChecksums.FileName);
            File.WriteAllText(sums, "not a checksum \u001b[2J\n");
            string path = Path.Combine(_dir, "mine.onnx");
            File.WriteAllBytes(path, TinyOnnx("w", 1f));
            var e = Assert.Throws<InvalidDataException>(() => ModelChecksums.Verify(path, File.ReadAllBytes(path)));
            Assert.That(e.Message, Is.EqualTo(sums + ":1: not '<sha256>  <file>': 'not a checksum \\x1B[2J'"));
            File.WriteAllText(sums, new string('0', 64) + "  other.onnx\n");
            e = Assert.Throws<InvalidDataException>(() => OrtPoseModel.Load(path));
            Assert.That(e.Message, Does.StartWith(path + ": not listed in " + sums));
            File.WriteAllText(sums, ModelChecksums.Sha256Hex(File.ReadAllBytes(path)) + "  ./mine.onnx\n");
            e = Assert.Throws<InvalidDataException>(() => OrtPoseModel.Load(path));
            Assert.That(e.Message, Is.EqualTo(sums + ":1: './mine.onnx' is not a plain file name (the checksum file lists the files of its own folder)"));
            File.WriteAllText(sums, ModelChecksums.Sha256Hex(File.ReadAllBytes(path)) + " *mine.onnx\n");
            Assert.That(ModelChecksums.Verify(path, File.ReadAllBytes(path)), Is.True);
        }

        [Test]
        public void BothGraphsCarryTheWeightsFilesConstants()
        {
            var weights = PoseWeights.Read(RepoPaths.Weights).Constants;
            foreach (PoseModelKind kind in new[] { PoseModelKind.Windowed, PoseModelKind.Streaming })
                using (var ort = OrtPoseModel.Load(RepoPaths.ModelFor(kind)))
                    Assert.That(ort.Constants.Mismatch(weights), Is.Null, kind.ToString());
        }

        [TestCase(PoseModelKind.Windowed)]
        [TestCase(PoseModelKind.Streaming)]
        public void ManagedAndOnnxRuntime_AgreeOnTheProbe_AndADamagedNormalisationIsFlagged(PoseModelKind kind)
        {
            using var ort = OrtPoseModel.Load(RepoPaths.ModelFor(kind));
            using var managed = ManagedPoseModel.Load(RepoPaths.Weights, kind);
            BackendAgreementResult r = BackendAgreement.Compare(managed, ort, 40);
            TestContext.WriteLine(r.Describe("managed", "onnxruntime"));
            Assert.That(r.Agrees, Is.True, r.Describe("managed", "onnxruntime"));
            Assert.That(r.MaxPositionDifference, Is.LessThan(BackendAgreement.ToleranceMetres));

            // y_std, the last tensor, scaled by 1.05 and the file resealed: loads, but poses differ.
            byte[] file = File.ReadAllBytes(RepoPaths.Weights);
            int ystd = file.Length - PoseWeights.ChecksumLength - ModelShape.OutputSize * 4;
            for (int i = 0; i < ModelShape.OutputSize; i++)
                BitConverter.GetBytes(BitConverter.ToSingle(file, ystd + 4 * i) * 1.05f).CopyTo(file, ystd + 4 * i);
            using (var sha = System.Security.Cryptography.SHA256.Create())
                sha.ComputeHash(file, 0, file.Length - 32).CopyTo(file, file.Length - 32);
            var weights = PoseWeights.Parse(file, "scaled.bytes");
            using var damaged = new ManagedPoseModel(weights, kind);
            BackendAgreementResult d = BackendAgreement.Compare(damaged, ort, 40);
            TestContext.WriteLine(d.Describe("damaged managed", "onnxruntime"));
            Assert.That(d.Agrees, Is.False);
            Assert.That(d.Describe("managed", "onnxruntime"), Does.StartWith("WARNING: managed and onnxruntime disagree by "));
            Assert.That(d.MaxPositionDifference, Is.GreaterThan(0.005));
        }

        [Test]
        public void NaNOutputs_NeverReadAsAgreement()
        {
            var r = new BackendAgreementResult(double.NaN, double.NaN, 1);
            Assert.That(r.Agrees, Is.False);
        }
    }
}
