using System;
using System.IO;
using System.Numerics;

namespace GeoPose.Core
{
    /// <summary>
    /// The p-LSTM run in plain C# (System.Numerics SIMD), no inference runtime: one pass over
    /// packed weights per layer, the LSTM gates fused with their activations, no per-node
    /// dispatch. The same network and numbers as the ONNX graphs (parity: Tests/Editor/Core
    /// ManagedPoseModelTests against the PyTorch goldens, dotnet/ against ONNX Runtime).
    /// <para>Streaming: one step for every avatar, the units in chain order. Windowed: unit by unit
    /// over all 35 frames, so a unit's weights stay in cache across the window and its input
    /// projections for every frame are one matrix product; only the recurrence runs frame by frame,
    /// and units whose outputs are no other unit's cue run their regressor for the last frame only.</para>
    /// <para>Where it is fast: hardware-accelerated <see cref="Vector{T}"/> (.NET / CoreCLR, a
    /// dedicated server, the dotnet/ harness). Unity's Mono and IL2CPP run Vector&lt;T&gt; as
    /// ordinary structs, so in a player use the Inference Engine backend unless measured otherwise.</para>
    /// Construct once (the weights are packed then); every call after that allocates nothing.
    /// One thread at a time per instance: the scratch buffers (and the windowed mode's sliding
    /// memo) belong to the instance, so give each thread its own. Results depend only on the
    /// inputs; the buffers carry no meaning between calls.
    /// </summary>
    public sealed partial class ManagedPoseModel : IPoseModel
    {
        sealed class Unit
        {
            public PackedLinear Input, Recurrent, Fc1, Fc2;
            public PackedLinear InputX, InputCue;      // Input split at column XDim (sliding windows only; InputCue null without a cue)
            public int InDim, OutDim, ZOffset;
            public int[] CueOffsets, CueLengths;
            public bool IsCue;
        }

        readonly Unit[] _units;
        readonly PackedLinear _final1, _final2;
        readonly float[] _xMean, _xStd, _yMean, _yStd;
        readonly int _hidden, _gates, _rowsPerBatch;   // gate i (i, f, g, o) of row r starts at r * _gStride + i * _hidden
        readonly int _zStride, _uStride, _gStride, _h1Stride, _oStride, _f1Stride, _ynStride;
        readonly int _zAt, _uAt, _gAt, _hsAt, _cwAt, _h1At, _oAt, _f1At, _ynAt, _pxAt, _fzAt, _hfAt, _gxAt, _gyAt;
        readonly float[] _scratch;

        /// <summary>Which graph this backend computes.</summary>
        public PoseModelKind Kind { get; }
        /// <summary>The largest batch a call may pass.</summary>
        public int MaxBatch { get; }
        /// <summary>The weights file it was built from.</summary>
        public string Source { get; }
        /// <summary>The constants of the weights file.</summary>
        public ModelConstants Constants { get; }

        /// <summary>Reads geopose-weights.bytes (checked against its folder's <see cref="ModelChecksums.FileName"/>, see <see cref="PoseWeights.Read"/>) and builds the backend for one mode.</summary>
        public static ManagedPoseModel Load(string weightsPath, PoseModelKind kind, int maxBatch = 1, bool slidingWindows = true) =>
            new ManagedPoseModel(PoseWeights.Read(weightsPath), kind, maxBatch, slidingWindows);

        /// <summary>
        /// Builds the backend for one mode from parsed weights; checks every tensor's shape.
        /// <paramref name="slidingWindows"/> (windowed only): reuse work between calls whose windows
        /// overlap (see <see cref="SlidingWindows"/>); false computes every window from scratch.
        /// </summary>
        public ManagedPoseModel(PoseWeights weights, PoseModelKind kind, int maxBatch = 1, bool slidingWindows = true)
        {
            if (weights == null) throw new ArgumentNullException(nameof(weights));
            if (maxBatch < 1) throw new ArgumentOutOfRangeException(nameof(maxBatch), "at least one avatar");
            int fs = weights.Constants.FeatureSize;
            if (weights.XDim != fs || weights.YDim != ModelShape.OutputSize ||
                weights.Hidden != ModelShape.Hidden || weights.Units != ModelShape.Layers)
                throw new InvalidDataException($"{weights.Source}: network is X {weights.XDim}, Y {weights.YDim}, " +
                    $"{weights.Units} units of {weights.Hidden}; this runtime needs X {fs} (its constants' " +
                    $"{Features.Size} tracker columns + {fs - Features.Size} of heading history), " +
                    $"Y {ModelShape.OutputSize}, {ModelShape.Layers} units of {ModelShape.Hidden}");
            Kind = kind;
            MaxBatch = maxBatch;
            Source = weights.Source;
            Constants = weights.Constants;
            _hidden = weights.Hidden;
            _gates = 4 * _hidden;
            _rowsPerBatch = kind == PoseModelKind.Windowed ? ModelShape.Window : 1;
            int x = weights.XDim, y = weights.YDim;

            _units = new Unit[weights.Units];
            int zOffset = x, maxIn = 0, maxOut = 0;
            var isCue = new bool[weights.Units];
            foreach (int[] cues in weights.UnitCues)
                foreach (int j in cues) isCue[j] = true;
            for (int k = 0; k < _units.Length; k++)
            {
                string p = $"units.{k}.";
                int inDim = weights.UnitInput(k), outDim = weights.UnitOutputs[k];
                float[] wih = weights.Get(p + "lstm.weight_ih_l0", _gates, inDim);
                float[] bih = weights.Get(p + "lstm.bias_ih_l0", _gates), bhh = weights.Get(p + "lstm.bias_hh_l0", _gates);
                var u = new Unit
                {
                    InDim = inDim, OutDim = outDim, ZOffset = zOffset, IsCue = isCue[k],
                    Input = new PackedLinear(wih, _gates, inDim, bih, bhh),
                    Recurrent = new PackedLinear(weights.Get(p + "lstm.weight_hh_l0", _gates, _hidden), _gates, _hidden),
                    Fc1 = new PackedLinear(weights.Get(p + "fc.0.weight", weights.UnitFc, _hidden), weights.UnitFc, _hidden,
                        weights.Get(p + "fc.0.bias", weights.UnitFc)),
                    Fc2 = new PackedLinear(weights.Get(p + "fc.2.weight", outDim, weights.UnitFc), outDim, weights.UnitFc,
                        weights.Get(p + "fc.2.bias", outDim)),
                };
                int[] cuesK = weights.UnitCues[k];
                u.CueOffsets = new int[cuesK.Length];
                u.CueLengths = new int[cuesK.Length];
                for (int i = 0; i < cuesK.Length; i++)
                {
                    u.CueOffsets[i] = _units[cuesK[i]].ZOffset;
                    u.CueLengths[i] = weights.UnitOutputs[cuesK[i]];
                }
                if (kind == PoseModelKind.Windowed && slidingWindows)
                {
                    u.InputX = new PackedLinear(Columns(wih, inDim, 0, x), _gates, x, bih, bhh);
                    if (inDim > x) u.InputCue = new PackedLinear(Columns(wih, inDim, x, inDim - x), _gates, inDim - x);
                }
                _units[k] = u;
                zOffset += outDim;
                maxIn = Math.Max(maxIn, inDim);
                maxOut = Math.Max(maxOut, u.Fc2.PaddedOut);
            }
            _final1 = new PackedLinear(weights.Get("final.0.weight", weights.FinalFc, x + y), weights.FinalFc, x + y,
                weights.Get("final.0.bias", weights.FinalFc));
            _final2 = new PackedLinear(weights.Get("final.2.weight", y, weights.FinalFc), y, weights.FinalFc,
                weights.Get("final.2.bias", y));
            _xMean = weights.Get("x_mean", x);
            _xStd = weights.Get("x_std", x);
            _yMean = weights.Get("y_mean", y);
            _yStd = weights.Get("y_std", y);
            for (int i = 0; i < x; i++)
                if (!(_xStd[i] > 0f)) throw new InvalidDataException($"{Source}: x_std[{i}] is {_xStd[i]}; must be positive");

            const int T = ModelShape.Window;
            int rows = maxBatch * _rowsPerBatch;
            _zStride = x + y;
            _uStride = maxIn;
            _gStride = _units[0].Input.PaddedOut;
            _h1Stride = _units[0].Fc1.PaddedOut;
            _oStride = maxOut;
            _f1Stride = _final1.PaddedOut;
            _ynStride = _final2.PaddedOut;
            int at = 0;
            _zAt = Take(ref at, rows * _zStride);
            _uAt = Take(ref at, rows * _uStride);
            _gAt = Take(ref at, rows * _gStride);
            _hsAt = Take(ref at, rows * _hidden);
            _cwAt = Take(ref at, maxBatch * _hidden);
            _h1At = Take(ref at, rows * _h1Stride);
            _oAt = Take(ref at, rows * _oStride);
            _f1At = Take(ref at, maxBatch * _f1Stride);
            _ynAt = Take(ref at, maxBatch * _ynStride);
            if (kind == PoseModelKind.Windowed && slidingWindows)
            {
                SlidingWindows = true;
                _pxAt = Take(ref at, maxBatch * _gStride);
                _fzAt = Take(ref at, maxBatch * _zStride);
                _hfAt = Take(ref at, maxBatch * _hidden);
                _gxAt = Take(ref at, maxBatch * T * x);
                _gyAt = Take(ref at, maxBatch * y);
                AllocateMemo();
            }
            _scratch = new float[at + 2 * Vector<float>.Count];   // Cell's last vector may read past a gate row; slack for the last one
        }

        static float[] Columns(float[] m, int cols, int from, int count)
        {
            int rows = m.Length / cols;
            var r = new float[rows * count];
            for (int i = 0; i < rows; i++) Array.Copy(m, i * cols + from, r, i * count, count);
            return r;
        }

        static int Take(ref int at, int floats)
        {
            int start = at;
            at += (floats + 15) & ~15;     // buffers start a multiple of 16 floats apart
            return start;
        }

        /// <inheritdoc/>
        public unsafe void RunStreaming(int batch, ReadOnlySpan<float> x, ReadOnlySpan<float> h, ReadOnlySpan<float> c,
            Span<float> y, Span<float> hOut, Span<float> cOut)
        {
            if (Kind != PoseModelKind.Streaming) throw new NotSupportedException($"{Source}: this backend was built for the windowed model");
            int state = ModelShape.StateSize(batch);
            Check(batch, x.Length, batch * Constants.FeatureSize, y.Length);
            if (h.Length < state || c.Length < state || hOut.Length < state || cOut.Length < state)
                throw new ArgumentException($"h, c, hOut and cOut must each hold 9 x {batch} x 100 = {state} floats");
            int H = _hidden;
            fixed (float* s = _scratch)
            fixed (float* px = x)
            fixed (float* ph = h)
            fixed (float* pc = c)
            fixed (float* pho = hOut)
            fixed (float* pco = cOut)
            {
                float* z = s + _zAt, g = s + _gAt, h1 = s + _h1At, o = s + _oAt;
                Normalize(batch, px, z);
                for (int k = 0; k < _units.Length; k++)
                {
                    var u = _units[k];
                    float* uIn = Assemble(u, batch, z, s + _uAt);
                    u.Input.Forward(batch, uIn, _uStride, g, _gStride, relu: false);
                    u.Recurrent.Forward(batch, ph + k * batch * H, H, g, _gStride, relu: false, accumulate: true);
                    for (int b = 0; b < batch; b++)
                    {
                        int at = (k * batch + b) * H;
                        Cell(g + b * _gStride, pc + at, pho + at, pco + at, H);
                    }
                    u.Fc1.Forward(batch, pho + k * batch * H, H, h1, _h1Stride, relu: true);
                    u.Fc2.Forward(batch, h1, _h1Stride, o, _oStride, relu: false);
                    Scatter(u, batch, o, _oStride, z, _zStride);
                }
                fixed (float* py = y) Final(batch, z, _zStride, s, py);
            }
        }

        /// <inheritdoc/>
        public unsafe void RunWindowed(int batch, ReadOnlySpan<float> x, Span<float> y)
        {
            if (Kind != PoseModelKind.Windowed) throw new NotSupportedException($"{Source}: this backend was built for the streaming model");
            Check(batch, x.Length, batch * ModelShape.Window * Constants.FeatureSize, y.Length);
            fixed (float* s = _scratch)
            fixed (float* px = x)
            fixed (float* py = y)
            {
                if (SlidingWindows) RunSliding(batch, px, py, s);
                else RunDirect(batch, px, py, s);
            }
        }

        // Every window from scratch: unit by unit over all 35 frames of every window in the batch.
        unsafe void RunDirect(int batch, float* px, float* py, float* s)
        {
            const int T = ModelShape.Window;
            int H = _hidden, rows = batch * T;
            float* z = s + _zAt, g = s + _gAt, hs = s + _hsAt, cw = s + _cwAt, h1 = s + _h1At, o = s + _oAt;
            Normalize(rows, px, z);                 // row b * 35 + t
            for (int k = 0; k < _units.Length; k++)
            {
                var u = _units[k];
                float* uIn = Assemble(u, rows, z, s + _uAt);
                u.Input.Forward(rows, uIn, _uStride, g, _gStride, relu: false);
                for (int t = 0; t < T; t++)
                {
                    if (t > 0)                       // zero initial state: frame 0 has no recurrent term
                        u.Recurrent.Forward(batch, hs + (t - 1) * H, T * H, g + t * _gStride, T * _gStride, relu: false, accumulate: true);
                    for (int b = 0; b < batch; b++)
                        Cell(g + (b * T + t) * _gStride, t == 0 ? null : cw + b * H, hs + (b * T + t) * H, cw + b * H, H);
                }
                if (u.IsCue)
                {
                    u.Fc1.Forward(rows, hs, H, h1, _h1Stride, relu: true);
                    u.Fc2.Forward(rows, h1, _h1Stride, o, _oStride, relu: false);
                    Scatter(u, rows, o, _oStride, z, _zStride);
                }
                else                                 // only the final regressor reads it: last frame only
                {
                    u.Fc1.Forward(batch, hs + (T - 1) * H, T * H, h1, _h1Stride, relu: true);
                    u.Fc2.Forward(batch, h1, _h1Stride, o, _oStride, relu: false);
                    Scatter(u, batch, o, _oStride, z + (T - 1) * _zStride, T * _zStride);
                }
            }
            Final(batch, z + (T - 1) * _zStride, T * _zStride, s, py);
        }

        void Check(int batch, int xLength, int xNeeded, int yLength)
        {
            if (batch < 1 || batch > MaxBatch) throw new ArgumentOutOfRangeException(nameof(batch), $"batch {batch}; this backend was built for 1..{MaxBatch}");
            if (xLength < xNeeded) throw new ArgumentException($"x holds {xLength} floats, batch {batch} needs {xNeeded}");
            if (yLength < batch * ModelShape.OutputSize) throw new ArgumentException($"y holds {yLength} floats, batch {batch} needs {batch * ModelShape.OutputSize}");
        }

        unsafe void Normalize(int rows, float* x, float* z)
        {
            int n = _xMean.Length;
            for (int r = 0; r < rows; r++)
                for (int i = 0; i < n; i++)
                    z[r * _zStride + i] = (x[r * n + i] - _xMean[i]) / _xStd[i];
        }

        // Unit input row = X ++ the cue units' outputs, gathered from the z rows.
        unsafe float* Assemble(Unit u, int rows, float* z, float* dst)
        {
            int xDim = _xMean.Length;
            for (int r = 0; r < rows; r++)
            {
                float* src = z + r * _zStride, d = dst + r * _uStride;
                Buffer.MemoryCopy(src, d, xDim * 4, xDim * 4);
                d += xDim;
                for (int i = 0; i < u.CueOffsets.Length; i++)
                {
                    long bytes = u.CueLengths[i] * 4;
                    Buffer.MemoryCopy(src + u.CueOffsets[i], d, bytes, bytes);
                    d += u.CueLengths[i];
                }
            }
            return dst;
        }

        static unsafe void Scatter(Unit u, int rows, float* o, int oStride, float* z, int zStride)
        {
            long bytes = u.OutDim * 4;
            for (int r = 0; r < rows; r++) Buffer.MemoryCopy(o + r * oStride, z + r * zStride + u.ZOffset, bytes, bytes);
        }

        unsafe void Final(int batch, float* z, int zStride, float* s, float* y)
        {
            float* f1 = s + _f1At, yn = s + _ynAt;
            _final1.Forward(batch, z, zStride, f1, _f1Stride, relu: true);
            _final2.Forward(batch, f1, _f1Stride, yn, _ynStride, relu: false);
            int n = _yMean.Length;
            for (int b = 0; b < batch; b++)
                for (int i = 0; i < n; i++)
                    y[b * n + i] = yn[b * _ynStride + i] * _yStd[i] + _yMean[i];
        }

        // One LSTM cell update from its pre-activation gates (PyTorch order i, f, g, o, H floats
        // apart). cPrev null = zero state; cPrev may be cOut. When H is not a multiple of the vector
        // width the last vector is computed whole: its extra lanes read the next gate (or the next
        // row or scratch region, or the slack at the scratch's end), and are never stored, so
        // nothing outside [0, H) of hOut/cOut is written or of cPrev read.
        static unsafe void Cell(float* g, float* cPrev, float* hOut, float* cOut, int H)
        {
            int v = Vector<float>.Count;
            float* tail = stackalloc float[v];
            for (int j = 0; j < H; j += v)
            {
                bool whole = j + v <= H;
                var i = VectorMath.Sigmoid(*(Vector<float>*)(g + j));
                var gg = VectorMath.Tanh(*(Vector<float>*)(g + 2 * H + j));
                var o = VectorMath.Sigmoid(*(Vector<float>*)(g + 3 * H + j));
                var cn = i * gg;
                if (cPrev != null)
                {
                    Vector<float> cp;
                    if (whole) cp = *(Vector<float>*)(cPrev + j);
                    else
                    {
                        for (int l = 0; l < v; l++) tail[l] = j + l < H ? cPrev[j + l] : 0f;
                        cp = *(Vector<float>*)tail;
                    }
                    cn += VectorMath.Sigmoid(*(Vector<float>*)(g + H + j)) * cp;
                }
                var hn = o * VectorMath.Tanh(cn);
                if (whole)
                {
                    *(Vector<float>*)(cOut + j) = cn;
                    *(Vector<float>*)(hOut + j) = hn;
                }
                else
                    for (int l = 0; j + l < H; l++)
                    {
                        cOut[j + l] = cn[l];
                        hOut[j + l] = hn[l];
                    }
            }
        }

        /// <summary>Nothing native to release; here for <see cref="IPoseModel"/>.</summary>
        public void Dispose() { }
    }
}
