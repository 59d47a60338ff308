using System;

namespace GeoPose.Core
{
    /// <summary>
    /// A 3x3 matrix stored by rows (Mrc = row r, column c) acting on column vectors: v' = M v.
    /// Rotations are the common case; their columns are the images of the x, y, z axes.
    /// </summary>
    [Serializable]
    public struct Mat3
    {
        /// <summary>Entries, row-major.</summary>
        public float M00, M01, M02, M10, M11, M12, M20, M21, M22;

        /// <summary>Creates a matrix from its entries, row by row.</summary>
        public Mat3(float m00, float m01, float m02, float m10, float m11, float m12, float m20, float m21, float m22)
        {
            M00 = m00; M01 = m01; M02 = m02;
            M10 = m10; M11 = m11; M12 = m12;
            M20 = m20; M21 = m21; M22 = m22;
        }

        /// <summary>The identity.</summary>
        public static Mat3 Identity => new Mat3(1f, 0f, 0f, 0f, 1f, 0f, 0f, 0f, 1f);

        /// <summary>The matrix whose rows are r0, r1, r2.</summary>
        public static Mat3 FromRows(Vec3 r0, Vec3 r1, Vec3 r2) =>
            new Mat3(r0.X, r0.Y, r0.Z, r1.X, r1.Y, r1.Z, r2.X, r2.Y, r2.Z);

        /// <summary>The matrix whose columns are c0, c1, c2.</summary>
        public static Mat3 FromColumns(Vec3 c0, Vec3 c1, Vec3 c2) =>
            new Mat3(c0.X, c1.X, c2.X, c0.Y, c1.Y, c2.Y, c0.Z, c1.Z, c2.Z);

        /// <summary>Entry by row and column, 0..2 each.</summary>
        public float this[int row, int col]
        {
            get
            {
                switch (row * 3 + col)
                {
                    case 0: return M00; case 1: return M01; case 2: return M02;
                    case 3: return M10; case 4: return M11; case 5: return M12;
                    case 6: return M20; case 7: return M21; case 8: return M22;
                    default: throw new ArgumentOutOfRangeException(nameof(row));
                }
            }
            set
            {
                switch (row * 3 + col)
                {
                    case 0: M00 = value; break; case 1: M01 = value; break; case 2: M02 = value; break;
                    case 3: M10 = value; break; case 4: M11 = value; break; case 5: M12 = value; break;
                    case 6: M20 = value; break; case 7: M21 = value; break; case 8: M22 = value; break;
                    default: throw new ArgumentOutOfRangeException(nameof(row));
                }
            }
        }

        /// <summary>Column c (0..2).</summary>
        public Vec3 Column(int c) =>
            c == 0 ? new Vec3(M00, M10, M20) : c == 1 ? new Vec3(M01, M11, M21) : new Vec3(M02, M12, M22);

        /// <summary>Row r (0..2).</summary>
        public Vec3 Row(int r) =>
            r == 0 ? new Vec3(M00, M01, M02) : r == 1 ? new Vec3(M10, M11, M12) : new Vec3(M20, M21, M22);

        /// <summary>The transpose (the inverse, for a rotation).</summary>
        public Mat3 Transposed => new Mat3(M00, M10, M20, M01, M11, M21, M02, M12, M22);

        /// <summary>Matrix product a b.</summary>
        public static Mat3 operator *(Mat3 a, Mat3 b) => new Mat3(
            a.M00 * b.M00 + a.M01 * b.M10 + a.M02 * b.M20,
            a.M00 * b.M01 + a.M01 * b.M11 + a.M02 * b.M21,
            a.M00 * b.M02 + a.M01 * b.M12 + a.M02 * b.M22,
            a.M10 * b.M00 + a.M11 * b.M10 + a.M12 * b.M20,
            a.M10 * b.M01 + a.M11 * b.M11 + a.M12 * b.M21,
            a.M10 * b.M02 + a.M11 * b.M12 + a.M12 * b.M22,
            a.M20 * b.M00 + a.M21 * b.M10 + a.M22 * b.M20,
            a.M20 * b.M01 + a.M21 * b.M11 + a.M22 * b.M21,
            a.M20 * b.M02 + a.M21 * b.M12 + a.M22 * b.M22);

        /// <summary>Matrix times column vector, M v.</summary>
        public static Vec3 operator *(Mat3 m, Vec3 v) => new Vec3(
            m.M00 * v.X + m.M01 * v.Y + m.M02 * v.Z,
            m.M10 * v.X + m.M11 * v.Y + m.M12 * v.Z,
            m.M20 * v.X + m.M21 * v.Y + m.M22 * v.Z);

        /// <summary>M^T v without forming the transpose.</summary>
        public Vec3 TransposeMultiply(Vec3 v) => new Vec3(
            M00 * v.X + M10 * v.Y + M20 * v.Z,
            M01 * v.X + M11 * v.Y + M21 * v.Z,
            M02 * v.X + M12 * v.Y + M22 * v.Z);

        /// <summary>M^T B without forming the transpose.</summary>
        public Mat3 TransposeMultiply(Mat3 b) => Transposed * b;

        /// <summary>True when every entry is finite.</summary>
        public bool IsFinite => Row(0).IsFinite && Row(1).IsFinite && Row(2).IsFinite;

        /// <summary>Largest absolute entry difference, for tests and tolerance checks.</summary>
        public static float MaxAbsDiff(Mat3 a, Mat3 b)
        {
            float m = 0f;
            for (int r = 0; r < 3; r++)
                for (int c = 0; c < 3; c++)
                    m = Math.Max(m, Math.Abs(a[r, c] - b[r, c]));
            return m;
        }

        /// <summary>
        /// Angle in degrees of the rotation a b^T (the geodesic distance of two rotations), as
        /// atan2(sin, cos) from the skew and trace parts: acos of the trace alone loses ~0.05 deg near 0.
        /// </summary>
        public static float AngleBetweenDeg(Mat3 a, Mat3 b)
        {
            Mat3 d = a * b.Transposed;
            double cos = (d.M00 + d.M11 + d.M22 - 1.0) * 0.5;
            double sx = d.M21 - d.M12, sy = d.M02 - d.M20, sz = d.M10 - d.M01;
            double sin = 0.5 * Math.Sqrt(sx * sx + sy * sy + sz * sz);
            return (float)(Math.Atan2(sin, cos) * (180.0 / Math.PI));
        }
    }
}
