using System;

namespace GeoPose.Core
{
    /// <summary>
    /// A rotation quaternion stored (x, y, z, w) like Unity's. The Hamilton product and the
    /// q -> R formula are the standard ones, numerically identical to Unity's Quaternion * Vector3.
    /// </summary>
    [Serializable]
    public struct Quat
    {
        /// <summary>Components; (X, Y, Z) is the vector part, W the scalar part.</summary>
        public float X, Y, Z, W;

        /// <summary>Creates a quaternion from (x, y, z, w).</summary>
        public Quat(float x, float y, float z, float w) { X = x; Y = y; Z = z; W = w; }

        /// <summary>The identity rotation.</summary>
        public static Quat Identity => new Quat(0f, 0f, 0f, 1f);

        /// <summary>Hamilton product: (a b) v = a (b v).</summary>
        public static Quat operator *(Quat a, Quat b) => new Quat(
            a.W * b.X + a.X * b.W + a.Y * b.Z - a.Z * b.Y,
            a.W * b.Y - a.X * b.Z + a.Y * b.W + a.Z * b.X,
            a.W * b.Z + a.X * b.Y - a.Y * b.X + a.Z * b.W,
            a.W * b.W - a.X * b.X - a.Y * b.Y - a.Z * b.Z);

        /// <summary>Rotates v (q v q*), the same as ToMat3() * v.</summary>
        public static Vec3 operator *(Quat q, Vec3 v) => q.ToMat3() * v;

        /// <summary>The conjugate (the inverse, for a unit quaternion).</summary>
        public Quat Conjugate => new Quat(-X, -Y, -Z, W);

        /// <summary>Squared norm.</summary>
        public float NormSquared => X * X + Y * Y + Z * Z + W * W;

        /// <summary>True when every component is finite.</summary>
        public bool IsFinite => MathUtil.IsFinite(X) && MathUtil.IsFinite(Y) && MathUtil.IsFinite(Z) && MathUtil.IsFinite(W);

        /// <summary>Dot product of the 4-vectors.</summary>
        public static float Dot(Quat a, Quat b) => a.X * b.X + a.Y * b.Y + a.Z * b.Z + a.W * b.W;

        /// <summary>
        /// Unit quaternion, or false (and the identity) when q is not finite or too close to zero
        /// to carry a direction: callers decide what a bad rotation means (a lost tracker).
        /// </summary>
        public static bool TryNormalize(Quat q, out Quat unit)
        {
            float n2 = q.NormSquared;
            if (!q.IsFinite || !(n2 > 1e-8f) || !MathUtil.IsFinite(n2))
            {
                unit = Identity;
                return false;
            }
            float inv = (float)(1.0 / Math.Sqrt(n2));
            unit = new Quat(q.X * inv, q.Y * inv, q.Z * inv, q.W * inv);
            return true;
        }

        /// <summary>Unit quaternion, the identity for a degenerate input. Never NaN.</summary>
        public Quat Normalized { get { Quat u; TryNormalize(this, out u); return u; } }

        /// <summary>Rotation of angleDeg degrees about a unit axis (left-handed like Unity's AngleAxis).</summary>
        public static Quat AngleAxis(float angleDeg, Vec3 axis)
        {
            float len = axis.Length;
            if (!(len > 1e-12f)) return Identity;
            double half = angleDeg * (Math.PI / 360.0);
            float s = (float)Math.Sin(half) / len;
            return new Quat(axis.X * s, axis.Y * s, axis.Z * s, (float)Math.Cos(half));
        }

        /// <summary>The rotation matrix (acts on column vectors). Assumes a unit quaternion.</summary>
        public Mat3 ToMat3()
        {
            float xx = X * X, yy = Y * Y, zz = Z * Z;
            float xy = X * Y, xz = X * Z, yz = Y * Z;
            float wx = W * X, wy = W * Y, wz = W * Z;
            return new Mat3(
                1f - 2f * (yy + zz), 2f * (xy - wz), 2f * (xz + wy),
                2f * (xy + wz), 1f - 2f * (xx + zz), 2f * (yz - wx),
                2f * (xz - wy), 2f * (yz + wx), 1f - 2f * (xx + yy));
        }

        /// <summary>The quaternion of a rotation matrix (Shepperd's method, stable for every angle).</summary>
        public static Quat FromMat3(Mat3 m)
        {
            float tr = m.M00 + m.M11 + m.M22;
            Quat q;
            if (tr > 0f)
            {
                float s = (float)Math.Sqrt(tr + 1.0) * 2f;
                q = new Quat((m.M21 - m.M12) / s, (m.M02 - m.M20) / s, (m.M10 - m.M01) / s, 0.25f * s);
            }
            else if (m.M00 > m.M11 && m.M00 > m.M22)
            {
                float s = (float)Math.Sqrt(Math.Max(1.0 + m.M00 - m.M11 - m.M22, 1e-12)) * 2f;
                q = new Quat(0.25f * s, (m.M01 + m.M10) / s, (m.M02 + m.M20) / s, (m.M21 - m.M12) / s);
            }
            else if (m.M11 > m.M22)
            {
                float s = (float)Math.Sqrt(Math.Max(1.0 + m.M11 - m.M00 - m.M22, 1e-12)) * 2f;
                q = new Quat((m.M01 + m.M10) / s, 0.25f * s, (m.M12 + m.M21) / s, (m.M02 - m.M20) / s);
            }
            else
            {
                float s = (float)Math.Sqrt(Math.Max(1.0 + m.M22 - m.M00 - m.M11, 1e-12)) * 2f;
                q = new Quat((m.M02 + m.M20) / s, (m.M12 + m.M21) / s, 0.25f * s, (m.M10 - m.M01) / s);
            }
            return q.Normalized;
        }

        /// <summary>
        /// Spherical interpolation along the shorter arc, t in [0, 1]; falls back to a normalised
        /// lerp for nearly equal rotations, where slerp's sin() would divide by ~0.
        /// </summary>
        public static Quat Slerp(Quat a, Quat b, float t)
        {
            float cos = Dot(a, b);
            if (cos < 0f) { b = new Quat(-b.X, -b.Y, -b.Z, -b.W); cos = -cos; }
            float wa, wb;
            if (cos > 0.9995f)
            {
                wa = 1f - t; wb = t;
            }
            else
            {
                double theta = Math.Acos(cos);
                double sin = Math.Sin(theta);
                wa = (float)(Math.Sin((1.0 - t) * theta) / sin);
                wb = (float)(Math.Sin(t * theta) / sin);
            }
            return new Quat(a.X * wa + b.X * wb, a.Y * wa + b.Y * wb, a.Z * wa + b.Z * wb, a.W * wa + b.W * wb).Normalized;
        }

        /// <summary>
        /// Angle in degrees between two unit rotations, from atan2 of the relative rotation's vector
        /// and scalar parts: acos of a float dot product would lose ~0.05 deg near zero.
        /// </summary>
        public static float AngleDeg(Quat a, Quat b)
        {
            Quat d = a.Conjugate * b;
            double v = Math.Sqrt((double)d.X * d.X + (double)d.Y * d.Y + (double)d.Z * d.Z);
            return (float)(2.0 * Math.Atan2(v, Math.Abs((double)d.W)) * (180.0 / Math.PI));
        }

        /// <inheritdoc/>
        public override string ToString() => "(" + X.ToString("R", System.Globalization.CultureInfo.InvariantCulture) + ", " + Y.ToString("R", System.Globalization.CultureInfo.InvariantCulture) + ", " +
            Z.ToString("R", System.Globalization.CultureInfo.InvariantCulture) + ", " + W.ToString("R", System.Globalization.CultureInfo.InvariantCulture) + ")";
    }
}
