using System;

namespace GeoPose.Core
{
    /// <summary>
    /// A skeleton description: point names, parents and rest offsets (each in the parent's canonical
    /// frame, identity = T-pose facing +Z). The first <see cref="RotationJointCount"/> points carry
    /// predicted rotations (Y order); the rest are end points with positions only. Built from arrays
    /// so a user's rig can supply its own offsets; <see cref="Canonical"/> is the 22-point default.
    /// </summary>
    public sealed class Skeleton
    {
        readonly string[] _names;
        readonly int[] _parents;
        readonly Vec3[] _offsets;

        /// <summary>Number of points (joints and end points).</summary>
        public int PointCount => _names.Length;
        /// <summary>Number of rotation-carrying joints; they come first.</summary>
        public int RotationJointCount { get; }

        /// <summary>Name of point i.</summary>
        public string Name(int i) => _names[i];
        /// <summary>Parent of point i, -1 for the root.</summary>
        public int Parent(int i) => _parents[i];
        /// <summary>Rest offset of point i in its parent's canonical frame (the root's is unused).</summary>
        public Vec3 Offset(int i) => _offsets[i];

        /// <summary>
        /// Creates a skeleton. Rules (checked, with the offending index named): equal lengths, point 0
        /// is the only root, every parent precedes its child (so FK runs in one pass), every parent
        /// is a rotation joint, and offsets are finite.
        /// </summary>
        public Skeleton(string[] names, int[] parents, Vec3[] offsets, int rotationJointCount)
        {
            if (names == null) throw new ArgumentNullException(nameof(names));
            if (parents == null) throw new ArgumentNullException(nameof(parents));
            if (offsets == null) throw new ArgumentNullException(nameof(offsets));
            if (parents.Length != names.Length || offsets.Length != names.Length)
                throw new ArgumentException("names, parents and offsets must have the same length (" +
                    names.Length + ", " + parents.Length + ", " + offsets.Length + ")");
            if (rotationJointCount < 1 || rotationJointCount > names.Length)
                throw new ArgumentOutOfRangeException(nameof(rotationJointCount));
            if (parents[0] != -1) throw new ArgumentException("point 0 must be the root (parent -1)", nameof(parents));
            for (int i = 1; i < names.Length; i++)
            {
                if (parents[i] < 0 || parents[i] >= i)
                    throw new ArgumentException("point " + i + " (" + names[i] + "): parent " + parents[i] + " must precede it", nameof(parents));
                if (parents[i] >= rotationJointCount)
                    throw new ArgumentException("point " + i + " (" + names[i] + "): parent must be a rotation joint", nameof(parents));
                if (!offsets[i].IsFinite)
                    throw new ArgumentException("point " + i + " (" + names[i] + "): offset is not finite", nameof(offsets));
            }
            _names = (string[])names.Clone();
            _parents = (int[])parents.Clone();
            _offsets = (Vec3[])offsets.Clone();
            RotationJointCount = rotationJointCount;
        }

        /// <summary>Index of the named point, or -1.</summary>
        public int IndexOf(string name)
        {
            for (int i = 0; i < _names.Length; i++) if (_names[i] == name) return i;
            return -1;
        }

        /// <summary>
        /// The canonical 22-point skeleton of conventions.md with the given offsets (22 entries,
        /// e.g. a user's measured rig or a clip's mean offsets).
        /// </summary>
        public static Skeleton CanonicalWithOffsets(Vec3[] offsets) =>
            new Skeleton(CanonicalSkeleton.Names, CanonicalSkeleton.Parents, offsets, CanonicalSkeleton.RotationJointCount);

        /// <summary>The canonical skeleton with the default adult offsets (<see cref="CanonicalSkeleton.DefaultOffsets"/>).</summary>
        public static Skeleton Canonical() => CanonicalWithOffsets(CanonicalSkeleton.DefaultOffsets);
    }
}
