using System;

namespace GeoPose.Core.Tests
{
    /// <summary>
    /// A tiny deterministic stand-in for the network, for pipeline tests: it maps the newest frame's
    /// features to a plausible Y (pelvis under the head, pelvis turned a little with the head, small
    /// joint bends driven by the features) and mixes in a little of the history (the window mean, or
    /// the streaming state) so that history handling is visible in the output. Allocation-free.
    /// Optional failure injection: NaN outputs or exceptions every N calls.
    /// </summary>
    sealed class FakePoseModel : IPoseModel
    {
        public PoseModelKind Kind { get; }
        public ModelConstants Constants { get; set; } = Reference();
        public long Calls;
        public int NaNEvery, ThrowEvery;
        public int LastBatch;

        public FakePoseModel(PoseModelKind kind) { Kind = kind; }

        /// <summary>Constants of a stand-in network: the reference adult, trained at <paramref name="eyeHeight"/>, reading a heading history over <paramref name="headingHistory"/> seconds when given.</summary>
        public static ModelConstants Reference(float eyeHeight = 1.555f, float[] headingHistory = null)
        {
            var rest = new float[3 * CanonicalSkeleton.PointCount];
            for (int i = 0; i < CanonicalSkeleton.PointCount; i++)
            {
                Vec3 o = CanonicalSkeleton.DefaultOffsets[i];
                rest[3 * i] = o.X; rest[3 * i + 1] = o.Y; rest[3 * i + 2] = o.Z;
            }
            var values = new System.Collections.Generic.Dictionary<string, float[]>
            {
                ["training_eye_height"] = new[] { eyeHeight }, ["window"] = new float[] { ModelShape.Window },
                ["rate_hz"] = new float[] { ModelShape.RateHz }, ["hmd_offset"] = new[] { 0f, 0.08f, 0.10f },
                ["left_controller_offset"] = new[] { -0.08f, 0f, 0f }, ["right_controller_offset"] = new[] { 0.08f, 0f, 0f },
                ["rest_offsets"] = rest,
            };
            if (headingHistory != null) values[ModelConstants.HeadingHistoryName] = headingHistory;
            return new ModelConstants(values, "stand-in model");
        }

        public void RunWindowed(int batch, ReadOnlySpan<float> x, Span<float> y)
        {
            if (Kind != PoseModelKind.Windowed) throw new NotSupportedException("streaming model");
            int fs = Constants.FeatureSize, w = ModelShape.Window;
            if (x.Length < batch * w * fs || y.Length < batch * ModelShape.OutputSize) throw new ArgumentException("bad tensor sizes");
            Inject();
            LastBatch = batch;
            for (int b = 0; b < batch; b++)
            {
                ReadOnlySpan<float> win = x.Slice(b * w * fs, w * fs);
                float meanHeadY = 0f;
                for (int t = 0; t < w; t++) meanHeadY += win[t * fs + 1];
                meanHeadY /= w;
                Emit(win.Slice((w - 1) * fs, fs), meanHeadY, y.Slice(b * ModelShape.OutputSize, ModelShape.OutputSize));
            }
            Poison(y);
        }

        public void RunStreaming(int batch, ReadOnlySpan<float> x, ReadOnlySpan<float> h, ReadOnlySpan<float> c,
            Span<float> y, Span<float> hOut, Span<float> cOut)
        {
            if (Kind != PoseModelKind.Streaming) throw new NotSupportedException("windowed model");
            int fs = Constants.FeatureSize, n = ModelShape.StateSize(batch);
            if (x.Length < batch * fs || h.Length < n || c.Length < n || hOut.Length < n || cOut.Length < n || y.Length < batch * ModelShape.OutputSize)
                throw new ArgumentException("bad tensor sizes");
            Inject();
            LastBatch = batch;
            for (int l = 0; l < ModelShape.Layers; l++)
                for (int b = 0; b < batch; b++)
                    for (int k = 0; k < ModelShape.Hidden; k++)
                    {
                        int i = (l * batch + b) * ModelShape.Hidden + k;
                        float xi = x[b * fs + (l + k) % fs];
                        float z = 0.5f * h[i] + 0.1f * xi;
                        hOut[i] = z / (1f + Math.Abs(z));   // a cheap squashing function keeps the fuzz fast
                        cOut[i] = 0.9f * c[i] + 0.01f * xi;
                    }
            for (int b = 0; b < batch; b++)
            {
                float memory = hOut[b * ModelShape.Hidden + 1] * 0.1f;   // layer 0, avatar b
                Emit(x.Slice(b * fs, fs), x[b * fs + 1] + memory, y.Slice(b * ModelShape.OutputSize, ModelShape.OutputSize));
            }
            Poison(y);
        }

        void Inject()
        {
            Calls++;
            if (ThrowEvery > 0 && Calls % ThrowEvery == 0) throw new InvalidOperationException("injected backend failure");
        }

        void Poison(Span<float> y)
        {
            if (NaNEvery > 0 && Calls % NaNEvery == 0) y[5] = float.NaN;
        }

        static void Emit(ReadOnlySpan<float> last, float historyHeadY, Span<float> y)
        {
            y[0] = 0.5f * last[0];
            y[1] = last[1] - 0.68f + 0.01f * (historyHeadY - last[1]);
            y[2] = 0.5f * last[2] - 0.05f;
            for (int k = 0; k < 6; k++) y[3 + k] = 0.2f * last[3 + k] + (k == 0 || k == 4 ? 0.8f : 0f);
            for (int j = 1; j < 18; j++)
            {
                int o = 9 + (j - 1) * 6;
                y[o] = 1f; y[o + 1] = 0.2f * (float)Math.Sin(last[(j * 5) % 27]); y[o + 2] = 0f;
                y[o + 3] = 0.2f * (float)Math.Sin(last[(j * 7 + 3) % 27]); y[o + 4] = 1f; y[o + 5] = 0.1f * last[(j * 3) % 27];
            }
        }

        public void Dispose() { }
    }
}
