using System;
using NUnit.Framework;

namespace GeoPose.Core.Tests
{
    /// <summary>
    /// The per-frame path allocates nothing on the managed heap in steady state. Measured with
    /// Allocations (a GC.Alloc Recorder in Unity, GC.GetAllocatedBytesForCurrentThread on .NET) over 10,000 frames of a 90 Hz jittered stream. The model
    /// backend inside the measurement is the allocation-free fake: real backends (ONNX Runtime,
    /// Sentis) are measured by their own tests, so this covers Runtime/Core only.
    /// </summary>
    public class AllocationTests
    {
        [TestCase(PoseModelKind.Windowed, 1, false)]
        [TestCase(PoseModelKind.Streaming, 1, false)]
        [TestCase(PoseModelKind.Windowed, 8, false)]
        [TestCase(PoseModelKind.Streaming, 8, false)]
        [TestCase(PoseModelKind.Windowed, 1, true)]
        [TestCase(PoseModelKind.Streaming, 8, true)]
        public void SteadyState10000Frames_ZeroBytes_FakeBackendInside_RealBackendOutside(PoseModelKind kind, int avatars, bool inputSmoothing)
        {
            const int warmup = 500, frames = 10000;
            double[] stamps = TestMotion.Stamps(warmup + 3 * frames, 90, 0.002, 0.05, 31);
            var input = new TrackerFrame[stamps.Length];
            for (int i = 0; i < stamps.Length; i++) input[i] = TestMotion.At(stamps[i]);
            using (var p = new PosePipeline(new FakePoseModel(kind), Skeleton.Canonical(), avatars, new PipelineSettings { InputSmoothing = inputSmoothing }))
            {
                Run(p, input, 0, warmup, avatars);
                // The runtime itself (JIT tiering, test host) can put a few bytes on this thread once;
                // an allocation of the frame path shows in every window, so the best of three counts.
                long best = long.MaxValue;
                string all = "";
                for (int attempt = 0; attempt < 3 && best != 0; attempt++)
                {
                    var before = Allocations.Start();
                    Run(p, input, warmup + attempt * frames, frames, avatars);
                    long bytes = before.Stop();
                    best = Math.Min(best, bytes);
                    all += (all.Length > 0 ? ", " : "") + bytes;
                }
                TestContext.WriteLine(kind + ", " + avatars + " avatar(s), input smoothing " + inputSmoothing + ": " + best + " bytes allocated over " + frames + " frames (windows: " + all + "; " + p.Stats.ModelCalls + " model calls in all)");
                Assert.That(best, Is.EqualTo(0));
            }
        }

        static void Run(PosePipeline p, TrackerFrame[] input, int first, int count, int avatars)
        {
            for (int i = first; i < first + count; i++)
            {
                for (int b = 0; b < avatars; b++) p.Submit(b, input[i]);
                p.Update();
            }
        }
    }
}
