using System;

namespace GeoPose.Core.Tests
{
    /// <summary>Helpers for tests: deterministic random rotations, comparisons.</summary>
    static class TestMath
    {
        public static Quat RandomRotation(Random rng)
        {
            // Uniform on SO(3) (Shoemake's subgroup algorithm).
            double u1 = rng.NextDouble(), u2 = rng.NextDouble() * 2 * Math.PI, u3 = rng.NextDouble() * 2 * Math.PI;
            double a = Math.Sqrt(1 - u1), b = Math.Sqrt(u1);
            return new Quat((float)(a * Math.Sin(u2)), (float)(a * Math.Cos(u2)), (float)(b * Math.Sin(u3)), (float)(b * Math.Cos(u3)));
        }

        public static Vec3 RandomVec(Random rng, float scale) =>
            new Vec3((float)(rng.NextDouble() * 2 - 1) * scale, (float)(rng.NextDouble() * 2 - 1) * scale, (float)(rng.NextDouble() * 2 - 1) * scale);

        public static float MaxAbsDiff(Vec3 a, Vec3 b) => Math.Max(Math.Abs(a.X - b.X), Math.Max(Math.Abs(a.Y - b.Y), Math.Abs(a.Z - b.Z)));

        public static bool IsRotation(Mat3 m, float tol)
        {
            Mat3 mtm = m.Transposed * m;
            if (Mat3.MaxAbsDiff(mtm, Mat3.Identity) > tol) return false;
            float det = Vec3.Dot(m.Column(0), Vec3.Cross(m.Column(1), m.Column(2)));
            return Math.Abs(det - 1f) < tol;
        }

        public static Quat Yaw(float deg) => Quat.AngleAxis(deg, Vec3.UnitY);
        public static Quat Pitch(float deg) => Quat.AngleAxis(deg, Vec3.UnitX);
    }
}
