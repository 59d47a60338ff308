using System;

namespace GeoPose.Core
{
    /// <summary>
    /// A 3-vector in Unity's tracking space (left-handed, +Y up, +Z forward, +X right, metres).
    /// Kept separate from UnityEngine.Vector3 so Runtime/Core builds without the engine; the Unity
    /// layer converts field by field.
    /// </summary>
    [Serializable]
    public struct Vec3 : IEquatable<Vec3>
    {
        /// <summary>Components.</summary>
        public float X, Y, Z;

        /// <summary>Creates a vector from its components.</summary>
        public Vec3(float x, float y, float z) { X = x; Y = y; Z = z; }

        /// <summary>(0, 0, 0).</summary>
        public static Vec3 Zero => new Vec3(0f, 0f, 0f);
        /// <summary>(1, 0, 0), right.</summary>
        public static Vec3 UnitX => new Vec3(1f, 0f, 0f);
        /// <summary>(0, 1, 0), up.</summary>
        public static Vec3 UnitY => new Vec3(0f, 1f, 0f);
        /// <summary>(0, 0, 1), forward.</summary>
        public static Vec3 UnitZ => new Vec3(0f, 0f, 1f);

        /// <summary>Component by index 0..2.</summary>
        public float this[int i]
        {
            get { return i == 0 ? X : i == 1 ? Y : i == 2 ? Z : throw new ArgumentOutOfRangeException(nameof(i)); }
            set { if (i == 0) X = value; else if (i == 1) Y = value; else if (i == 2) Z = value; else throw new ArgumentOutOfRangeException(nameof(i)); }
        }

        /// <summary>Sum.</summary>
        public static Vec3 operator +(Vec3 a, Vec3 b) => new Vec3(a.X + b.X, a.Y + b.Y, a.Z + b.Z);
        /// <summary>Difference.</summary>
        public static Vec3 operator -(Vec3 a, Vec3 b) => new Vec3(a.X - b.X, a.Y - b.Y, a.Z - b.Z);
        /// <summary>Negation.</summary>
        public static Vec3 operator -(Vec3 a) => new Vec3(-a.X, -a.Y, -a.Z);
        /// <summary>Scale.</summary>
        public static Vec3 operator *(Vec3 a, float s) => new Vec3(a.X * s, a.Y * s, a.Z * s);
        /// <summary>Scale.</summary>
        public static Vec3 operator *(float s, Vec3 a) => new Vec3(a.X * s, a.Y * s, a.Z * s);

        /// <summary>Dot product.</summary>
        public static float Dot(Vec3 a, Vec3 b) => a.X * b.X + a.Y * b.Y + a.Z * b.Z;

        /// <summary>
        /// The numeric cross product (a.y b.z - a.z b.y, ...). In Unity's left-handed axes
        /// Cross(up, forward) = right, which is what the avatar frame relies on.
        /// </summary>
        public static Vec3 Cross(Vec3 a, Vec3 b) =>
            new Vec3(a.Y * b.Z - a.Z * b.Y, a.Z * b.X - a.X * b.Z, a.X * b.Y - a.Y * b.X);

        /// <summary>Euclidean length.</summary>
        public float Length => (float)Math.Sqrt(X * X + Y * Y + Z * Z);

        /// <summary>Squared length.</summary>
        public float LengthSquared => X * X + Y * Y + Z * Z;

        /// <summary>Linear interpolation, t unclamped.</summary>
        public static Vec3 Lerp(Vec3 a, Vec3 b, float t) =>
            new Vec3(a.X + (b.X - a.X) * t, a.Y + (b.Y - a.Y) * t, a.Z + (b.Z - a.Z) * t);

        /// <summary>Distance between two points.</summary>
        public static float Distance(Vec3 a, Vec3 b) => (a - b).Length;

        /// <summary>True when no component is NaN or infinite.</summary>
        public bool IsFinite => MathUtil.IsFinite(X) && MathUtil.IsFinite(Y) && MathUtil.IsFinite(Z);

        /// <summary>Exact component equality.</summary>
        public bool Equals(Vec3 other) => X == other.X && Y == other.Y && Z == other.Z;
        /// <inheritdoc/>
        public override bool Equals(object obj) => obj is Vec3 v && Equals(v);
        /// <inheritdoc/>
        public override int GetHashCode() => X.GetHashCode() ^ (Y.GetHashCode() * 397) ^ (Z.GetHashCode() * 7919);
        /// <inheritdoc/>
        public override string ToString() => "(" + X.ToString("R", System.Globalization.CultureInfo.InvariantCulture) + ", " +
            Y.ToString("R", System.Globalization.CultureInfo.InvariantCulture) + ", " +
            Z.ToString("R", System.Globalization.CultureInfo.InvariantCulture) + ")";
    }
}
