using System;
using System.IO;
using System.Text.Json;
using GeoPose.Replay;
using NUnit.Framework;

namespace GeoPose.Integration.Tests
{
    /// <summary>
    /// The replay's viewer.html: written beside the other outputs with every BVH frame and input frame
    /// in it, its path printed last; without three.js installed, the rest written and the reason said.
    /// (The page itself runs in a browser under `make test-viewer`.)
    /// </summary>
    [TestFixture]
    public class ReplayViewerTests
    {
        string _dir;
        [SetUp] public void Make() => _dir = ReplayCli.TempDir("viewer");
        [TearDown] public void Clean() => ReplayCli.Cleanup(_dir);

        static ReplayOptions Quick(string outDir) => new ReplayOptions
        {
            Recording = RepoPaths.ReplayCsv, TruthPath = RepoPaths.ReplayTruth, OutDir = outDir,
            Modes = new System.Collections.Generic.List<GeoPose.Core.PoseModelKind> { GeoPose.Core.PoseModelKind.Streaming },
            Compare = false, Pictures = false, Warmup = false, ProgressSeconds = 0,
        };

        [Test, Timeout(300000)]
        public void WritesThePage_WithEveryFrame_AndPrintsItsPathLast()
        {
            if (!File.Exists(Path.Combine(ReplayViewer.SourceDir, "node_modules", "three", "build", "three.module.js")))
            {
                if (Environment.GetEnvironmentVariable("CI") == "true") Assert.Fail("three.js is not installed in " + ReplayViewer.SourceDir + " (make setup runs npm ci)");
                Assert.Ignore("three.js is not installed in " + ReplayViewer.SourceDir + " (npm ci there)");
            }
            string outDir = Path.Combine(_dir, "out");
            var stdout = new StringWriter(); var stderr = new StringWriter();
            int code = ReplayCommand.Execute(Quick(outDir), stdout, stderr);
            Assert.That(code, Is.EqualTo(0), stderr.ToString());
            string[] lines = stdout.ToString().TrimEnd().Split('\n');
            string page = Path.Combine(outDir, ReplayViewer.FileName);
            Assert.That(lines[lines.Length - 1], Does.StartWith("viewer: " + page));
            string html = File.ReadAllText(page);
            const string open = "<script type=\"application/json\" id=\"geopose-data\">";
            int at = html.IndexOf(open, StringComparison.Ordinal) + open.Length;
            using var data = JsonDocument.Parse(html.Substring(at, html.IndexOf("</script>", at, StringComparison.Ordinal) - at));
            using var summary = JsonDocument.Parse(File.ReadAllText(Path.Combine(outDir, "summary.json")));
            JsonElement mode = data.RootElement.GetProperty("modes").GetProperty("streaming");
            long frames = summary.RootElement.GetProperty("streaming").GetProperty("bvh_frames").GetInt64();
            Assert.That(mode.GetProperty("frames").GetInt64(), Is.EqualTo(frames));
            Assert.That(mode.GetProperty("bones").GetBytesFromBase64().Length, Is.EqualTo(frames * mode.GetProperty("nodes").GetArrayLength() * 3 * 2));
            Assert.That(mode.GetProperty("trackers").GetBytesFromBase64().Length, Is.EqualTo(frames * ViewerTrack.TrackerValues * 2));
            Assert.That(mode.GetProperty("truth").GetBytesFromBase64().Length, Is.EqualTo(frames * GeoPose.Core.CanonicalSkeleton.PointCount * 3 * 2));
            Assert.That(mode.GetProperty("series").GetProperty("t").GetBytesFromBase64().Length, Is.EqualTo(summary.RootElement.GetProperty("frames").GetInt64() * 8));
        }

        [Test]
        public void PastTheLongestPage_KeepsNothing_AndWritesNoPage()
        {
            var track = new ViewerTrack(false);
            var trackers = new GeoPose.Core.TrackerFrame();
            var m = AvatarMetrics.FrameValues.None;
            long frames = 0;
            for (double t = ViewerTrack.MaxSeconds - 1; t < ViewerTrack.MaxSeconds + 1; t += 0.1) track.Add(++frames, t, in trackers, in m, null);
            Assert.That(track.TooLong, Is.True);
            var result = new ModeResult { Viewer = track, BvhPath = Path.Combine(_dir, "none.bvh") };
            string src = Path.Combine(_dir, "viewer-source"), three = Path.Combine(src, "node_modules", "three", "build");
            Directory.CreateDirectory(three);
            foreach (string f in new[] { "three.core.js", "three.module.js" }) File.WriteAllText(Path.Combine(three, f), "");
            string page = ReplayViewer.Write(src, _dir, "long.csv", Backends.Managed, 0f, new[] { ("streaming", result) }, out string why);
            Assert.That(page, Is.Null);
            Assert.That(why, Does.Contain("longer than " + ViewerTrack.MaxSeconds / 60 + " minutes"));
            Assert.That(File.Exists(Path.Combine(_dir, ReplayViewer.FileName)), Is.False);
        }

        [Test, Timeout(300000)]
        public void WithoutThreeJs_WritesTheRest_AndSaysWhy()
        {
            string src = Path.Combine(_dir, "viewer-source");
            Directory.CreateDirectory(src);
            foreach (string f in new[] { "viewer-template.html", "viewer.js" }) File.Copy(Path.Combine(ReplayViewer.SourceDir, f), Path.Combine(src, f));
            string outDir = Path.Combine(_dir, "out");
            var o = Quick(outDir);
            o.ViewerDir = src;
            var stdout = new StringWriter(); var stderr = new StringWriter();
            int code = ReplayCommand.Execute(o, stdout, stderr);
            Assert.That(code, Is.EqualTo(0), stderr.ToString());
            Assert.That(stderr.ToString(), Does.Contain("note: no viewer.html: three.js is not installed"));
            Assert.That(stderr.ToString(), Does.Contain("npm ci"));
            Assert.That(File.Exists(Path.Combine(outDir, "summary.json")) && File.Exists(Path.Combine(outDir, "geopose-streaming.bvh")));
            Assert.That(File.Exists(Path.Combine(outDir, ReplayViewer.FileName)), Is.False);
        }
    }
}
