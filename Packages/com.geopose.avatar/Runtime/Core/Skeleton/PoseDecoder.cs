using System;

namespace GeoPose.Core
{
    /// <summary>
    /// Y (111 floats) to a pose in tracking space: p_a(pelvis) (3), 6D(R_a(pelvis)) (6), then
    /// 6D(R_local(j)) for j = 1..17. The pelvis is carried out of the avatar frame
    /// (p_w = M^T p_a + a, R_w = M^T R_a); the other joints go through FK.
    /// </summary>
    internal static class PoseDecoder
    {
        /// <summary>Floats in Y.</summary>
        public const int OutputSize = 111;

        /// <summary>The pelvis world pose from Y.</summary>
        public static void DecodeRoot(ReadOnlySpan<float> y, in AvatarFrame frame, out Vec3 position, out Mat3 rotation)
        {
            Vec3 pa = new Vec3(y[0], y[1], y[2]);
            position = frame.PointToWorld(pa);
            rotation = frame.RotationToWorld(SixD.Decode(y.Slice(3, 6)));
        }

        /// <summary>Local rotations of joints 1..rotationJointCount-1 into locals (locals[0] = identity).</summary>
        public static void DecodeLocals(ReadOnlySpan<float> y, int rotationJointCount, Span<Mat3> locals)
        {
            if (y.Length < 9 + (rotationJointCount - 1) * 6) throw new ArgumentException("Y is too short for the skeleton", nameof(y));
            locals[0] = Mat3.Identity;
            for (int j = 1; j < rotationJointCount; j++)
                locals[j] = SixD.Decode(y.Slice(9 + (j - 1) * 6, 6));
        }

        /// <summary>
        /// The whole decode: world pelvis, global rotations of the rotation joints and positions of all
        /// points. locals is scratch of RotationJointCount entries. Allocation-free.
        /// </summary>
        public static void Decode(ReadOnlySpan<float> y, in AvatarFrame frame, Skeleton skeleton,
            Span<Mat3> locals, Span<Mat3> globalRotations, Span<Vec3> positions)
        {
            Vec3 p; Mat3 r;
            DecodeRoot(y, frame, out p, out r);
            DecodeLocals(y, skeleton.RotationJointCount, locals);
            ForwardKinematics.Solve(skeleton, p, r, locals, globalRotations, positions);
        }
    }
}
