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
        static List<Row> Rows(Summary[] summaries)
        {
            var results = new List<Row>();
            foreach (var s in summaries)
                foreach (BenchmarkReport r in s.Reports)
                {
                    if (r.ResultStatistics == null) continue;
                    var p = r.BenchmarkCase.Parameters;
                    var type = r.BenchmarkCase.Descriptor.Type;
                    bool batched = type == typeof(BatchBenchmarks);
                    bool driver = type == typeof(DriverBenchmarks);
                    results.Add(new Row
                    {
                        Method = r.BenchmarkCase.Descriptor.WorkloadMethodDisplayInfo,
                        Kind = driver ? nameof(GeoPose.Core.PoseModelKind.Streaming) : p["Kind"].ToString(),
                        Backend = batched ? p["Backend"].ToString()
                            : type == typeof(ManagedFrameBenchmarks) || driver ? nameof(Backend.Managed) : nameof(Backend.OnnxRuntime),
                        Avatars = batched ? (int)p["Avatars"] : 1,
                        MeanNs = r.ResultStatistics.Median,
                        ErrorNs = r.ResultStatistics.StandardError,
                        AllocBytes = r.GcStats.GetBytesAllocatedPerOperation(r.BenchmarkCase) ?? -1,
                    });
                }
            return results;
        }

        static int Main(string[] args)
        {
            CultureInfo.CurrentCulture = CultureInfo.InvariantCulture;
            bool quick = false, profileOnly = false, driverOnly = false;
            string summaryPath = null, artifacts = null;
            for (int i = 0; i < args.Length; i++)
            {
                switch (args[i])
                {
                    case "--quick": quick = true; break;
                    case "--summary": summaryPath = args[++i]; break;
                    case "--artifacts": artifacts = args[++i]; break;
                    case "--profile-only": profileOnly = true; break;
                    case "--driver-only": driverOnly = true; break;
                    default:
                        Console.Error.WriteLine("unknown argument '" + args[i] + "'\nusage: GeoPose.Benchmarks [--quick] [--summary FILE.md] [--artifacts DIR] [--profile-only] [--driver-only]");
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
            if (driverOnly)
            {
                // The avatar driver's rows alone (its section of the summary), without the ORT tables.
                var rows = Rows(BenchmarkRunner.Run(new[] { typeof(DriverBenchmarks) }, config));
                Directory.CreateDirectory(Path.GetDirectoryName(summaryPath));
                string dmd = "# GeoPose avatar driver per-frame time (C#, one thread)\n\nCommand: `dotnet run --project dotnet/GeoPose.Benchmarks -c Release -- " + string.Join(" ", args) + "`" +
                    (quick ? " (quick: ShortRun, 5 iterations, numbers are indicative)" : "") + "; took " + (DateTime.UtcNow - started).TotalSeconds.ToString("F0") + " s.\n\n" + SummaryWriter.DriverMarkdown(rows);
                File.WriteAllText(summaryPath, dmd);
                Console.WriteLine();
                Console.WriteLine(dmd);
                Console.WriteLine("summary written to " + summaryPath);
                return rows.Count == 0 ? 1 : 0;
            }
            // Interleaved and profiler tables first: they also take the process's first ORT sessions
            // (which measured several times slower inside BenchmarkDotNet when they came first).
            Roofline.Result roof = Roofline.Measure();
            string interleaved = Interleaved.Markdown(quick ? 15 : 40, 5.0);
            string profile = OrtProfile.Markdown(quick ? 200 : 1000, Path.Combine(artifacts, "ort-profile"));
            var results = Rows(BenchmarkRunner.Run(new[] { typeof(FrameBenchmarks), typeof(ManagedFrameBenchmarks), typeof(BatchBenchmarks), typeof(DriverBenchmarks) }, config));
            Directory.CreateDirectory(Path.GetDirectoryName(summaryPath));
            string md = SummaryWriter.Markdown(results, roof, quick, args, DateTime.UtcNow - started) + Environment.NewLine + SummaryWriter.DriverMarkdown(results) + Environment.NewLine + interleaved + profile;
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
