using System;
using System.Collections.Generic;
using System.Globalization;
using NUnit.Framework;

namespace GeoPose.Core.Tests
{
    /// <summary>
    /// Bad input never throws and never reaches the output as NaN, and the avatar recovers. The fake
    /// model keeps these fast; it depends on the window only weakly, so the recovery measured here is
    /// that of the guard, the clock, the blend and the filter. With the real windowed model the
    /// window itself flushes in 35 ticks by construction.
    /// </summary>
    public class RobustnessFuzzTests
    {
        static bool PoseIsSane(AvatarPose p)
        {
            if (!p.PelvisPosition.IsFinite || !p.PelvisRotation.IsFinite) return false;
            for (int i = 0; i < p.Positions.Length; i++) if (!p.Positions[i].IsFinite || p.Positions[i].LengthSquared > 1e8f) return false;
            for (int i = 0; i < p.GlobalRotations.Length; i++)
            {
                Quat q = p.GlobalRotations[i];
                if (!q.IsFinite || Math.Abs(q.NormSquared - 1f) > 1e-3f) return false;
            }
            return true;
        }

        [TestCase(PoseModelKind.Windowed, 600000)]
        [TestCase(PoseModelKind.Streaming, 400000)]
        public void MillionHostileFramesInAll_NeverNaN_NeverThrow(PoseModelKind kind, int hostileFrames)
        {
            using (var p = new PosePipeline(new FakePoseModel(kind) { NaNEvery = 997, ThrowEvery = 4999 }, Skeleton.Canonical()))
                Feed(p, kind + " (fake backend)", new Random(kind == PoseModelKind.Windowed ? 41 : 42), hostileFrames);
        }

        // The real managed backend behind the same guard: whatever reaches it (held, re-started,
        // clamped input) must come out finite. Fewer frames: every one runs the network.
        [TestCase(PoseModelKind.Windowed, 2000)]
        [TestCase(PoseModelKind.Streaming, 30000)]
        public void HostileFrames_ManagedBackend_NeverNaN_NeverThrow(PoseModelKind kind, int hostileFrames)
        {
            string weights = TestData.FindInPackage("Runtime/Models/geopose-weights.bytes");
            if (weights == null) TestData.Missing("Runtime/Models/geopose-weights.bytes not found (run `make ship`)");
            using (var p = new PosePipeline(ManagedPoseModel.Load(weights, kind), Skeleton.Canonical()))
                Feed(p, kind + " (managed backend)", new Random(kind == PoseModelKind.Windowed ? 43 : 44), hostileFrames);
        }

        // Clean runs of 0-11 frames between hostile bursts of 1-59 frames of a random kind, at a
        // jittered 90 Hz, until hostileFrames hostile frames went in; every pose must stay sane.
        static void Feed(PosePipeline p, string what, Random rng, int hostileFrames)
        {
            var hostile = new HostileInput(rng.Next());
            int fed = 0, total = 0;
            double t = 1.0;
            while (fed < hostileFrames)
            {
                int clean = rng.Next(0, 12), burst = rng.Next(1, 60);
                for (int i = 0; i < clean; i++, total++)
                {
                    t += 1.0 / 90 + (rng.NextDouble() - 0.5) * 0.004;
                    p.Push(TestMotion.At(t));
                    if (!PoseIsSane(p.Pose(0))) Assert.Fail("insane pose after clean frame " + total);
                }
                hostile.Begin((Hostility)rng.Next(HostileInput.KindCount), TestMotion.At(t));
                for (int i = 0; i < burst; i++, total++, fed++)
                {
                    t += 1.0 / 90 + (rng.NextDouble() - 0.5) * 0.004;
                    p.Push(hostile.Corrupt(TestMotion.At(t)));
                    if (!PoseIsSane(p.Pose(0))) Assert.Fail("insane pose after hostile frame " + total);
                }
            }
            PipelineStats s = p.Stats;
            TestContext.WriteLine(string.Format(CultureInfo.InvariantCulture,
                "{0}: {1} hostile of {2} frames; dropped {3}, discontinuities {4}, frames with lost trackers {5}, model errors {6}, held steps {7}",
                what, fed, total, s.DroppedFrames, s.Discontinuities, s.FramesWithLostTrackers, s.ModelErrors, s.HeldSteps));
            Assert.That(fed, Is.GreaterThanOrEqualTo(hostileFrames));
        }

        [TestCase(PoseModelKind.Windowed)]
        [TestCase(PoseModelKind.Streaming)]
        public void AfterEachKindOfBurst_RecoversWithin35Frames_Measured(PoseModelKind kind)
        {
            // Two pipelines see the same 90 Hz stream; one gets a hostile burst, then both get clean
            // frames. Recovery = frames after the burst until the hostile pipeline's pose stays within
            // 2 cm (every point) and 2 deg (every joint) of the reference for the rest of the segment.
            const float tolPos = 0.02f, tolDeg = 2f;
            var rng = new Random(kind == PoseModelKind.Windowed ? 51 : 52);
            var hostile = new HostileInput(rng.Next());
            var perKind = new List<int>[HostileInput.KindCount];
            for (int k = 0; k < perKind.Length; k++) perKind[k] = new List<int>();
            double t = 1.0;
            using (var reference = new PosePipeline(new FakePoseModel(kind), Skeleton.Canonical()))
            using (var p = new PosePipeline(new FakePoseModel(kind), Skeleton.Canonical()))
            {
                for (int i = 0; i < 120; i++) { t += 1.0 / 90; reference.Push(TestMotion.At(t)); p.Push(TestMotion.At(t)); }
                const int cleanLength = 120;
                for (int round = 0; round < 130 * HostileInput.KindCount; round++)
                {
                    var kindOfBurst = (Hostility)(round % HostileInput.KindCount);
                    int burst = rng.Next(1, 41);
                    hostile.Begin(kindOfBurst, TestMotion.At(t));
                    for (int i = 0; i < burst; i++)
                    {
                        t += 1.0 / 90 + (rng.NextDouble() - 0.5) * 0.004;
                        TrackerFrame f = TestMotion.At(t);
                        reference.Push(f);
                        p.Push(hostile.Corrupt(f));
                    }
                    int lastBad = -1;
                    for (int i = 0; i < cleanLength; i++)
                    {
                        t += 1.0 / 90 + (rng.NextDouble() - 0.5) * 0.004;
                        TrackerFrame f = TestMotion.At(t);
                        AvatarPose a = reference.Push(f), b = p.Push(f);
                        if (!Close(a, b, tolPos, tolDeg)) lastBad = i;
                    }
                    perKind[(int)kindOfBurst].Add(lastBad + 1);
                }
            }
            int worst = 0;
            foreach (var list in perKind) foreach (int r in list) worst = Math.Max(worst, r);
            for (int k = 0; k < perKind.Length; k++)
            {
                var l = perKind[k]; l.Sort();
                double mean = 0; foreach (int r in l) mean += r; mean /= l.Count;
                TestContext.WriteLine(string.Format(CultureInfo.InvariantCulture, "{0} {1,-18} recovery frames (90 Hz input): mean {2,5:F1}  p95 {3,3}  max {4,3}  over {5} bursts of 1-40 frames",
                    kind, (Hostility)k, mean, l[(int)(0.95 * (l.Count - 1))], l[l.Count - 1], l.Count));
            }
            Assert.That(worst, Is.LessThanOrEqualTo(35));
        }

        static bool Close(AvatarPose a, AvatarPose b, float tolPos, float tolDeg)
        {
            for (int j = 0; j < a.Positions.Length; j++) if (Vec3.Distance(a.Positions[j], b.Positions[j]) > tolPos) return false;
            for (int j = 0; j < a.GlobalRotations.Length; j++) if (Quat.AngleDeg(a.GlobalRotations[j], b.GlobalRotations[j]) > tolDeg) return false;
            return true;
        }
    }
}
