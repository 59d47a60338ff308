using System;

namespace GeoPose.Core
{
    /// <summary>
    /// Small vector/rotation helpers on Runtime/Core's types that the solvers share. Pure C# (no
    /// UnityEngine type), so the rig math runs and is tested without an Editor.
    /// </summary>
    internal static class SolverMath
    {
        /// <summary>Unit vector of v, or <paramref name="fallback"/> when v is shorter than 1e-6 or not finite.</summary>
        public static Vec3 NormalizeOr(Vec3 v, Vec3 fallback)
        {
            float len = v.Length;
            if (!(len > 1e-6f) || !MathUtil.IsFinite(len)) return fallback;
            return v * (1f / len);
        }

        /// <summary>Inverse of a unit quaternion.</summary>
        public static Quat Inverse(Quat q) => q.Conjugate;

        /// <summary>
        /// The shortest rotation taking direction <paramref name="from"/> onto <paramref name="to"/>;
        /// the identity when either is degenerate; a half turn about a perpendicular axis when they
        /// are opposite. Never NaN.
        /// </summary>
        public static Quat FromTo(Vec3 from, Vec3 to)
        {
            Vec3 a = NormalizeOr(from, Vec3.Zero);
            Vec3 b = NormalizeOr(to, Vec3.Zero);
            if (a.LengthSquared == 0f || b.LengthSquared == 0f) return Quat.Identity;
            float d = Vec3.Dot(a, b);
            if (d > 0.999999f) return Quat.Identity;
            if (d < -0.999999f)
            {
                Vec3 axis = Vec3.Cross(a, Vec3.UnitX);
                if (axis.LengthSquared < 1e-6f) axis = Vec3.Cross(a, Vec3.UnitY);
                axis = NormalizeOr(axis, Vec3.UnitY);
                return new Quat(axis.X, axis.Y, axis.Z, 0f);
            }
            Vec3 c = Vec3.Cross(a, b);
            // q = (cross, 1 + dot) normalised: half-angle form without trigonometry.
            return new Quat(c.X, c.Y, c.Z, 1f + d).Normalized;
        }

        /// <summary>Angle in radians between two directions (0 for a degenerate one).</summary>
        public static float Angle(Vec3 a, Vec3 b)
        {
            Vec3 na = NormalizeOr(a, Vec3.Zero), nb = NormalizeOr(b, Vec3.Zero);
            if (na.LengthSquared == 0f || nb.LengthSquared == 0f) return 0f;
            return (float)Math.Acos(MathUtil.Clamp(Vec3.Dot(na, nb), -1f, 1f));
        }

        /// <summary>Exponential smoothing weight for a step of dt seconds and time constant tau (1 = no smoothing).</summary>
        public static float SmoothingAlpha(float dt, float tau)
        {
            if (!(tau > 1e-5f) || !MathUtil.IsFinite(dt)) return 1f;
            if (!(dt > 0f)) return 0f;
            return 1f - (float)Math.Exp(-dt / tau);
        }

        /// <summary>v clamped to a length of at most maxLength (direction kept).</summary>
        public static Vec3 ClampLength(Vec3 v, float maxLength)
        {
            float len = v.Length;
            if (!MathUtil.IsFinite(len)) return Vec3.Zero;
            return len > maxLength && len > 0f ? v * (maxLength / len) : v;
        }
    }
}
