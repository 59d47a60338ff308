using System;
using System.Numerics;
using System.Runtime.InteropServices;

namespace GeoPose.Core
{
    /// <summary>Small scalar helpers shared by the math types.</summary>
    internal static class MathUtil
    {
        /// <summary>True when f is neither NaN nor infinite (float.IsFinite is not in every Unity profile).</summary>
        public static bool IsFinite(float f) => !float.IsNaN(f) && !float.IsInfinity(f);

        /// <summary>True when d is neither NaN nor infinite.</summary>
        public static bool IsFinite(double d) => !double.IsNaN(d) && !double.IsInfinity(d);

        /// <summary>
        /// True when every value is finite. A vector pass: x * 0 is 0 for a finite x and NaN for
        /// NaN or +-Inf, so one NaN anywhere leaves a NaN in the running sum (NaN != NaN).
        /// </summary>
        public static bool AllFinite(ReadOnlySpan<float> values)
        {
            var vectors = MemoryMarshal.Cast<float, Vector<float>>(values);
            var acc = Vector<float>.Zero;
            for (int i = 0; i < vectors.Length; i++) acc += vectors[i] * Vector<float>.Zero;
            if (!Vector.EqualsAll(acc, acc)) return false;
            for (int i = vectors.Length * Vector<float>.Count; i < values.Length; i++)
                if (!IsFinite(values[i])) return false;
            return true;
        }

        /// <summary>Clamps v to [lo, hi].</summary>
        public static float Clamp(float v, float lo, float hi) => v < lo ? lo : v > hi ? hi : v;

        /// <summary>Degrees per radian.</summary>
        public const float Rad2Deg = 57.29577951308232f;
    }
}
