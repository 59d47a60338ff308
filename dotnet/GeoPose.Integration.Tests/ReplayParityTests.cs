using System;
using System.Collections.Generic;
using System.IO;
using GeoPose.Core;
using GeoPose.Replay;
using NUnit.Framework;

namespace GeoPose.Integration.Tests
{
    /// <summary>
    /// Replay parity: the bundled recording (Tests/Data~/replay.csv, a held-out clip's imaginary
    /// trackers at exact 60 Hz) replayed through the whole C# pipeline — guard, resampler, avatar
    /// frame, features, ONNX Runtime, decode, FK, smoothing off — over the clip's own offsets reproduces
    /// Python's MPJPE and root PE for that clip within 0.1 cm. The metrics are computed here from
    /// positions (PoseMetrics), not by the pipeline.
    /// </summary>
    public class ReplayParityTests
    {
        const double ToleranceCm = 0.1;

        internal static (List<TrackerFrame> frames, ReplayTruth truth) LoadReplay()
        {
            string csv = RepoPaths.ReplayCsv, json = RepoPaths.ReplayTruth;
            if (!File.Exists(csv) || !File.Exists(json))
            {
                string why = "replay recording not there yet (" + csv + " and " + json +
                    "): made by `python3 -m geopose recording` on the held-out clip; this parity test waits for it";
                // in CI (CI=true) a missing recording fails: nothing may pass silently there
                if (string.Equals(Environment.GetEnvironmentVariable("CI")?.Trim(), "true", StringComparison.OrdinalIgnoreCase))
                    Assert.Fail(why);
                Assert.Ignore(why);
            }
            var errors = new List<TrackerCsvError>();
            var frames = ReplayRunner.ReadCsv(csv, errors);
            Assert.That(errors, Is.Empty, "bad rows in " + csv);
            var truth = ReplayTruth.Load(json);
            Assert.That(frames.Count, Is.EqualTo(truth.Frames), "frames in " + csv + " vs positions in " + json);
            return (frames, truth);
        }

        [TestCase(PoseModelKind.Windowed, Backends.OnnxRuntime)]
        [TestCase(PoseModelKind.Streaming, Backends.OnnxRuntime)]
        [TestCase(PoseModelKind.Windowed, Backends.Managed)]
        [TestCase(PoseModelKind.Streaming, Backends.Managed)]
        public void Replay_ReproducesPythonMetrics(PoseModelKind kind, string backend)
        {
            var (frames, truth) = LoadReplay();
            ExpectedMetrics expected;
            if (!truth.TryExpected(kind, out expected))
            {
                string msg = RepoPaths.ReplayTruth + " has no expected." + kind.ToString().ToLowerInvariant() + " metrics (written when `geopose recording` is given the model)";
                if (Environment.GetEnvironmentVariable("GEOPOSE_REPLAY_DIR") != null) Assert.Ignore(msg);
                Assert.Fail(msg);
            }
            ReplayResult result;
            using (var model = ReplayRunner.Open(backend, kind))
                result = ReplayRunner.Run(model, Skeleton.CanonicalWithOffsets(truth.Offsets), frames);
            Assert.That(result.NonFiniteFrames, Is.EqualTo(0), "non-finite poses");
            Assert.That(result.Stats.Discontinuities, Is.EqualTo(0), "the clean recording must not trigger the guard");
            Assert.That(result.HeldFrames, Is.EqualTo(0), "held poses");
            var (mpjpe, rootPe) = PoseMetrics.Mean(result.Positions, truth.Positions, truth.Frames);
            TestContext.WriteLine(kind + " (" + backend + ") on " + truth.Source + " (" + truth.Frames + " frames): MPJPE C# " + mpjpe.ToString("F4") +
                " cm vs Python " + expected.MpjpeCm.ToString("F4") + " cm (diff " + (mpjpe - expected.MpjpeCm).ToString("+0.0E+0;-0.0E+0") +
                "); root PE C# " + rootPe.ToString("F4") + " vs " + expected.RootPeCm.ToString("F4") + " cm (diff " + (rootPe - expected.RootPeCm).ToString("+0.0E+0;-0.0E+0") + ")");
            Assert.That(mpjpe, Is.EqualTo(expected.MpjpeCm).Within(ToleranceCm), "MPJPE (cm)");
            Assert.That(rootPe, Is.EqualTo(expected.RootPeCm).Within(ToleranceCm), "root PE (cm)");
        }

        [Test]
        public void Replay_OneModelStepPerFrame()
        {
            // The recording's stamps are exact 60 Hz ticks: the resampler must pass them one to one,
            // or the parity above would compare shifted frames.
            var (frames, truth) = LoadReplay();
            var result = ReplayRunner.Run(PoseModelKind.Streaming, Skeleton.CanonicalWithOffsets(truth.Offsets), frames);
            Assert.That(result.Stats.ModelCalls, Is.EqualTo(frames.Count));
        }
    }
}
