using System;
using System.Diagnostics;
using System.Collections.Generic;
using System.Globalization;
using System.IO;
using System.Text.Json;
using GeoPose.Core;
using GeoPose.Replay;

namespace GeoPose.Demo
{
    /// <summary>
    /// `make demo`: the bundled recording (Tests/Data~/replay.csv, a held-out clip's imaginary
    /// trackers) through the C# runtime with the shipped models, streaming and windowed: timing,
    /// accuracy against the clip's ground truth beside Python's numbers, a BVH per mode and a PNG strip
    /// of predicted vs true skeletons. `replay &lt;trackers.csv&gt; --out &lt;dir&gt;` does the same for any
    /// tracker CSV (no ground truth: a summary JSON of plausibility statistics instead).
    /// </summary>
    static class Program
    {
        const string Usage =
            "usage:\n" +
            "  GeoPose.Demo [--out DIR] [--recording replay.csv] [--truth replay-truth.json] [--models DIR] [--backend managed|onnxruntime] [--smoothing]\n" +
            "      the bundled recording (default Packages/com.geopose.avatar/Tests/Data~/replay.csv) vs its ground truth\n" +
            "  GeoPose.Demo replay TRACKERS.csv --out DIR [--truth TRUTH.json] [--models DIR] [--backend managed|onnxruntime] [--smoothing]\n" +
            "      any tracker CSV (docs: Documentation~/tracker-formats.md); writes BVH, PNG and summary.json per mode\n" +
            "  --backend: which backend writes the files (default managed); the other is timed alongside for comparison";

        static int Main(string[] args)
        {
            CultureInfo.DefaultThreadCurrentCulture = CultureInfo.InvariantCulture;
            CultureInfo.CurrentCulture = CultureInfo.InvariantCulture;
            try { return Run(args); }
            catch (Exception e) when (e is FileNotFoundException || e is InvalidDataException || e is ArgumentException || e is TrackerCsvException || e is DirectoryNotFoundException)
            {
                Console.Error.WriteLine("error: " + e.Message);
                return 2;
            }
        }

        static int Run(string[] args)
        {
            string outDir = null, recording = null, truthPath = null, models = null, backend = Backends.Managed;
            bool smoothing = false, replayVerb = false;
            for (int i = 0; i < args.Length; i++)
            {
                string a = args[i];
                string Value() { if (i + 1 >= args.Length) throw new ArgumentException(a + " needs a value\n" + Usage); return args[++i]; }
                switch (a)
                {
                    case "replay" when i == 0: replayVerb = true; recording = Value(); break;
                    case "--out": outDir = Value(); break;
                    case "--recording": recording = Value(); break;
                    case "--truth": truthPath = Value(); break;
                    case "--models": models = Value(); break;
                    case "--backend": backend = Value(); break;
                    case "--smoothing": smoothing = true; break;
                    case "-h": case "--help": Console.WriteLine(Usage); return 0;
                    default: throw new ArgumentException("unknown argument '" + a + "'\n" + Usage);
                }
            }
            if (replayVerb && outDir == null) throw new ArgumentException("replay needs --out DIR\n" + Usage);
            outDir = Path.GetFullPath(outDir ?? Path.Combine(RepoPaths.Root, "build", "demo"));
            if (!replayVerb)
            {
                recording = recording ?? RepoPaths.ReplayCsv;
                truthPath = truthPath ?? RepoPaths.ReplayTruth;
                if (!File.Exists(recording))
                    throw new FileNotFoundException("the bundled recording is missing: " + recording +
                        "\n  it is derived from a held-out mocap clip by `python3 -m geopose recording --file <clip> --out Tests/Data~ --rate 60`" +
                        " (run inside Training~); or replay any tracker CSV with: GeoPose.Demo replay <trackers.csv> --out <dir>", recording);
                if (!File.Exists(truthPath)) throw new FileNotFoundException("ground truth of the bundled recording is missing: " + truthPath, truthPath);
            }
            if (backend != Backends.Managed && backend != Backends.OnnxRuntime)
                throw new ArgumentException("unknown backend '" + backend + "'\n" + Usage);
            string other = backend == Backends.Managed ? Backends.OnnxRuntime : Backends.Managed;
            string modelDir = models ?? RepoPaths.Models;
            foreach (string m in new[] { ModelPath(modelDir, PoseModelKind.Streaming), ModelPath(modelDir, PoseModelKind.Windowed), Path.Combine(modelDir, RepoPaths.WeightsFileName) })
                if (!File.Exists(m)) throw new FileNotFoundException("model missing: " + m + " (the shipped models live in Packages/com.geopose.avatar/Runtime/Models)", m);
            Directory.CreateDirectory(outDir);

            var errors = new List<TrackerCsvError>();
            var frames = ReplayRunner.ReadCsv(Path.GetFullPath(recording), errors);
            if (frames.Count == 0) throw new InvalidDataException(recording + ": no frames");
            foreach (var e in errors) Console.WriteLine("warning: " + e + " (row replayed as lost tracking)");
            ReplayTruth truth = truthPath != null ? ReplayTruth.Load(Path.GetFullPath(truthPath)) : null;
            if (truth != null && truth.Frames != frames.Count)
                Console.WriteLine("warning: " + truthPath + " has " + truth.Frames + " frames, the recording " + frames.Count + "; accuracy uses the first " + Math.Min(truth.Frames, frames.Count));
            Skeleton skeleton = truth != null ? Skeleton.CanonicalWithOffsets(truth.Offsets) : Skeleton.Canonical();
            var settings = smoothing ? new PipelineSettings() : ReplayRunner.PassThrough();

            Console.WriteLine("GeoPose demo: " + Path.GetFullPath(recording) + " (" + frames.Count + " frames, " +
                (frames[frames.Count - 1].Time - frames[0].Time).ToString("F2") + " s)" + (truth != null ? ", ground truth " + truth.Source : ", no ground truth") +
                ", skeleton " + (truth != null ? "from the truth file" : "default adult") + ", smoothing " + (smoothing ? "on" : "off"));
            Console.WriteLine("one thread; backends: managed = ManagedPoseModel (plain C#, geopose-weights.bytes), onnxruntime = ONNX Runtime CPU (intra-op 1);" +
                " time per frame = Submit + Update: guard, resample, avatar frame, features, inference, decode, FK. Files from " + backend + ".");
            Console.WriteLine();
            Console.WriteLine("| mode | backend | ms/frame mean | p50 | p99 | MPJPE cm (C#) | MPJPE cm (Python) | root PE cm (C#) | root PE cm (Python) | held | NaN |");
            Console.WriteLine("|---|---|---|---|---|---|---|---|---|---|---|");

            using var summary = new MemoryStream();
            using (var json = new Utf8JsonWriter(summary, new JsonWriterOptions { Indented = true }))
            {
                json.WriteStartObject();
                json.WriteString("recording", Path.GetFullPath(recording));
                json.WriteNumber("frames", frames.Count);
                json.WriteNumber("bad_rows", errors.Count);
                json.WriteBoolean("smoothing", smoothing);
                json.WriteString("backend", backend);
                foreach (var kind in new[] { PoseModelKind.Streaming, PoseModelKind.Windowed })
                {
                    string name = kind.ToString().ToLowerInvariant();
                    string model = backend == Backends.Managed ? Path.Combine(modelDir, RepoPaths.WeightsFileName) : ModelPath(modelDir, kind);
                    ReplayResult r = null, o = null;
                    double mean = 0, p50 = 0, p99 = 0, mpjpe = double.NaN, rootPe = double.NaN, otherMean = 0;
                    foreach (string b in new[] { backend, other })
                    {
                        ReplayResult res;
                        using (IPoseModel m = ReplayRunner.Open(b, kind, modelDir))
                        {
                            // warm-up: first calls (ORT's allocation and kernel selection, .NET's tiered JIT
                            // promoting the managed kernels to optimised code) are not per-frame cost
                            var warm = Stopwatch.StartNew();
                            do ReplayRunner.Run(m, skeleton, frames.GetRange(0, Math.Min(120, frames.Count)), settings);
                            while (warm.ElapsedMilliseconds < 600);
                            res = ReplayRunner.Run(m, skeleton, frames, settings);
                        }
                        double bm = 0; foreach (double s in res.FrameSeconds) bm += s; bm = bm / res.Frames * 1000;
                        double b50 = ReplayRunner.Percentile(res.FrameSeconds, 50) * 1000, b99 = ReplayRunner.Percentile(res.FrameSeconds, 99) * 1000;
                        string cMp = "-", pMp = "-", cRp = "-", pRp = "-";
                        double bMp = double.NaN, bRp = double.NaN;
                        if (truth != null)
                        {
                            (bMp, bRp) = PoseMetrics.Mean(res.Positions, truth.Positions, Math.Min(truth.Frames, res.Frames));
                            cMp = bMp.ToString("F3"); cRp = bRp.ToString("F3");
                            if (truth.TryExpected(kind, out var ex)) { pMp = ex.MpjpeCm.ToString("F3"); pRp = ex.RootPeCm.ToString("F3"); }
                        }
                        Console.WriteLine("| " + name + " | " + b + " | " + bm.ToString("F4") + " | " + b50.ToString("F4") + " | " + b99.ToString("F4") + " | " +
                            cMp + " | " + pMp + " | " + cRp + " | " + pRp + " | " + res.HeldFrames + " | " + res.NonFiniteFrames + " |");
                        if (b == backend) { r = res; mean = bm; p50 = b50; p99 = b99; mpjpe = bMp; rootPe = bRp; }
                        else { o = res; otherMean = bm; }
                    }

                    string bvh = Path.Combine(outDir, "geopose-" + name + ".bvh");
                    BvhWriter.Write(bvh, skeleton, r.Positions, r.Rotations);
                    string png = Path.Combine(outDir, "skeletons-" + name + ".png");
                    SkeletonStrip.Save(png, skeleton, r.Positions, truth?.Positions, StripFrames(Math.Min(r.Frames, truth?.Frames ?? r.Frames), 6));

                    json.WriteStartObject(name);
                    json.WriteString("model", model);
                    json.WriteNumber("nan_frames", r.NonFiniteFrames);
                    json.WriteNumber("held_frames", r.HeldFrames);
                    json.WriteNumber("model_calls", r.Stats.ModelCalls);
                    json.WriteNumber("discontinuities", r.Stats.Discontinuities);
                    json.WriteNumber("frames_with_lost_trackers", r.Stats.FramesWithLostTrackers);
                    json.WriteNumber("ms_per_frame_mean", Math.Round(mean, 5));
                    json.WriteNumber("ms_per_frame_p50", Math.Round(p50, 5));
                    json.WriteNumber("ms_per_frame_p99", Math.Round(p99, 5));
                    json.WriteNumber(other + "_ms_per_frame_mean", Math.Round(otherMean, 5));
                    json.WriteNumber(other + "_max_position_difference_m", Math.Round(MaxDifference(r, o), 7));
                    var ph = MotionStats.PelvisHeight(r.Positions);
                    json.WriteNumber("pelvis_height_mean_m", Math.Round(ph.mean, 4));
                    json.WriteNumber("pelvis_height_min_m", Math.Round(ph.min, 4));
                    json.WriteNumber("pelvis_height_max_m", Math.Round(ph.max, 4));
                    var ft = MotionStats.Feet(skeleton, r.Positions);
                    json.WriteNumber("lowest_foot_point_mean_m", Math.Round(ft.meanLowest, 4));
                    json.WriteNumber("floor_penetration_max_m", Math.Round(ft.maxPenetration, 4));
                    json.WriteNumber("foot_contact_fraction", Math.Round(ft.contactFraction, 4));
                    json.WriteNumber("jitter_m_per_s3", Math.Round(MotionStats.Jitter(r.Positions), 2));
                    if (truth != null)
                    {
                        json.WriteNumber("mpjpe_cm", Math.Round(mpjpe, 4));
                        json.WriteNumber("root_pe_cm", Math.Round(rootPe, 4));
                        if (truth.TryExpected(kind, out var ex))
                        {
                            json.WriteNumber("python_mpjpe_cm", Math.Round(ex.MpjpeCm, 4));
                            json.WriteNumber("python_root_pe_cm", Math.Round(ex.RootPeCm, 4));
                        }
                    }
                    json.WriteString("bvh", bvh);
                    json.WriteString("png", png);
                    json.WriteEndObject();
                }
                json.WriteEndObject();
            }
            string summaryPath = Path.Combine(outDir, "summary.json");
            File.WriteAllBytes(summaryPath, summary.ToArray());
            Console.WriteLine();
            Console.WriteLine("wrote " + outDir + ": geopose-{streaming,windowed}.bvh (Blender: File > Import > Motion Capture (.bvh), Y up; right-handed, z negated from Unity),");
            Console.WriteLine("      skeletons-{streaming,windowed}.png (top: front view, bottom: side view; orange = predicted" + (truth != null ? ", blue = truth" : "") + "), summary.json");
            return 0;
        }

        // Largest distance between the two backends' point positions over the replay.
        static double MaxDifference(ReplayResult a, ReplayResult b)
        {
            double m = 0;
            for (int f = 0; f < Math.Min(a.Frames, b.Frames); f++)
                for (int i = 0; i < a.Positions[f].Length; i++)
                    m = Math.Max(m, (a.Positions[f][i] - b.Positions[f][i]).Length);
            return m;
        }

        static string ModelPath(string dir, PoseModelKind k) => Path.Combine(dir, RepoPaths.ModelFileName(k));

        static int[] StripFrames(int frames, int count)
        {
            count = Math.Min(count, frames);
            var r = new int[count];
            for (int i = 0; i < count; i++) r[i] = (int)((i + 0.5) * frames / count);
            return r;
        }
    }
}
