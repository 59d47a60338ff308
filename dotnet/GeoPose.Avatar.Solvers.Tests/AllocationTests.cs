using System;
using GeoPose.Avatar.Samples.Multiplayer;
using GeoPose.Core;
using NUnit.Framework;

namespace GeoPose.Tests.Sample
{
    // The engine-free per-frame paths of the Unity layer allocate nothing in steady state
    // (measured with GC.GetAllocatedBytesForCurrentThread after a warm-up). The runtime itself
    // (JIT tiering, test host) can put a few bytes on the thread once; an allocation of the frame
    // path shows in every window, so the best of three windows counts (as in Core's test).
    public class AllocationTests
    {
        static long BestOfThree(Action frame, int frames)
        {
            long best = long.MaxValue;
            for (int attempt = 0; attempt < 3 && best != 0; attempt++)
            {
                long before = GC.GetAllocatedBytesForCurrentThread();
                for (int k = 0; k < frames; k++) frame();
                best = Math.Min(best, GC.GetAllocatedBytesForCurrentThread() - before);
            }
            return best;
        }

        [Test]
        public void SolversAllocateNothingPerFrame()
        {
            var cal = new HeightCalibration(1.6f);
            var root = new Vec3(0.17f, 1.43f, 0f);
            Quat sum = Quat.Identity;
            Action frame = () =>
            {
                for (int i = 0; i < 100; i++)
                {
                    var target = new Vec3(0.3f + 0.001f * i, 1.2f, 0.3f);
                    TwoBoneIK.Solve(root, root + new Vec3(0.28f, 0f, 0f), root + new Vec3(0.53f, 0f, 0f), target, root + new Vec3(0.2f, -0.3f, -0.1f), out var rd, out var md);
                    sum = RetargetMath.BoneWorld(rd, md, sum);
                    cal.AddSample(1.7f, Vec3.UnitZ, 1f / 72f);
                }
            };
            frame();
            Assert.That(BestOfThree(frame, 1000), Is.EqualTo(0), "bytes over 100,000 solver calls");
            Assert.That(sum.IsFinite, Is.True);
        }

        [Test]
        public void LoopbackCodecAndJitterBufferAllocateNothingPerFrame()
        {
            var recs = new[] { SyntheticMotion.Make(0, 5), SyntheticMotion.Make(1, 5) };
            var lb = new LoopbackTransport(recs);
            var buffers = new[] { new JitterBuffer(), new JitterBuffer(), new JitterBuffer() };
            var packet = new byte[SamplePackets.MaxSize];
            double now = 0;
            int decoded = 0;
            Action frame = () =>
            {
                now += 1.0 / 90.0;
                lb.Tick(now);
                while (lb.TryReceive(packet, out int n, out ulong player))
                    if (SamplePackets.TryDecode(new ReadOnlySpan<byte>(packet, 0, n), out var f)) { buffers[player].Add(f, now); decoded++; }
                for (int p = 1; p < buffers.Length; p++) buffers[p].TrySample(now, out _);
            };
            for (int i = 0; i < 90; i++) frame(); // warm-up: 1 s
            // windows of 10 s at 90 Hz, the recordings looping
            Assert.That(BestOfThree(frame, 900), Is.EqualTo(0), "bytes over 900 frames");
            Assert.That(decoded, Is.GreaterThan(1000));
        }
    }
}
