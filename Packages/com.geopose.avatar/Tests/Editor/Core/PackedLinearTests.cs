using System;
using NUnit.Framework;

namespace GeoPose.Core.Tests
{
    /// <summary>
    /// The packed SIMD layer against a plain double-precision matrix product, over shapes that
    /// reach every kernel (4x2, 4x1, 1x4, 1x1; groups of 1-4 panels; 1-9 rows), strided rows,
    /// accumulate and ReLU.
    /// </summary>
    public class PackedLinearTests
    {
        [Test]
        public unsafe void Forward_MatchesADoubleMatrixProduct_OnEveryKernelPath()
        {
            var rnd = new Random(11);
            int checkedShapes = 0;
            foreach (int outDim in new[] { 1, 3, 7, 8, 9, 12, 17, 24, 31, 33, 40, 111, 400 })
                foreach (int inDim in new[] { 1, 2, 5, 27, 100 })
                    foreach (int rows in new[] { 1, 2, 3, 4, 5, 8, 9 })
                    {
                        var w = new float[outDim * inDim];
                        var b1 = new float[outDim];
                        var b2 = new float[outDim];
                        for (int i = 0; i < w.Length; i++) w[i] = (float)(rnd.NextDouble() * 2 - 1);
                        for (int i = 0; i < outDim; i++) { b1[i] = (float)rnd.NextDouble(); b2[i] = (float)(rnd.NextDouble() - 0.5); }
                        var layer = new PackedLinear(w, outDim, inDim, b1, b2);
                        Assert.That(layer.PaddedOut, Is.GreaterThanOrEqualTo(outDim));
                        int inStride = inDim + 3, outStride = layer.PaddedOut + 5;       // strided rows
                        var x = new float[rows * inStride];
                        for (int i = 0; i < x.Length; i++) x[i] = (float)(rnd.NextDouble() * 2 - 1);
                        foreach (bool relu in new[] { false, true })
                            foreach (bool accumulate in new[] { false, true })
                            {
                                var y = new float[rows * outStride + 8];
                                for (int i = 0; i < y.Length; i++) y[i] = (float)(rnd.NextDouble() - 0.5);
                                var before = (float[])y.Clone();
                                fixed (float* px = x)
                                fixed (float* py = y)
                                    layer.Forward(rows, px, inStride, py, outStride, relu, accumulate);
                                for (int r = 0; r < rows; r++)
                                {
                                    for (int n = 0; n < layer.PaddedOut; n++)
                                    {
                                        double want = accumulate ? before[r * outStride + n] : 0;
                                        if (n < outDim)
                                        {
                                            if (!accumulate) want += (double)b1[n] + b2[n];
                                            for (int k = 0; k < inDim; k++) want += (double)w[n * inDim + k] * x[r * inStride + k];
                                        }
                                        if (relu) want = Math.Max(want, 0);
                                        float got = y[r * outStride + n];
                                        Assert.That(got, Is.EqualTo(want).Within(1e-4 + 1e-5 * Math.Abs(want)),
                                            $"out {outDim} in {inDim} rows {rows} relu {relu} acc {accumulate}: [{r}, {n}]");
                                    }
                                    for (int n = layer.PaddedOut; n < outStride; n++)      // the gap between rows is untouched
                                        Assert.That(y[r * outStride + n], Is.EqualTo(before[r * outStride + n]), "wrote past PaddedOut");
                                }
                                for (int i = rows * outStride; i < y.Length; i++) Assert.That(y[i], Is.EqualTo(before[i]), "wrote past the last row");
                            }
                        checkedShapes++;
                    }
            Assert.That(checkedShapes, Is.EqualTo(13 * 5 * 7));
        }

        [Test]
        public void Constructor_RejectsAWeightOfTheWrongSize()
        {
            Assert.Throws<ArgumentException>(() => new PackedLinear(new float[5], 2, 3));
        }
    }
}
