using System;

namespace GeoPose.Core
{
    /// <summary>
    /// The 6D rotation representation (Zhou et al. 2019) as settled in conventions.md: the first two
    /// <b>columns</b> of R, [R00, R10, R20, R01, R11, R21], decoded by Gram-Schmidt.
    /// </summary>
    internal static class SixD
    {
        /// <summary>Floats per rotation.</summary>
        public const int Size = 6;

        /// <summary>Writes 6D(R) into dst[0..6).</summary>
        public static void Encode(Mat3 r, Span<float> dst)
        {
            dst[0] = r.M00; dst[1] = r.M10; dst[2] = r.M20;
            dst[3] = r.M01; dst[4] = r.M11; dst[5] = r.M21;
        }

        /// <summary>
        /// Gram-Schmidt decode of src[0..6) into a rotation: b1 = normalize(a1),
        /// b2 = normalize(a2 - (b1.a2) b1), b3 = b1 x b2, R = [b1 b2 b3]. Degenerate input (a1 ~ 0,
        /// a2 parallel to a1, NaN/Inf) still yields a proper rotation: a1 falls back to +X, and a2
        /// to the first of +Y, +Z that is not parallel to b1. Never NaN.
        /// </summary>
        public static Mat3 Decode(ReadOnlySpan<float> src)
        {
            Vec3 a1 = new Vec3(src[0], src[1], src[2]);
            Vec3 a2 = new Vec3(src[3], src[4], src[5]);
            if (!a1.IsFinite) a1 = Vec3.UnitX;
            if (!a2.IsFinite) a2 = Vec3.UnitY;

            Vec3 b1;
            float l1 = a1.Length;
            b1 = l1 > 1e-6f && MathUtil.IsFinite(l1) ? a1 * (1f / l1) : Vec3.UnitX;

            Vec3 b2 = Orthogonalise(a2, b1);
            if (b2.X == 0f && b2.Y == 0f && b2.Z == 0f)
            {
                b2 = Orthogonalise(Vec3.UnitY, b1);
                if (b2.X == 0f && b2.Y == 0f && b2.Z == 0f) b2 = Orthogonalise(Vec3.UnitZ, b1);
            }
            Vec3 b3 = Vec3.Cross(b1, b2);
            return Mat3.FromColumns(b1, b2, b3);
        }

        // Unit part of a orthogonal to unit b, or zero when a is (nearly) parallel to b.
        static Vec3 Orthogonalise(Vec3 a, Vec3 b)
        {
            Vec3 p = a - b * Vec3.Dot(b, a);
            float l = p.Length;
            if (!(l > 1e-6f) || !MathUtil.IsFinite(l)) return Vec3.Zero;
            return p * (1f / l);
        }
    }
}
