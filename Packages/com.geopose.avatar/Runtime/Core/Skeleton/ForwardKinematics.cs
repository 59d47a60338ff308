using System;

namespace GeoPose.Core
{
    /// <summary>
    /// Forward kinematics over a <see cref="Skeleton"/>: p(j) = p(parent) + R(parent) offset(j),
    /// R(j) = R(parent) R_local(j). End points take their parent's global rotation.
    /// </summary>
    internal static class ForwardKinematics
    {
        /// <summary>
        /// Fills globalRotations (RotationJointCount, end points not included) and positions
        /// (PointCount). localRotations[0] is ignored: the root's global rotation is rootRotation.
        /// Allocation-free.
        /// </summary>
        public static void Solve(Skeleton skeleton, Vec3 rootPosition, Mat3 rootRotation,
            ReadOnlySpan<Mat3> localRotations, Span<Mat3> globalRotations, Span<Vec3> positions)
        {
            int nj = skeleton.RotationJointCount, np = skeleton.PointCount;
            if (localRotations.Length < nj || globalRotations.Length < nj || positions.Length < np)
                throw new ArgumentException("FK buffers are shorter than the skeleton");
            globalRotations[0] = rootRotation;
            positions[0] = rootPosition;
            for (int j = 1; j < np; j++)
            {
                int p = skeleton.Parent(j);
                Mat3 rp = globalRotations[p];
                positions[j] = positions[p] + rp * skeleton.Offset(j);
                if (j < nj) globalRotations[j] = rp * localRotations[j];
            }
        }
    }
}
