using System;
using System.Diagnostics;
using System.IO;
using System.Linq;
using System.Text;
using System.Text.Json;
using GeoPose.Core;
using GeoPose.Replay;
using NUnit.Framework;

namespace GeoPose.Integration.Tests
{
    /// <summary>
    /// The replay command against careless and hostile input: each case gets a named message and an
    /// exit code, never a stack trace, a hang or control characters on the terminal; what can be
    /// checked before computing is refused before computing. Inputs are generated in a temporary
    /// folder; every case is time-bounded.
    /// </summary>
    [TestFixture]
    public class ReplayCliHostileTests
    {
        string _dir;

        [SetUp] public void Make() => _dir = ReplayCli.TempDir("hostile");
        [TearDown] public void Clean() => ReplayCli.Cleanup(_dir);

        string P(string name) => Path.Combine(_dir, name);

        /// <summary>A synthetic recording of n rows at rateHz (the harness's plausible motion).</summary>
        string Recording(string name, int rows, double rateHz = 90, double timeScale = 1)
        {
            string path = P(name);
            using (var w = TrackerCsvWriter.Create(path))
            {
                w.WriteHeader();
                for (int i = 0; i < rows; i++)
                {
                    TrackerFrame f = SyntheticMotion.At(i / rateHz);
                    f.Time *= timeScale;
                    w.WriteFrame(in f);
                }
            }
            return path;
        }

        ReplayCli.Outcome Replay(string input, params string[] extra)
        {
            string outDir = P("out");
            var args = new System.Collections.Generic.List<string> { "replay", input, "--out", outDir, "--no-compare", "--no-pictures", "--no-warmup", "--quiet", "--mode", "streaming" };
            args.AddRange(extra);
            var r = ReplayCli.Run(outDir, args.ToArray());
            ReplayCli.AssertCleanMessage(r);
            TestContext.WriteLine(r.ToString());
            return r;
        }

        [Test, Timeout(60000)]
        public void MissingInput_NamedNotFound()
        {
            var r = Replay(P("nope.csv"));
            Assert.That(r.Code, Is.EqualTo(2));
            Assert.That(r.Err, Does.Contain("recording not found: " + P("nope.csv")));
            Assert.That(Directory.Exists(P("out")), Is.False, "refused before creating anything");
        }

        [Test, Timeout(60000)]
        public void DirectoryAsInput_SaysDirectory()
        {
            Directory.CreateDirectory(P("adir"));
            var r = Replay(P("adir"));
            Assert.That(r.Code, Is.EqualTo(2));
            Assert.That(r.Err, Does.Contain("is a directory, not a file"));
        }

        [Test, Timeout(60000)]
        public void UnreadableInput_SaysCannotRead()
        {
            string csv = Recording("locked.csv", 10);
            // another process's exclusive lock (or, when not root, no read permission) makes it unreadable
            using (new FileStream(csv, FileMode.Open, FileAccess.ReadWrite, FileShare.None))
            {
                var r = Replay(csv);
                Assert.That(r.Code, Is.EqualTo(2));
                Assert.That(r.Err, Does.Contain("cannot read recording " + csv));
            }
        }

        [Test, Timeout(60000)]
        public void OutIsAnExistingFile_RefusedBeforeComputing()
        {
            string csv = Recording("ok.csv", 200);
            File.WriteAllText(P("out"), "precious");
            var sw = Stopwatch.StartNew();
            var r = ReplayCli.Run(null, "replay", csv, "--out", P("out"), "--quiet");
            ReplayCli.AssertCleanMessage(r);
            Assert.That(r.Code, Is.EqualTo(2));
            Assert.That(r.Err, Does.Contain("is an existing file, not a folder"));
            Assert.That(File.ReadAllText(P("out")), Is.EqualTo("precious"));
            Assert.That(r.Out, Does.Not.Contain("| streaming"), "nothing was computed");
            TestContext.WriteLine("refused in " + sw.ElapsedMilliseconds + " ms");
        }

        [Test, Timeout(60000)]
        public void OutUnwritable_RefusedBeforeComputing()
        {
            string csv = Recording("ok.csv", 200);
            File.WriteAllText(P("afile"), "x");
            string under = Path.Combine(P("afile"), "sub");   // a folder cannot be made under a file
            var r = ReplayCli.Run(null, "replay", csv, "--out", under, "--quiet");
            ReplayCli.AssertCleanMessage(r);
            Assert.That(r.Code, Is.EqualTo(2));
            Assert.That(r.Err, Does.Contain("cannot write to --out"));
            Assert.That(r.Out, Does.Not.Contain("| streaming"));
        }

        [Test, Timeout(60000)]
        public void TruncatedTruth_NamedJsonError()
        {
            string csv = Recording("ok.csv", 50);
            string full = File.ReadAllText(RepoPaths.ReplayTruth);
            File.WriteAllText(P("truth.json"), full.Substring(0, full.Length / 3));
            var r = Replay(csv, "--truth", P("truth.json"));
            Assert.That(r.Code, Is.EqualTo(2));
            Assert.That(r.Err, Does.Contain("ground truth (--truth): " + P("truth.json") + ": not valid JSON at line"));
            Assert.That(r.Out, Does.Not.Contain("| streaming"));
        }

        [Test, Timeout(120000)]
        public void OverlongLine_SkippedInBoundedMemory()
        {
            // 60 rows, a 1 MiB line, 60 rows: the long line is one bad row, everything else replays
            string csv = Recording("long-line.csv", 60);
            string tail = File.ReadAllText(Recording("tail2.csv", 120));
            tail = tail.Substring(tail.IndexOf('\n') + 1);
            tail = tail.Substring(tail.IndexOf('\n', tail.Length / 2) + 1);
            File.AppendAllText(csv, "0.1," + new string('7', 1 << 20) + "\n" + tail);
            var r = Replay(csv);
            Assert.That(r.Code, Is.EqualTo(0));
            Assert.That(r.Err, Does.Contain(":62:0: LineTooLong:"));
            Assert.That(r.Err, Does.Contain("(row replayed as lost tracking)"));
            Assert.That(r.Summary.RootElement.GetProperty("frames").GetInt64(), Is.EqualTo(121));
        }

        [Test, Timeout(120000)]
        public void GigabyteLine_SkippedInBoundedMemory()
        {
            // header and 60 rows, then a 1 GiB line (a sparse run of NUL bytes: no disk), then 60 rows:
            // the tracker reader skips the line through its fixed buffer, so nothing after it is lost
            string csv = Recording("huge.csv", 60);
            string tail = File.ReadAllText(Recording("tail.csv", 120));
            tail = tail.Substring(tail.IndexOf('\n') + 1);
            tail = tail.Substring(tail.IndexOf('\n', tail.Length / 2) + 1);   // the second half of its rows
            using (var fs = new FileStream(csv, FileMode.Open, FileAccess.Write))
            {
                fs.Seek(0, SeekOrigin.End);
                fs.SetLength(fs.Length + (1L << 30));
                fs.Seek(0, SeekOrigin.End);
                byte[] b = Encoding.ASCII.GetBytes("\n" + tail);
                fs.Write(b, 0, b.Length);
            }
            long before = GC.GetAllocatedBytesForCurrentThread();
            var r = Replay(csv);
            long allocated = GC.GetAllocatedBytesForCurrentThread() - before;
            TestContext.WriteLine("allocated " + allocated / (1 << 20) + " MiB while reading a 1 GiB line (twice: scan and replay)");
            Assert.That(r.Code, Is.EqualTo(0), r.ToString());
            Assert.That(r.Err, Does.Contain(":62:0: LineTooLong:"));
            Assert.That(r.Summary.RootElement.GetProperty("frames").GetInt64(), Is.EqualTo(121));
            Assert.That(allocated, Is.LessThan(256L << 20), "memory must not follow the line length");
        }

        [TestCase(1), TestCase(2), TestCase(3), Timeout(60000)]
        public void OneToThreeRows_SummaryWritten_JitterNull(int rows)
        {
            string csv = Recording("short.csv", rows);
            var r = Replay(csv, "--mode", "both");
            Assert.That(r.Code, Is.EqualTo(0), r.ToString());
            Assert.That(r.Summary, Is.Not.Null, "summary.json always written");
            foreach (string m in new[] { "streaming", "windowed" })
            {
                var s = r.Mode(m);
                Assert.That(s.GetProperty("jitter_m_per_s3").ValueKind, Is.EqualTo(JsonValueKind.Null), m + ": jitter needs four frames");
                Assert.That(s.GetProperty("nan_frames").GetInt64(), Is.EqualTo(0));
                Assert.That(File.Exists(s.GetProperty("bvh").GetString()), Is.True);
            }
            Assert.That(r.Err, Does.Contain("only " + rows + " rows"));
        }

        [Test, Timeout(60000)]
        public void AllRowsBad_LoudRefusal()
        {
            var sb = new StringBuilder(TrackerCsv.Header(true) + "\n");
            for (int i = 0; i < 300; i++) sb.Append(i / 90.0).Append(",x,1,2\n");
            File.WriteAllText(P("bad.csv"), sb.ToString());
            var r = Replay(P("bad.csv"));
            Assert.That(r.Code, Is.EqualTo(2));
            Assert.That(r.Err, Does.Contain("none of its 300 rows has a usable tracker"));
            Assert.That(r.Out, Does.Not.Contain("| streaming"));
        }

        [Test, Timeout(60000)]
        public void MostRowsBad_WarningAndExit3()
        {
            string csv = Recording("some.csv", 100);
            var lines = File.ReadAllLines(csv);
            for (int i = 2; i < lines.Length; i += 3) lines[i] = lines[i].Replace(",", ";");   // every third row broken
            for (int i = 3; i < lines.Length; i += 3) lines[i] = "0.5,oops";
            File.WriteAllLines(csv, lines);
            var r = Replay(csv);
            Assert.That(r.Code, Is.EqualTo(ReplayCommand.UnusableInput));
            Assert.That(r.Err, Does.Contain("WARNING: "));
            Assert.That(r.Summary.RootElement.GetProperty("warnings").GetArrayLength(), Is.GreaterThan(0));
        }

        [Test, Timeout(60000)]
        public void MillisecondStamps_RefusedWithTheHint()
        {
            string csv = Recording("ms.csv", 300, 60, timeScale: 1000);
            var r = Replay(csv);
            Assert.That(r.Code, Is.EqualTo(2));
            Assert.That(r.Err, Does.Contain("the t column must be in seconds (these look like milliseconds: divide by 1000)"));
        }

        [Test, Timeout(60000)]
        public void BinaryFile_NoControlCharactersEchoed()
        {
            var rng = new Random(5);
            var bytes = new byte[4096];
            rng.NextBytes(bytes);
            byte[] esc = Encoding.ASCII.GetBytes("\u001b[2J\u001b[31mEVIL\u0007\r");
            Array.Copy(esc, bytes, esc.Length);
            File.WriteAllBytes(P("blob.csv"), bytes);
            var r = Replay(P("blob.csv"));   // AssertCleanMessage: no control character printed
            Assert.That(r.Code, Is.EqualTo(2));
            Assert.That(r.Err, Does.Contain("not a tracker CSV").Or.Contain("longer than"));
            // binary rows after a good header: every echoed field escaped too
            string csv = Recording("mixed.csv", 40);
            File.AppendAllText(csv, "0.5,\u001b[31m,\u009b,\u202e" + string.Concat(System.Linq.Enumerable.Repeat(",0", 21)) + "\n");
            var r2 = Replay(csv);
            Assert.That(r2.Err, Does.Contain("\\x1B[31m"));
        }

        [Test, Timeout(900000)]
        public void LongRecording_BoundedMemory_Progress_SkipFlags()
        {
            // 5 x 10^4 rows keep the test affordable; nothing is kept per row, so 10^6 costs the same memory
            const int rows = 50000;
            string csv = Recording("long.csv", rows, 90);
            var o = new ReplayOptions
            {
                Recording = csv, OutDir = P("out"), Compare = false, Pictures = true, Warmup = false, ProgressSeconds = 0.5,
                Modes = new System.Collections.Generic.List<PoseModelKind> { PoseModelKind.Streaming },
                // viewer.html holds the motion itself, bounded by ViewerTrack.MaxSeconds (ReplayViewerTests)
                Viewer = false,
            };
            var err = new StringWriter();
            long heap0 = GC.GetTotalMemory(true);
            var peak = new Peak();
            // a full collection every 200 ms: the live heap, not the garbage between collections
            using var timer = new System.Threading.Timer(_ => peak.See(GC.GetTotalMemory(true)), null, 0, 200);
            var sw = Stopwatch.StartNew();
            int code = ReplayCommand.Execute(o, new StringWriter(), err);
            long heap1 = GC.GetTotalMemory(true);
            TestContext.WriteLine(rows + " rows in " + sw.Elapsed.TotalSeconds.ToString("F1") + " s; managed heap " + heap0 / (1 << 20) + " -> " + heap1 / (1 << 20) +
                " MiB, peak " + peak.Value / (1 << 20) + " MiB\n" + err);
            Assert.That(code, Is.EqualTo(0), err.ToString());
            Assert.That(err.ToString(), Does.Contain("streaming: ").And.Contain(" / " + rows + " rows ("), "progress lines");
            Assert.That(peak.Value - heap0, Is.LessThan(48L << 20), "memory must not grow with the rows (the old runner kept 2.2 KB a frame: 110 MB here)");
            var s = JsonDocument.Parse(File.ReadAllBytes(Path.Combine(P("out"), "summary.json"))).RootElement;
            Assert.That(s.TryGetProperty("windowed", out _), Is.False, "--mode streaming skips the windowed mode");
            Assert.That(s.GetProperty("streaming").TryGetProperty("onnxruntime_ms_per_frame_mean", out _), Is.False, "--no-compare skips the other backend");
            Assert.That(s.GetProperty("streaming").GetProperty("nan_frames").GetInt64(), Is.EqualTo(0));
        }


        // the synthetic recording with its stamps rewritten row by row (null: the row unchanged)
        string Restamped(string name, int rows, Func<int, string, string> stamp, double rateHz = 90)
        {
            var lines = File.ReadAllLines(Recording(name, rows, rateHz));
            for (int i = 1; i < lines.Length; i++)
            {
                int comma = lines[i].IndexOf(',');
                lines[i] = stamp(i - 1, lines[i].Substring(0, comma)) + lines[i].Substring(comma);
            }
            File.WriteAllLines(P(name), lines);
            return P(name);
        }

        [TestCase("zero"), TestCase("reversed"), TestCase("empty"), TestCase("nan"), TestCase("iso"), TestCase("beyond-double"), Timeout(60000)]
        public void StampsThatDoNotAdvance_RowClockStated_Exit3(string kind)
        {
            const int rows = 300;
            string csv = Restamped(kind + ".csv", rows, (i, t) => kind switch
            {
                "zero" => "0",
                "reversed" => ((rows - i) / 90.0).ToString("R", System.Globalization.CultureInfo.InvariantCulture),
                "empty" => "",
                "nan" => "NaN",
                "iso" => "2026-12-24T19:00:" + (i / 90.0).ToString("00.000", System.Globalization.CultureInfo.InvariantCulture) + "Z",
                _ => (1e17 + i / 90.0).ToString("R", System.Globalization.CultureInfo.InvariantCulture),
            });
            var r = Replay(csv);
            Assert.That(r.Code, Is.EqualTo(ReplayCommand.UnusableInput), r.ToString());
            Assert.That(r.Err, Does.Contain("WARNING: the time stamps cannot time the replay").And.Contain("row clock"));
            Assert.That(r.Err, Does.Not.Contain("row replayed as lost tracking"), "no tracker was lost: only the stamps are bad");
            var s = r.Summary.RootElement;
            double hz = 1 / new PipelineSettings().NominalFrameSeconds;
            Assert.That(s.GetProperty("row_clock_hz").GetDouble(), Is.EqualTo(hz).Within(1e-3));
            Assert.That(s.GetProperty("duration_s").GetDouble(), Is.EqualTo((rows - 1) / hz).Within(1e-3));
            Assert.That(s.GetProperty("streaming").GetProperty("bvh_frames").GetInt64(), Is.EqualTo(rows), "one BVH frame per row");
            Assert.That(s.GetProperty("streaming").GetProperty("eye_height_calibrated").GetBoolean(), Is.True, "the calibration runs on the row clock");
        }

        [Test, Timeout(60000)]
        public void StampsFromAMillion_ReplayedAsIs()
        {
            string csv = Restamped("late.csv", 300, (i, t) => (1e6 + i / 90.0).ToString("F6", System.Globalization.CultureInfo.InvariantCulture));
            var r = Replay(csv);
            Assert.That(r.Code, Is.EqualTo(0), r.ToString());
            Assert.That(r.Summary.RootElement.GetProperty("row_clock_hz").ValueKind, Is.EqualTo(JsonValueKind.Null));
            Assert.That(r.Summary.RootElement.GetProperty("streaming").GetProperty("bvh_frames").GetInt64(), Is.EqualTo(300));
        }

        [TestCase("far"), TestCase("untracked"), Timeout(60000)]
        public void MostlyRejectedTrackers_WarningExit3_FractionInSummary(string kind)
        {
            const int rows = 300;
            var lines = File.ReadAllLines(Recording("rejected.csv", rows));
            for (int i = 1 + rows / 10; i < lines.Length; i++)
            {
                var f = lines[i].Split(',');
                if (kind == "far") for (int c = 1; c < 22; c += 7) { f[c] = "5000"; f[c + 2] = "-5000"; }   // 5 km away
                else for (int c = 22; c < 25; c++) f[c] = "0";
                lines[i] = string.Join(",", f);
            }
            File.WriteAllLines(P("rejected.csv"), lines);
            var r = Replay(P("rejected.csv"));
            Assert.That(r.Code, Is.EqualTo(ReplayCommand.UnusableInput), r.ToString());
            Assert.That(r.Err, Does.Contain("WARNING: streaming: 90 % of the frames had a tracker rejected or lost"));
            var s = r.Summary.RootElement;
            Assert.That(s.GetProperty("rejected_input_fraction").GetDouble(), Is.EqualTo(0.9).Within(0.01));
            Assert.That(s.GetProperty("streaming").GetProperty("rejected_input_fraction").GetDouble(), Is.EqualTo(0.9).Within(0.01));
        }

        [Test, Timeout(60000)]
        public void CleanRecording_RejectedFractionZero()
        {
            var r = Replay(Recording("clean.csv", 200));
            Assert.That(r.Code, Is.EqualTo(0), r.ToString());
            Assert.That(r.Summary.RootElement.GetProperty("rejected_input_fraction").GetDouble(), Is.EqualTo(0));
        }

        [Test, Timeout(60000)]
        public void LongComments_AreComments_BeforeTheHeaderAndInTheBody()
        {
            var lines = new System.Collections.Generic.List<string>(File.ReadAllLines(Recording("comments.csv", 120)));
            string comment = "# " + new string('c', 10000);
            lines.Insert(60, comment);
            lines.Insert(0, comment);
            File.WriteAllLines(P("comments.csv"), lines);
            var r = Replay(P("comments.csv"));
            Assert.That(r.Code, Is.EqualTo(0), r.ToString());
            Assert.That(r.Summary.RootElement.GetProperty("frames").GetInt64(), Is.EqualTo(120));
            Assert.That(r.Summary.RootElement.GetProperty("bad_rows").GetInt64(), Is.EqualTo(0));
        }

        [Test, Timeout(60000)]
        public void Duration_IsTheReplayClock()
        {
            // 360 rows at 90 Hz whose stamps step back by 2 s at row 180, and one absurd stamp at row 300
            string csv = Restamped("back.csv", 360, (i, t) => i == 300 ? "1e300"
                : ((i < 180 ? i : i - 180) / 90.0).ToString("R", System.Globalization.CultureInfo.InvariantCulture));
            var r = Replay(csv);
            var s = r.Summary.RootElement;
            // played: 179 steps, the step back adds nothing, 119 steps, the absurd stamp's gap one nominal
            // frame, the step back from it nothing, 58 steps
            double expected = (179 + 119 + 58) / 90.0 + new PipelineSettings().NominalFrameSeconds;
            Assert.That(s.GetProperty("duration_s").GetDouble(), Is.EqualTo(expected).Within(1e-3), r.ToString());
        }

        [TestCase(90), TestCase(60), Timeout(60000)]
        public void RoundedStamps_KeepTheLastRow(int rateHz)
        {
            const int rows = 492;
            string csv = Restamped("rounded.csv", rows, (i, t) => (i / (double)rateHz).ToString("F6", System.Globalization.CultureInfo.InvariantCulture), rateHz);
            var r = Replay(csv);
            Assert.That(r.Summary.RootElement.GetProperty("streaming").GetProperty("bvh_frames").GetInt64(), Is.EqualTo(rows), r.ToString());
        }

        [TestCase("summary.json"), TestCase("geopose-streaming.bvh"), TestCase("geopose-streaming.bvh.motion.tmp"), Timeout(60000)]
        public void OutputNameIsAFolder_RefusedBeforeComputing(string output)
        {
            Directory.CreateDirectory(Path.Combine(P("out"), output));
            var r = Replay(Recording("ok.csv", 100));
            Assert.That(r.Code, Is.EqualTo(2), r.ToString());
            Assert.That(r.Err, Does.Contain("output " + Path.Combine(P("out"), output) + " is an existing folder"));
            Assert.That(r.Out, Does.Not.Contain("| streaming"), "nothing was computed");
            Assert.That(Directory.GetFiles(P("out"), "*", SearchOption.AllDirectories), Is.Empty, "nothing left behind");
        }

        [Test, Timeout(60000)]
        public void OutIsADanglingLink_SaysSo()
        {
            File.CreateSymbolicLink(P("out"), P("gone"));
            var r = Replay(Recording("ok.csv", 50));
            Assert.That(r.Code, Is.EqualTo(2), r.ToString());
            Assert.That(r.Err, Does.Contain("is a symbolic link to " + P("gone") + ", which does not exist"));
            Assert.That(File.Exists(P("gone")) || Directory.Exists(P("gone")), Is.False);
        }

        [Test, Timeout(60000)]
        public void OutputNameIsALink_Refused()
        {
            Directory.CreateDirectory(P("out"));
            File.WriteAllText(P("precious.txt"), "precious");
            File.CreateSymbolicLink(Path.Combine(P("out"), "summary.json"), P("precious.txt"));
            var r = ReplayCli.Run(null, "replay", Recording("ok.csv", 50), "--out", P("out"), "--quiet", "--no-compare");
            ReplayCli.AssertCleanMessage(r);
            Assert.That(r.Code, Is.EqualTo(2), r.ToString());
            Assert.That(r.Err, Does.Contain("summary.json is a symbolic link"));
            Assert.That(File.ReadAllText(P("precious.txt")), Is.EqualTo("precious"));
        }

        [Test, Timeout(60000)]
        public void OutputNameIsTheInput_Refused()
        {
            Directory.CreateDirectory(P("out"));
            string csv = Recording("ok.csv", 50);
            string inside = Path.Combine(P("out"), "geopose-streaming.bvh");
            File.Copy(csv, inside);
            var r = Replay(inside);
            Assert.That(r.Code, Is.EqualTo(2), r.ToString());
            Assert.That(r.Err, Does.Contain("is the recording: the replay would overwrite its own input"));
            Assert.That(File.ReadAllText(inside), Is.EqualTo(File.ReadAllText(csv)));
        }

        [Test, Timeout(60000)]
        public void TruncatedGzip_WarningExit3()
        {
            string csv = Recording("full.csv", 400);
            byte[] raw = File.ReadAllBytes(csv);
            using (var ms = new MemoryStream())
            {
                using (var gz = new System.IO.Compression.GZipStream(ms, System.IO.Compression.CompressionLevel.Optimal, true)) gz.Write(raw, 0, raw.Length);
                File.WriteAllBytes(P("cut.csv.gz"), ms.ToArray().AsSpan(0, (int)ms.Length / 2).ToArray());
            }
            var r = Replay(P("cut.csv.gz"));
            Assert.That(r.Code, Is.EqualTo(ReplayCommand.UnusableInput), "half a recording is not the recording\n" + r);
            Assert.That(r.Err, Does.Contain("WARNING: " + P("cut.csv.gz") + ": looks truncated: "));
            // the whole file, gzip'd: no warning
            using (var ms = new MemoryStream())
            {
                using (var gz = new System.IO.Compression.GZipStream(ms, System.IO.Compression.CompressionLevel.Optimal, true)) gz.Write(raw, 0, raw.Length);
                File.WriteAllBytes(P("whole.csv.gz"), ms.ToArray());
            }
            Assert.That(Replay(P("whole.csv.gz")).Code, Is.EqualTo(0));
        }


        // the canonical rig as the replay writes it (ROOT pelvis ... left_wrist, no frames)
        string CanonicalRigText()
        {
            string path = P("canonical-rig.bvh");
            using (var w = new RigBvhWriter(path, RigDescription.Canonical(), 60)) w.Finish();
            return File.ReadAllText(path);
        }

        string Rig(string name, string text) { File.WriteAllText(P(name), text); return P(name); }

        // a chain of n joints under the head (a tail of tiny bones), written as text
        static string Chain(int n)
        {
            var b = new StringBuilder();
            for (int k = 0; k < n; k++) b.Append("JOINT tail").Append(k).Append("\n{\nOFFSET 0 0.0001 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n");
            b.Append("End Site\n{\nOFFSET 0 0.0001 0\n}\n");
            for (int k = 0; k < n; k++) b.Append("}\n");
            return b.ToString();
        }

        static string UnderHead(string rig, string inserted)
        {
            int head = rig.IndexOf("JOINT head", StringComparison.Ordinal);
            int channels = rig.IndexOf("CHANNELS", head, StringComparison.Ordinal);
            int eol = rig.IndexOf('\n', channels) + 1;
            return rig.Substring(0, eol) + inserted + rig.Substring(eol);
        }

        [Test, Timeout(120000)]
        public void RigHundredThousandDeep_NamedError()
        {
            string rig = Rig("deep.bvh", UnderHead(CanonicalRigText(), Chain(100000)));
            var r = Replay(Recording("ok.csv", 20), "--rig", rig);
            Assert.That(r.Code, Is.EqualTo(2), r.ToString());
            Assert.That(r.Err, Does.Contain("deep.bvh:").And.Contain("more than " + BvhRig.MaxNodes + " joints and End Sites"));
            Assert.That(!Directory.Exists(P("out")) || Directory.GetFiles(P("out")).Length == 0, Is.True, "nothing left behind (no .motion.tmp)");
        }

        [Test, Timeout(300000)]
        public void RigFourThousandDeep_WrittenWithoutRecursion()
        {
            // on a thread with a 256 KiB stack: a writer recursing per joint overflows it
            string rig = Rig("deep.bvh", UnderHead(CanonicalRigText(), Chain(BvhRig.MaxNodes - 60)));
            ReplayCli.Outcome r = null;
            var t = new System.Threading.Thread(() => r = Replay(Recording("ok.csv", 10), "--rig", rig, "--no-feet"), 256 * 1024);
            t.Start(); t.Join();
            Assert.That(r.Code, Is.EqualTo(0).Or.EqualTo(ReplayCommand.UnusableInput), r.ToString());
            var bvh = BvhFile.Parse(r.Mode("streaming").GetProperty("bvh").GetString());
            Assert.That(bvh.IndexOf("tail" + (BvhRig.MaxNodes - 61)), Is.GreaterThan(0));
        }

        [TestCase("CHANNELS 1e10", "expected a channel count from 0 to 6, found '1e10'")]
        [TestCase("CHANNELS -1", "expected a channel count from 0 to 6, found '-1'")]
        [TestCase("End Site JOINT", "an End Site holds no joints, found 'JOINT'")]
        [TestCase("OFFSET 1e400", "expected a finite number, found '1e400'")]
        [TestCase("Xrotaton", "expected a channel name (Xposition ... Zrotation), found 'Xrotaton'")]
        [TestCase("no brace", "expected '{', found 'OFFSET'")]
        [TestCase("cut", "the hierarchy ends inside")]
        [Timeout(60000)]
        public void RigMalformedToken_NamedWithLine(string damage, string message)
        {
            string text = CanonicalRigText();
            int spine = text.IndexOf("JOINT spine2", StringComparison.Ordinal);
            int ch = text.IndexOf("CHANNELS 3", spine, StringComparison.Ordinal);
            int line = text.Substring(0, ch).Split('\n').Length;
            switch (damage)
            {
                case "CHANNELS 1e10": text = text.Substring(0, ch) + "CHANNELS 1e10" + text.Substring(ch + 10); break;
                case "CHANNELS -1": text = text.Substring(0, ch) + "CHANNELS -1" + text.Substring(ch + 10); break;
                case "Xrotaton": text = text.Substring(0, ch) + text.Substring(ch, 60).Replace("Xrotation", "Xrotaton") + text.Substring(ch + 60); break;
                case "End Site JOINT":
                    int end = text.IndexOf("End Site", StringComparison.Ordinal);
                    int close = text.IndexOf('}', end);
                    line = text.Substring(0, close).Split('\n').Length;
                    text = text.Substring(0, close) + "JOINT inner\n{\nOFFSET 0 1 0\nCHANNELS 0\n}\n" + text.Substring(close);
                    break;
                case "OFFSET 1e400":
                    int off = text.IndexOf("OFFSET", spine, StringComparison.Ordinal);
                    line = text.Substring(0, off).Split('\n').Length;
                    text = text.Substring(0, off) + "OFFSET 1e400 0 0\n" + text.Substring(text.IndexOf('\n', off) + 1);
                    break;
                case "no brace":
                    int brace = text.IndexOf('{', spine);
                    line = text.Substring(0, brace).Split('\n').Length + 1;
                    text = text.Substring(0, brace) + text.Substring(brace + 1);
                    break;
                case "cut": text = text.Substring(0, text.IndexOf("MOTION", StringComparison.Ordinal) - 4); line = -1; break;
            }
            var r = Replay(Recording("ok.csv", 20), "--rig", Rig("bad.bvh", text));
            Assert.That(r.Code, Is.EqualTo(2), r.ToString());
            Assert.That(r.Err, Does.Contain("rig (--rig) " + P("bad.bvh") + ":" + (line > 0 ? line + ": " : "")).And.Contain(message));
            Assert.That(r.Err, Does.Not.Contain("internal error"));
        }

        [TestCase("left_wrist"), TestCase("head"), Timeout(60000)]
        public void RigMissingBone_NamesThatBone(string bone)
        {
            string text = CanonicalRigText().Replace("JOINT " + bone + "\n", "JOINT somethingelse\n");
            var r = Replay(Recording("ok.csv", 20), "--rig", Rig("missing.bvh", text));
            Assert.That(r.Code, Is.EqualTo(2), r.ToString());
            Assert.That(r.Err, Does.Contain("has no bone named " + bone));
        }

        [Test, Timeout(60000)]
        public void RigDuplicateName_NamesBothLines()
        {
            string text = CanonicalRigText();
            int first = text.Split('\n').ToList().FindIndex(l => l.Trim() == "JOINT left_toe") + 1;
            text = text.Replace("JOINT right_toe\n", "JOINT left_toe\n");
            var r = Replay(Recording("ok.csv", 20), "--rig", Rig("dup.bvh", text));
            Assert.That(r.Code, Is.EqualTo(2), r.ToString());
            Assert.That(r.Err, Does.Contain("the joint name 'left_toe' is used twice (first on line " + first + ")"));
        }

        [Test, Timeout(60000)]
        public void RigNameWithSlash_Loads()
        {
            string text = CanonicalRigText().Replace("JOINT left_toe\n", "JOINT left_toe/End\n").Replace("JOINT neck\n", "JOINT neck/1\n");
            var r = Replay(Recording("ok.csv", 30), "--rig", Rig("slash.bvh", text));
            Assert.That(r.Code, Is.EqualTo(0), r.ToString());
        }

        [TestCase("1e20"), TestCase("1e38"), TestCase("40"), Timeout(60000)]
        public void RigImpossibleBone_Refused(string x)
        {
            string text = CanonicalRigText();
            int wrist = text.IndexOf("JOINT left_wrist", StringComparison.Ordinal);
            int off = text.IndexOf("OFFSET", wrist, StringComparison.Ordinal);
            int line = text.Substring(0, off).Split('\n').Length - 2;   // the JOINT line
            text = text.Substring(0, off) + "OFFSET " + x + " 0 0\n" + text.Substring(text.IndexOf('\n', off) + 1);
            var r = Replay(Recording("ok.csv", 20), "--rig", Rig("long.bvh", text));
            Assert.That(r.Code, Is.EqualTo(2), r.ToString());
            Assert.That(r.Err, Does.Contain("long.bvh:" + line + ": the bone to left_wrist is").And.Contain("no body has such a bone"));
        }

        [Test, Timeout(120000)]
        public void RigWithLongMotion_HierarchyOnlyRead()
        {
            string text = CanonicalRigText();
            int channels = 0;
            foreach (string l in text.Split('\n')) if (l.Trim().StartsWith("CHANNELS")) channels += int.Parse(l.Trim().Split(' ')[1]);
            string row = string.Join(" ", Enumerable.Repeat("0", channels)) + "\n";
            const int frames = 200000;
            using (var w = new StreamWriter(P("long-motion.bvh")))
            {
                w.Write(text.Substring(0, text.IndexOf("MOTION", StringComparison.Ordinal)));
                w.Write("MOTION\nFrames: " + frames + "\nFrame Time: 0.01\n");
                for (int f = 0; f < frames; f++) w.Write(row);
            }
            long size = new FileInfo(P("long-motion.bvh")).Length;
            long before = GC.GetAllocatedBytesForCurrentThread();
            BvhRig.Load(P("long-motion.bvh"), 0, out string note);
            long allocated = GC.GetAllocatedBytesForCurrentThread() - before;
            TestContext.WriteLine("a " + size / (1 << 20) + " MiB rig read with " + allocated / 1024 + " KiB allocated");
            Assert.That(allocated, Is.LessThan(4L << 20), "the MOTION section a rig does not need is not read");
        }

        // the synthetic player scaled to another eye height (every position about the floor)
        string Scaled(string name, int rows, float eyeHeight)
        {
            float k = eyeHeight / SyntheticMotion.At(0).Head.Position.Y;
            string path = P(name);
            using (var w = TrackerCsvWriter.Create(path))
            {
                w.WriteHeader();
                for (int i = 0; i < rows; i++)
                {
                    TrackerFrame f = SyntheticMotion.At(i / 90.0);
                    for (int s = 0; s < 3; s++) { var t = f[s]; t.Position = t.Position * k; f[s] = t; }
                    w.WriteFrame(in f);
                }
            }
            return path;
        }

        [TestCase(1.0f), TestCase(1.3f), TestCase(2.2f), Timeout(120000)]
        public void SupportedEyeHeights_CalibratedAndScaled(float eye)
        {
            var adult = Replay(Scaled("adult.csv", 360, 1.62f)).Mode("streaming");
            double adultPelvis = adult.GetProperty("pelvis_height_mean_m").GetDouble();
            Directory.Delete(P("out"), true);
            var r = Replay(Scaled("user.csv", 360, eye));
            Assert.That(r.Code, Is.EqualTo(0), r.ToString());
            var s = r.Mode("streaming");
            Assert.That(s.GetProperty("eye_height_clamped").GetBoolean(), Is.False);
            Assert.That(s.GetProperty("calibrated_eye_height_m").GetDouble(), Is.EqualTo(eye).Within(0.03 * eye));
            // the same motion at another size: the pelvis scales with the eye height (not a squatting adult)
            Assert.That(s.GetProperty("pelvis_height_mean_m").GetDouble() / adultPelvis, Is.EqualTo(eye / 1.62).Within(0.06));
        }

        [TestCase(0.79f), TestCase(2.38f), Timeout(60000)]
        public void EyeHeightOutsideTheRange_ClampedAndWarned(float eye)
        {
            var r = Replay(Scaled("user.csv", 360, eye));
            Assert.That(r.Code, Is.EqualTo(ReplayCommand.UnusableInput), r.ToString());
            Assert.That(r.Err, Does.Contain("WARNING: streaming: the user's eye height measured ").And.Contain(" m, outside the supported 0.9-2.3 m"));
            var s = r.Mode("streaming");
            Assert.That(s.GetProperty("eye_height_clamped").GetBoolean(), Is.True);
            Assert.That(s.GetProperty("measured_eye_height_m").GetDouble(), Is.EqualTo(eye).Within(0.02 * eye), "the HMD's highest level height (the head bobs 2 %)");
            Assert.That(s.GetProperty("calibrated_eye_height_m").GetDouble(), Is.EqualTo(eye < 1 ? HeightCalibration.MinEyeHeight : HeightCalibration.MaxEyeHeight).Within(1e-3),
                "drawn at the nearest supported height, not the training one");
            Assert.That(r.Summary.RootElement.GetProperty("rejected_input_fraction").GetDouble(), Is.GreaterThan(0.5));
        }

        [Test, Timeout(60000)]
        public void LyingOnTheFloor_TheBodyStaysAbove_AndTheWholeBodyIsMeasured()
        {
            // 4 s standing, then lying on the back: the HMD 0.2 m up looking at the ceiling, the hands beside the hips
            string path = P("lying.csv");
            using (var w = TrackerCsvWriter.Create(path))
            {
                w.WriteHeader();
                for (int i = 0; i < 900; i++)
                {
                    double t = i / 90.0;
                    TrackerFrame f = SyntheticMotion.At(t);
                    if (t > 4)
                    {
                        float z = 0.02f * MathF.Sin((float)t);
                        f.Head = new TrackerSample(new Vec3(0f, 0.2f, 0.8f + z), Quat.AngleAxis(-90f, Vec3.UnitX));
                        f.Left = new TrackerSample(new Vec3(-0.3f, 0.1f, 0.1f), Quat.AngleAxis(90f, Vec3.UnitZ));
                        f.Right = new TrackerSample(new Vec3(0.3f, 0.1f, 0.1f), Quat.AngleAxis(-90f, Vec3.UnitZ));
                    }
                    w.WriteFrame(in f);
                }
            }
            var r = Replay(path);
            var s = r.Mode("streaming");
            TestContext.WriteLine("pelvis min " + s.GetProperty("pelvis_height_min_m") + " m, soles " + s.GetProperty("floor_penetration_max_m") + " m, body " + s.GetProperty("body_floor_penetration_max_m") + " m below the floor");
            Assert.That(s.GetProperty("body_floor_penetration_max_m").GetDouble(), Is.LessThanOrEqualTo(0.001), "no joint above the feet under the floor");
            Assert.That(s.GetProperty("pelvis_height_min_m").GetDouble(), Is.GreaterThanOrEqualTo(0.0));
        }

        [TestCase("utf-16"), TestCase("utf-16-bom"), TestCase("utf-8-bom"), TestCase("cr"), TestCase("crlf"), TestCase("latin-1-comment"), Timeout(60000)]
        public void EncodingsAndLineEnds_ReplayTheSameRows(string kind)
        {
            string text = File.ReadAllText(Recording("plain.csv", 120));
            byte[] bytes = kind switch
            {
                "utf-16" => Encoding.Unicode.GetBytes(text),
                "utf-16-bom" => Encoding.Unicode.GetPreamble().Concat(Encoding.Unicode.GetBytes(text)).ToArray(),
                "utf-8-bom" => Encoding.UTF8.GetPreamble().Concat(Encoding.UTF8.GetBytes(text)).ToArray(),
                "cr" => Encoding.ASCII.GetBytes(text.Replace("\n", "\r")),
                "crlf" => Encoding.ASCII.GetBytes(text.Replace("\n", "\r\n")),
                _ => new byte[] { (byte)'#', (byte)' ', 0xE9, 0xFC, (byte)'\n' }.Concat(Encoding.ASCII.GetBytes(text)).ToArray(),
            };
            File.WriteAllBytes(P("enc.csv"), bytes);
            var r = Replay(P("enc.csv"));
            if (kind == "utf-16")
            {
                Assert.That(r.Code, Is.EqualTo(2), r.ToString());
                Assert.That(r.Err, Does.Contain("UTF-16 without a byte-order mark? Save it as UTF-8"));
                return;
            }
            Assert.That(r.Code, Is.EqualTo(0), r.ToString());
            Assert.That(r.Summary.RootElement.GetProperty("frames").GetInt64(), Is.EqualTo(120));
            Assert.That(r.Summary.RootElement.GetProperty("bad_rows").GetInt64(), Is.EqualTo(0));
        }

        [Test, Timeout(60000)]
        public void BundledRecording_EveryRowInTheBvh()
        {
            var r = Replay(RepoPaths.ReplayCsv);
            var s = r.Summary.RootElement;
            Assert.That(s.GetProperty("streaming").GetProperty("bvh_frames").GetInt64(), Is.EqualTo(s.GetProperty("frames").GetInt64()), r.ToString());
        }

        sealed class Peak
        {
            long _v;
            public long Value => System.Threading.Interlocked.Read(ref _v);
            public void See(long m)
            {
                long seen;
                do { seen = Value; if (m <= seen) return; }
                while (System.Threading.Interlocked.CompareExchange(ref _v, m, seen) != seen);
            }
        }
    }
}
