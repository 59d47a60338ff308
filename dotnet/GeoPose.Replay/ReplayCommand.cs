using System;
using System.Collections.Generic;
using System.Diagnostics;
using System.Globalization;
using System.IO;
using System.Text.Json;
using GeoPose.Core;

namespace GeoPose.Replay
{
    /// <summary>
    /// `GeoPose.Demo replay` and `make demo`: a tracker recording through the avatar driver with the
    /// component's defaults, per mode a BVH, a timeline and a skeleton strip, and one summary.json.
    /// Every problem is a named message on the error stream and an exit code, never a stack trace:
    /// 0 done; 2 bad arguments or input, checked before anything is computed; 3 outputs written but
    /// of doubtful quality (see the WARNING lines and summary.json's warnings and
    /// rejected_input_fraction); 70 an internal error (GEOPOSE_DEBUG=1 prints its stack). A run that
    /// fails removes what it wrote.
    /// </summary>
    public static class ReplayCommand
    {
        /// <summary>Outputs written, but of doubtful quality (the recording mostly unusable, its clock replaced, an eye height clamped).</summary>
        public const int UnusableInput = 3;
        /// <summary>A bug: the message says what; GEOPOSE_DEBUG=1 adds the stack trace.</summary>
        public const int InternalError = 70;

        /// <summary>Usage text.</summary>
        public const string Usage =
            "usage:\n" +
            "  GeoPose.Demo [--out DIR] [options]\n" +
            "      the bundled recording (Packages/com.geopose.avatar/Tests/Data~/replay.csv) and its ground truth\n" +
            "  GeoPose.Demo replay TRACKERS.csv --out DIR [--truth TRUTH.json] [options]\n" +
            "      any tracker CSV, plain or gzip (Documentation~/tracker-formats.md); per mode a BVH, timeline and\n" +
            "      skeleton PNGs, and summary.json\n" +
            "options (defaults: the GeoPoseAvatar component's):\n" +
            "  --rig RIG.bvh          the avatar: that BVH's hierarchy and rest pose (T-pose; default the canonical skeleton)\n" +
            "  --rig-unit METRES      metres per unit of the rig BVH (default: recognised from its height)\n" +
            "  --no-smoothing         turn the input and output smoothing off\n" +
            "  --no-input-smoothing   turn the input smoothing off (the trackers the model reads; on by default)\n" +
            "  --no-calibration       no automatic height calibration (the training eye height is assumed)\n" +
            "  --eye-height M         set the eye height explicitly (the calibration API), metres\n" +
            "  --no-ik                no arm IK       --no-feet   no ground contact, foot lock or floor clamp\n" +
            "  --no-stance            the network's feet with ground contact and foot lock, no still feet while standing\n" +
            "  --no-rig-scaling       the rig keeps its size instead of matching the user's eye height\n" +
            "  --floor M              the floor's height in tracking space (default 0)\n" +
            "  --controllers tracker|openxr-grip|openxr-aim|auto   what the hand rotations are (default: the recording's\n" +
            "                         '# controllers:' line, else tracker); auto estimates the offsets (Documentation~/controllers.md)\n" +
            "  --mode streaming|windowed|both   (default both)\n" +
            "  --backend managed|onnxruntime    whose results are written (default managed)\n" +
            "  --no-compare           do not run the other backend alongside\n" +
            "  --bvh-rate HZ          BVH sample rate (default the recording's rate)\n" +
            "  --no-pictures          no PNGs      --no-warmup   time from the first frame\n" +
            "  --no-viewer            no viewer.html (the replay in a browser, three.js from dotnet/GeoPose.Viewer)\n" +
            "  --models DIR           model folder (default Packages/com.geopose.avatar/Runtime/Models)\n" +
            "  --quiet                no progress lines";

        /// <summary>Runs the command; returns the exit code. Output goes to the writers (Console by default).</summary>
        public static int Main(string[] args, TextWriter stdout = null, TextWriter stderr = null)
        {
            stdout ??= Console.Out;
            stderr ??= Console.Error;
            var culture = CultureInfo.CurrentCulture;
            CultureInfo.CurrentCulture = CultureInfo.InvariantCulture;
            try { return Run(args, stdout, stderr); }
            catch (ReplayException e)
            {
                stderr.WriteLine("error: " + e.Message);
                return e.ExitCode;
            }
            catch (Exception e)
            {
                bool debug = Environment.GetEnvironmentVariable("GEOPOSE_DEBUG") == "1";
                bool input = e is IOException || e is UnauthorizedAccessException || e is InvalidDataException || e is TrackerCsvException || e is JsonException;
                stderr.WriteLine("error: " + (input ? "" : "internal error (" + e.GetType().Name + "), please report it: ") + SafeText.Of(e.Message) +
                                 (debug ? "\n" + e : input ? "" : " (GEOPOSE_DEBUG=1 prints where)"));
                return input ? ReplayException.InputError : InternalError;
            }
            finally { CultureInfo.CurrentCulture = culture; }
        }

        static int Run(string[] args, TextWriter stdout, TextWriter stderr)
        {
            var o = new ReplayOptions();
            bool replayVerb = false, quiet = false;
            for (int i = 0; i < args.Length; i++)
            {
                string a = args[i];
                string Value()
                {
                    if (i + 1 >= args.Length) throw new ReplayException(a + " needs a value\n" + Usage);
                    return args[++i];
                }
                double Number(double lo, double hi)
                {
                    string v = Value();
                    if (!double.TryParse(v, NumberStyles.Float, CultureInfo.InvariantCulture, out double d) || !(d >= lo && d <= hi))
                        throw new ReplayException(a + " needs a number within [" + lo + ", " + hi + "], got '" + SafeText.Of(v) + "'");
                    return d;
                }
                switch (a)
                {
                    case "replay" when i == 0: replayVerb = true; o.Recording = Value(); break;
                    case "--recording": o.Recording = Value(); break;
                    case "--out": o.OutDir = Value(); break;
                    case "--truth": o.TruthPath = Value(); break;
                    case "--models": o.ModelDir = Value(); break;
                    case "--backend":
                        o.Backend = Value();
                        if (o.Backend != Backends.Managed && o.Backend != Backends.OnnxRuntime)
                            throw new ReplayException("unknown backend '" + SafeText.Of(o.Backend) + "': use managed or onnxruntime");
                        break;
                    case "--mode":
                        string m = Value();
                        o.Modes = m == "streaming" ? new List<PoseModelKind> { PoseModelKind.Streaming }
                            : m == "windowed" ? new List<PoseModelKind> { PoseModelKind.Windowed }
                            : m == "both" ? new List<PoseModelKind> { PoseModelKind.Streaming, PoseModelKind.Windowed }
                            : throw new ReplayException("unknown mode '" + SafeText.Of(m) + "': use streaming, windowed or both");
                        break;
                    case "--rig": o.RigPath = Value(); break;
                    case "--rig-unit": o.RigUnit = Number(1e-4, 100); break;
                    case "--smoothing": o.Smoothing = true; break;
                    case "--no-smoothing": o.Smoothing = false; break;
                    case "--no-input-smoothing": o.InputSmoothing = false; break;
                    case "--no-calibration": o.Calibration = false; break;
                    case "--eye-height": o.EyeHeight = (float)Number(HeightCalibration.MinEyeHeight, HeightCalibration.MaxEyeHeight); break;
                    case "--no-ik": o.ArmIK = false; break;
                    case "--no-feet": o.Feet = false; break;
                    case "--no-stance": o.Stance = false; break;
                    case "--no-rig-scaling": o.ScaleRigToUser = false; break;
                    case "--floor": o.FloorHeight = (float)Number(-10, 10); break;
                    case "--controllers":
                        string cv = Value();
                        if (!ControllerConventions.TryParse(cv, out ControllerConvention conv))
                            throw new ReplayException("unknown controller convention '" + SafeText.Of(cv) + "': use " + string.Join(", ", ControllerConventions.Names));
                        o.Controllers = conv;
                        break;
                    case "--no-compare": o.Compare = false; break;
                    case "--bvh-rate": o.BvhRate = Number(1, 1000); break;
                    case "--no-pictures": o.Pictures = false; break;
                    case "--no-warmup": o.Warmup = false; break;
                    case "--no-viewer": o.Viewer = false; break;
                    case "--quiet": quiet = true; break;
                    case "-h": case "--help": stdout.WriteLine(Usage); return 0;
                    default: throw new ReplayException("unknown argument '" + SafeText.Of(a) + "'\n" + Usage);
                }
            }
            if (quiet) o.ProgressSeconds = 0;
            if (replayVerb && o.OutDir == null) throw new ReplayException("replay needs --out DIR\n" + Usage);
            if (!replayVerb)
            {
                // the bundled demo: its recording and ground truth unless told otherwise
                o.Recording ??= RepoPaths.ReplayCsv;
                o.TruthPath ??= RepoPaths.ReplayTruth;
                o.OutDir ??= Path.Combine(RepoPaths.Root, "build", "demo");
                if (!File.Exists(o.Recording))
                    throw new ReplayException("the bundled recording is missing: " + SafeText.Of(o.Recording) +
                        "\n  make it from a mocap clip with `python3 -m geopose recording --file <clip> --out Tests/Data~` (inside Training~)," +
                        " or replay any tracker CSV with: GeoPose.Demo replay <trackers.csv> --out <dir>");
            }
            return Execute(o, stdout, stderr);
        }

        /// <summary>Runs a replay with options (the command line already parsed).</summary>
        public static int Execute(ReplayOptions o, TextWriter stdout, TextWriter stderr)
        {
            // 1. Everything that can be checked before computing.
            TrackerInput.CheckReadableFile(o.Recording, "recording");
            if (o.TruthPath != null) TrackerInput.CheckReadableFile(o.TruthPath, "ground truth (--truth)");
            if (o.RigPath != null) TrackerInput.CheckReadableFile(o.RigPath, "rig (--rig)");
            o.ModelDir = o.ModelDir ?? RepoPaths.Models;
            foreach (string file in ModelFiles(o))
                if (!File.Exists(file)) throw new ReplayException("model missing: " + SafeText.Of(file) + " (the shipped models live in Packages/com.geopose.avatar/Runtime/Models; --models DIR)");
            bool outExisted = Directory.Exists(o.OutDir ?? "");
            o.OutDir = PrepareOutDir(o.OutDir);
            List<string> outputs = OutputPaths(o);
            CheckOutputs(o, outputs);
            var before = new Dictionary<string, DateTime>();
            foreach (string p in outputs) if (File.Exists(p)) before[p] = File.GetLastWriteTimeUtc(p);
            try { return Compute(o, stdout, stderr); }
            catch
            {
                RemoveOutputs(outputs, before, outExisted ? null : o.OutDir);
                throw;
            }
        }

        // everything a run writes into --out, the BVH side files included
        static List<string> OutputPaths(ReplayOptions o)
        {
            var list = new List<string> { Path.Combine(o.OutDir, SummaryFileName) };
            foreach (PoseModelKind kind in o.Modes)
            {
                string mode = ModeName(kind);
                string bvh = ReplaySession.BvhPath(o.OutDir, mode);
                list.Add(bvh);
                list.Add(RigBvhWriter.SideFile(bvh));
                if (o.Pictures)
                {
                    list.Add(ReplaySession.TimelinePath(o.OutDir, mode));
                    list.Add(ReplaySession.StripPath(o.OutDir, mode));
                }
            }
            return list;
        }

        internal static string ModeName(PoseModelKind kind) => kind == PoseModelKind.Windowed ? "windowed" : "streaming";

        // Refuses, before any work, an output name that cannot be written as a plain new file: a
        // folder, a symbolic link (dangling or not: writing through it changes a file elsewhere), or
        // one of the run's own inputs.
        static void CheckOutputs(ReplayOptions o, List<string> outputs)
        {
            var inputs = new List<(string role, string path)> { ("the recording", o.Recording) };
            if (o.TruthPath != null) inputs.Add(("the ground truth (--truth)", o.TruthPath));
            if (o.RigPath != null) inputs.Add(("the rig (--rig)", o.RigPath));
            foreach (string p in outputs)
            {
                string name = SafeText.Of(p);
                var info = new FileInfo(p);
                if (info.LinkTarget != null)
                    throw new ReplayException("output " + name + " is a symbolic link (to " + SafeText.Of(info.LinkTarget) + "): remove it or choose another --out");
                if (Directory.Exists(p)) throw new ReplayException("output " + name + " is an existing folder: remove it or choose another --out");
                foreach (var (role, input) in inputs)
                    if (SameFile(p, input))
                        throw new ReplayException("output " + name + " is " + role + ": the replay would overwrite its own input; choose another --out");
            }
        }

        static bool SameFile(string a, string b)
        {
            string fa = Path.GetFullPath(a), fb = Path.GetFullPath(b);
            if (string.Equals(fa, fb, StringComparison.Ordinal)) return true;
            // a link or another spelling of the input: compare what both resolve to
            try
            {
                var ia = new FileInfo(fa); var ib = new FileInfo(fb);
                if (!ia.Exists || !ib.Exists) return false;
                string ra = ia.ResolveLinkTarget(true)?.FullName ?? fa, rb = ib.ResolveLinkTarget(true)?.FullName ?? fb;
                return string.Equals(ra, rb, StringComparison.Ordinal);
            }
            catch (IOException) { return false; }
        }

        // After a failed run: nothing it wrote stays (a half set of outputs reads as a result), files
        // it did not touch stay, and a folder it created goes when empty.
        static void RemoveOutputs(List<string> outputs, Dictionary<string, DateTime> before, string createdDir)
        {
            foreach (string p in outputs)
                try
                {
                    if (File.Exists(p) && !(before.TryGetValue(p, out DateTime t) && File.GetLastWriteTimeUtc(p) == t)) File.Delete(p);
                }
                catch (IOException) { } catch (UnauthorizedAccessException) { }
            try { if (createdDir != null && Directory.Exists(createdDir) && Directory.GetFileSystemEntries(createdDir).Length == 0) Directory.Delete(createdDir); }
            catch (IOException) { } catch (UnauthorizedAccessException) { }
        }

        static int Compute(ReplayOptions o, TextWriter stdout, TextWriter stderr)
        {
            ReplayTruth truth = null;
            if (o.TruthPath != null)
            {
                try { truth = ReplayTruth.Load(o.TruthPath); }
                catch (Exception e) when (e is InvalidDataException || e is FileNotFoundException || e is IOException || e is InvalidOperationException || e is FormatException)
                {
                    throw new ReplayException("ground truth (--truth): " + SafeText.Of(e.Message), ReplayException.InputError, e);
                }
            }
            RigDescription rig;
            string rigName;
            if (o.RigPath != null) { rig = BvhRig.Load(o.RigPath, o.RigUnit, out string note); rigName = SafeText.Of(o.RigPath) + " (" + note + ")"; }
            else if (truth != null && truth.Offsets != null) { rig = RigDescription.FromSkeleton(Skeleton.CanonicalWithOffsets(truth.Offsets)); rigName = "canonical skeleton with the truth's offsets"; }
            else { rig = RigDescription.Canonical(); rigName = "canonical skeleton (default adult)"; }

            ControllerConvention? declared;
            using (var header = TrackerInput.Open(o.Recording, o.MaxLineChars)) declared = header.Controllers;
            if (o.Controllers.HasValue && declared.HasValue && o.Controllers != declared)
                stderr.WriteLine("note: the recording declares '# controllers: " + ControllerConventions.Name(declared.Value) + "'; --controllers " +
                                 ControllerConventions.Name(o.Controllers.Value) + " replaces it");
            o.Controllers ??= declared ?? ControllerConvention.Tracker;
            if (o.Controllers == ControllerConvention.Auto)
            {
                string priorPath = Path.Combine(o.ModelDir, ControllerPrior.FileName);
                if (!File.Exists(priorPath))
                    throw new ReplayException("--controllers auto needs " + SafeText.Of(priorPath) + " (written with the models by `python3 -m geopose controller-prior`)");
                try { o.ControllerPrior = ControllerPrior.Parse(File.ReadAllText(priorPath), priorPath); }
                catch (InvalidDataException e) { throw new ReplayException(SafeText.Of(e.Message), ReplayException.InputError, e); }
            }

            // 2. One pass over the recording: refuse what cannot be replayed before any model runs.
            string name = SafeText.Of(o.Recording);
            var sw = Stopwatch.StartNew();
            var pipelineDefaults = new PipelineSettings();
            RecordingScan scan = RecordingScan.Of(o.Recording, pipelineDefaults.MaxGapSeconds, o.MaxLineChars, pipelineDefaults.NominalFrameSeconds);
            string verdict = scan.Verdict(name);
            if (verdict != null) throw new ReplayException(verdict);
            var warnings = new List<string>();
            foreach (string e in scan.Errors) stderr.WriteLine("warning: " + e);
            if (scan.BadRows > scan.Errors.Count) stderr.WriteLine("warning: ... and " + (scan.BadRows - scan.Errors.Count) + " more bad rows");
            if (scan.StoppedEarly != null) warnings.Add(scan.StoppedEarly);
            if (scan.BadRows * 2 > scan.Rows)
                warnings.Add(scan.BadRows + " of " + scan.Rows + " rows are bad (see the warnings above): the avatar mostly holds its pose or runs on a made-up clock");
            if (scan.RowClockSeconds > 0)
                warnings.Add("the time stamps cannot time the replay (" + scan.AdvancingSteps + " of " + (scan.Rows - 1) + " steps between rows move forward: equal, reversed, unreadable or beyond double precision):" +
                    " replayed on a row clock, one row every " + (scan.RowClockSeconds * 1000).ToString("G4") + " ms (" + (1 / scan.RowClockSeconds).ToString("F1") + " Hz, " +
                    (scan.MedianStep > 0 && scan.RowClockSeconds == scan.MedianStep ? "the median of the steps that advanced" : "the pipeline's nominal rate") + ")");
            if (scan.Rows < 4)
                stderr.WriteLine("note: only " + scan.Rows + " rows: jitter needs four advancing frames and is null in summary.json");

            stdout.WriteLine("GeoPose replay: " + name + " (" + scan.Rows + " rows, " + scan.Duration.ToString("F2") + " s, " +
                (double.IsNaN(scan.Rate) ? "rate unknown" : scan.Rate.ToString("F1") + (scan.RowClockSeconds > 0 ? " Hz row clock" : " Hz median")) + ")" +
                (truth != null ? ", ground truth " + SafeText.Of(truth.Source ?? o.TruthPath) : ", no ground truth"));
            stdout.WriteLine("avatar: " + rigName + "; smoothing " + OnOff(o.Smoothing) + ", input smoothing " + OnOff(o.Smoothing && o.InputSmoothing) + ", height calibration " +
                (!float.IsNaN(o.EyeHeight) ? "set to " + o.EyeHeight + " m" : OnOff(o.Calibration)) + ", arm IK " + OnOff(o.ArmIK) +
                ", feet " + OnOff(o.Feet) + ", controllers " + ControllerConventions.Name(o.Controllers.Value) + "; files from " + o.Backend + (o.Compare ? " (the other backend timed alongside)" : ""));
            stdout.WriteLine();
            stdout.WriteLine("| mode | ms/frame mean | p99 | NaN | foot contact | lowest foot mean m | hand err mean m | head err mean m | eye height m | MPJPE cm |");
            stdout.WriteLine("|---|---|---|---|---|---|---|---|---|---|");

            var results = new List<(string name, ModeResult r)>();
            foreach (PoseModelKind kind in o.Modes)
            {
                string mode = ModeName(kind);
                var last = Stopwatch.StartNew();
                Action<long> progress = o.ProgressSeconds > 0 ? rows =>
                {
                    if (last.Elapsed.TotalSeconds < o.ProgressSeconds) return;
                    last.Restart();
                    stderr.WriteLine(mode + ": " + rows + " / " + scan.Rows + " rows (" + (100.0 * rows / Math.Max(1, scan.Rows)).ToString("F0") + "%), " + sw.Elapsed.TotalSeconds.ToString("F0") + " s");
                } : (Action<long>)null;
                ModeResult r = ReplaySession.Run(o, kind, rig, truth, scan, mode, progress);
                results.Add((mode, r));
                var m = r.Metrics;
                stdout.WriteLine("| " + mode + " | " + N(m.MsMean, "F4") + " | " + N(m.MsPercentile(99), "F4") + " | " + m.NanFrames + " | " +
                    N(m.FootContactFraction, "F3") + " | " + N(m.LowestFootPointMean, "F4") + " | " + N(m.HandErrorMean, "F4") + " | " +
                    N(m.HeadErrorMean, "F4") + " | " + r.EyeHeight.ToString("F3") + " | " + (double.IsNaN(r.MpjpeCm) ? "-" : r.MpjpeCm.ToString("F3")) + " |");
                if (r.Metrics.NanFrames > 0) warnings.Add(mode + ": " + r.Metrics.NanFrames + " frames with NaN in the output");
                double lost = scan.Rows > 0 ? r.Stats.FramesWithLostTrackers / (double)scan.Rows : 0;
                if (lost > MaxRejectedInputFraction)
                    warnings.Add(mode + ": " + (100 * lost).ToString("F0") + " % of the frames had a tracker rejected or lost (untracked, unreadable, absurd, frozen or out of reach):" +
                        " the avatar there is a held or guessed pose, not the recording");
                if (r.EyeHeightClamped)
                    warnings.Add(mode + ": the user's eye height measured " + r.MeasuredEyeHeight.ToString("F2") + " m, outside the supported " + HeightCalibration.MinEyeHeight + "-" +
                        HeightCalibration.MaxEyeHeight + " m: the avatar is drawn at " + r.EyeHeight.ToString("F2") + " m (a child or a very tall player, or --floor wrong?)");
                if (r.Stats.Discontinuities * 10 > Math.Max(10, scan.Rows))
                    warnings.Add(mode + ": " + r.Stats.Discontinuities + " discontinuities in " + scan.Rows + " rows (gaps, teleports, clock restarts): the model restarted again and again");
                if (r.OtherMaxDifference > 1e-3)
                    warnings.Add(mode + ": the two backends disagree by " + (r.OtherMaxDifference * 1000).ToString("F1") + " mm (more than 1 mm): a damaged or mismatched model file?");
            }

            string summaryPath = Path.Combine(o.OutDir, SummaryFileName);
            WriteSummary(summaryPath, o, scan, truth, rigName, results, warnings);
            stdout.WriteLine();
            stdout.WriteLine("wrote " + SafeText.Of(o.OutDir) + ": summary.json" + (results.Count > 0 ? ", geopose-<mode>.bvh (Blender: File > Import > Motion Capture (.bvh), Y up)" : "") +
                (o.Pictures ? ", timeline-<mode>.png, skeletons-<mode>.png" : ""));
            if (truth != null && o.Calibration && float.IsNaN(o.EyeHeight))
                stdout.WriteLine("note: Python's metrics in the truth file are for the uncalibrated model; --no-calibration --no-smoothing reproduces them");
            foreach (string w in warnings) stderr.WriteLine("WARNING: " + w);
            if (o.Viewer && results.Count > 0)
            {
                string viewer = ReplayViewer.Write(o.ViewerDir ?? ReplayViewer.SourceDir, o.OutDir, o.Recording, o.Backend, o.FloorHeight, results, out string missing);
                if (viewer != null) stdout.WriteLine("viewer: " + SafeText.Of(viewer) + " (open it in a browser, no server needed)");
                else stderr.WriteLine("note: no " + ReplayViewer.FileName + ": " + SafeText.Of(missing));
            }
            return warnings.Count > 0 ? UnusableInput : 0;
        }

        /// <summary>The summary's file name in the output folder.</summary>
        public const string SummaryFileName = "summary.json";

        /// <summary>Above this fraction of frames with rejected input, a replay warns (exit 3).</summary>
        public const double MaxRejectedInputFraction = 0.5;

        /// <summary>Fraction of the rows whose output used a rejected or lost tracker (the guard held or guessed it) or a clamped eye height.</summary>
        static double RejectedInputFraction(ModeResult r, RecordingScan scan) =>
            scan.Rows > 0 ? Math.Min(1.0, r.RejectedFrames / (double)scan.Rows) : 0;

        static IEnumerable<string> ModelFiles(ReplayOptions o)
        {
            var backends = new List<string> { o.Backend };
            if (o.Compare) backends.Add(o.Backend == Backends.Managed ? Backends.OnnxRuntime : Backends.Managed);
            foreach (string b in backends)
            {
                if (b == Backends.Managed) yield return Path.Combine(o.ModelDir, RepoPaths.WeightsFileName);
                else foreach (var k in o.Modes) yield return Path.Combine(o.ModelDir, RepoPaths.ModelFileName(k));
            }
        }

        /// <summary>Creates the output folder and proves it writable, before anything is computed.</summary>
        public static string PrepareOutDir(string dir)
        {
            if (string.IsNullOrEmpty(dir)) throw new ReplayException("--out needs a folder");
            string full;
            try { full = Path.GetFullPath(dir); }
            catch (Exception e) when (e is ArgumentException || e is NotSupportedException || e is PathTooLongException)
            {
                throw new ReplayException("--out " + SafeText.Of(dir) + " is not a usable path: " + SafeText.Of(e.Message));
            }
            var info = new FileInfo(full);
            if (info.LinkTarget != null && !Directory.Exists(full))
            {
                FileSystemInfo target = null;
                try { target = info.ResolveLinkTarget(true); } catch (IOException) { }
                throw new ReplayException("--out " + SafeText.Of(full) + " is a symbolic link to " + SafeText.Of(info.LinkTarget) + ", which " +
                    (target != null && target.Exists ? "is a file, not a folder" : "does not exist") + ": remove the link or choose another --out");
            }
            if (File.Exists(full)) throw new ReplayException("--out " + SafeText.Of(full) + " is an existing file, not a folder");
            try
            {
                Directory.CreateDirectory(full);
                string probe = Path.Combine(full, ".geopose-write-test-" + Guid.NewGuid().ToString("N"));
                File.WriteAllText(probe, "");
                File.Delete(probe);
            }
            catch (Exception e) when (e is IOException || e is UnauthorizedAccessException)
            {
                throw new ReplayException("cannot write to --out " + SafeText.Of(full) + ": " + SafeText.Of(e.Message));
            }
            return full;
        }

        static void WriteSummary(string path, ReplayOptions o, RecordingScan scan, ReplayTruth truth, string rigName,
                                 List<(string name, ModeResult r)> results, List<string> warnings)
        {
            string other = o.Backend == Backends.Managed ? Backends.OnnxRuntime : Backends.Managed;
            using var stream = new MemoryStream();
            using (var j = new Utf8JsonWriter(stream, new JsonWriterOptions { Indented = true }))
            {
                j.WriteStartObject();
                j.WriteString("recording", Path.GetFullPath(o.Recording));
                j.WriteNumber("frames", scan.Rows);
                j.WriteNumber("bad_rows", scan.BadRows);
                Num(j, "duration_s", scan.Duration, 4);
                Num(j, "input_rate_hz", scan.Rate, 3);
                j.WriteNumber("non_advancing_steps", scan.NonAdvancingSteps);
                j.WriteNumber("long_gaps", scan.LongGaps);
                Num(j, "row_clock_hz", scan.RowClockSeconds > 0 ? 1 / scan.RowClockSeconds : double.NaN, 3);
                j.WriteString("backend", o.Backend);
                j.WriteString("rig", rigName);
                j.WriteBoolean("smoothing", o.Smoothing);
                j.WriteBoolean("input_smoothing", o.Smoothing && o.InputSmoothing);
                j.WriteBoolean("calibration", o.Calibration && float.IsNaN(o.EyeHeight));
                if (!float.IsNaN(o.EyeHeight)) Num(j, "explicit_eye_height_m", o.EyeHeight, 4);
                j.WriteBoolean("arm_ik", o.ArmIK);
                j.WriteBoolean("feet", o.Feet);
                j.WriteBoolean("stance", o.StanceOn);
                j.WriteBoolean("rig_scaled_to_user", o.ScaleRigToUser);
                Num(j, "floor_height_m", o.FloorHeight, 4);
                j.WriteString("controllers", ControllerConventions.Name(o.Controllers ?? ControllerConvention.Tracker));
                if (truth != null && !double.IsNaN(truth.TrackingEyeHeight)) Num(j, "truth_eye_height_m", truth.TrackingEyeHeight, 4);
                double rejected = 0;
                foreach (var (_, r) in results) rejected = Math.Max(rejected, RejectedInputFraction(r, scan));
                Num(j, "rejected_input_fraction", rejected, 4);
                j.WriteStartArray("warnings");
                foreach (string w in warnings) j.WriteStringValue(w);
                j.WriteEndArray();
                foreach (var (name, r) in results)
                {
                    var m = r.Metrics;
                    j.WriteStartObject(name);
                    j.WriteNumber("nan_frames", m.NanFrames);
                    Num(j, "hand_to_controller_error_mean_m", m.HandErrorMean, 5);
                    Num(j, "hand_to_controller_error_max_m", m.HandErrorMax, 5);
                    Num(j, "head_to_hmd_error_mean_m", m.HeadErrorMean, 5);
                    Num(j, "head_to_hmd_error_max_m", m.HeadErrorMax, 5);
                    Num(j, "foot_contact_fraction", m.FootContactFraction, 4);
                    Num(j, "lowest_foot_point_mean_m", m.LowestFootPointMean, 5);
                    Num(j, "floor_penetration_max_m", m.FloorPenetrationMax, 5);
                    Num(j, "body_floor_penetration_max_m", m.BodyFloorPenetrationMax, 5);
                    Num(j, "foot_skate_m_per_s", m.FootSkate, 4);
                    Num(j, "pelvis_below_head_fraction", m.PelvisBelowHeadFraction, 4);
                    Num(j, "calibrated_eye_height_m", r.EyeHeight, 4);
                    j.WriteBoolean("eye_height_calibrated", r.EyeHeightCalibrated);
                    j.WriteBoolean("eye_height_clamped", r.EyeHeightClamped);
                    Num(j, "measured_eye_height_m", r.MeasuredEyeHeight, 4);
                    if (truth != null && !double.IsNaN(truth.TrackingEyeHeight)) Num(j, "eye_height_error_m", r.EyeHeight - truth.TrackingEyeHeight, 4);
                    Num(j, "jitter_m_per_s3", m.Jitter, 2);
                    var still = m.Still;
                    Num(j, "still_fraction", still.StillFraction, 4);
                    Num(j, "hmd_jitter_m_per_s3", still.HmdJitter, 2);
                    Num(j, "lower_body_jitter_m_per_s3", still.LowerBodyJitter, 2);
                    Num(j, "foot_speed_while_still_m_per_s", still.FootSpeedWhileStill, 4);
                    Num(j, "foot_lifts_per_min_while_still", still.FootLiftsPerMinuteWhileStill, 3);
                    Num(j, "foot_contact_fraction_while_still", still.FootContactFractionWhileStill, 4);
                    Num(j, "knee_bend_while_still_deg", still.KneeBendWhileStill, 1);
                    if (still.TruthKneeBendWhileStill.HasValue) Num(j, "truth_knee_bend_while_still_deg", still.TruthKneeBendWhileStill, 1);
                    Num(j, "head_to_hmd_error_flicker_m", still.HeadErrorFlicker, 6);
                    Num(j, "ms_per_frame_mean", m.MsMean, 5);
                    Num(j, "ms_per_frame_p50", m.MsPercentile(50), 5);
                    Num(j, "ms_per_frame_p99", m.MsPercentile(99), 5);
                    j.WriteNumber("standing_frames", m.StandingFrames);
                    Num(j, "foot_contact_fraction_standing", m.StandingFootContactFraction, 4);
                    Num(j, "lowest_foot_point_mean_standing_m", m.StandingLowestFootPointMean, 5);
                    Num(j, "calibrated_at_s", m.CalibratedAt, 3);
                    j.WriteNumber("standing_frames_after_calibration", m.StandingFramesCalibrated);
                    Num(j, "foot_contact_fraction_standing_after_calibration", m.StandingFootContactFractionCalibrated, 4);
                    Num(j, "lowest_foot_point_mean_standing_after_calibration_m", m.StandingLowestFootPointMeanCalibrated, 5);
                    Num(j, "hand_to_controller_error_mean_after_calibration_m", m.HandErrorMeanCalibrated, 5);
                    Num(j, "head_to_hmd_error_mean_after_calibration_m", m.HeadErrorMeanCalibrated, 5);
                    var (pm, pmin, pmax) = m.PelvisHeight;
                    Num(j, "pelvis_height_mean_m", pm, 4);
                    Num(j, "pelvis_height_min_m", pmin, 4);
                    Num(j, "pelvis_height_max_m", pmax, 4);
                    j.WriteNumber("held_frames", m.HeldFrames);
                    j.WriteNumber("model_calls", r.Stats.ModelCalls);
                    j.WriteNumber("discontinuities", r.Stats.Discontinuities);
                    j.WriteNumber("frames_with_lost_trackers", r.Stats.FramesWithLostTrackers);
                    Num(j, "rejected_input_fraction", RejectedInputFraction(r, scan), 4);
                    j.WriteNumber("clock_gaps_cut", r.GapsCut);
                    WriteOffsetEstimate(j, r);
                    if (o.Compare)
                    {
                        Num(j, other + "_ms_per_frame_mean", r.OtherMs, 5);
                        Num(j, other + "_max_position_difference_m", r.OtherMaxDifference, 7);
                    }
                    if (truth != null && truth.Frames > 0)
                    {
                        j.WriteNumber("truth_frames_compared", r.TruthFrames);
                        Num(j, "mpjpe_cm", r.MpjpeCm, 4);
                        Num(j, "root_pe_cm", r.RootPeCm, 4);
                        Num(j, "rig_mpjpe_cm", r.RigMpjpeCm, 4);
                        Num(j, "rig_root_pe_cm", r.RigRootPeCm, 4);
                        Num(j, "foot_error_while_truth_planted_m", r.Planted.Error, 4);
                        Num(j, "foot_speed_while_truth_planted_m_per_s", r.Planted.Speed, 4);
                        if (truth.TryExpected(r.Kind, out var ex))
                        {
                            Num(j, "python_mpjpe_cm", ex.MpjpeCm, 4);
                            Num(j, "python_root_pe_cm", ex.RootPeCm, 4);
                        }
                    }
                    Num(j, "bvh_rate_hz", r.BvhRate, 3);
                    j.WriteNumber("bvh_frames", r.BvhFrames);
                    j.WriteString("bvh", r.BvhPath);
                    if (r.TimelinePath != null) j.WriteString("timeline_png", r.TimelinePath);
                    if (r.StripPath != null) j.WriteString("skeletons_png", r.StripPath);
                    j.WriteEndObject();
                }
                j.WriteEndObject();
            }
            File.WriteAllBytes(path, stream.ToArray());
        }

        // The auto convention's estimate per hand: Unity Euler degrees (what the Inspector's custom
        // offsets take), the quaternion, whether it had the evidence to be used, and how far the
        // estimate after the first half of the rows is from the final one (its drift).
        static void WriteOffsetEstimate(Utf8JsonWriter j, ModeResult r)
        {
            if (r.OffsetEstimate == null) return;
            string[] hands = { "left", "right" };
            j.WriteStartObject("controller_offset_estimate_deg");
            for (int h = 0; h < 2; h++)
            {
                Vec3 e = DeviceOffsetRotations.ToEuler(r.OffsetEstimate[h]);
                j.WriteStartArray(hands[h]);
                j.WriteNumberValue(Math.Round(e.X, 2)); j.WriteNumberValue(Math.Round(e.Y, 2)); j.WriteNumberValue(Math.Round(e.Z, 2));
                j.WriteEndArray();
            }
            j.WriteEndObject();
            j.WriteStartObject("controller_offset_estimate_quat");
            for (int h = 0; h < 2; h++)
            {
                Quat q = r.OffsetEstimate[h];
                j.WriteStartArray(hands[h]);
                j.WriteNumberValue(Math.Round(q.X, 6)); j.WriteNumberValue(Math.Round(q.Y, 6)); j.WriteNumberValue(Math.Round(q.Z, 6)); j.WriteNumberValue(Math.Round(q.W, 6));
                j.WriteEndArray();
            }
            j.WriteEndObject();
            j.WriteStartObject("controller_offset_estimated");
            for (int h = 0; h < 2; h++) j.WriteBoolean(hands[h], r.OffsetEstimated[h]);
            j.WriteEndObject();
            j.WriteStartObject("controller_offset_drift_deg");
            for (int h = 0; h < 2; h++)
                Num(j, hands[h], r.OffsetEstimateAtHalf != null ? Quat.AngleDeg(r.OffsetEstimateAtHalf[h], r.OffsetEstimate[h]) : double.NaN, 2);
            j.WriteEndObject();
        }

        // JSON has no NaN: a measure that does not exist (no frames of that kind) is null
        static void Num(Utf8JsonWriter j, string key, double? v, int digits)
        {
            if (v.HasValue && !double.IsNaN(v.Value) && !double.IsInfinity(v.Value)) j.WriteNumber(key, Math.Round(v.Value, digits));
            else j.WriteNull(key);
        }

        static string N(double? v, string f) => v.HasValue && !double.IsNaN(v.Value) ? v.Value.ToString(f) : "-";
        static string OnOff(bool b) => b ? "on" : "off";
    }
}
