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
    /// the input was mostly unusable (see the WARNING lines); 70 an internal error (GEOPOSE_DEBUG=1
    /// prints its stack).
    /// </summary>
    public static class ReplayCommand
    {
        /// <summary>Outputs written, but the recording was mostly unusable.</summary>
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
            "  --no-smoothing         turn the output smoothing off\n" +
            "  --no-calibration       no automatic height calibration (the training eye height is assumed)\n" +
            "  --eye-height M         set the eye height explicitly (the calibration API), metres\n" +
            "  --no-ik                no arm IK       --no-feet   no ground contact, foot lock or floor clamp\n" +
            "  --no-rig-scaling       the rig keeps its size instead of matching the user's eye height\n" +
            "  --floor M              the floor's height in tracking space (default 0)\n" +
            "  --mode streaming|windowed|both   (default both)\n" +
            "  --backend managed|onnxruntime    whose results are written (default managed)\n" +
            "  --no-compare           do not run the other backend alongside\n" +
            "  --bvh-rate HZ          BVH sample rate (default the recording's rate)\n" +
            "  --no-pictures          no PNGs      --no-warmup   time from the first frame\n" +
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
                    case "--no-calibration": o.Calibration = false; break;
                    case "--eye-height": o.EyeHeight = (float)Number(HeightCalibration.MinEyeHeight, HeightCalibration.MaxEyeHeight); break;
                    case "--no-ik": o.ArmIK = false; break;
                    case "--no-feet": o.Feet = false; break;
                    case "--no-rig-scaling": o.ScaleRigToUser = false; break;
                    case "--floor": o.FloorHeight = (float)Number(-10, 10); break;
                    case "--no-compare": o.Compare = false; break;
                    case "--bvh-rate": o.BvhRate = Number(1, 1000); break;
                    case "--no-pictures": o.Pictures = false; break;
                    case "--no-warmup": o.Warmup = false; break;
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
            o.OutDir = PrepareOutDir(o.OutDir);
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

            // 2. One pass over the recording: refuse what cannot be replayed before any model runs.
            string name = SafeText.Of(o.Recording);
            var sw = Stopwatch.StartNew();
            RecordingScan scan = RecordingScan.Of(o.Recording, new PipelineSettings().MaxGapSeconds, o.MaxLineChars);
            string verdict = scan.Verdict(name);
            if (verdict != null) throw new ReplayException(verdict);
            var warnings = new List<string>();
            foreach (string e in scan.Errors) stderr.WriteLine("warning: " + e + " (row replayed as lost tracking)");
            if (scan.BadRows > scan.Errors.Count) stderr.WriteLine("warning: ... and " + (scan.BadRows - scan.Errors.Count) + " more bad rows");
            if (scan.StoppedEarly != null) warnings.Add(scan.StoppedEarly);
            if (scan.BadRows * 2 > scan.Rows)
                warnings.Add(scan.BadRows + " of " + scan.Rows + " rows are bad (replayed as lost tracking): the avatar mostly holds its pose");
            if (scan.Rows < 4)
                stderr.WriteLine("note: only " + scan.Rows + " rows: jitter needs four advancing frames and is null in summary.json");

            stdout.WriteLine("GeoPose replay: " + name + " (" + scan.Rows + " rows, " + scan.Duration.ToString("F2") + " s, " +
                (double.IsNaN(scan.Rate) ? "rate unknown" : scan.Rate.ToString("F1") + " Hz median") + ")" +
                (truth != null ? ", ground truth " + SafeText.Of(truth.Source ?? o.TruthPath) : ", no ground truth"));
            stdout.WriteLine("avatar: " + rigName + "; smoothing " + OnOff(o.Smoothing) + ", height calibration " +
                (!float.IsNaN(o.EyeHeight) ? "set to " + o.EyeHeight + " m" : OnOff(o.Calibration)) + ", arm IK " + OnOff(o.ArmIK) +
                ", feet " + OnOff(o.Feet) + "; files from " + o.Backend + (o.Compare ? " (the other backend timed alongside)" : ""));
            stdout.WriteLine();
            stdout.WriteLine("| mode | ms/frame mean | p99 | NaN | foot contact | lowest foot mean m | hand err mean m | head err mean m | eye height m | MPJPE cm |");
            stdout.WriteLine("|---|---|---|---|---|---|---|---|---|---|");

            var results = new List<(string name, ModeResult r)>();
            foreach (PoseModelKind kind in o.Modes)
            {
                string mode = kind == PoseModelKind.Windowed ? "windowed" : "streaming";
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
                if (r.Stats.Discontinuities * 10 > Math.Max(10, scan.Rows))
                    warnings.Add(mode + ": " + r.Stats.Discontinuities + " discontinuities in " + scan.Rows + " rows (gaps, teleports, clock restarts): the model restarted again and again");
                if (r.OtherMaxDifference > 1e-3)
                    warnings.Add(mode + ": the two backends disagree by " + (r.OtherMaxDifference * 1000).ToString("F1") + " mm (more than 1 mm): a damaged or mismatched model file?");
            }

            string summaryPath = Path.Combine(o.OutDir, "summary.json");
            WriteSummary(summaryPath, o, scan, truth, rigName, results, warnings);
            stdout.WriteLine();
            stdout.WriteLine("wrote " + SafeText.Of(o.OutDir) + ": summary.json" + (results.Count > 0 ? ", geopose-<mode>.bvh (Blender: File > Import > Motion Capture (.bvh), Y up)" : "") +
                (o.Pictures ? ", timeline-<mode>.png, skeletons-<mode>.png" : ""));
            if (truth != null && o.Calibration && float.IsNaN(o.EyeHeight))
                stdout.WriteLine("note: Python's metrics in the truth file are for the uncalibrated model; --no-calibration --no-smoothing reproduces them");
            foreach (string w in warnings) stderr.WriteLine("WARNING: " + w);
            return warnings.Count > 0 ? UnusableInput : 0;
        }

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
                j.WriteString("backend", o.Backend);
                j.WriteString("rig", rigName);
                j.WriteBoolean("smoothing", o.Smoothing);
                j.WriteBoolean("calibration", o.Calibration && float.IsNaN(o.EyeHeight));
                if (!float.IsNaN(o.EyeHeight)) Num(j, "explicit_eye_height_m", o.EyeHeight, 4);
                j.WriteBoolean("arm_ik", o.ArmIK);
                j.WriteBoolean("feet", o.Feet);
                j.WriteBoolean("rig_scaled_to_user", o.ScaleRigToUser);
                Num(j, "floor_height_m", o.FloorHeight, 4);
                if (truth != null && !double.IsNaN(truth.TrackingEyeHeight)) Num(j, "truth_eye_height_m", truth.TrackingEyeHeight, 4);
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
                    Num(j, "foot_skate_m_per_s", m.FootSkate, 4);
                    Num(j, "pelvis_below_head_fraction", m.PelvisBelowHeadFraction, 4);
                    Num(j, "calibrated_eye_height_m", r.EyeHeight, 4);
                    j.WriteBoolean("eye_height_calibrated", r.EyeHeightCalibrated);
                    if (truth != null && !double.IsNaN(truth.TrackingEyeHeight)) Num(j, "eye_height_error_m", r.EyeHeight - truth.TrackingEyeHeight, 4);
                    Num(j, "jitter_m_per_s3", m.Jitter, 2);
                    var still = m.Still;
                    Num(j, "still_fraction", still.StillFraction, 4);
                    Num(j, "hmd_jitter_m_per_s3", still.HmdJitter, 2);
                    Num(j, "lower_body_jitter_m_per_s3", still.LowerBodyJitter, 2);
                    Num(j, "foot_speed_while_still_m_per_s", still.FootSpeedWhileStill, 4);
                    Num(j, "foot_lifts_per_min_while_still", still.FootLiftsPerMinuteWhileStill, 3);
                    Num(j, "foot_contact_fraction_while_still", still.FootContactFractionWhileStill, 4);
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
                    j.WriteNumber("clock_gaps_cut", r.GapsCut);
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
