using System;
using GeoPose.Core;
using GeoPose.OnnxRuntime;
using GeoPose.Replay;
using NUnit.Framework;

namespace GeoPose.Integration.Tests
{
    /// <summary>
    /// The zero-allocation standard (DEVELOPERS.md) with the real backends INSIDE the measurement: 10,000 frames of the full
    /// pipeline (90 Hz jittered input -> resampler -> frame math -> ONNX Runtime or the managed
    /// backend -> decode -> FK) on
    /// GC.GetAllocatedBytesForCurrentThread. Core's own AllocationTests cover the pipeline with the
    /// fake backend. The collection-based Run path is measured too, to show what it costs.
    /// </summary>
    public class OrtAllocationTests
    {
        const int Warmup = 300, Frames = 10000;

        // Windowed at 120 Hz input (a tick every other frame) keeps its ~35x costlier calls inside the
        // test budget; streaming at 90 Hz (2 ticks every 3 frames).
        [TestCase(PoseModelKind.Streaming, 1, 90)]
        [TestCase(PoseModelKind.Streaming, 8, 90)]
        [TestCase(PoseModelKind.Windowed, 1, 120)]
        public void FullPipeline_OrtIoBinding_ZeroBytes(PoseModelKind kind, int avatars, int rateHz)
        {
            long bytes = Measure(kind, avatars, rateHz, Frames, OrtRunPath.IoBinding, out long calls);
            TestContext.WriteLine(kind + ", " + avatars + " avatar(s), " + rateHz + " Hz input, IOBinding: " + bytes + " bytes over " + Frames + " frames (" + calls + " ORT calls)");
            Assert.That(bytes, Is.EqualTo(0));
        }

        // The managed backend inside the measurement: pipeline + ManagedPoseModel (windowed with its
        // sliding-window memo, at 60 Hz so every call slides by one tick).
        [TestCase(PoseModelKind.Streaming, 1, 90)]
        [TestCase(PoseModelKind.Streaming, 8, 90)]
        [TestCase(PoseModelKind.Windowed, 1, 60)]
        public void FullPipeline_ManagedBackend_ZeroBytes(PoseModelKind kind, int avatars, int rateHz)
        {
            ManagedPoseModel managed = null;
            long bytes = Measure(() => managed = ManagedPoseModel.Load(RepoPaths.Weights, kind, avatars), avatars, rateHz, Frames, out long calls);
            TestContext.WriteLine(kind + ", " + avatars + " avatar(s), " + rateHz + " Hz input, managed backend: " + bytes + " bytes over " + Frames +
                " frames (" + calls + " model calls" + (kind == PoseModelKind.Windowed ? ", " + managed.WindowsFromMemo + " windows from the sliding memo" : "") + ")");
            Assert.That(bytes, Is.EqualTo(0));
        }

        [Test]
        public void FullPipeline_OrtCollectionRun_Measured()
        {
            // Not the path OrtPoseModel uses by default; reported, with a loose bound so a regression in
            // ORT's managed wrapper shows up here and not in a profiler later.
            long bytes = Measure(PoseModelKind.Streaming, 1, 90, 3000, OrtRunPath.PreallocatedRun, out long calls);
            double perCall = bytes / (double)calls;
            TestContext.WriteLine("Streaming, Run(names, OrtValues, names, OrtValues): " + bytes + " bytes over " + calls + " ORT calls = " + perCall.ToString("F1") + " bytes/call");
            Assert.That(perCall, Is.LessThanOrEqualTo(1024));
        }

        static long Measure(PoseModelKind kind, int avatars, int rateHz, int frames, OrtRunPath path, out long calls) =>
            Measure(() => OrtPoseModel.Load(RepoPaths.ModelFor(kind), avatars, new OrtPoseModelOptions { RunPath = path }), avatars, rateHz, frames, out calls);

        static long Measure(Func<IPoseModel> open, int avatars, int rateHz, int frames, out long calls)
        {
            var input = SyntheticMotion.Stream(Warmup + frames, rateHz, jitter: 0.002, seed: 7);
            using var model = open();
            using var p = new PosePipeline(model, Skeleton.Canonical(), avatars, new PipelineSettings());
            for (int i = 0; i < Warmup; i++) Step(p, input[i], avatars);
            long before0 = p.Stats.ModelCalls;
            long before = GC.GetAllocatedBytesForCurrentThread();
            for (int i = Warmup; i < Warmup + frames; i++) Step(p, input[i], avatars);
            long bytes = GC.GetAllocatedBytesForCurrentThread() - before;
            calls = p.Stats.ModelCalls - before0;
            Assert.That(p.Stats.ModelErrors, Is.EqualTo(0), "model errors");
            Assert.That(calls, Is.GreaterThanOrEqualTo(frames / 2), "model calls");
            return bytes;
        }

        static void Step(PosePipeline p, in TrackerFrame f, int avatars)
        {
            for (int b = 0; b < avatars; b++) p.Submit(b, f);
            p.Update();
        }
    }
}
