using System;
using System.Collections.Generic;
using System.IO;
using System.Security.Cryptography;
using NUnit.Framework;

namespace GeoPose.Core.Tests
{
    // The hostile weights-file corpus: damaged copies of small files built here (exact messages)
    // and of the shipped file (the checksum catches any flipped byte). Time-bound.
    [Timeout(60000)]
    public class HostileWeightsTests
    {
        // A one-unit weights file with the given tensors and the stand-in model's constants, in
        // the format of the given version (the header says it; the layout is version 3's, sealed
        // by a SHA-256 trailer). dataAt receives each tensor's first data byte.
        internal static byte[] Build(int version, List<int> dataAt, params (string name, int[] shape, float[] data)[] tensors)
        {
            var m = new MemoryStream();
            using (var b = new BinaryWriter(m, System.Text.Encoding.UTF8, leaveOpen: true))
            {
                b.Write(new[] { (byte)'G', (byte)'P', (byte)'W', (byte)'1' });
                foreach (int v in new[] { version, 1, 1, 1, 1, 1, 1, 1, 0 }) b.Write(v);
                var c = FakePoseModel.Reference();
                var constants = new Dictionary<string, float[]>
                {
                    ["training_eye_height"] = new[] { c.TrainingEyeHeight }, ["window"] = new float[] { c.Window }, ["rate_hz"] = new float[] { c.RateHz },
                    ["hmd_offset"] = V(c.HmdOffset), ["left_controller_offset"] = V(c.LeftControllerOffset),
                    ["right_controller_offset"] = V(c.RightControllerOffset), ["rest_offsets"] = new float[66],
                };
                b.Write(constants.Count);
                foreach (var kv in constants)
                {
                    byte[] n = System.Text.Encoding.UTF8.GetBytes(kv.Key);
                    b.Write(n.Length); b.Write(n); b.Write(kv.Value.Length);
                    foreach (float v in kv.Value) b.Write(v);
                }
                b.Write(tensors.Length);
                foreach (var (name, shape, data) in tensors)
                {
                    byte[] n = System.Text.Encoding.UTF8.GetBytes(name);
                    b.Write(n.Length); b.Write(n); b.Write(shape.Length);
                    foreach (int d in shape) b.Write(d);
                    b.Flush();
                    dataAt?.Add((int)m.Position);
                    foreach (float v in data) b.Write(v);
                }
            }
            Seal(m);
            return m.ToArray();
        }

        static float[] V(Vec3 v) => new[] { v.X, v.Y, v.Z };

        static void Seal(MemoryStream m)
        {
            byte[] body = m.ToArray();
            using (var sha = SHA256.Create()) m.Write(sha.ComputeHash(body), 0, 32);
        }

        // Recomputes the SHA-256 trailer after an edit: what a buggy exporter would write.
        static byte[] Resealed(byte[] file)
        {
            var m = new MemoryStream();
            m.Write(file, 0, file.Length - 32);
            Seal(m);
            return m.ToArray();
        }

        static string Hex(byte[] bytes, int start, int count)
        {
            byte[] h;
            using (var sha = SHA256.Create()) h = sha.ComputeHash(bytes, start, count);
            return BitConverter.ToString(h).Replace("-", "").ToLowerInvariant();
        }

        static byte[] Small(List<int> at = null) =>
            Build(3, at, ("a", new[] { 3 }, new[] { 0.5f, -0.25f, 1f }), ("b", new[] { 2, 2 }, new[] { -0.1f, 0.2f, 0.3f, 0.4f }));

        static string Message(byte[] file, string source) =>
            Assert.Throws<InvalidDataException>(() => PoseWeights.Parse(file, source)).Message;

        static void Put(byte[] file, int at, float v) => BitConverter.GetBytes(v).CopyTo(file, at);

        [Test]
        public void AGoodFile_IsVerified()
        {
            var w = PoseWeights.Parse(Small(), "w.bytes");
            Assert.That(w.Version, Is.EqualTo(3));
            Assert.That(w.Checksum, Has.Length.EqualTo(64));
            Assert.That(w.Constants.TrainingEyeHeight, Is.EqualTo(1.555f));
            Assert.That(w.MaxAbs, Is.EqualTo(1f));
        }

        [Test]
        public void AFlippedExponentBit_IsCaughtByTheChecksum_AndByTheValueCheckWhenResealed()
        {
            var at = new List<int>();
            byte[] file = Small(at);
            // b[0] = -0.1f = 0xBDCCCCCD; bit 30 flipped: 0xFDCCCCCD = -3.4e37
            byte[] flipped = (byte[])file.Clone();
            flipped[at[1] + 3] ^= 0x40;
            Assert.That(BitConverter.ToSingle(flipped, at[1]), Is.LessThan(-3e37f));
            int body = file.Length - 32;
            Assert.That(Message(flipped, "w.bytes"), Is.EqualTo(
                "w.bytes: checksum mismatch: the SHA-256 of bytes 0-" + (body - 1) + " is " + Hex(flipped, 0, body) + ", the file records " +
                BitConverter.ToString(file, body, 32).Replace("-", "").ToLowerInvariant() + ": the file is damaged (truncated or altered); " +
                "export it again with `python3 -m geopose export`"));
            Assert.That(Message(Resealed(flipped), "w.bytes"), Is.EqualTo(
                "w.bytes: byte " + at[1] + ": b[0] is " + BitConverter.ToSingle(flipped, at[1]).ToString("R", System.Globalization.CultureInfo.InvariantCulture) +
                ", beyond +-10000: not a trained weight (a damaged file or a diverged checkpoint)"));
        }

        [Test]
        public void AWeightOf3e38_ATensorScaledBy1e30_AndANaN_AreRefusedByName()
        {
            var at = new List<int>();
            byte[] big = Small(at);
            Put(big, at[1] + 8, 3e38f);
            Assert.That(Message(Resealed(big), "big.bytes"), Is.EqualTo(
                "big.bytes: byte " + (at[1] + 8) + ": b[2] is 3E+38, beyond +-10000: not a trained weight (a damaged file or a diverged checkpoint)"));

            byte[] scaled = Small(at = new List<int>());
            float[] a = { 0.5f, -0.25f, 1f };
            for (int i = 0; i < 3; i++) Put(scaled, at[0] + 4 * i, a[i] * 1e30f);
            Assert.That(Message(Resealed(scaled), "scaled.bytes"), Is.EqualTo(
                "scaled.bytes: byte " + at[0] + ": a[0] is 5E+29, beyond +-10000: not a trained weight (a damaged file or a diverged checkpoint)"));

            byte[] nan = Small(at = new List<int>());
            Put(nan, at[1] + 12, float.NaN);
            Assert.That(Message(Resealed(nan), "nan.bytes"), Is.EqualTo("nan.bytes: byte " + (at[1] + 12) + ": b[3] is NaN"));
            Put(nan, at[1] + 12, float.NegativeInfinity);
            Assert.That(Message(Resealed(nan), "inf.bytes"), Is.EqualTo("inf.bytes: byte " + (at[1] + 12) + ": b[3] is -Infinity"));
            // 1e4 itself is allowed: the bound is on the magnitude, strictly above
            Put(nan, at[1] + 12, -1e4f);
            Assert.That(PoseWeights.Parse(Resealed(nan), "edge.bytes").MaxAbs, Is.EqualTo(1e4f));
        }

        [Test]
        public void ATruncatedFile_IsAChecksumMismatch_OrAHeaderError()
        {
            byte[] file = Small();
            var cut = new byte[file.Length - 10];
            Array.Copy(file, cut, cut.Length);
            int body = cut.Length - 32;
            Assert.That(Message(cut, "cut.bytes"), Does.StartWith("cut.bytes: checksum mismatch: the SHA-256 of bytes 0-" + (body - 1) + " is " + Hex(cut, 0, body)));
            var stub = new byte[20];
            Array.Copy(file, stub, stub.Length);
            Assert.That(Message(stub, "stub.bytes"), Is.EqualTo("stub.bytes: byte 8: file ends inside the header (truncated)"));
            Assert.That(Message(new byte[] { (byte)'G', (byte)'P', (byte)'W', (byte)'1', 2, 0 }, "six.bytes"), Is.EqualTo("six.bytes: byte 4: file ends inside version"));
        }

        [Test]
        public void FilesWithoutConstants_AndUnknownVersions_AreRefused()
        {
            foreach (int version in new[] { 1, 2 })
                Assert.That(Message(Build(version, null, ("a", new[] { 1 }, new[] { 0f })), "old.bytes"), Is.EqualTo("old.bytes: byte 8: format version " + version +
                    ", this runtime reads 3 (older files carry no model constants): export the checkpoint again with `python3 -m geopose export`"));
            Assert.That(Message(Build(4, null, ("a", new[] { 1 }, new[] { 0f })), "v4.bytes"), Is.EqualTo("v4.bytes: byte 8: format version 4, this runtime reads 3"));
        }

        [Test]
        public void AMissingOrForeignConstant_IsRefusedByName()
        {
            // the window of another pipeline: rebuild the file with window = 30 in the constants block
            byte[] file = Small();
            int at = IndexOf(file, System.Text.Encoding.UTF8.GetBytes("window")) + 6 + 4;
            Put(file, at, 30f);
            Assert.That(Message(Resealed(file), "w30.bytes"), Is.EqualTo("w30.bytes: model constant window is 30 frames; this runtime's pipeline is built for 35"));
            file = Small();
            byte[] name = System.Text.Encoding.UTF8.GetBytes("hmd_offset");
            int n = IndexOf(file, name);
            file[n] = (byte)'x';                     // "xmd_offset": an unknown name, and hmd_offset missing
            Assert.That(Message(Resealed(file), "nohmd.bytes"), Does.StartWith("nohmd.bytes: model constant hmd_offset is missing"));
        }

        static int IndexOf(byte[] hay, byte[] needle)
        {
            for (int i = 0; i + needle.Length <= hay.Length; i++)
            {
                int k = 0;
                while (k < needle.Length && hay[i + k] == needle[k]) k++;
                if (k == needle.Length) return i;
            }
            throw new ArgumentException("not found");
        }

        [Test]
        public void TheShippedFile_IsTheCurrentVersion_ItsWeightsFarBelowTheBound_AndAnyFlippedByteIsCaught()
        {
            string path = TestData.FindInPackage("Runtime/Models/geopose-weights.bytes");
            if (path == null) Assert.Ignore("no shipped weights");
            byte[] good = File.ReadAllBytes(path);
            var w = PoseWeights.Parse(good, path);
            TestContext.WriteLine("shipped weights: version " + w.Version + ", max |w| " + w.MaxAbs + " (bound " + PoseWeights.MaxAbsWeight + ")");
            Assert.That(w.Version, Is.EqualTo(PoseWeights.FormatVersion));
            Assert.That(w.MaxAbs * 100f, Is.LessThan(PoseWeights.MaxAbsWeight), "the bound is at least 100 x the largest trained value");
            var rng = new Random(4);
            for (int trial = 0; trial < 12; trial++)
            {
                byte[] bad = (byte[])good.Clone();
                int at = rng.Next(bad.Length);
                bad[at] ^= (byte)(1 << rng.Next(8));
                var e = Assert.Throws<InvalidDataException>(() => PoseWeights.Parse(bad, "shipped-copy.bytes"), "byte " + at);
                Assert.That(e.Message, Does.StartWith("shipped-copy.bytes: "));
            }
        }
    }
}
