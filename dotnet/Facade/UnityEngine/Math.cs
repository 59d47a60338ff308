using System;

namespace UnityEngine
{
    // Vector3 and Quaternion as UnityCsReference's Runtime/Export/Math/Vector3.cs and Quaternion.cs
    // compute them (the native ones, Euler and LookRotation, from their documented definitions):
    // BEHAVIOUR.md, "Maths".
    public struct Vector3
    {
        public float x;
        public float y;
        public float z;

        public Vector3(float x, float y, float z) { this.x = x; this.y = y; this.z = z; }

        public static Vector3 zero => new Vector3(0f, 0f, 0f);
        public static Vector3 one => new Vector3(1f, 1f, 1f);
        public static Vector3 up => new Vector3(0f, 1f, 0f);
        public static Vector3 left => new Vector3(-1f, 0f, 0f);
        public static Vector3 right => new Vector3(1f, 0f, 0f);

        public float magnitude => (float)Math.Sqrt(x * x + y * y + z * z);

        public static Vector3 operator +(Vector3 a, Vector3 b) => new Vector3(a.x + b.x, a.y + b.y, a.z + b.z);
        public static Vector3 operator -(Vector3 a, Vector3 b) => new Vector3(a.x - b.x, a.y - b.y, a.z - b.z);
        public static Vector3 operator *(Vector3 a, float d) => new Vector3(a.x * d, a.y * d, a.z * d);

        public static float Distance(Vector3 a, Vector3 b)
        {
            float dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
            return (float)Math.Sqrt(dx * dx + dy * dy + dz * dz);
        }

        public override string ToString() => FormattableString.Invariant($"({x:F2}, {y:F2}, {z:F2})");

        internal static Vector3 Scale(Vector3 a, Vector3 b) => new Vector3(a.x * b.x, a.y * b.y, a.z * b.z);
        internal static Vector3 Cross(Vector3 a, Vector3 b) => new Vector3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
        internal Vector3 normalized
        {
            get
            {
                float m = magnitude;
                return m > 1e-5f ? new Vector3(x / m, y / m, z / m) : zero; // Vector3.kEpsilon rule of Normalize
            }
        }
    }

    public struct Quaternion
    {
        public float x;
        public float y;
        public float z;
        public float w;

        public Quaternion(float x, float y, float z, float w) { this.x = x; this.y = y; this.z = z; this.w = w; }

        public static Quaternion identity => new Quaternion(0f, 0f, 0f, 1f);

        public static Quaternion operator *(Quaternion lhs, Quaternion rhs) => new Quaternion(
            lhs.w * rhs.x + lhs.x * rhs.w + lhs.y * rhs.z - lhs.z * rhs.y,
            lhs.w * rhs.y + lhs.y * rhs.w + lhs.z * rhs.x - lhs.x * rhs.z,
            lhs.w * rhs.z + lhs.z * rhs.w + lhs.x * rhs.y - lhs.y * rhs.x,
            lhs.w * rhs.w - lhs.x * rhs.x - lhs.y * rhs.y - lhs.z * rhs.z);

        // Quaternion.cs's expansion of q v q*, term for term.
        public static Vector3 operator *(Quaternion rotation, Vector3 point)
        {
            float x = rotation.x * 2F, y = rotation.y * 2F, z = rotation.z * 2F;
            float xx = rotation.x * x, yy = rotation.y * y, zz = rotation.z * z;
            float xy = rotation.x * y, xz = rotation.x * z, yz = rotation.y * z;
            float wx = rotation.w * x, wy = rotation.w * y, wz = rotation.w * z;
            Vector3 res;
            res.x = (1F - (yy + zz)) * point.x + (xy - wz) * point.y + (xz + wy) * point.z;
            res.y = (xy + wz) * point.x + (1F - (xx + zz)) * point.y + (yz - wx) * point.z;
            res.z = (xz - wy) * point.x + (yz + wx) * point.y + (1F - (xx + yy)) * point.z;
            return res;
        }

        const float kEpsilon = 0.000001F;

        public static float Angle(Quaternion a, Quaternion b)
        {
            float dot = Math.Min(Math.Abs(a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w), 1.0F);
            return dot > 1.0f - kEpsilon ? 0.0f : (float)(Math.Acos(dot) * 2.0 * (180.0 / Math.PI));
        }

        // Unity's Euler order: z, then x, then y (extrinsic), so q = qy * qx * qz.
        public static Quaternion Euler(float x, float y, float z)
        {
            const double d2r = Math.PI / 360.0; // half angles
            Quaternion qx = new Quaternion((float)Math.Sin(x * d2r), 0f, 0f, (float)Math.Cos(x * d2r));
            Quaternion qy = new Quaternion(0f, (float)Math.Sin(y * d2r), 0f, (float)Math.Cos(y * d2r));
            Quaternion qz = new Quaternion(0f, 0f, (float)Math.Sin(z * d2r), (float)Math.Cos(z * d2r));
            return qy * qx * qz;
        }

        public static Quaternion Euler(Vector3 euler) => Euler(euler.x, euler.y, euler.z);

        // The rotation whose +Z is forward and whose +Y lies in the plane of forward and upwards;
        // identity for a zero forward (Unity logs "Look rotation viewing vector is zero" then).
        public static Quaternion LookRotation(Vector3 forward, Vector3 upwards)
        {
            Vector3 f = forward.normalized;
            if (f.magnitude == 0f) return identity;
            Vector3 r = Vector3.Cross(upwards, f).normalized;
            if (r.magnitude == 0f) return FromToRotation(new Vector3(0f, 0f, 1f), f); // up parallel to forward
            Vector3 u = Vector3.Cross(f, r);
            return FromBasis(r, u, f);
        }

        internal static Quaternion FromBasis(Vector3 r, Vector3 u, Vector3 f)
        {
            // columns r, u, f of the rotation matrix
            float m00 = r.x, m01 = u.x, m02 = f.x, m10 = r.y, m11 = u.y, m12 = f.y, m20 = r.z, m21 = u.z, m22 = f.z;
            float trace = m00 + m11 + m22;
            Quaternion q;
            if (trace > 0f)
            {
                float s = (float)Math.Sqrt(trace + 1f) * 2f;
                q = new Quaternion((m21 - m12) / s, (m02 - m20) / s, (m10 - m01) / s, 0.25f * s);
            }
            else if (m00 > m11 && m00 > m22)
            {
                float s = (float)Math.Sqrt(1f + m00 - m11 - m22) * 2f;
                q = new Quaternion(0.25f * s, (m01 + m10) / s, (m02 + m20) / s, (m21 - m12) / s);
            }
            else if (m11 > m22)
            {
                float s = (float)Math.Sqrt(1f + m11 - m00 - m22) * 2f;
                q = new Quaternion((m01 + m10) / s, 0.25f * s, (m12 + m21) / s, (m02 - m20) / s);
            }
            else
            {
                float s = (float)Math.Sqrt(1f + m22 - m00 - m11) * 2f;
                q = new Quaternion((m02 + m20) / s, (m12 + m21) / s, 0.25f * s, (m10 - m01) / s);
            }
            return Normalize(q);
        }

        internal static Quaternion FromToRotation(Vector3 a, Vector3 b)
        {
            Vector3 c = Vector3.Cross(a, b);
            float d = a.x * b.x + a.y * b.y + a.z * b.z;
            if (d < -0.999999f) return new Quaternion(0f, 1f, 0f, 0f);
            return Normalize(new Quaternion(c.x, c.y, c.z, 1f + d));
        }

        internal static Quaternion Inverse(Quaternion q) => new Quaternion(-q.x, -q.y, -q.z, q.w);

        // Quaternion.Normalize's rule: identity below kEpsilon (Mathf.Epsilon in the source).
        internal static Quaternion Normalize(Quaternion q)
        {
            float mag = (float)Math.Sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
            if (!(mag >= float.Epsilon)) return identity;
            return new Quaternion(q.x / mag, q.y / mag, q.z / mag, q.w / mag);
        }

        public override string ToString() => FormattableString.Invariant($"({x:F5}, {y:F5}, {z:F5}, {w:F5})");
    }
}
