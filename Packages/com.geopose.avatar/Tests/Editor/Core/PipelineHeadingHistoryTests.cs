using System;
using System.Collections.Generic;
using NUnit.Framework;

namespace GeoPose.Core.Tests
{
    /// <summary>
    /// A network that reads the heading history gets it from the pipeline: after the 27 tracker
    /// columns, per time constant the (sin, cos) of the angle from the heading to its exponential
    /// average, computed here by hand from the avatar frames (the formula of features.heading_history,
    /// which GoldenFrameTests holds HeadingHistory to); restarted with the model's own history.
    /// </summary>
    public class PipelineHeadingHistoryTests
    {
        static readonly float[] Taus = { 0.5f, 2f };

        // Records every X row the pipeline hands the stand-in network.
        sealed class Recording : IPoseModel
        {
            readonly FakePoseModel _inner;
            public readonly List<float[]> Rows = new List<float[]>();
            public Recording(PoseModelKind kind) { _inner = new FakePoseModel(kind) { Constants = FakePoseModel.Reference(headingHistory: Taus) }; }
            public PoseModelKind Kind => _inner.Kind;
            public ModelConstants Constants => _inner.Constants;
            public void RunWindowed(int batch, ReadOnlySpan<float> x, Span<float> y) { Rows.Add(x.ToArray()); _inner.RunWindowed(batch, x, y); }
            public void RunStreaming(int batch, ReadOnlySpan<float> x, ReadOnlySpan<float> h, ReadOnlySpan<float> c, Span<float> y, Span<float> hOut, Span<float> cOut)
            { Rows.Add(x.ToArray()); _inner.RunStreaming(batch, x, h, c, y, hOut, cOut); }
            public void Dispose() { }
        }

        // A player turning the head left and right while the hands stay in front of the body.
        static TrackerFrame Frame(double t, Vec3 at)
        {
            float yaw = (float)(60.0 * Math.Sin(1.3 * t));
            Quat head = Quat.AngleAxis(yaw, Vec3.UnitY);
            return new TrackerFrame(t, new TrackerSample(at + new Vec3(0f, 1.6f, 0f), head),
                new TrackerSample(at + new Vec3(-0.25f, 1.0f, 0.3f), Quat.Identity),
                new TrackerSample(at + new Vec3(0.25f, 1.0f, 0.3f), Quat.Identity));
        }

        // The expected history by hand: avg <- normalise((1 - a) avg + a z), a = 1 - exp(-1 / (60 tau)).
        sealed class ByHand
        {
            readonly Vec3[] _avg = new Vec3[Taus.Length];
            bool _started;
            public void Reset() => _started = false;
            public float[] Step(AvatarFrame f)
            {
                var h = new float[2 * Taus.Length];
                Vec3 x = f.M.Row(0), z = f.M.Row(2);
                for (int k = 0; k < Taus.Length; k++)
                {
                    double a = 1 - Math.Exp(-1.0 / (60.0 * Taus[k]));
                    Vec3 v = _started ? _avg[k] : z;
                    v = new Vec3((float)((1 - a) * v.X + a * z.X), (float)((1 - a) * v.Y + a * z.Y), (float)((1 - a) * v.Z + a * z.Z));
                    v = v * (1f / v.Length);
                    _avg[k] = v;
                    h[2 * k] = Vec3.Dot(v, x); h[2 * k + 1] = Vec3.Dot(v, z);
                }
                _started = true;
                return h;
            }
        }

        [TestCase(PoseModelKind.Streaming)]
        [TestCase(PoseModelKind.Windowed)]
        public void TheNetworkReadsTheHistoryOfItsAvatarFrames(PoseModelKind kind)
        {
            var model = new Recording(kind);
            Assert.That(model.Constants.FeatureSize, Is.EqualTo(27 + 4));
            var settings = new PipelineSettings { Smoothing = false, InputSmoothing = false };
            using (var p = new PosePipeline(model, Skeleton.Canonical(), 1, settings))
            {
                var hand = new ByHand();
                Vec3 fwd = Vec3.UnitZ;
                float turned = 0f;
                for (int i = 0; i < 240; i++)
                {
                    bool teleport = i == 150;   // 3 m in one frame: the history restarts with the model's
                    Vec3 at = i >= 150 ? new Vec3(3f, 0f, 0f) : Vec3.Zero;
                    TrackerFrame f = Frame(1.0 + i / 60.0, at);
                    p.Push(f);
                    AvatarFrame a = AvatarFrame.Solve(f, fwd); fwd = a.Forward;
                    if (teleport) hand.Reset();
                    float[] want = hand.Step(a);
                    float[] row = model.Rows[model.Rows.Count - 1];
                    int newest = kind == PoseModelKind.Windowed ? (ModelShape.Window - 1) * 31 : 0;
                    Assert.That(row.Length, Is.EqualTo(kind == PoseModelKind.Windowed ? ModelShape.Window * 31 : 31));
                    for (int c = 0; c < 4; c++)
                        Assert.That(row[newest + 27 + c], Is.EqualTo(want[c]).Within(1e-5f), "frame " + i + " column " + (27 + c));
                    if (teleport) Assert.That(new[] { row[newest + 27], row[newest + 28] }, Is.EqualTo(new[] { 0f, 1f }).Within(1e-6f), "restarted");
                    turned = Math.Max(turned, Math.Abs(row[newest + 29]));
                }
                Assert.That(p.Stats.Discontinuities, Is.EqualTo(1), "the teleport was seen");
                Assert.That(turned, Is.GreaterThan(0.3f), "the head's turns show in the 2 s history");
            }
        }

        [Test]
        public void ANetworkWithoutHistoryReadsTheTrackerColumns()
        {
            var model = new FakePoseModel(PoseModelKind.Streaming);
            Assert.That(model.Constants.FeatureSize, Is.EqualTo(Features.Size));
            Assert.That(model.Constants.HeadingHistorySeconds, Is.Empty);
        }
    }
}
