using System;
using System.Collections.Generic;
using System.IO;
using System.Linq;
using System.Text;
using System.Text.Json;
using GeoPose.Core;
using GeoPose.OnnxRuntime;
using GeoPose.Replay;

namespace GeoPose.Benchmarks
{
    /// <summary>
    /// Where an ORT call's time goes, from ONNX Runtime's own profiler: per call, the session's
    /// model_run time, the summed kernel time of each op type, and the rest (graph executor, per-node
    /// dispatch, I/O binding) = model_run - sum of kernels. Runs outside BenchmarkDotNet (profiling
    /// adds its own cost, so only the shares are meant, not the absolute times).
    /// </summary>
    static class OrtProfile
    {
        public static string Markdown(int calls, string dir)
        {
            var sb = new StringBuilder();
            sb.AppendLine("## Inside one ORT call (ONNX Runtime profiler, " + calls + " calls per mode, batch 1)");
            sb.AppendLine();
            sb.AppendLine("| mode | op type | nodes | µs per call | share of model_run |");
            sb.AppendLine("|---|---|---|---|---|");
            Directory.CreateDirectory(dir);
            foreach (var kind in new[] { PoseModelKind.Streaming, PoseModelKind.Windowed })
            {
                string prefix = Path.Combine(dir, "ort-profile-" + kind.ToString().ToLowerInvariant());
                string file;
                using (var m = OrtPoseModel.Load(RepoPaths.ModelFor(kind), 1, new OrtPoseModelOptions { ProfilePrefix = prefix }))
                {
                    var w = kind == PoseModelKind.Windowed;
                    var x = new float[(w ? ModelShape.Window : 1) * m.Constants.FeatureSize];
                    var rng = new Random(2);
                    for (int i = 0; i < x.Length; i++) x[i] = (float)(rng.NextDouble() - 0.5);
                    var y = new float[ModelShape.OutputSize];
                    var st = new StreamingState(1);
                    for (int i = 0; i < calls; i++)
                    {
                        if (w) m.RunWindowed(1, x, y);
                        else m.RunStreaming(1, x, st.H, st.C, y, st.HOut, st.COut);
                    }
                    file = m.EndProfiling();
                }
                var (run, ops) = Parse(file, calls);
                string name = kind.ToString().ToLowerInvariant();
                double kernels = 0;
                foreach (var (op, nodes, us) in ops.OrderByDescending(o => o.us))
                {
                    kernels += us;
                    sb.AppendLine("| " + name + " | " + op + " | " + nodes + " | " + us.ToString("F1") + " | " + (us / run * 100).ToString("F0") + "% |");
                }
                sb.AppendLine("| " + name + " | **outside kernels** (executor, dispatch, binding) | | " + (run - kernels).ToString("F1") + " | " + ((run - kernels) / run * 100).ToString("F0") + "% |");
                sb.AppendLine("| " + name + " | **model_run total** | | " + run.ToString("F1") + " | 100% |");
                try { File.Delete(file); } catch (IOException) { }
            }
            sb.AppendLine();
            return sb.ToString();
        }

        /// <summary>(mean model_run µs, per op type (nodes, mean kernel µs per call)) over the last calls - warm-up runs.</summary>
        static (double run, List<(string op, int nodes, double us)> ops) Parse(string file, int calls)
        {
            using var doc = JsonDocument.Parse(File.ReadAllBytes(file));
            var runs = new List<double>();
            var perOp = new Dictionary<string, (HashSet<string> nodes, double us)>();
            foreach (var e in doc.RootElement.EnumerateArray())
            {
                if (!e.TryGetProperty("cat", out var cat) || !e.TryGetProperty("dur", out var dur)) continue;
                string n = e.GetProperty("name").GetString();
                if (cat.GetString() == "Session" && n == "model_run") runs.Add(dur.GetDouble());
                else if (cat.GetString() == "Node" && n.EndsWith("_kernel_time", StringComparison.Ordinal))
                {
                    string op = e.TryGetProperty("args", out var a) && a.TryGetProperty("op_name", out var o) ? o.GetString() : "?";
                    if (!perOp.TryGetValue(op, out var v)) v = (new HashSet<string>(), 0);
                    v.nodes.Add(n);
                    v.us += dur.GetDouble();
                    perOp[op] = v;
                }
            }
            // kernel sums are over every run: divide by the runs recorded
            int count = Math.Max(1, runs.Count);
            double meanRun = runs.Count > 0 ? runs.Average() : double.NaN;
            return (meanRun, perOp.Select(kv => (kv.Key, kv.Value.nodes.Count, kv.Value.us / count)).ToList());
        }
    }
}
