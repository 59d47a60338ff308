using System;
using GeoPose.Core;
using GeoPose.OnnxRuntime;
using GeoPose.Replay;
using NUnit.Framework;

namespace GeoPose.Integration.Tests
{
    /// <summary>ONNX Runtime on both shipped graphs vs the PyTorch golden pairs (conventions.md: within 1e-4).</summary>
    public class OrtGoldenTests
    {
        const float Tolerance = 1e-4f;
        GoldenModel _g;

        [OneTimeSetUp]
        public void Load() => _g = GoldenModel.Load(RepoPaths.GoldenModel);

        [Test]
        public void Windowed_EachCase_MatchesPyTorch()
        {
            using var m = OrtPoseModel.Load(RepoPaths.WindowedModel);
            Assert.That(_g.WindowedX.Length, Is.GreaterThan(0), "golden-model.json has no windowed cases");
            var y = new float[ModelShape.OutputSize];
            float worst = 0;
            for (int i = 0; i < _g.WindowedX.Length; i++)
            {
                Assert.That(_g.WindowedX[i].Length, Is.EqualTo(ModelShape.Window * m.Constants.FeatureSize), "case " + i + " x");
                m.RunWindowed(1, _g.WindowedX[i], y);
                worst = Math.Max(worst, MaxAbs(y, _g.WindowedY[i]));
            }
            TestContext.WriteLine("windowed: max |ORT - PyTorch| over " + _g.WindowedX.Length + " cases = " + worst.ToString("E2"));
            Assert.That(worst, Is.LessThanOrEqualTo(Tolerance));
        }

        [Test]
        public void Windowed_AllCasesInOneBatch_MatchesPyTorch()
        {
            int n = _g.WindowedX.Length;
            using var m = OrtPoseModel.Load(RepoPaths.WindowedModel, maxBatch: n + 2);
            int fx = ModelShape.Window * m.Constants.FeatureSize, fy = ModelShape.OutputSize;
            var x = new float[n * fx];
            var y = new float[n * fy];
            for (int i = 0; i < n; i++) _g.WindowedX[i].CopyTo(x, i * fx);
            m.RunWindowed(n, x, y);
            float worst = 0;
            for (int i = 0; i < n; i++) worst = Math.Max(worst, MaxAbs(new ReadOnlySpan<float>(y, i * fy, fy), _g.WindowedY[i]));
            TestContext.WriteLine("windowed batch " + n + ": max error " + worst.ToString("E2"));
            Assert.That(worst, Is.LessThanOrEqualTo(Tolerance));
        }

        [Test]
        public void Streaming_SteppedFrameByFrame_CarryingState_MatchesPyTorch()
        {
            int b = _g.Batch;
            Assert.That(b, Is.GreaterThanOrEqualTo(1));
            using var m = OrtPoseModel.Load(RepoPaths.StreamingModel, maxBatch: b);
            int fs = m.Constants.FeatureSize, fy = ModelShape.OutputSize;
            var state = new StreamingState(b);
            var x = new float[b * fs];
            var y = new float[b * fy];
            float worstY = 0; int worstFrame = -1;
            for (int t = 0; t < _g.Frames; t++)
            {
                for (int i = 0; i < b; i++) _g.StreamX[i][t].CopyTo(x, i * fs);
                m.RunStreaming(b, x, state.H, state.C, y, state.HOut, state.COut);
                for (int i = 0; i < b; i++)
                {
                    float e = MaxAbs(new ReadOnlySpan<float>(y, i * fy, fy), _g.StreamY[i][t]);
                    if (e > worstY) { worstY = e; worstFrame = t; }
                    state.Commit(i);
                }
            }
            float worstH = MaxAbs(state.H, _g.HFinal), worstC = MaxAbs(state.C, _g.CFinal);
            TestContext.WriteLine("streaming batch " + b + ", " + _g.Frames + " frames: max |dy| " + worstY.ToString("E2") +
                " (frame " + worstFrame + "), final |dh| " + worstH.ToString("E2") + ", |dc| " + worstC.ToString("E2"));
            Assert.That(worstY, Is.LessThanOrEqualTo(Tolerance), "y");
            Assert.That(worstH, Is.LessThanOrEqualTo(Tolerance), "h_final");
            Assert.That(worstC, Is.LessThanOrEqualTo(Tolerance), "c_final");
        }

        [Test]
        public void Streaming_PaddedBatch_RowsAreIndependent()
        {
            // Batch 1 on a model built for 4 and row 0 of a batch of 3 must agree: the layout [9, B, 100] is honoured.
            using var m = OrtPoseModel.Load(RepoPaths.StreamingModel, maxBatch: 4);
            int fs = m.Constants.FeatureSize, fy = ModelShape.OutputSize;
            var s1 = new StreamingState(1); var s3 = new StreamingState(3);
            var x1 = new float[fs]; var x3 = new float[3 * fs];
            var y1 = new float[fy]; var y3 = new float[3 * fy];
            float worst = 0;
            for (int t = 0; t < 20; t++)
            {
                _g.StreamX[0][t].CopyTo(x1, 0);
                _g.StreamX[0][t].CopyTo(x3, 0);
                _g.StreamX[_g.Batch - 1][t].CopyTo(x3, fs);
                _g.StreamX[0][_g.Frames - 1 - t].CopyTo(x3, 2 * fs);
                m.RunStreaming(1, x1, s1.H, s1.C, y1, s1.HOut, s1.COut); s1.Commit(0);
                m.RunStreaming(3, x3, s3.H, s3.C, y3, s3.HOut, s3.COut);
                for (int i = 0; i < 3; i++) s3.Commit(i);
                worst = Math.Max(worst, MaxAbs(y1, new ReadOnlySpan<float>(y3, 0, fy)));
            }
            Assert.That(worst, Is.LessThanOrEqualTo(1e-5f));
        }

        static float MaxAbs(ReadOnlySpan<float> a, ReadOnlySpan<float> b)
        {
            Assert.That(a.Length, Is.EqualTo(b.Length), "length");
            float m = 0;
            for (int i = 0; i < a.Length; i++)
            {
                float d = Math.Abs(a[i] - b[i]);
                if (!(d <= m)) m = float.IsNaN(d) ? float.PositiveInfinity : d;
            }
            return m;
        }
    }
}
