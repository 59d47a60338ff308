using System;
using System.Collections.Generic;
using System.Diagnostics;
using System.Text;
using GeoPose.Core;

namespace GeoPose.Benchmarks
{
    /// <summary>
    /// The breakdown measured interleaved: in every round each part runs for a few milliseconds, in
    /// a rotating order, and the median over rounds is kept. A machine whose load changes from minute
    /// to minute (other jobs training on the same 2 cores) then shifts every part alike, so the ratios
    /// between rows hold even where BenchmarkDotNet's sequential absolute numbers drift.
    /// </summary>
    static class Interleaved
    {
        const double PaperMs = 7.58;

        public static string Markdown(int rounds, double sliceMs)
        {
            var parts = new (string label, string key)[]
            {
                ("end to end (PosePipeline Submit + Update, default settings)", "EndToEnd"),
                ("ORT inference (OrtPoseModel call)", "Inference"),
                ("managed end to end (same pipeline, ManagedPoseModel)", "ManagedEndToEnd"),
                ("managed inference (ManagedPoseModel call)", "ManagedInference"),
                ("ORT floor: trivial graph, same I/O", "OrtFloor"),
                ("ORT node floor: same I/O, 104 near-empty kernels", "OrtNodeFloor"),
                ("avatar frame + features", "FrameMath"),
                ("decode + FK", "DecodeFk"),
            };
            var medians = new Dictionary<(PoseModelKind, string), double>();
            foreach (var kind in new[] { PoseModelKind.Streaming, PoseModelKind.Windowed })
            {
                var b = new FrameBenchmarks { Kind = kind };
                b.Setup();
                var m = new ManagedFrameBenchmarks { Kind = kind };
                m.Setup();
                var fns = new Func<double>[]
                {
                    () => b.EndToEnd(), () => b.Inference(), () => m.EndToEnd(), () => m.Inference(),
                    () => b.OrtFloor(), () => b.OrtNodeFloor(), () => b.FrameMath(), () => b.DecodeFk(),
                };
                // Half a second of each part first: .NET's tiered JIT promotes the hot methods to
                // optimised code in the background, and a part measured before that is measured slow.
                foreach (var f in fns)
                    for (long t0 = Stopwatch.GetTimestamp(); (Stopwatch.GetTimestamp() - t0) * 1000.0 / Stopwatch.Frequency < 500;) f();
                var ops = new int[fns.Length];
                for (int i = 0; i < fns.Length; i++) ops[i] = Calibrate(fns[i], sliceMs);
                var samples = new List<double>[fns.Length];
                for (int i = 0; i < fns.Length; i++) samples[i] = new List<double>();
                for (int r = 0; r < rounds; r++)
                    for (int k = 0; k < fns.Length; k++)
                    {
                        int i = (k + r) % fns.Length;
                        samples[i].Add(Time(fns[i], ops[i]));
                    }
                for (int i = 0; i < fns.Length; i++) medians[(kind, parts[i].key)] = Median(samples[i]);
                b.Cleanup();
                m.Cleanup();
            }
            double M(PoseModelKind k, string key) => medians[(k, key)];
            var sb = new StringBuilder();
            sb.AppendLine("## Interleaved breakdown (" + rounds + " rounds of ~" + sliceMs + " ms per part, median; ms per frame)");
            sb.AppendLine();
            sb.AppendLine("| part | streaming | share of streaming end to end | windowed | share of windowed end to end | streaming / windowed |");
            sb.AppendLine("|---|---|---|---|---|---|");
            double se = M(PoseModelKind.Streaming, "EndToEnd"), we = M(PoseModelKind.Windowed, "EndToEnd");
            foreach (var (label, key) in parts)
            {
                double s = M(PoseModelKind.Streaming, key), w = M(PoseModelKind.Windowed, key);
                sb.AppendLine("| " + label + " | " + F(s) + " | " + P(s / se) + " | " + F(w) + " | " + P(w / we) + " | " + (s / w).ToString("F3") + " |");
            }
            double sm = M(PoseModelKind.Streaming, "Inference") - M(PoseModelKind.Streaming, "OrtNodeFloor");
            double wm = M(PoseModelKind.Windowed, "Inference") - M(PoseModelKind.Windowed, "OrtNodeFloor");
            sb.AppendLine("| model math beyond the node floor (inference - node floor) | " + F(sm) + " | " + P(sm / se) + " | " + F(wm) + " | " + P(wm / we) + " | " + (sm / wm).ToString("F3") + " |");
            sb.AppendLine();
            double mse = M(PoseModelKind.Streaming, "ManagedEndToEnd"), mwe = M(PoseModelKind.Windowed, "ManagedEndToEnd");
            sb.AppendLine("Shares are of the ONNX Runtime end to end. Against the paper's " + PaperMs + " ms per frame: ONNX Runtime streaming " + (PaperMs / se).ToString("F1") + "x faster, windowed " +
                (PaperMs / we).ToString("F1") + "x; managed streaming " + (PaperMs / mse).ToString("F1") + "x, windowed " + (PaperMs / mwe).ToString("F1") +
                "x. Managed / ONNX Runtime end to end: streaming " + (mse / se).ToString("F2") + ", windowed " + (mwe / we).ToString("F2") + ".");
            sb.AppendLine();
            return sb.ToString();
        }

        static int Calibrate(Func<double> f, double sliceMs)
        {
            for (int i = 0; i < 3; i++) f();
            long t0 = Stopwatch.GetTimestamp();
            int n = 0;
            while ((Stopwatch.GetTimestamp() - t0) * 1000.0 / Stopwatch.Frequency < sliceMs) { f(); n++; }
            return Math.Max(1, n);
        }

        static double Time(Func<double> f, int ops)
        {
            long t0 = Stopwatch.GetTimestamp();
            for (int i = 0; i < ops; i++) f();
            return (Stopwatch.GetTimestamp() - t0) * 1000.0 / Stopwatch.Frequency / ops;
        }

        static double Median(List<double> v) { v.Sort(); return v.Count % 2 == 1 ? v[v.Count / 2] : 0.5 * (v[v.Count / 2 - 1] + v[v.Count / 2]); }
        static string F(double ms) => ms < 0.1 ? ms.ToString("F4") : ms.ToString("F3");
        static string P(double r) => (r * 100).ToString("F1") + "%";
    }
}
