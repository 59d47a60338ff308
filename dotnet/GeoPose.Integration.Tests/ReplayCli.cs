using System;
using System.IO;
using System.Text.Json;
using GeoPose.Replay;
using NUnit.Framework;

namespace GeoPose.Integration.Tests
{
    /// <summary>Runs the replay command in-process (what `GeoPose.Demo replay` runs) and captures what it says.</summary>
    internal static class ReplayCli
    {
        internal sealed class Outcome
        {
            public int Code;
            public string Out, Err;
            public string OutDir;
            public JsonDocument Summary;
            public string SummaryPath => Path.Combine(OutDir, "summary.json");
            public JsonElement Mode(string m) => Summary.RootElement.GetProperty(m);
            public override string ToString() => "exit " + Code + "\nstdout:\n" + Out + "\nstderr:\n" + Err;
        }

        /// <summary>A fresh temporary folder (deleted by the caller's TearDown through <see cref="Cleanup"/>).</summary>
        internal static string TempDir(string tag)
        {
            string d = Path.Combine(Path.GetTempPath(), "geopose-" + tag + "-" + Guid.NewGuid().ToString("N").Substring(0, 8));
            Directory.CreateDirectory(d);
            return d;
        }

        internal static void Cleanup(string dir)
        {
            try { if (dir != null && Directory.Exists(dir)) Directory.Delete(dir, true); } catch (IOException) { } catch (UnauthorizedAccessException) { }
        }

        internal static Outcome Run(string outDir, params string[] args)
        {
            var o = new StringWriter();
            var e = new StringWriter();
            int code = ReplayCommand.Main(args, o, e);
            var r = new Outcome { Code = code, Out = o.ToString(), Err = e.ToString(), OutDir = outDir };
            if (outDir != null && File.Exists(r.SummaryPath)) r.Summary = JsonDocument.Parse(File.ReadAllBytes(r.SummaryPath));
            return r;
        }

        /// <summary>The command's contract for any failure: a named message, no stack trace, nothing that moves a terminal.</summary>
        internal static void AssertCleanMessage(Outcome r)
        {
            string all = r.Out + r.Err;
            Assert.That(all, Does.Not.Contain("   at "), "a stack trace was printed\n" + r);
            Assert.That(all, Does.Not.Contain("Exception:"), "an exception was printed\n" + r);
            foreach (char c in all)
                Assert.That(c >= 0x20 || c == '\n' || c == '\r' || c == '\t', Is.True, "control character U+" + ((int)c).ToString("X4") + " printed\n" + r);
        }
    }
}
