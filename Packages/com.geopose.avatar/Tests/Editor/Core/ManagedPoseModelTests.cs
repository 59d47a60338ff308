using System;
using System.Collections.Generic;
using System.IO;
using System.Numerics;
using NUnit.Framework;

namespace GeoPose.Core.Tests
{
    /// <summary>
    /// The managed C# backend against PyTorch (Tests/Data~/golden-model.json, written by
    /// `python3 -m geopose export`) within 1e-4, both modes and batches; its SIMD exp / sigmoid /
    /// tanh against System.MathF; the weights reader's errors; zero allocation per call.
    /// </summary>
    public class ManagedPoseModelTests
    {
        const float Tolerance = 1e-4f;
        static PoseWeights _weights;

        // X per frame of the shipped network (its tracker columns and heading history)
        static int Fs => Weights().Constants.FeatureSize;
        static Dictionary<string, object> _golden;

        static PoseWeights Weights()
        {
            if (_weights != null) return _weights;
            string path = TestData.FindInPackage("Runtime/Models/geopose-weights.bytes");
            if (path == null) TestData.Missing("Runtime/Models/geopose-weights.bytes not found (run `make ship`)");
            return _weights = PoseWeights.Read(path);
        }

        static Dictionary<string, object> Golden()
        {
            if (_golden != null) return _golden;
            string path = TestData.Find("golden-model.json");
            if (path == null) TestData.Missing("Tests/Data~/golden-model.json not found (run `make ship`)");
            return _golden = MiniJson.Obj(MiniJson.Parse(File.ReadAllText(path)), "golden-model.json");
        }

        // Row-major flattening of a nested numeric array.
        static float[] Floats(object o, string what)
        {
            var f = new List<float>();
            void Walk(object e)
            {
                if (e is List<object> list) foreach (object c in list) Walk(c);
                else f.Add((float)Convert.ToDouble(e, System.Globalization.CultureInfo.InvariantCulture));
            }
            Walk(o ?? throw new InvalidDataException("golden-model.json: " + what + " is missing"));
            return f.ToArray();
        }

        static float MaxAbs(ReadOnlySpan<float> a, ReadOnlySpan<float> b)
        {
            float m = 0;
            for (int i = 0; i < b.Length; i++) m = Math.Max(m, Math.Abs(a[i] - b[i]));
            return m;
        }

        [Test]
        public void Windowed_EachGoldenCase_MatchesPyTorch_AloneAndBatched()
        {
            var cases = MiniJson.Arr(MiniJson.Get(Golden(), "windowed"), "windowed");
            Assert.That(cases.Count, Is.GreaterThan(0));
            int fx = ModelShape.Window * Fs, fy = ModelShape.OutputSize, n = cases.Count;
            // batch of n + 2 with the cases in rows 1..n: rows must not leak into each other
            using var m = new ManagedPoseModel(Weights(), PoseModelKind.Windowed, n + 2);
            var xb = new float[(n + 2) * fx];
            var yb = new float[(n + 2) * fy];
            var y1 = new float[fy];
            var rnd = new Random(5);
            for (int i = 0; i < xb.Length; i++) xb[i] = (float)(rnd.NextDouble() * 2 - 1);
            float worstAlone = 0, worstBatch = 0;
            var wants = new float[n][];
            for (int i = 0; i < n; i++)
            {
                var c = MiniJson.Obj(cases[i], "windowed case");
                float[] x = Floats(MiniJson.Get(c, "x"), "x");
                wants[i] = Floats(MiniJson.Get(c, "y"), "y");
                Assert.That(x.Length, Is.EqualTo(fx));
                m.RunWindowed(1, x, y1);
                worstAlone = Math.Max(worstAlone, MaxAbs(y1, wants[i]));
                x.CopyTo(xb, (i + 1) * fx);
            }
            m.RunWindowed(n + 2, xb, yb);
            for (int i = 0; i < n; i++) worstBatch = Math.Max(worstBatch, MaxAbs(new ReadOnlySpan<float>(yb, (i + 1) * fy, fy), wants[i]));
            TestContext.WriteLine($"windowed: max |managed - PyTorch| alone {worstAlone:E2}, in a batch of {n + 2} {worstBatch:E2}");
            Assert.That(worstAlone, Is.LessThanOrEqualTo(Tolerance));
            Assert.That(worstBatch, Is.LessThanOrEqualTo(Tolerance));
        }

        [TestCase(1)]
        [TestCase(5)]   // more than one 4-row kernel block, with a remainder
        public void Streaming_SteppedCarryingState_MatchesPyTorch(int maxBatch)
        {
            var s = MiniJson.Obj(MiniJson.Get(Golden(), "streaming"), "streaming");
            var xs = MiniJson.Arr(MiniJson.Get(s, "x"), "x");
            var ys = MiniJson.Arr(MiniJson.Get(s, "y"), "y");
            int b = Math.Min(xs.Count, maxBatch), frames = MiniJson.Arr(xs[0], "x[0]").Count;
            int fs = Fs, fy = ModelShape.OutputSize;
            using var m = new ManagedPoseModel(Weights(), PoseModelKind.Streaming, maxBatch);
            var state = new StreamingState(b);
            var x = new float[b * fs];
            var y = new float[b * fy];
            float worst = 0;
            for (int t = 0; t < frames; t++)
            {
                for (int i = 0; i < b; i++) Floats(MiniJson.Arr(xs[i], "x")[t], "x").CopyTo(x, i * fs);
                m.RunStreaming(b, x, state.H, state.C, y, state.HOut, state.COut);
                for (int i = 0; i < b; i++)
                {
                    worst = Math.Max(worst, MaxAbs(new ReadOnlySpan<float>(y, i * fy, fy), Floats(MiniJson.Arr(ys[i], "y")[t], "y")));
                    state.Commit(i);
                }
            }
            float[] hFinal = Floats(MiniJson.Get(s, "h_final"), "h_final"), cFinal = Floats(MiniJson.Get(s, "c_final"), "c_final");
            float dh = 0, dc = 0;
            if (b == xs.Count)
            {
                dh = MaxAbs(state.H, hFinal);
                dc = MaxAbs(state.C, cFinal);
            }
            TestContext.WriteLine($"streaming batch {b}, {frames} frames: max |dy| {worst:E2}, final |dh| {dh:E2}, |dc| {dc:E2}");
            Assert.That(worst, Is.LessThanOrEqualTo(Tolerance), "y");
            Assert.That(dh, Is.LessThanOrEqualTo(Tolerance), "h_final");
            Assert.That(dc, Is.LessThanOrEqualTo(Tolerance), "c_final");
        }

        [Test]
        public void Streaming_BatchRowsAreIndependent_AcrossKernelBlocks()
        {
            // 9 avatars (two 4-row blocks + a remainder row) with different inputs: each row equals
            // the same avatar run alone.
            const int n = 9;
            int fs = Fs, fy = ModelShape.OutputSize;
            using var alone = new ManagedPoseModel(Weights(), PoseModelKind.Streaming, 1);
            using var many = new ManagedPoseModel(Weights(), PoseModelKind.Streaming, n);
            var sN = new StreamingState(n);
            var s1 = new StreamingState[n];
            for (int i = 0; i < n; i++) s1[i] = new StreamingState(1);
            var rnd = new Random(9);
            var xN = new float[n * fs];
            var yN = new float[n * fy];
            var y1 = new float[fy];
            float worst = 0;
            for (int t = 0; t < 12; t++)
            {
                for (int i = 0; i < xN.Length; i++) xN[i] = (float)(rnd.NextDouble() * 2 - 1);
                many.RunStreaming(n, xN, sN.H, sN.C, yN, sN.HOut, sN.COut);
                for (int i = 0; i < n; i++)
                {
                    sN.Commit(i);
                    alone.RunStreaming(1, new ReadOnlySpan<float>(xN, i * fs, fs), s1[i].H, s1[i].C, y1, s1[i].HOut, s1[i].COut);
                    s1[i].Commit(0);
                    worst = Math.Max(worst, MaxAbs(new ReadOnlySpan<float>(yN, i * fy, fy), y1));
                }
            }
            Assert.That(worst, Is.LessThanOrEqualTo(1e-5f));
        }

        // A plausible feature stream: the normalisation mean plus smooth motion and noise.
        static float[][] Stream(int frames, int seed)
        {
            var w = Weights();
            float[] mean = w.Get("x_mean", Fs), std = w.Get("x_std", Fs);
            var rnd = new Random(seed);
            var f = new float[frames][];
            for (int t = 0; t < frames; t++)
            {
                f[t] = new float[Fs];
                for (int i = 0; i < f[t].Length; i++)
                    f[t][i] = mean[i] + std[i] * (float)(0.8 * Math.Sin(0.05 * t + i) + 0.2 * (rnd.NextDouble() - 0.5));
            }
            return f;
        }

        [Test]
        public void SlidingWindows_EqualFromScratch_OnEveryCallOfAStream()
        {
            using var sliding = new ManagedPoseModel(Weights(), PoseModelKind.Windowed, 1);
            using var scratch = new ManagedPoseModel(Weights(), PoseModelKind.Windowed, 1, slidingWindows: false);
            Assert.That(sliding.SlidingWindows, Is.True);
            Assert.That(scratch.SlidingWindows, Is.False);
            var history = new WindowedHistory(ModelShape.Window, Fs);
            var x = new float[ModelShape.Window * Fs];
            var a = new float[ModelShape.OutputSize];
            var b = new float[ModelShape.OutputSize];
            float worst = 0;
            foreach (float[] frame in Stream(150, 1))
            {
                history.Push(frame);        // the first Push fills the window with copies
                history.CopyTo(x);
                sliding.RunWindowed(1, x, a);
                scratch.RunWindowed(1, x, b);
                worst = Math.Max(worst, MaxAbs(a, b));
            }
            TestContext.WriteLine($"150 frames: max |sliding - scratch| {worst:E2}; from the memo {sliding.WindowsFromMemo}, from scratch {sliding.WindowsFromScratch}");
            Assert.That(worst, Is.LessThanOrEqualTo(1e-5f));
            Assert.That(sliding.WindowsFromMemo, Is.EqualTo(150 - 34), "every window after the first 34 comes from the sliding sequences");
        }

        [Test]
        public void SlidingWindows_AnyCallerBehaviour_GetsTheWindowsAnswer()
        {
            // Four rows: sliding by one; repeating a window then sliding; jumping 3 frames (catch-up)
            // then 9 (restart); unrelated random windows. Every answer must equal the from-scratch one.
            const int n = 4, frames = 140;
            int fw = ModelShape.Window * Fs, fy = ModelShape.OutputSize, fs = Fs;
            using var sliding = new ManagedPoseModel(Weights(), PoseModelKind.Windowed, n);
            using var scratch = new ManagedPoseModel(Weights(), PoseModelKind.Windowed, n, slidingWindows: false);
            var streams = new float[n][][];
            for (int i = 0; i < n; i++) streams[i] = Stream(frames * 3 + 40, 10 + i);
            var pos = new int[n];
            var x = new float[n * fw];
            var a = new float[n * fy];
            var b = new float[n * fy];
            var rnd = new Random(3);
            float worst = 0;
            for (int call = 0; call < frames; call++)
            {
                pos[0] += 1;
                pos[1] += call % 3 == 0 ? 0 : 1;
                pos[2] += call % 40 == 39 ? 9 : call % 2 == 0 ? 3 : 1;
                pos[3] = rnd.Next(0, frames);
                for (int i = 0; i < n; i++)
                    for (int t = 0; t < ModelShape.Window; t++)
                        Array.Copy(streams[i][Math.Min(pos[i] + t, streams[i].Length - 1)], 0, x, i * fw + t * fs, fs);
                sliding.RunWindowed(n, x, a);
                scratch.RunWindowed(n, x, b);
                worst = Math.Max(worst, MaxAbs(a, b));
            }
            TestContext.WriteLine($"max |sliding - scratch| {worst:E2}; from the memo {sliding.WindowsFromMemo}, from scratch {sliding.WindowsFromScratch}");
            Assert.That(worst, Is.LessThanOrEqualTo(1e-5f));
            Assert.That(sliding.WindowsFromMemo, Is.GreaterThan(2 * (frames - 70)), "rows 0-2 are served by the memo once warm");
        }

        [Test]
        public void VectorMath_MatchesSystemMath_OverTheGateRange()
        {
            int v = Vector<float>.Count;
            var lanes = new float[v];
            double worstSig = 0, worstTanh = 0;
            for (int i = 0; i <= 400000; i += v)
            {
                for (int l = 0; l < v; l++) lanes[l] = -20f + 40f * (i + l) / 400000f;
                var x = new Vector<float>(lanes);
                Vector<float> s = VectorMath.Sigmoid(x), t = VectorMath.Tanh(x);
                for (int l = 0; l < v; l++)
                {
                    double xd = lanes[l];
                    worstSig = Math.Max(worstSig, Math.Abs(s[l] - 1 / (1 + Math.Exp(-xd))));
                    worstTanh = Math.Max(worstTanh, Math.Abs(t[l] - Math.Tanh(xd)));
                }
            }
            TestContext.WriteLine($"over [-20, 20]: sigmoid abs {worstSig:E2}, tanh abs {worstTanh:E2} (fused multiply-add: {VectorMath.FusedMultiplyAdd})");
            Assert.That(worstSig, Is.LessThan(3e-7));
            Assert.That(worstTanh, Is.LessThan(5e-7));
        }

        [Test]
        public void VectorMath_SaturatesOnHugeInputs()
        {
            var big = new Vector<float>(1e30f);
            var inf = new Vector<float>(float.PositiveInfinity);
            Assert.That(VectorMath.Sigmoid(big)[0], Is.EqualTo(1f).Within(5e-7f));
            Assert.That(VectorMath.Sigmoid(-big)[0], Is.EqualTo(0f).Within(5e-7f));
            Assert.That(VectorMath.Tanh(inf)[0], Is.EqualTo(1f).Within(5e-7f));
            Assert.That(VectorMath.Tanh(-inf)[0], Is.EqualTo(-1f).Within(5e-7f));
            Assert.That(VectorMath.Relu(new Vector<float>(-3f))[0], Is.EqualTo(0f));
            Assert.That(VectorMath.Clamp(new Vector<float>(5f), new Vector<float>(-1f), new Vector<float>(2f))[0], Is.EqualTo(2f));
        }

        [Test]
        public void Calls_AllocateNothing_InSteadyState()
        {
            using var st = new ManagedPoseModel(Weights(), PoseModelKind.Streaming, 4);
            using var w = new ManagedPoseModel(Weights(), PoseModelKind.Windowed, 2);
            var state = new StreamingState(4);
            var x = new float[4 * Fs];
            var xw = new float[2 * ModelShape.Window * Fs];
            var y = new float[4 * ModelShape.OutputSize];
            for (int i = 0; i < 50; i++)
            {
                st.RunStreaming(4, x, state.H, state.C, y, state.HOut, state.COut);
                w.RunWindowed(2, xw, y);
            }
            var before = Allocations.Start();
            for (int i = 0; i < 1000; i++)
            {
                st.RunStreaming(4, x, state.H, state.C, y, state.HOut, state.COut);
                w.RunWindowed(2, xw, y);
            }
            long bytes = before.Stop();
            TestContext.WriteLine($"1000 streaming (batch 4) + 1000 windowed (batch 2) calls: {bytes} bytes");
            Assert.That(bytes, Is.EqualTo(0));
        }

        [Test]
        public void WrongMode_WrongBatch_ShortBuffers_AreNamedErrors()
        {
            using var st = new ManagedPoseModel(Weights(), PoseModelKind.Streaming, 2);
            var y = new float[2 * ModelShape.OutputSize];
            Assert.Throws<NotSupportedException>(() => st.RunWindowed(1, new float[ModelShape.Window * Fs], y));
            var s = new StreamingState(3);
            var e = Assert.Throws<ArgumentOutOfRangeException>(() => st.RunStreaming(3, new float[3 * 27], s.H, s.C, new float[3 * 111], s.HOut, s.COut));
            StringAssert.Contains("1..2", e.Message);
            var a = Assert.Throws<ArgumentException>(() => st.RunStreaming(1, new float[5], s.H, s.C, y, s.HOut, s.COut));
            StringAssert.Contains("x holds 5", a.Message);
        }

        // The fields of a version-2 file followed by a fresh SHA-256 of them.
        static byte[] Sealed(byte[] fields)
        {
            var file = new byte[fields.Length + 32];
            fields.CopyTo(file, 0);
            using (var sha = System.Security.Cryptography.SHA256.Create()) sha.ComputeHash(fields).CopyTo(file, fields.Length);
            return file;
        }

        // A one-unit network file holding the given tensors (zeros); only the header is real.
        // A one-unit weights file of zero tensors (the hostile corpus's builder, sealed); a tensor too
        // large to write gets no data, so that the reader meets the end of the file inside it.
        static byte[] Tiny(params (string name, int[] shape)[] tensors)
        {
            var t = new (string, int[], float[])[tensors.Length];
            for (int i = 0; i < tensors.Length; i++)
            {
                long count = 1;
                foreach (int d in tensors[i].shape) count *= d;
                t[i] = (tensors[i].name, tensors[i].shape, new float[count < 1000 ? count : 0]);
            }
            return HostileWeightsTests.Build(PoseWeights.FormatVersion, null, t);
        }

        [Test]
        public void WeightsReader_NamesTheProblem()
        {
            string path = TestData.FindInPackage("Runtime/Models/geopose-weights.bytes");
            if (path == null) TestData.Missing("no shipped weights");
            byte[] good = File.ReadAllBytes(path);

            var e = Assert.Throws<InvalidDataException>(() => PoseWeights.Parse(new byte[] { 0x08, 0x01, 0x02, 0x03, 0, 0 }, "model.onnx"));
            StringAssert.Contains("model.onnx", e.Message);
            StringAssert.Contains("GPW1", e.Message);

            // The structural checks behind the checksum: damaged files resealed with a fresh SHA-256.
            var cut = new byte[good.Length / 2];
            Array.Copy(good, cut, cut.Length);
            e = Assert.Throws<InvalidDataException>(() => PoseWeights.Parse(Sealed(cut), "cut.bytes"));
            StringAssert.Contains("cut.bytes", e.Message);
            StringAssert.Contains("past the end", e.Message);
            e = Assert.Throws<InvalidDataException>(() => PoseWeights.Parse(cut, "cut.bytes"));
            StringAssert.Contains("cut.bytes: checksum mismatch", e.Message);

            var longer = new byte[good.Length - 32 + 3];
            Array.Copy(good, longer, good.Length - 32);
            e = Assert.Throws<InvalidDataException>(() => PoseWeights.Parse(Sealed(longer), "long.bytes"));
            StringAssert.Contains("3 bytes left", e.Message);

            var version = (byte[])good.Clone();
            version[4] = 9;
            e = Assert.Throws<InvalidDataException>(() => PoseWeights.Parse(version, "v.bytes"));
            StringAssert.Contains("format version 9, this runtime reads 3", e.Message);

            var nan = new byte[good.Length - 32];
            Array.Copy(good, nan, nan.Length);
            BitConverter.GetBytes(float.NaN).CopyTo(nan, nan.Length - 4);     // last float of y_std
            e = Assert.Throws<InvalidDataException>(() => PoseWeights.Parse(Sealed(nan), "nan.bytes"));
            StringAssert.Contains("y_std[110] is NaN", e.Message);

            e = Assert.Throws<InvalidDataException>(() => PoseWeights.Parse(Tiny(("a", new[] { 1 }), ("a", new[] { 1 })), "dup.bytes"));
            StringAssert.Contains("tensor a appears twice", e.Message);
            e = Assert.Throws<InvalidDataException>(() => PoseWeights.Parse(Tiny(("huge", new[] { 1 << 20, 1 << 20, 1 << 20, 1 << 20 })), "huge.bytes"));
            StringAssert.Contains("huge: [1048576", e.Message);
            StringAssert.Contains("runs past the end", e.Message);
            Assert.That(PoseWeights.Parse(Tiny(("a", new[] { 1 }), ("b", new[] { 2, 1 })), "tiny.bytes").Get("b", 2, 1).Length, Is.EqualTo(2));

            var w = PoseWeights.Parse(good, "ok.bytes");
            var s = Assert.Throws<InvalidDataException>(() => w.Get("final.0.weight", 1, 2));
            // the final layer reads X and the nine units' outputs (111)
            StringAssert.Contains("final.0.weight is [256, " + (Fs + 111) + "], expected [1, 2]", s.Message);
            var missing = Assert.Throws<InvalidDataException>(() => w.Get("units.9.lstm.weight_ih_l0", 400, 27));
            StringAssert.Contains("units.9.lstm.weight_ih_l0 is missing", missing.Message);
        }
    }
}
