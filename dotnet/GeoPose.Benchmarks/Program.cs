using System;
using System.Collections.Generic;
using System.Globalization;
using System.IO;
using BenchmarkDotNet.Columns;
using BenchmarkDotNet.Configs;
using BenchmarkDotNet.Diagnosers;
using BenchmarkDotNet.Exporters;
using BenchmarkDotNet.Jobs;
using BenchmarkDotNet.Loggers;
using BenchmarkDotNet.Reports;
using BenchmarkDotNet.Running;
using BenchmarkDotNet.Toolchains.InProcess.Emit;
using Perfolizer.Horology;
using GeoPose.Replay;

namespace GeoPose.Benchmarks
{
    /// <summary>
    /// `dotnet run --project dotnet/GeoPose.Benchmarks -c Release -- [--quick] [--summary FILE] [--artifacts DIR]`.
    /// All benchmarks run in this one process (in-process toolchain), so the ratios in the summary
    /// compare numbers measured side by side under the same machine load.
    /// </summary>
    static class Program
    {
        static int Main(string[] args)
        {
            CultureInfo.CurrentCulture = CultureInfo.InvariantCulture;
            bool quick = false, profileOnly = false;
            string summaryPath = null, artifacts = null;
            for (int i = 0; i < args.Length; i++)
            {
                switch (args[i])
                {
                    case "--quick": quick = true; break;
                    case "--summary": summaryPath = args[++i]; break;
                    case "--artifacts": artifacts = args[++i]; break;
                    case "--profile-only": profileOnly = true; break;
                    default:
                        Console.Error.WriteLine("unknown argument '" + args[i] + "'\nusage: GeoPose.Benchmarks [--quick] [--summary FILE.md] [--artifacts DIR] [--profile-only]");
                        return 2;
                }
            }
            string root = RepoPaths.Root;
            artifacts = Path.GetFullPath(artifacts ?? Path.Combine(root, "build", "bench", "artifacts"));
            summaryPath = Path.GetFullPath(summaryPath ?? Path.Combine(root, "build", "bench", "summary.md"));

            if (profileOnly)
            {
                var rf = Roofline.Measure();
                Console.WriteLine($"peak {rf.PeakGflops:F1} GFLOP/s, read {rf.ReadGBps:F1} GB/s over {rf.WeightBytes / 1e6:F2} MB; MACs streaming {rf.StreamingMacs:F0}, sliding {rf.SlidingMacs:F0}, scratch {rf.ScratchMacs:F0}");
                Console.WriteLine(Interleaved.Markdown(quick ? 15 : 40, 5.0));
                Console.WriteLine(OrtProfile.Markdown(quick ? 200 : 1000, Path.Combine(artifacts, "ort-profile")));
                return 0;
            }
            Job job = quick
                ? Job.ShortRun.WithWarmupCount(2).WithIterationCount(5).WithIterationTime(TimeInterval.FromMilliseconds(80))
                : Job.Default.WithWarmupCount(6).WithIterationCount(20).WithIterationTime(TimeInterval.FromMilliseconds(250));
            job = job.WithLaunchCount(1).WithToolchain(InProcessEmitToolchain.Instance).WithId(quick ? "quick" : "full");
            var config = ManualConfig.CreateEmpty()
                .AddJob(job)
                .AddLogger(ConsoleLogger.Default)
                .AddColumnProvider(DefaultColumnProviders.Instance)
                .AddDiagnoser(MemoryDiagnoser.Default)
                .AddExporter(MarkdownExporter.GitHub)
                .WithArtifactsPath(artifacts)
                .WithOptions(ConfigOptions.JoinSummary);

            var started = DateTime.UtcNow;
            // Interleaved and profiler tables first: they also take the process's first ORT sessions
            // (which measured several times slower inside BenchmarkDotNet when they came first).
            Roofline.Result roof = Roofline.Measure();
            string interleaved = Interleaved.Markdown(quick ? 15 : 40, 5.0);
            string profile = OrtProfile.Markdown(quick ? 200 : 1000, Path.Combine(artifacts, "ort-profile"));
            Summary[] summaries = BenchmarkRunner.Run(new[] { typeof(FrameBenchmarks), typeof(ManagedFrameBenchmarks), typeof(BatchBenchmarks) }, config);
            var results = new List<Row>();
            foreach (var s in summaries)
                foreach (BenchmarkReport r in s.Reports)
                {
                    if (r.ResultStatistics == null) continue;
                    var p = r.BenchmarkCase.Parameters;
                    bool batched = r.BenchmarkCase.Descriptor.Type == typeof(BatchBenchmarks);
                    results.Add(new Row
                    {
                        Method = r.BenchmarkCase.Descriptor.WorkloadMethodDisplayInfo,
                        Kind = p["Kind"].ToString(),
                        Backend = batched ? p["Backend"].ToString()
                            : r.BenchmarkCase.Descriptor.Type == typeof(ManagedFrameBenchmarks) ? nameof(Backend.Managed) : nameof(Backend.OnnxRuntime),
                        Avatars = batched ? (int)p["Avatars"] : 1,
                        MeanNs = r.ResultStatistics.Median,
                        ErrorNs = r.ResultStatistics.StandardError,
                        AllocBytes = r.GcStats.GetBytesAllocatedPerOperation(r.BenchmarkCase) ?? -1,
                    });
                }
            Directory.CreateDirectory(Path.GetDirectoryName(summaryPath));
            string md = SummaryWriter.Markdown(results, roof, quick, args, DateTime.UtcNow - started) + Environment.NewLine + interleaved + profile;
            File.WriteAllText(summaryPath, md);
            Console.WriteLine();
            Console.WriteLine(md);
            Console.WriteLine("summary written to " + summaryPath + "; BenchmarkDotNet artifacts in " + artifacts);
            return results.Count == 0 ? 1 : 0;
        }
    }

    sealed class Row
    {
        public string Method, Kind, Backend;
        public int Avatars;
        public double MeanNs, ErrorNs;
        public long AllocBytes;
    }
}
