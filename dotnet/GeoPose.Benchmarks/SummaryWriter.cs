using System;
using System.Collections.Generic;
using System.Linq;
using System.Text;

namespace GeoPose.Benchmarks
{
    /// <summary>The Markdown summary: breakdown, ratios against windowed and the paper, batching, targets.</summary>
    static class SummaryWriter
    {
        /// <summary>GeoPose's generation time per frame in the paper (RTX 3070, Unity), ms.</summary>
        const double PaperMs = 7.58;

        public static string Markdown(List<Row> rows, bool quick, string[] args, TimeSpan took)
        {
            var sb = new StringBuilder();
            sb.AppendLine("# GeoPose per-frame generation time (C#, ONNX Runtime CPU, one thread)");
            sb.AppendLine();
            sb.AppendLine("Command: `dotnet run --project dotnet/GeoPose.Benchmarks -c Release" + (args.Length > 0 ? " -- " + string.Join(" ", args) : "") + "`" +
                (quick ? " (quick: ShortRun, 5 iterations, numbers are indicative)" : "") + "; took " + took.TotalSeconds.ToString("F0") + " s.");
            sb.AppendLine("Machine: " + Environment.ProcessorCount + " logical cores, " + System.Runtime.InteropServices.RuntimeInformation.OSDescription +
                ", .NET " + Environment.Version + ", ONNX Runtime intra-op 1 / inter-op 1, spinning off. All rows are BenchmarkDotNet medians (robust to the load spikes of a shared machine), measured in this one process" +
                " (in-process toolchain), so ratios compare like with like even on a loaded machine; absolute numbers move with the load.");
            sb.AppendLine("Paper baseline: GeoPose generation " + PaperMs + " ms per frame (RTX 3070, Unity). One frame = one 60 Hz model tick.");
            sb.AppendLine();

            double Get(string m, string k, int n = 1) => rows.FirstOrDefault(r => r.Method == m && r.Kind == k && r.Avatars == n)?.MeanNs / 1e6 ?? double.NaN;
            long Alloc(string m, string k, int n = 1) => rows.FirstOrDefault(r => r.Method == m && r.Kind == k && r.Avatars == n)?.AllocBytes ?? -1;

            sb.AppendLine("## One avatar: end to end and breakdown (ms per frame)");
            sb.AppendLine();
            sb.AppendLine("| part | streaming | windowed | streaming / windowed | allocated B/op (s / w) |");
            sb.AppendLine("|---|---|---|---|---|");
            var parts = new[]
            {
                ("EndToEnd", "end to end: PosePipeline Submit + Update (guard, resample, frame math, ORT, decode, smoothing, FK)"),
                ("FrameMath", "avatar frame + features"),
                ("Inference", "ORT inference (OrtPoseModel call, copies included)"),
                ("OrtFloor", "ORT floor: same I/O, trivial graph (per-call overhead)"),
                ("OrtNodeFloor", "ORT node floor: same I/O, 104 near-empty kernels (per-node dispatch)"),
                ("DecodeFk", "decode (6D, 18 joints) + FK (22 points)"),
            };
            foreach (var (m, label) in parts)
            {
                double s = Get(m, "Streaming"), w = Get(m, "Windowed");
                sb.AppendLine("| " + label + " | " + F(s) + " | " + F(w) + " | " + R(s / w) + " | " + Alloc(m, "Streaming") + " / " + Alloc(m, "Windowed") + " |");
            }
            double sInf = Get("Inference", "Streaming"), sFloor = Get("OrtFloor", "Streaming"), wInf = Get("Inference", "Windowed"), wFloor = Get("OrtFloor", "Windowed");
            sb.AppendLine("| model math = inference - floor | " + F(sInf - sFloor) + " | " + F(wInf - wFloor) + " | " + R((sInf - sFloor) / (wInf - wFloor)) + " | |");
            sb.AppendLine();
            double sE = Get("EndToEnd", "Streaming"), wE = Get("EndToEnd", "Windowed");
            sb.AppendLine("These rows run one after another, the interleaved table below side by side; on a machine whose load drifts, a row on which the two tables disagree was hit by a load change: rerun.");
            sb.AppendLine();
            sb.AppendLine("## Against the paper's " + PaperMs + " ms per frame");
            sb.AppendLine();
            sb.AppendLine("| mode | ms per frame | paper / this (speed-up) | this / windowed |");
            sb.AppendLine("|---|---|---|---|");
            sb.AppendLine("| streaming | " + F(sE) + " | " + R(PaperMs / sE) + "x | " + R(sE / wE) + " |");
            sb.AppendLine("| windowed | " + F(wE) + " | " + R(PaperMs / wE) + "x | 1.00 |");
            sb.AppendLine();

            sb.AppendLine("## Batched avatars: N avatars in one model call per frame");
            sb.AppendLine();
            sb.AppendLine("| mode | N | end to end ms per frame | ms per avatar | per-avatar vs N = 1 | inference only ms | paper / per-frame | allocated B/op |");
            sb.AppendLine("|---|---|---|---|---|---|---|---|");
            foreach (string k in new[] { "Streaming", "Windowed" })
            {
                double one = Get("BatchEndToEnd", k, 1);
                foreach (int n in new[] { 1, 8, 32 })
                {
                    double e = Get("BatchEndToEnd", k, n);
                    sb.AppendLine("| " + k.ToLowerInvariant() + " | " + n + " | " + F(e) + " | " + F(e / n) + " | " + R((e / n) / one) + " | " +
                        F(Get("BatchInference", k, n)) + " | " + R(PaperMs / e) + "x | " + Alloc("BatchEndToEnd", k, n) + " |");
                }
            }
            sb.AppendLine();
            sb.AppendLine("## Targets (this machine, one thread)");
            sb.AppendLine();
            sb.AppendLine("| target | measured | met |");
            sb.AppendLine("|---|---|---|");
            Target(sb, "streaming <= 0.1 ms per frame end to end", sE, 0.1);
            Target(sb, "windowed <= 1.5 ms per frame end to end", wE, 1.5);
            Target(sb, "32 avatars batched (streaming) <= 1 ms per frame", Get("BatchEndToEnd", "Streaming", 32), 1.0);
            Target(sb, "32 avatars batched (windowed) <= 1 ms per frame", Get("BatchEndToEnd", "Windowed", 32), 1.0);
            sb.AppendLine();
            sb.AppendLine("Where a target is missed, the breakdown above says which part: the ORT floor row is what any" +
                " ONNX Runtime call of this I/O costs before a single multiply, so `floor / end to end` is the share no" +
                " C# change can remove.");
            return sb.ToString();
        }

        static void Target(StringBuilder sb, string what, double ms, double limit) =>
            sb.AppendLine("| " + what + " | " + F(ms) + " ms | " + (double.IsNaN(ms) ? "not measured" : ms <= limit ? "yes" : "no (" + R(ms / limit) + "x the target)") + " |");

        static string F(double ms) => double.IsNaN(ms) ? "-" : ms < 0.1 ? ms.ToString("F4") : ms.ToString("F3");
        static string R(double r) => double.IsNaN(r) || double.IsInfinity(r) ? "-" : r.ToString("F2");
        static string P(double r) => double.IsNaN(r) ? "-" : (r * 100).ToString("F0") + "%";
    }
}
