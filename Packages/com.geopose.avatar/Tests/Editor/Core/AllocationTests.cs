using System;
using NUnit.Framework;

namespace GeoPose.Core.Tests
{
    /// <summary>
    /// The per-frame path allocates nothing on the managed heap in steady state. Measured with
    /// GC.GetAllocatedBytesForCurrentThread over 10,000 frames of a 90 Hz jittered stream. The model
    /// backend inside the measurement is the allocation-free fake: real backends (ONNX Runtime,
    /// Sentis) are measured by their own tests, so this covers Runtime/Core only.
    /// </summary>
    public class AllocationTests
    {
        [TestCase(PoseModelKind.Windowed, 1)]
        [TestCase(PoseModelKind.Streaming, 1)]
        [TestCase(PoseModelKind.Windowed, 8)]
        [TestCase(PoseModelKind.Streaming, 8)]
        public void SteadyState10000Frames_ZeroBytes_FakeBackendInside_RealBackendOutside(PoseModelKind kind, int avatars)
        {
            const int warmup = 500, frames = 10000;
            double[] stamps = TestMotion.Stamps(warmup + frames, 90, 0.002, 0.05, 31);
            var input = new TrackerFrame[stamps.Length];
            for (int i = 0; i < stamps.Length; i++) input[i] = TestMotion.At(stamps[i]);
            using (var p = new PosePipeline(new FakePoseModel(kind), Skeleton.Canonical(), avatars))
            {
                for (int i = 0; i < warmup; i++) Frame(p, input[i], avatars);
                long before = GC.GetAllocatedBytesForCurrentThread();
                for (int i = warmup; i < warmup + frames; i++) Frame(p, input[i], avatars);
                long bytes = GC.GetAllocatedBytesForCurrentThread() - before;
                TestContext.WriteLine(kind + ", " + avatars + " avatar(s): " + bytes + " bytes allocated over " + frames + " frames (" + p.Stats.ModelCalls + " model calls in all)");
                Assert.That(bytes, Is.EqualTo(0));
            }
        }

        static void Frame(PosePipeline p, TrackerFrame f, int avatars)
        {
            for (int b = 0; b < avatars; b++) p.Submit(b, f);
            p.Update();
        }
    }
}
