using System;
using System.Numerics;
using System.Runtime.CompilerServices;
using static GeoPose.Core.VectorMath;

namespace GeoPose.Core
{
    /// <summary>
    /// A dense layer y = W x + b with W packed for SIMD: output columns in panels of
    /// <see cref="Vector{T}.Count"/> (8 floats with AVX2), four panels to a group (the last group
    /// holds what remains, 1 to 4), each group stored input-major ([group][in][panels][lane]). A broadcast input multiplies whole panels:
    /// no horizontal sums, no gathers, and a single row (batch 1, bound by how fast the weights
    /// stream from cache) reads the weights as one sequential stream. Rows (batch entries, time
    /// steps) are processed four at a time so each weight load feeds four multiply-adds (larger
    /// batches are bound by the multiply-adds).
    /// Outputs are written in whole panels: an output row must hold <see cref="PaddedOut"/> floats
    /// (the padding columns hold W = 0, b = 0, so they come out 0).
    /// </summary>
    internal sealed class PackedLinear
    {
        /// <summary>Input size.</summary>
        public int In { get; }
        /// <summary>Output size.</summary>
        public int Out { get; }
        /// <summary>Output size rounded up to whole panels: the width an output row must have.</summary>
        public int PaddedOut { get; }

        const int Group = 4;    // panels per group
        const int PrefetchAhead = 512;   // floats
        readonly float[] _w;    // [group][In][panels in the group][V]
        readonly float[] _b;    // [PaddedOut]
        readonly int _panels;

        /// <summary>Packs a row-major [out, in] weight matrix and up to two biases (summed, as an LSTM's two biases are).</summary>
        public PackedLinear(float[] weight, int outDim, int inDim, float[] bias = null, float[] bias2 = null)
        {
            if (weight == null || weight.Length != outDim * inDim) throw new ArgumentException($"weight must hold {outDim} x {inDim} floats");
            int v = Vector<float>.Count;
            In = inDim;
            Out = outDim;
            _panels = (outDim + v - 1) / v;
            PaddedOut = _panels * v;
            _w = new float[_panels * inDim * v];
            _b = new float[PaddedOut];
            for (int n = 0; n < outDim; n++)
            {
                int p = n / v, lane = n % v, g = p / Group, j = p % Group, width = GroupWidth(g);
                for (int k = 0; k < inDim; k++) _w[g * Group * inDim * v + (k * width + j) * v + lane] = weight[n * inDim + k];
                _b[n] = (bias != null ? bias[n] : 0f) + (bias2 != null ? bias2[n] : 0f);
            }
        }

        int GroupWidth(int g) => Math.Min(Group, _panels - g * Group);

        /// <summary>
        /// output[r] = (accumulate ? output[r] : b) + W input[r] for rows r = 0..rows-1, then ReLU when asked.
        /// Rows are <paramref name="inStride"/> / <paramref name="outStride"/> floats apart, so a
        /// strided view (one time step of every sequence) needs no copy.
        /// </summary>
        public unsafe void Forward(int rows, float* input, int inStride, float* output, int outStride, bool relu, bool accumulate = false)
        {
            int v = Vector<float>.Count, groups = (_panels + Group - 1) / Group;
            fixed (float* w = _w)
            fixed (float* b = _b)
                for (int g = 0; g < groups; g++)
                {
                    int width = GroupWidth(g), ks = width * v, col = g * Group * v;
                    float* wg = w + g * Group * In * v;
                    int r = 0;
                    for (; r + 4 <= rows; r += 4)
                    {
                        float* a = input + r * inStride;
                        float* c = output + r * outStride + col;
                        int j = 0;
                        for (; j + 2 <= width; j += 2)
                            Kernel4x2(a, inStride, wg + j * v, ks, b + col + j * v, c + j * v, outStride, relu, accumulate);
                        if (j < width)
                            Kernel4x1(a, inStride, wg + j * v, ks, b + col + j * v, c + j * v, outStride, relu, accumulate);
                    }
                    for (; r < rows; r++)
                    {
                        float* a = input + r * inStride;
                        float* c = output + r * outStride + col;
                        if (width == Group) Kernel1x4(a, wg, ks, b + col, c, relu, accumulate);
                        else
                            for (int j = 0; j < width; j++)
                                Kernel1x1(a, wg + j * v, ks, b + col + j * v, c + j * v, relu, accumulate);
                    }
                }
        }

        // w0: the first panel's k = 0 lanes; k advances by ks floats; the second panel is the next vector.
        unsafe void Kernel4x2(float* a, int lda, float* w0, int ks, float* b, float* c, int ldc, bool relu, bool acc)
        {
            int v = Vector<float>.Count, k = In;
            Vector<float> c00, c01, c10, c11, c20, c21, c30, c31;
            if (acc)
            {
                c00 = Load(c); c01 = Load(c + v);
                c10 = Load(c + ldc); c11 = Load(c + ldc + v);
                c20 = Load(c + 2 * ldc); c21 = Load(c + 2 * ldc + v);
                c30 = Load(c + 3 * ldc); c31 = Load(c + 3 * ldc + v);
            }
            else
            {
                c00 = c10 = c20 = c30 = Load(b);
                c01 = c11 = c21 = c31 = Load(b + v);
            }
            float* a0 = a, a1 = a + lda, a2 = a + 2 * lda, a3 = a + 3 * lda;
            for (int i = 0; i < k; i++)
            {
                var v0 = Load(w0 + i * ks);
                var v1 = Load(w0 + i * ks + v);
                var x = new Vector<float>(a0[i]);
                c00 = Mad(v0, x, c00); c01 = Mad(v1, x, c01);
                x = new Vector<float>(a1[i]);
                c10 = Mad(v0, x, c10); c11 = Mad(v1, x, c11);
                x = new Vector<float>(a2[i]);
                c20 = Mad(v0, x, c20); c21 = Mad(v1, x, c21);
                x = new Vector<float>(a3[i]);
                c30 = Mad(v0, x, c30); c31 = Mad(v1, x, c31);
            }
            if (relu)
            {
                c00 = VectorMath.Relu(c00); c01 = VectorMath.Relu(c01); c10 = VectorMath.Relu(c10); c11 = VectorMath.Relu(c11);
                c20 = VectorMath.Relu(c20); c21 = VectorMath.Relu(c21); c30 = VectorMath.Relu(c30); c31 = VectorMath.Relu(c31);
            }
            Store(c, c00); Store(c + v, c01);
            Store(c + ldc, c10); Store(c + ldc + v, c11);
            Store(c + 2 * ldc, c20); Store(c + 2 * ldc + v, c21);
            Store(c + 3 * ldc, c30); Store(c + 3 * ldc + v, c31);
        }

        unsafe void Kernel4x1(float* a, int lda, float* w0, int ks, float* b, float* c, int ldc, bool relu, bool acc)
        {
            int v = Vector<float>.Count, k = In;
            Vector<float> c0, c1, c2, c3;
            if (acc) { c0 = Load(c); c1 = Load(c + ldc); c2 = Load(c + 2 * ldc); c3 = Load(c + 3 * ldc); }
            else c0 = c1 = c2 = c3 = Load(b);
            float* a0 = a, a1 = a + lda, a2 = a + 2 * lda, a3 = a + 3 * lda;
            for (int i = 0; i < k; i++)
            {
                var v0 = Load(w0 + i * ks);
                c0 = Mad(v0, new Vector<float>(a0[i]), c0);
                c1 = Mad(v0, new Vector<float>(a1[i]), c1);
                c2 = Mad(v0, new Vector<float>(a2[i]), c2);
                c3 = Mad(v0, new Vector<float>(a3[i]), c3);
            }
            if (relu)
            {
                c0 = VectorMath.Relu(c0); c1 = VectorMath.Relu(c1); c2 = VectorMath.Relu(c2); c3 = VectorMath.Relu(c3);
            }
            Store(c, c0); Store(c + ldc, c1); Store(c + 2 * ldc, c2); Store(c + 3 * ldc, c3);
        }

        // A full group for one row: the group's weights are one contiguous stream.
        unsafe void Kernel1x4(float* a, float* w0, int ks, float* b, float* c, bool relu, bool acc)
        {
            int v = Vector<float>.Count, k = In;
            Vector<float> c0, c1, c2, c3;
            if (acc) { c0 = Load(c); c1 = Load(c + v); c2 = Load(c + 2 * v); c3 = Load(c + 3 * v); }
            else { c0 = Load(b); c1 = Load(b + v); c2 = Load(b + 2 * v); c3 = Load(b + 3 * v); }
            float* wi = w0;
            int i = 0;
            for (; i + 2 <= k; i += 2, wi += 2 * ks)      // two inputs per trip: half the loop overhead
            {
#if NET5_0_OR_GREATER
                if (System.Runtime.Intrinsics.X86.Sse.IsSupported)          // one prefetch per 64-byte line this trip reads
                    for (int l = 0; l < 2 * ks; l += 16) System.Runtime.Intrinsics.X86.Sse.Prefetch0(wi + PrefetchAhead + l);
#endif
                var x = new Vector<float>(a[i]);
                c0 = Mad(Load(wi), x, c0);
                c1 = Mad(Load(wi + v), x, c1);
                c2 = Mad(Load(wi + 2 * v), x, c2);
                c3 = Mad(Load(wi + 3 * v), x, c3);
                x = new Vector<float>(a[i + 1]);
                c0 = Mad(Load(wi + ks), x, c0);
                c1 = Mad(Load(wi + ks + v), x, c1);
                c2 = Mad(Load(wi + ks + 2 * v), x, c2);
                c3 = Mad(Load(wi + ks + 3 * v), x, c3);
            }
            if (i < k)
            {
                var x = new Vector<float>(a[i]);
                c0 = Mad(Load(wi), x, c0);
                c1 = Mad(Load(wi + v), x, c1);
                c2 = Mad(Load(wi + 2 * v), x, c2);
                c3 = Mad(Load(wi + 3 * v), x, c3);
            }
            if (relu)
            {
                c0 = VectorMath.Relu(c0); c1 = VectorMath.Relu(c1); c2 = VectorMath.Relu(c2); c3 = VectorMath.Relu(c3);
            }
            Store(c, c0); Store(c + v, c1); Store(c + 2 * v, c2); Store(c + 3 * v, c3);
        }

        // One panel for one row: four partial sums over alternating inputs, so the multiply-adds
        // do not wait on each other (a single chain would run at the instruction's latency).
        unsafe void Kernel1x1(float* a, float* w0, int ks, float* b, float* c, bool relu, bool acc)
        {
            int k = In, i = 0;
            var c0 = acc ? Load(c) : Load(b);
            Vector<float> c1 = Vector<float>.Zero, c2 = Vector<float>.Zero, c3 = Vector<float>.Zero;
            for (; i + 4 <= k; i += 4)
            {
                c0 = Mad(Load(w0 + i * ks), new Vector<float>(a[i]), c0);
                c1 = Mad(Load(w0 + (i + 1) * ks), new Vector<float>(a[i + 1]), c1);
                c2 = Mad(Load(w0 + (i + 2) * ks), new Vector<float>(a[i + 2]), c2);
                c3 = Mad(Load(w0 + (i + 3) * ks), new Vector<float>(a[i + 3]), c3);
            }
            for (; i < k; i++) c0 = Mad(Load(w0 + i * ks), new Vector<float>(a[i]), c0);
            c0 = (c0 + c1) + (c2 + c3);
            if (relu) c0 = VectorMath.Relu(c0);
            Store(c, c0);
        }

        static unsafe Vector<float> Load(float* p) => *(Vector<float>*)p;
        static unsafe void Store(float* p, Vector<float> value) => *(Vector<float>*)p = value;
    }
}
