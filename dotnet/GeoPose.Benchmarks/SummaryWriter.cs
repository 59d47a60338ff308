using System;
using System.Collections.Generic;
using System.Linq;
using System.Text;

namespace GeoPose.Benchmarks
{
    /// <summary>The Markdown summary: targets, breakdown, ratios against windowed and the paper, batching, roofline.</summary>
    static class SummaryWriter
    {
        /// <summary>GeoPose's generation time per frame in the paper (RTX 3070, Unity), ms.</summary>
        const double PaperMs = 7.58;
        const string Ort = nameof(Backend.OnnxRuntime), Managed = nameof(Backend.Managed);

        public static string Markdown(List<Row> rows, Roofline.Result roof, bool quick, string[] args, TimeSpan took)
        {
            var sb = new StringBuilder();
            sb.AppendLine("# GeoPose per-frame generation time (C#, one thread): ONNX Runtime and the managed backend");
            sb.AppendLine();
            sb.AppendLine("Command: `dotnet run --project dotnet/GeoPose.Benchmarks -c Release" + (args.Length > 0 ? " -- " + string.Join(" ", args) : "") + "`" +
                (quick ? " (quick: ShortRun, 5 iterations, numbers are indicative)" : "") + "; took " + took.TotalSeconds.ToString("F0") + " s.");
            sb.AppendLine("Machine: " + Environment.ProcessorCount + " logical cores, " + System.Runtime.InteropServices.RuntimeInformation.OSDescription +
                ", .NET " + Environment.Version + ", Vector<float> of " + System.Numerics.Vector<float>.Count + " lanes, fused multiply-add " +
                (GeoPose.Core.VectorMath.FusedMultiplyAdd ? "on" : "off") + "; ONNX Runtime intra-op 1 / inter-op 1, spinning off. " +
                "All rows are BenchmarkDotNet medians (robust to the load spikes of a shared machine), measured in this one process" +
                " (in-process toolchain), so ratios compare like with like even on a loaded machine; absolute numbers move with the load.");
            sb.AppendLine("Backends: **ONNX Runtime** = OrtPoseModel on Runtime/Models/*.onnx; **managed** = ManagedPoseModel (Runtime/Core, plain C#) on" +
                " Runtime/Models/geopose-weights.bytes, windowed with sliding windows on (the default). Same network, parity 1e-4 with PyTorch for both.");
            sb.AppendLine("Paper baseline: GeoPose generation " + PaperMs + " ms per frame (RTX 3070, Unity). One frame = one 60 Hz model tick.");
            sb.AppendLine();

            double Get(string m, string k, string backend, int n = 1) =>
                rows.FirstOrDefault(r => r.Method == m && r.Kind == k && r.Backend == backend && r.Avatars == n)?.MeanNs / 1e6 ?? double.NaN;
            long Alloc(string m, string k, string backend, int n = 1) =>
                rows.FirstOrDefault(r => r.Method == m && r.Kind == k && r.Backend == backend && r.Avatars == n)?.AllocBytes ?? -1;

            double sE = Get("EndToEnd", "Streaming", Ort), wE = Get("EndToEnd", "Windowed", Ort);
            double msE = Get("ManagedEndToEnd", "Streaming", Managed), mwE = Get("ManagedEndToEnd", "Windowed", Managed);
            double s32o = Get("BatchEndToEnd", "Streaming", Ort, 32), s32m = Get("BatchEndToEnd", "Streaming", Managed, 32);
            double w32o = Get("BatchEndToEnd", "Windowed", Ort, 32), w32m = Get("BatchEndToEnd", "Windowed", Managed, 32);

            sb.AppendLine("## Targets (this machine, one thread, end to end)");
            sb.AppendLine();
            sb.AppendLine("| target | ONNX Runtime | managed | met | floor for any float32 implementation here (roofline below) |");
            sb.AppendLine("|---|---|---|---|---|");
            Target(sb, "streaming <= 0.1 ms per frame", sE, msE, 0.1, roof.BoundMs(roof.StreamingMacs));
            Target(sb, "windowed <= 1.5 ms per frame", wE, mwE, 1.5, Math.Min(roof.BoundMs(roof.SlidingMacs), roof.BoundMs(roof.ScratchMacs)));
            Target(sb, "32 avatars batched (streaming) <= 1 ms per frame", s32o, s32m, 1.0, roof.BoundMs(32 * roof.StreamingMacs));
            Target(sb, "32 avatars batched (windowed) <= 1 ms per frame", w32o, w32m, 1.0, roof.BoundMs(32 * roof.SlidingMacs));
            sb.AppendLine();
            sb.AppendLine("The floor is max(multiply-adds x 2 / peak FLOP rate, weight bytes / read bandwidth), both measured in this process: a target whose floor is above it cannot be met by any float32 implementation of this network on this machine's one thread.");
            sb.AppendLine();

            sb.AppendLine("## One avatar: end to end and breakdown (ms per frame)");
            sb.AppendLine();
            sb.AppendLine("| part | streaming | windowed | streaming / windowed | allocated B/op (s / w) |");
            sb.AppendLine("|---|---|---|---|---|");
            var parts = new[]
            {
                ("EndToEnd", Ort, "ONNX Runtime end to end: PosePipeline Submit + Update (guard, resample, frame math, ORT, decode, smoothing, FK)"),
                ("ManagedEndToEnd", Managed, "managed end to end: the same PosePipeline path, managed backend"),
                ("FrameMath", Ort, "avatar frame + features"),
                ("Inference", Ort, "ORT inference (OrtPoseModel call, copies included)"),
                ("ManagedInference", Managed, "managed inference (ManagedPoseModel call; windows sliding by one tick per call)"),
                ("OrtFloor", Ort, "ORT floor: same I/O, trivial graph (per-call overhead)"),
                ("OrtNodeFloor", Ort, "ORT node floor: same I/O, 104 near-empty kernels (per-node dispatch)"),
                ("DecodeFk", Ort, "decode (6D, 18 joints) + FK (22 points)"),
            };
            foreach (var (m, backend, label) in parts)
            {
                double s = Get(m, "Streaming", backend), w = Get(m, "Windowed", backend);
                sb.AppendLine("| " + label + " | " + F(s) + " | " + F(w) + " | " + R(s / w) + " | " + Alloc(m, "Streaming", backend) + " / " + Alloc(m, "Windowed", backend) + " |");
            }
            double sInf = Get("Inference", "Streaming", Ort), sFloor = Get("OrtFloor", "Streaming", Ort), wInf = Get("Inference", "Windowed", Ort), wFloor = Get("OrtFloor", "Windowed", Ort);
            sb.AppendLine("| ORT model math = inference - floor | " + F(sInf - sFloor) + " | " + F(wInf - wFloor) + " | " + R((sInf - sFloor) / (wInf - wFloor)) + " | |");
            sb.AppendLine("| managed / ORT, end to end | " + R(msE / sE) + " | " + R(mwE / wE) + " | | |");
            sb.AppendLine("| managed / ORT, inference | " + R(Get("ManagedInference", "Streaming", Managed) / sInf) + " | " + R(Get("ManagedInference", "Windowed", Managed) / wInf) + " | | |");
            sb.AppendLine();
            sb.AppendLine("These rows run one after another, the interleaved table below side by side; on a machine whose load drifts, a row on which the two tables disagree was hit by a load change: rerun." +
                " Allocated B/op is BenchmarkDotNet's whole-process count (the JIT's tiering thread included), spread over the operations of an iteration;" +
                " the per-thread tests (AllocationTests, OrtAllocationTests) measure the frame path itself: 0 bytes over 10,000 frames for both backends." +
                " All timings are steady state with the weights warm in this core's caches; in an application whose frame evicts them, add their reload.");
            sb.AppendLine();

            sb.AppendLine("## Against the paper's " + PaperMs + " ms per frame and the windowed mode");
            sb.AppendLine();
            sb.AppendLine("| backend | mode | ms per frame | paper / this (speed-up) | this / windowed (same backend) |");
            sb.AppendLine("|---|---|---|---|---|");
            sb.AppendLine("| ONNX Runtime | streaming | " + F(sE) + " | " + R(PaperMs / sE) + "x | " + R(sE / wE) + " |");
            sb.AppendLine("| ONNX Runtime | windowed | " + F(wE) + " | " + R(PaperMs / wE) + "x | 1.00 |");
            sb.AppendLine("| managed | streaming | " + F(msE) + " | " + R(PaperMs / msE) + "x | " + R(msE / mwE) + " |");
            sb.AppendLine("| managed | windowed | " + F(mwE) + " | " + R(PaperMs / mwE) + "x | 1.00 |");
            sb.AppendLine();

            sb.AppendLine("## Batched avatars: N avatars in one model call per frame");
            sb.AppendLine();
            sb.AppendLine("| backend | mode | N | end to end ms per frame | ms per avatar | per-avatar vs N = 1 | inference only ms | paper / per-frame | allocated B/op |");
            sb.AppendLine("|---|---|---|---|---|---|---|---|---|");
            foreach (string backend in new[] { Ort, Managed })
                foreach (string k in new[] { "Streaming", "Windowed" })
                {
                    double one = Get("BatchEndToEnd", k, backend, 1);
                    foreach (int n in new[] { 1, 8, 32 })
                    {
                        double e = Get("BatchEndToEnd", k, backend, n);
                        sb.AppendLine("| " + (backend == Ort ? "ONNX Runtime" : "managed") + " | " + k.ToLowerInvariant() + " | " + n + " | " + F(e) + " | " + F(e / n) + " | " +
                            R((e / n) / one) + " | " + F(Get("BatchInference", k, backend, n)) + " | " + R(PaperMs / e) + "x | " + Alloc("BatchEndToEnd", k, backend, n) + " |");
                    }
                }
            sb.AppendLine();

            sb.AppendLine("## Roofline: the floor under any float32 implementation on this machine");
            sb.AppendLine();
            sb.AppendLine("Measured in this process: peak " + roof.PeakGflops.ToString("F1") + " GFLOP/s (ten independent Vector<float> multiply-add chains, VectorMath.Mad), read bandwidth " +
                roof.ReadGBps.ToString("F1") + " GB/s (summing a buffer of the weights' size, " + (roof.WeightBytes / 1e6).ToString("F2") + " MB). Multiply-adds counted from the weights file.");
            sb.AppendLine();
            sb.AppendLine("| work per frame | multiply-adds | compute floor ms | weight-streaming floor ms | floor ms | managed measured ms (end to end) | measured / floor |");
            sb.AppendLine("|---|---|---|---|---|---|---|");
            Roof(sb, "streaming, 1 avatar", roof.StreamingMacs, roof, msE);
            Roof(sb, "windowed, 1 avatar, sliding (35 staggered sequences, one step)", roof.SlidingMacs, roof, mwE);
            Roof(sb, "windowed, 1 avatar, from scratch (35 frames)", roof.ScratchMacs, roof, double.NaN);
            Roof(sb, "streaming, 32 avatars", 32 * roof.StreamingMacs, roof, s32m);
            Roof(sb, "windowed, 32 avatars, sliding", 32 * roof.SlidingMacs, roof, w32m);
            sb.AppendLine();
            sb.AppendLine("At batch 1 the streaming step is bound by streaming its weights from cache (every weight is used once per call); batched and windowed work is bound by the multiply-adds. ONNX Runtime's own floor (per call and per node) is in the breakdown above and the profiler table below.");
            return sb.ToString();
        }

        /// <summary>The avatar driver's section: targets, the ratio to the model alone, allocation.</summary>
        public static string DriverMarkdown(List<Row> rows)
        {
            double Get(string m) => rows.FirstOrDefault(r => r.Method == m && r.Backend == Managed)?.MeanNs / 1e6 ?? double.NaN;
            long Alloc(string m) => rows.FirstOrDefault(r => r.Method == m && r.Backend == Managed)?.AllocBytes ?? -1;
            double one = Get("DriverStreaming"), model = Get("DriverModelAlone"), solve = Get("DriverSolveAlone");
            double crowd = Get("DriverCrowd32"), crowdModel = Get("DriverCrowd32ModelAlone");
            var sb = new StringBuilder();
            sb.AppendLine("## The avatar driver (managed backend, streaming, one thread)");
            sb.AppendLine();
            sb.AppendLine("AvatarDriver with the component's defaults: calibration, input scaling, guard, resampler, input smoothing, model, decode, output smoothing, FK and the retarget solve (head shift, arm IK, ground contact, foot lock, floor clamp) on the canonical rig; DriverBenchmarks. Allocated B/op is BenchmarkDotNet's count: for an operation of a millisecond a quick run makes few operations per iteration, and the count then shows the harness's own allocations; `AvatarDriverTests.TheDriverAllocatesNothingPerFrame` counts the bytes of 600 frames of 1 and of " + DriverBenchmarks.Crowd + " avatars directly, and asserts 0.");
            sb.AppendLine();
            sb.AppendLine("| case | ms per frame | target | met | model alone, ms | driver / model | allocated B/op |");
            sb.AppendLine("|---|---|---|---|---|---|---|");
            sb.AppendLine("| 1 avatar | " + F(one) + " | <= 0.1 | " + Met(one, 0.1) + " | " + F(model) + " | " + R(one / model) + " | " + Alloc("DriverStreaming") + " |");
            sb.AppendLine("| " + DriverBenchmarks.Crowd + " avatars (one batched call + " + DriverBenchmarks.Crowd + " solves) | " + F(crowd) + " | <= 2 | " + Met(crowd, 2.0) + " | " + F(crowdModel) + " | " + R(crowd / crowdModel) + " | " + Alloc("DriverCrowd32") + " |");
            sb.AppendLine("| the retarget solve alone (1 avatar) | " + F(solve) + " | | | | | " + Alloc("DriverSolveAlone") + " |");
            return sb.ToString();
        }

        static string Met(double ms, double limit) => double.IsNaN(ms) ? "not measured" : ms <= limit ? "yes" : "no (" + R(ms / limit) + "x)";

        static void Target(StringBuilder sb, string what, double ort, double managed, double limit, double floor)
        {
            double best = Math.Min(double.IsNaN(ort) ? double.MaxValue : ort, double.IsNaN(managed) ? double.MaxValue : managed);
            string met = best == double.MaxValue ? "not measured" : best <= limit ? "yes" : "no (" + R(best / limit) + "x the target)";
            string feasible = floor > limit ? F(floor) + " ms: above the target, out of reach here" : F(floor) + " ms";
            sb.AppendLine("| " + what + " | " + F(ort) + " ms | " + F(managed) + " ms | " + met + " | " + feasible + " |");
        }

        static void Roof(StringBuilder sb, string what, double macs, Roofline.Result r, double measured) =>
            sb.AppendLine("| " + what + " | " + (macs / 1e6).ToString("F2") + " M | " + F(r.ComputeMs(macs)) + " | " + F(r.MemoryMs) + " | " + F(r.BoundMs(macs)) + " | " +
                F(measured) + " | " + R(measured / r.BoundMs(macs)) + " |");

        static string F(double ms) => double.IsNaN(ms) ? "-" : ms < 0.1 ? ms.ToString("F4") : ms.ToString("F3");
        static string R(double r) => double.IsNaN(r) || double.IsInfinity(r) ? "-" : r.ToString("F2");
    }
}
