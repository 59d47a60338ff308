using System;
using NUnit.Framework;

namespace GeoPose.Core.Tests
{
    public class PosePipelineTests
    {
        static PipelineSettings NoSmoothing() => new PipelineSettings { Smoothing = false, InputSmoothing = false };

        static void AssertFinite(AvatarPose p)
        {
            Assert.That(p.PelvisPosition.IsFinite && p.PelvisRotation.IsFinite, Is.True);
            foreach (var v in p.Positions) Assert.That(v.IsFinite, Is.True);
            foreach (var q in p.GlobalRotations) Assert.That(q.IsFinite && Math.Abs(q.NormSquared - 1f) < 1e-3f, Is.True);
        }

        [Test]
        public void BeforeAnyFrame_PoseIsTheRestPoseOnTheFloor()
        {
            using (var p = new PosePipeline(new FakePoseModel(PoseModelKind.Windowed), Skeleton.Canonical()))
            {
                AvatarPose pose = p.Pose(0);
                AssertFinite(pose);
                Assert.That(pose.Steps, Is.EqualTo(0));
                Assert.That(pose.Positions[20].Y, Is.EqualTo(0f).Within(1e-6f));
            }
        }

        // More than a window of ticks between two Updates (a hitch, a paused player loop): Submit
        // never throws, keeps the newest 35 ticks and counts the dropped ones.
        [TestCase(PoseModelKind.Streaming)]
        [TestCase(PoseModelKind.Windowed)]
        public void SubmitWithoutUpdate_DropsTheOldestTicks(PoseModelKind kind)
        {
            var model = new FakePoseModel(kind);
            using (var p = new PosePipeline(model, Skeleton.Canonical(), 1, NoSmoothing()))
            using (var reference = new PosePipeline(new FakePoseModel(kind), Skeleton.Canonical(), 1, NoSmoothing()))
            {
                const int frames = 40; // 60 Hz input: one tick per frame, the first starts the clock
                for (int i = 0; i < frames; i++)
                {
                    TrackerFrame f = TestMotion.At(1.0 + i / 60.0);
                    Assert.DoesNotThrow(() => p.Submit(0, f), "submit " + i);
                    reference.Push(f); // updated every frame: its last pose is the newest tick's
                }
                double last = reference.Pose(0).Time;
                Assert.That(p.Stats.DroppedTicks, Is.EqualTo(frames - ModelShape.Window));
                p.Update();
                AvatarPose pose = p.Pose(0);
                Assert.That(model.Calls, Is.EqualTo(kind == PoseModelKind.Streaming ? ModelShape.Window : 1));
                Assert.That(pose.Time, Is.EqualTo(last).Within(1e-6), "the newest tick was kept");
                AssertFinite(pose);
                p.Push(TestMotion.At(1.0 + frames / 60.0));
                Assert.That(p.Pose(0).Steps, Is.EqualTo(2));
            }
        }

        [Test]
        public void Windowed_MatchesAHandAssembledWindow()
        {
            // Independent path: keep our own list of the last 35 frames' features, run the fake model
            // and decode with the newest avatar frame; the pipeline must agree (60 Hz input: one tick a frame).
            var model = new FakePoseModel(PoseModelKind.Windowed);
            Skeleton sk = Skeleton.Canonical();
            using (var p = new PosePipeline(model, sk, 1, NoSmoothing()))
            {
                var window = new float[35 * 27]; var y = new float[111]; var x = new float[27];
                var locals = new Mat3[18]; var g = new Mat3[18]; var pos = new Vec3[22];
                Vec3 fwd = Vec3.UnitZ;
                for (int i = 0; i < 100; i++)
                {
                    TrackerFrame f = TestMotion.At(2.0 + i / 60.0);
                    AvatarPose pose = p.Push(f);
                    AvatarFrame a = AvatarFrame.Solve(f, fwd); fwd = a.Forward;
                    Features.Compute(f, a, x);
                    if (i == 0) for (int t = 0; t < 35; t++) Array.Copy(x, 0, window, t * 27, 27);
                    else { Array.Copy(window, 27, window, 0, 34 * 27); Array.Copy(x, 0, window, 34 * 27, 27); }
                    new FakePoseModel(PoseModelKind.Windowed).RunWindowed(1, window, y);
                    PoseDecoder.Decode(y, a, sk, locals, g, pos);
                    Assert.That(pose.Steps, Is.EqualTo(i + 1));
                    for (int j = 0; j < 22; j++) Assert.That(TestMath.MaxAbsDiff(pose.Positions[j], pos[j]), Is.LessThan(1e-5f), "frame " + i + " point " + j);
                    for (int j = 0; j < 18; j++) Assert.That(Mat3.AngleBetweenDeg(pose.GlobalMatrices[j], g[j]), Is.LessThan(0.05f));
                }
            }
        }

        [Test]
        public void Streaming_MatchesAHandRunRecurrence()
        {
            var model = new FakePoseModel(PoseModelKind.Streaming);
            Skeleton sk = Skeleton.Canonical();
            using (var p = new PosePipeline(model, sk, 1, NoSmoothing()))
            {
                var reference = new HandRunRecurrence(sk);
                for (int i = 0; i < 60; i++)
                {
                    TrackerFrame f = TestMotion.At(1.0 + i / 60.0);
                    AvatarPose pose = p.Push(f);
                    Vec3[] pos = reference.Step(f);
                    for (int j = 0; j < 22; j++) Assert.That(TestMath.MaxAbsDiff(pose.Positions[j], pos[j]), Is.LessThan(1e-5f), "frame " + i + " point " + j);
                }
            }
        }

        // The streaming model run by hand, one tick a call: the avatar frame, the features, the
        // state carried to the next tick and the decode, as the pipeline is meant to do them.
        sealed class HandRunRecurrence
        {
            readonly Skeleton _sk;
            readonly FakePoseModel _model = new FakePoseModel(PoseModelKind.Streaming);
            readonly float[] _h, _c, _ho, _co, _y = new float[111], _x = new float[27];
            readonly Mat3[] _locals = new Mat3[18], _g = new Mat3[18];
            readonly Vec3[] _pos = new Vec3[22];
            Vec3 _fwd = Vec3.UnitZ;

            public HandRunRecurrence(Skeleton sk)
            {
                _sk = sk;
                int n = ModelShape.StateSize(1);
                _h = new float[n]; _c = new float[n]; _ho = new float[n]; _co = new float[n];
            }

            public Vec3[] Step(in TrackerFrame f)
            {
                AvatarFrame a = AvatarFrame.Solve(f, _fwd); _fwd = a.Forward;
                Features.Compute(f, a, _x);
                _model.RunStreaming(1, _x, _h, _c, _y, _ho, _co);
                Array.Copy(_ho, _h, _h.Length); Array.Copy(_co, _c, _c.Length);
                PoseDecoder.Decode(_y, a, _sk, _locals, _g, _pos);
                return _pos;
            }
        }

        [Test]
        public void InputSmoothing_FeedsTheModelAndItsFrameFilteredTrackers()
        {
            // The hand-run recurrence again, on trackers through the input filter (held to Python by
            // GoldenFrameTests.InputSmoothing_MatchesPython): the features and the avatar frame that
            // decodes the output both come from the filtered ticks (60 Hz input: one tick a frame).
            var settings = new PipelineSettings { Smoothing = false, InputSmoothing = true };
            Skeleton sk = Skeleton.Canonical();
            using (var p = new PosePipeline(new FakePoseModel(PoseModelKind.Streaming), sk, 1, settings))
            using (var raw = new PosePipeline(new FakePoseModel(PoseModelKind.Streaming), sk, 1, NoSmoothing()))
            {
                var reference = new HandRunRecurrence(sk);
                var filter = new OneEuroTrackers();
                float moved = 0f;
                for (int i = 0; i < 60; i++)
                {
                    TrackerFrame f = TestMotion.At(1.0 + i / 60.0);
                    AvatarPose pose = p.Push(f);
                    TrackerFrame fs = filter.Filter(f, i == 0 ? 0f : 1f / 60f, settings.InputSmoothingMinCutoffHz, settings.InputSmoothingBeta, settings.InputSmoothingDerivativeCutoffHz);
                    Vec3[] pos = reference.Step(fs);
                    for (int j = 0; j < 22; j++) Assert.That(TestMath.MaxAbsDiff(pose.Positions[j], pos[j]), Is.LessThan(1e-5f), "frame " + i + " point " + j);
                    moved = Math.Max(moved, TestMath.MaxAbsDiff(raw.Push(f).Positions[0], pose.Positions[0]));
                }
                Assert.That(moved, Is.GreaterThan(1e-3f), "the filter changes what the model sees");
            }
        }

        [TestCase(PoseModelKind.Windowed)]
        [TestCase(PoseModelKind.Streaming)]
        public void InputSmoothing_RestartsWithTheModelsHistory(PoseModelKind kind)
        {
            // After a teleport the model starts over from its first tick, and so does the input filter:
            // that tick passes unfiltered, so the pose equals a pipeline's without input smoothing.
            Skeleton sk = Skeleton.Canonical();
            using (var p = new PosePipeline(new FakePoseModel(kind), sk, 1, new PipelineSettings { Smoothing = false, InputSmoothing = true }))
            using (var raw = new PosePipeline(new FakePoseModel(kind), sk, 1, NoSmoothing()))
            {
                var jump = new Vec3(3f, 0f, -2f);
                for (int i = 0; i < 40; i++)
                {
                    TrackerFrame f = TestMotion.At(1.0 + i / 60.0);
                    if (i >= 30) { f.Head.Position += jump; f.Left.Position += jump; f.Right.Position += jump; }
                    AvatarPose a = p.Push(f), b = raw.Push(f);
                    if (i == 30)
                        for (int j = 0; j < 22; j++) Assert.That(TestMath.MaxAbsDiff(a.Positions[j], b.Positions[j]), Is.LessThan(1e-5f), "point " + j);
                }
                Assert.That(p.Stats.Discontinuities, Is.EqualTo(1));
            }
        }

        [TestCase(PoseModelKind.Windowed)]
        [TestCase(PoseModelKind.Streaming)]
        public void Batched_EqualsOneAvatarAtATime(PoseModelKind kind)
        {
            const int n = 5;
            var batchModel = new FakePoseModel(kind);
            using (var batch = new PosePipeline(batchModel, Skeleton.Canonical(), n))
            {
                var singles = new PosePipeline[n];
                for (int b = 0; b < n; b++) singles[b] = new PosePipeline(new FakePoseModel(kind), Skeleton.Canonical());
                // Different rates per avatar, so the batch has padding rows in streaming rounds.
                var stamps = new double[n][];
                for (int b = 0; b < n; b++) stamps[b] = TestMotion.Stamps(400, 72 + 12 * b, 0.002, 0.05, 20 + b);
                for (int i = 0; i < 400; i++)
                {
                    for (int b = 0; b < n; b++)
                    {
                        TrackerFrame f = TestMotion.At(stamps[b][i], 0.37f * b);
                        batch.Submit(b, f);
                        singles[b].Push(f);
                    }
                    batch.Update();
                    for (int b = 0; b < n; b++)
                        for (int j = 0; j < 22; j++)
                            Assert.That(TestMath.MaxAbsDiff(batch.Pose(b).Positions[j], singles[b].Pose(0).Positions[j]), Is.LessThan(1e-6f));
                }
                Assert.That(batchModel.LastBatch, Is.EqualTo(n));
                foreach (var s in singles) s.Dispose();
            }
        }

        [Test]
        public void At120Hz_StepsEveryOtherFrame_AndHoldsBetween()
        {
            var model = new FakePoseModel(PoseModelKind.Windowed);
            using (var p = new PosePipeline(model, Skeleton.Canonical()))
            {
                for (int i = 0; i < 240; i++) p.Push(TestMotion.At(1.0 + i / 120.0 + 1e-6));
                Assert.That(p.Stats.ModelCalls, Is.InRange(119, 121));
                Assert.That(p.Pose(0).Steps, Is.EqualTo(p.Stats.ModelCalls));
            }
        }

        [Test]
        public void ModelFailures_HoldTheLastPose_NeverThrow()
        {
            var model = new FakePoseModel(PoseModelKind.Windowed) { NaNEvery = 3, ThrowEvery = 7 };
            using (var p = new PosePipeline(model, Skeleton.Canonical()))
            {
                for (int i = 0; i < 200; i++) { p.Push(TestMotion.At(1.0 + i / 60.0)); AssertFinite(p.Pose(0)); }
                Assert.That(p.Stats.ModelErrors, Is.GreaterThan(0));
                Assert.That(p.Stats.HeldSteps, Is.GreaterThan(p.Stats.ModelErrors));
            }
        }

        [Test]
        public void OwnsModel_DisposesIt()
        {
            var m = new DisposableProbe();
            new PosePipeline(m, Skeleton.Canonical(), 1, null, ownsModel: true).Dispose();
            Assert.That(m.Disposed, Is.True);
            var m2 = new DisposableProbe();
            new PosePipeline(m2, Skeleton.Canonical()).Dispose();
            Assert.That(m2.Disposed, Is.False);
        }

        sealed class DisposableProbe : IPoseModel
        {
            public bool Disposed;
            public PoseModelKind Kind => PoseModelKind.Windowed;
            public ModelConstants Constants => FakePoseModel.Reference();
            public void RunWindowed(int batch, ReadOnlySpan<float> x, Span<float> y) { }
            public void RunStreaming(int batch, ReadOnlySpan<float> x, ReadOnlySpan<float> h, ReadOnlySpan<float> c, Span<float> y, Span<float> hOut, Span<float> cOut) { }
            public void Dispose() { Disposed = true; }
        }
    }
}
