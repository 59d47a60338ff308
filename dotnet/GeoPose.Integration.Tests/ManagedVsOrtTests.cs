using System;
using GeoPose.Core;
using GeoPose.OnnxRuntime;
using GeoPose.Replay;
using NUnit.Framework;

namespace GeoPose.Integration.Tests
{
    /// <summary>
    /// The managed C# backend against ONNX Runtime on the shipped files (two independent
    /// implementations of the same exported network): batches of 1, 5 and 32, both modes, on
    /// plausible feature streams, within 1e-4.
    /// </summary>
    public class ManagedVsOrtTests
    {
        const float Tolerance = 1e-4f;

        // X per frame of the shipped network
        static int Fs => PoseWeights.Read(RepoPaths.Weights).Constants.FeatureSize;

        static float[][] Stream(int frames, int seed)
        {
            var w = PoseWeights.Read(RepoPaths.Weights);
            int fs = w.Constants.FeatureSize;
            float[] mean = w.Get("x_mean", fs), std = w.Get("x_std", fs);
            var rnd = new Random(seed);
            var f = new float[frames][];
            for (int t = 0; t < frames; t++)
            {
                f[t] = new float[fs];
                for (int i = 0; i < f[t].Length; i++)
                    f[t][i] = mean[i] + std[i] * (float)(Math.Sin(0.04 * t + 0.7 * i + seed) + 0.3 * (rnd.NextDouble() - 0.5));
            }
            return f;
        }

        static float MaxAbs(float[] a, float[] b)
        {
            float m = 0;
            for (int i = 0; i < a.Length; i++) m = Math.Max(m, Math.Abs(a[i] - b[i]));
            return m;
        }

        [TestCase(1)]
        [TestCase(5)]
        [TestCase(32)]
        public void Streaming_80Steps_SameAsOrt(int batch)
        {
            int fs = Fs, fy = ModelShape.OutputSize;
            using var ort = OrtPoseModel.Load(RepoPaths.StreamingModel, batch);
            using var man = ManagedPoseModel.Load(RepoPaths.Weights, PoseModelKind.Streaming, batch);
            var streams = new float[batch][][];
            for (int b = 0; b < batch; b++) streams[b] = Stream(80, b);
            StreamingState so = new StreamingState(batch), sm = new StreamingState(batch);
            var x = new float[batch * fs];
            float[] yo = new float[batch * fy], ym = new float[batch * fy];
            float worst = 0;
            for (int t = 0; t < 80; t++)
            {
                for (int b = 0; b < batch; b++) streams[b][t].CopyTo(x, b * fs);
                ort.RunStreaming(batch, x, so.H, so.C, yo, so.HOut, so.COut);
                man.RunStreaming(batch, x, sm.H, sm.C, ym, sm.HOut, sm.COut);
                for (int b = 0; b < batch; b++) { so.Commit(b); sm.Commit(b); }
                worst = Math.Max(worst, MaxAbs(yo, ym));
            }
            float dh = MaxAbs(so.H, sm.H), dc = MaxAbs(so.C, sm.C);
            TestContext.WriteLine($"streaming batch {batch}, 80 steps: max |managed - ORT| y {worst:E2}, h {dh:E2}, c {dc:E2}");
            Assert.That(worst, Is.LessThanOrEqualTo(Tolerance));
            Assert.That(dh, Is.LessThanOrEqualTo(Tolerance));
            Assert.That(dc, Is.LessThanOrEqualTo(Tolerance));
        }

        [TestCase(1)]
        [TestCase(5)]
        public void Windowed_SlidingStream_SameAsOrt(int batch)
        {
            int fs = Fs, fy = ModelShape.OutputSize, fw = ModelShape.Window * fs;
            using var ort = OrtPoseModel.Load(RepoPaths.WindowedModel, batch);
            using var man = ManagedPoseModel.Load(RepoPaths.Weights, PoseModelKind.Windowed, batch);
            var streams = new float[batch][][];
            var histories = new WindowedHistory[batch];
            for (int b = 0; b < batch; b++) { streams[b] = Stream(90, 7 + b); histories[b] = new WindowedHistory(ModelShape.Window, fs); }
            var x = new float[batch * fw];
            float[] yo = new float[batch * fy], ym = new float[batch * fy];
            float worst = 0;
            for (int t = 0; t < 90; t++)
            {
                for (int b = 0; b < batch; b++)
                {
                    histories[b].Push(streams[b][t]);
                    histories[b].CopyTo(new Span<float>(x, b * fw, fw));
                }
                ort.RunWindowed(batch, x, yo);
                man.RunWindowed(batch, x, ym);
                worst = Math.Max(worst, MaxAbs(yo, ym));
            }
            TestContext.WriteLine($"windowed batch {batch}, 90 sliding windows ({man.WindowsFromMemo} from the memo): max |managed - ORT| {worst:E2}");
            Assert.That(man.WindowsFromMemo, Is.EqualTo(batch * (90 - 34)));
            Assert.That(worst, Is.LessThanOrEqualTo(Tolerance));
        }
    }
}
