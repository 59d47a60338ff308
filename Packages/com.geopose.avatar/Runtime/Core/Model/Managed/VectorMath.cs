using System;
using System.Numerics;
using System.Runtime.CompilerServices;

namespace GeoPose.Core
{
    /// <summary>
    /// sigmoid and tanh on whole SIMD vectors, for the LSTM gates. tanh is a rational [13/6]
    /// minimax fit on [-7.905, 7.905] (absolute error below 5e-7 everywhere, tested against
    /// System.Math), sigmoid(x) = (1 + tanh(x / 2)) / 2: multiply-adds and one division per
    /// vector, no exp, no integer tricks. Inputs are clamped to the fit's range first, so huge or
    /// infinite pre-activations saturate (tanh to +-0.9999998, sigmoid to 1.2e-7 / 0.9999999). Only <see cref="System.Numerics"/> operations, so it runs wherever Vector&lt;T&gt; does.
    /// </summary>
    internal static class VectorMath
    {
        static readonly Vector<float> Limit = new Vector<float>(7.90531110763549805f), NegLimit = new Vector<float>(-7.90531110763549805f);
        static readonly Vector<float> A1 = new Vector<float>(4.89352455891786e-03f), A3 = new Vector<float>(6.37261928875436e-04f),
            A5 = new Vector<float>(1.48572235717979e-05f), A7 = new Vector<float>(5.12229709037114e-08f),
            A9 = new Vector<float>(-8.60467152213735e-11f), A11 = new Vector<float>(2.00018790482477e-13f),
            A13 = new Vector<float>(-2.76076847742355e-16f);
        static readonly Vector<float> B0 = new Vector<float>(4.89352518554385e-03f), B2 = new Vector<float>(2.26843463243900e-03f),
            B4 = new Vector<float>(1.18534705686654e-04f), B6 = new Vector<float>(1.19825839466702e-06f);
        static readonly Vector<float> Half = new Vector<float>(0.5f);

        /// <summary>tanh per lane (absolute error below 5e-7).</summary>
        [MethodImpl(MethodImplOptions.AggressiveInlining)]   // a call costs more than the maths
        public static Vector<float> Tanh(Vector<float> x)
        {
            x = Clamp(x, NegLimit, Limit);
            var x2 = x * x;
            var p = Mad(Mad(Mad(Mad(Mad(Mad(A13, x2, A11), x2, A9), x2, A7), x2, A5), x2, A3), x2, A1) * x;
            var q = Mad(Mad(Mad(B6, x2, B4), x2, B2), x2, B0);
            return p / q;
        }

        /// <summary>1 / (1 + e^-x) per lane, as (1 + tanh(x / 2)) / 2 (absolute error below 3e-7).</summary>
        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        public static Vector<float> Sigmoid(Vector<float> x) => Mad(Tanh(x * Half), Half, Half);

        /// <summary>
        /// True when <see cref="Mad"/> is fused (one rounding, one instruction: x86 FMA3 or Arm64
        /// NEON on .NET 9+); then the compute-bound kernels run about 1.6x faster on this project's
        /// benchmark machine. Unity's runtimes take the portable multiply-then-add path. Set
        /// DOTNET_EnableAVX2=0 to take that path under .NET (make test runs both).
        /// </summary>
        public static readonly bool FusedMultiplyAdd =
#if NET9_0_OR_GREATER
            System.Runtime.Intrinsics.X86.Fma.IsSupported || System.Runtime.Intrinsics.Arm.AdvSimd.Arm64.IsSupported;
#else
            false;
#endif

        /// <summary>a * b + c per lane; fused (one rounding, one instruction) where the hardware has it.</summary>
        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        public static Vector<float> Mad(Vector<float> a, Vector<float> b, Vector<float> c)
        {
#if NET9_0_OR_GREATER
            if (FusedMultiplyAdd) return Vector.FusedMultiplyAdd(a, b, c);
#endif
            return a * b + c;
        }

        /// <summary>
        /// min(max(x, lo), hi) per lane: the native min/max instructions on .NET 9+ (Vector.Min/Max
        /// follow IEEE 754-2019 there, a many-instruction sequence that made the gates 3x slower),
        /// two compare-and-selects elsewhere. A NaN lane comes out lo on x86 and on the portable path
        /// (Arm's native max passes NaN through; the pipeline's guard keeps NaN out of the model anyway).
        /// </summary>
        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        public static Vector<float> Clamp(Vector<float> x, Vector<float> lo, Vector<float> hi)
        {
#if NET9_0_OR_GREATER
            return Vector.MinNative(Vector.MaxNative(x, lo), hi);      // one instruction each
#else
            x = Vector.ConditionalSelect(Vector.GreaterThan(x, lo), x, lo);
            return Vector.ConditionalSelect(Vector.LessThan(x, hi), x, hi);
#endif
        }

        /// <summary>max(x, 0) per lane as one compare-and-select (NaN becomes 0).</summary>
        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        public static Vector<float> Relu(Vector<float> x) => Vector.ConditionalSelect(Vector.GreaterThan(x, Vector<float>.Zero), x, Vector<float>.Zero);
    }
}
