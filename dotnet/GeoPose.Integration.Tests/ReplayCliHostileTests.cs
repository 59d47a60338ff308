using System;
using System.Diagnostics;
using System.IO;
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
