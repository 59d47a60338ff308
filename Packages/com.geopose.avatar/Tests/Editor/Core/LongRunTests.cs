using System;
using System.Globalization;
using NUnit.Framework;

namespace GeoPose.Core.Tests
{
    // Long-run stability at a size CI can afford: one simulated hour of a 90 Hz headset through
    // the pipeline (seconds of CPU; 20 minutes took 18 s on a machine loaded 17-fold), with the
    // fake model: the pipeline's own state is what is under test. Flat memory (no managed allocation after
    // warm-up), bounded state (the model clock stays on 60 Hz, nothing dropped or reset), no drift
    // (a periodic motion gives the same pose every period to the end).
    [Timeout(600000)]
    public class LongRunTests
    {
        const double Period = 10.0;   // every frequency of the motion is a multiple of 1 / Period

        static TrackerFrame Periodic(double t)
        {
            double w = 2 * Math.PI / Period;
            var head = new Vec3((float)(0.3 * Math.Sin(w * t)), 1.6f + (float)(0.04 * Math.Sin(3 * w * t)), (float)(0.2 * Math.Cos(w * t)));
            Quat yaw = Quat.AngleAxis((float)(35 * Math.Sin(w * t)), Vec3.UnitY);
            Vec3 l = head + yaw * new Vec3(-0.3f, -0.5f + (float)(0.15 * Math.Sin(7 * w * t)), 0.25f);
            Vec3 r = head + yaw * new Vec3(0.3f, -0.5f + (float)(0.15 * Math.Cos(5 * w * t)), 0.25f);
            return new TrackerFrame(t, new TrackerSample(head, yaw), new TrackerSample(l, yaw), new TrackerSample(r, yaw));
        }

        [TestCase(PoseModelKind.Streaming, 3600)]
        [TestCase(PoseModelKind.Windowed, 3600)]
        public void LongRunAt90Hz_FlatMemory_BoundedState_NoDrift(PoseModelKind kind, int simulatedSeconds)
        {
            const double rate = 90.0, t0 = 5000.0; // starts at a large clock: precision of late times is part of the test
            int frames = (int)(simulatedSeconds * rate);
            var model = new FakePoseModel(kind);
            using (var p = new PosePipeline(model, Skeleton.Canonical()))
            {
                int warm = (int)(2 * Period * rate); // two periods: history full, filters settled
                var early = new Vec3[p.Skeleton.PointCount];
                for (int i = 0; i < warm; i++) p.Push(Periodic(t0 + i / rate));
                // the reference pose: one period after warm-up, at a frame on the 60 Hz tick grid
                int reference = warm + (int)(Period * rate);
                var before = Allocations.Start();
                long callsBefore = p.Stats.ModelCalls;
                float worstDrift = 0f;
                int compared = 0;
                for (int i = warm; i < frames; i++)
                {
                    AvatarPose pose = p.Push(Periodic(t0 + i / rate));
                    if (i == reference) pose.Positions.CopyTo(early, 0);
                    // every whole period after the reference (the 90 Hz frame lands on the same phase)
                    else if (i > reference && (i - reference) % (int)(Period * rate) == 0)
                    {
                        for (int j = 0; j < early.Length; j++) worstDrift = Math.Max(worstDrift, Vec3.Distance(early[j], pose.Positions[j]));
                        compared++;
                    }
                }
                long allocated = before.Stop();
                long calls = p.Stats.ModelCalls - callsBefore;
                double seconds = (frames - warm) / rate;
                TestContext.WriteLine(string.Format(CultureInfo.InvariantCulture,
                    "{0}: {1} frames ({2:F0} s at 90 Hz): {3} bytes allocated, {4} model calls ({5:F3} per second), drift over {6} periods {7:E2} m, dropped {8}, discontinuities {9}, held {10}",
                    kind, frames - warm, seconds, allocated, calls, calls / seconds, compared, worstDrift,
                    p.Stats.DroppedFrames, p.Stats.Discontinuities, p.Stats.HeldSteps));
                Assert.That(allocated, Is.EqualTo(0), "bytes allocated over the run");
                Assert.That(Math.Abs(calls - seconds * ModelShape.RateHz), Is.LessThanOrEqualTo(2), "the model clock stays at 60 Hz");
                Assert.That(p.Stats.DroppedFrames + p.Stats.Discontinuities + p.Stats.ModelErrors, Is.EqualTo(0));
                Assert.That(compared, Is.GreaterThan(simulatedSeconds / Period - 5));
                Assert.That(worstDrift, Is.LessThan(1e-3f), "the same phase gives the same pose at the end of the run");
            }
        }
    }
}
