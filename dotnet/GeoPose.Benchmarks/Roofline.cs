using System;
using System.Diagnostics;
using System.Numerics;
using System.Text;
using GeoPose.Core;

namespace GeoPose.Benchmarks
{
    /// <summary>
    /// What this machine can do at best, measured in this process, against what the network needs
    /// per frame: the floor under any implementation of the same float32 maths on one thread.
    /// Peak = independent fused multiply-adds on Vector&lt;float&gt; (VectorMath.Mad, the backend's own
    /// instruction); bandwidth = summing a buffer the size of the weights (they must stream from
    /// cache once per call at batch 1). Multiply-adds per frame are counted from the weights file.
    /// </summary>
    static class Roofline
    {
        public sealed class Result
        {
            public double PeakGflops, ReadGBps, WeightBytes;
            public double StreamingMacs, SlidingMacs, ScratchMacs;

            /// <summary>Lower bound in ms for one call doing `macs` multiply-adds and reading the weights once.</summary>
            public double BoundMs(double macs) => Math.Max(2 * macs / (PeakGflops * 1e9), WeightBytes / (ReadGBps * 1e9)) * 1e3;
            public double ComputeMs(double macs) => 2 * macs / (PeakGflops * 1e9) * 1e3;
            public double MemoryMs => WeightBytes / (ReadGBps * 1e9) * 1e3;
        }

        public static Result Measure()
        {
            var w = Models.Weights;
            var r = new Result { PeakGflops = Peak(), WeightBytes = 4.0 * WeightFloats(w) };
            r.ReadGBps = Read((int)(r.WeightBytes / 4));
            Count(w, r);
            return r;
        }

        // Multiply-adds of one streaming step, one sliding-window step and one window from scratch (per avatar).
        static void Count(PoseWeights w, Result r)
        {
            const int T = ModelShape.Window;
            var cue = new bool[w.Units];
            foreach (int[] c in w.UnitCues) foreach (int j in c) cue[j] = true;
            double stream = 0, sliding = 0, scratch = 0;
            int H = w.Hidden, G = 4 * H;
            for (int k = 0; k < w.Units; k++)
            {
                int n = w.UnitInput(k);
                double fc = H * w.UnitFc + w.UnitFc * w.UnitOutputs[k];
                stream += G * (n + H) + fc;
                sliding += G * w.XDim + T * (double)G * (n - w.XDim + H) + (cue[k] ? T : 1) * fc;
                scratch += T * (double)G * n + (T - 1) * (double)G * H + (cue[k] ? T : 1) * fc;
            }
            double final = (w.XDim + w.YDim) * w.FinalFc + w.FinalFc * w.YDim;
            r.StreamingMacs = stream + final;
            r.SlidingMacs = sliding + final;
            r.ScratchMacs = scratch + final;
        }

        static double WeightFloats(PoseWeights w)
        {
            double n = 0;
            int H = w.Hidden;
            for (int k = 0; k < w.Units; k++)
                n += 4 * H * (w.UnitInput(k) + H + 2) + w.UnitFc * (H + 1) + w.UnitOutputs[k] * (w.UnitFc + 1);
            return n + w.FinalFc * (w.XDim + w.YDim + 1) + w.YDim * (w.FinalFc + 1);
        }

        static double Peak()
        {
            const int iters = 2_000_000;
            double best = 0;
            for (var warm = Stopwatch.StartNew(); warm.ElapsedMilliseconds < 300;) Chains(10_000);
            for (int t = 0; t < 7; t++)
            {
                long t0 = Stopwatch.GetTimestamp();
                float sink = Chains(iters);
                double s = (Stopwatch.GetTimestamp() - t0) / (double)Stopwatch.Frequency;
                if (sink == 42f) Console.Write("");
                best = Math.Max(best, 10.0 * 2 * Vector<float>.Count * iters / s / 1e9);
            }
            return best;
        }

        // Ten independent multiply-add chains: enough in flight to hide the instruction's latency.
        static float Chains(int iters)
        {
            var m = new Vector<float>(0.9999999f);
            var b = new Vector<float>(1e-7f);
            Vector<float> a0 = Vector<float>.One, a1 = a0, a2 = a0, a3 = a0, a4 = a0, a5 = a0, a6 = a0, a7 = a0, a8 = a0, a9 = a0;
            for (int i = 0; i < iters; i++)
            {
                a0 = VectorMath.Mad(a0, m, b); a1 = VectorMath.Mad(a1, m, b); a2 = VectorMath.Mad(a2, m, b);
                a3 = VectorMath.Mad(a3, m, b); a4 = VectorMath.Mad(a4, m, b); a5 = VectorMath.Mad(a5, m, b);
                a6 = VectorMath.Mad(a6, m, b); a7 = VectorMath.Mad(a7, m, b); a8 = VectorMath.Mad(a8, m, b);
                a9 = VectorMath.Mad(a9, m, b);
            }
            return Vector.Dot(a0 + a1 + a2 + a3 + a4 + a5 + a6 + a7 + a8 + a9, Vector<float>.One);
        }

        static unsafe double Read(int floats)
        {
            var data = new float[floats];
            for (int i = 0; i < data.Length; i++) data[i] = i % 7;
            double best = double.MaxValue;
            fixed (float* p = data)
            {
                // warm for half a second first, so the JIT's optimised code is what gets timed
                for (var warm = Stopwatch.StartNew(); warm.ElapsedMilliseconds < 500;) Sum(p, floats);
                for (int t = 0; t < 50; t++)
                {
                    long t0 = Stopwatch.GetTimestamp();
                    float sink = 0;
                    for (int k = 0; k < 20; k++) sink += Sum(p, floats);
                    best = Math.Min(best, (Stopwatch.GetTimestamp() - t0) / (double)Stopwatch.Frequency / 20);
                    if (sink == 42f) Console.Write("");
                }
            }
            return floats * 4.0 / best / 1e9;
        }

        // Eight independent sums of whole vectors, read the way the kernels read their weights.
        static unsafe float Sum(float* d, int n)
        {
            int v = Vector<float>.Count, i = 0;
            Vector<float> a0 = default, a1 = default, a2 = default, a3 = default, a4 = default, a5 = default, a6 = default, a7 = default;
            for (; i + 8 * v <= n; i += 8 * v)
            {
                a0 += *(Vector<float>*)(d + i); a1 += *(Vector<float>*)(d + i + v);
                a2 += *(Vector<float>*)(d + i + 2 * v); a3 += *(Vector<float>*)(d + i + 3 * v);
                a4 += *(Vector<float>*)(d + i + 4 * v); a5 += *(Vector<float>*)(d + i + 5 * v);
                a6 += *(Vector<float>*)(d + i + 6 * v); a7 += *(Vector<float>*)(d + i + 7 * v);
            }
            float s = Vector.Dot(a0 + a1 + a2 + a3 + a4 + a5 + a6 + a7, Vector<float>.One);
            for (; i < n; i++) s += d[i];
            return s;
        }
    }
}
