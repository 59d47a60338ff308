using System;

namespace GeoPose.Core
{
    /// <summary>
    /// The avatar frame of one tracker frame (conventions.md, Avatar frame): an origin a on
    /// the floor under the centre of the trackers' bounding box taken in the heading axes, and a
    /// heading-only rotation M (rows
    /// x_a, y_a, z_a). p_a = M (p_w - a), R_a = M R_w; back: p_w = M^T p_a + a, R_w = M^T R_a.
    /// </summary>
    [Serializable]
    internal struct AvatarFrame
    {
        /// <summary>Threshold below which a horizontal heading is considered degenerate.</summary>
        public const float HeadingEpsilon = 1e-3f;

        /// <summary>Origin a: the centre of the trackers' box in the heading axes, on the floor.</summary>
        public Vec3 Origin;
        /// <summary>World-to-avatar rotation, rows x_a (right), y_a (up), z_a (forward).</summary>
        public Mat3 M;

        /// <summary>Creates a frame from an origin and a rotation.</summary>
        public AvatarFrame(Vec3 origin, Mat3 m) { Origin = origin; M = m; }

        /// <summary>Heading z_a, horizontal unit vector; carry it to the next Solve as the last fallback.</summary>
        public Vec3 Forward => M.Row(2);

        /// <summary>The frame at the origin facing +Z.</summary>
        public static AvatarFrame Identity => new AvatarFrame(Vec3.Zero, Mat3.Identity);

        /// <summary>
        /// Solves the frame. Heading: the head's forward f projected on the floor; when that is
        /// shorter than 1e-3 (looking straight down or up) the head's up axis u, which tips forward
        /// when looking down and backward when looking up, gives h = -sign(f.y) (u.x, 0, u.z); when
        /// that is also degenerate, previousForward (+Z if it is unusable). Never NaN for finite
        /// positions and a unit quaternion; non-finite inputs are the caller's (TrackerGuard's) job,
        /// but even then the rotation stays a proper rotation.
        /// </summary>
        public static AvatarFrame Solve(Vec3 head, Quat headRotation, Vec3 left, Vec3 right, Vec3 previousForward) =>
            Solve(head, headRotation.ToMat3(), left, right, previousForward);

        /// <summary>The same with the head rotation as a matrix (its columns 2 and 1 give forward and up).</summary>
        public static AvatarFrame Solve(Vec3 head, Mat3 headRotation, Vec3 left, Vec3 right, Vec3 previousForward)
        {
            Mat3 rh = headRotation;
            Vec3 f = rh.Column(2);
            Vec3 h = new Vec3(f.X, 0f, f.Z);
            Vec3 z;
            if (!TryUnitHorizontal(h, out z))
            {
                Vec3 u = rh.Column(1);
                float sign = f.Y > 0f ? 1f : -1f;
                Vec3 h1 = new Vec3(-sign * u.X, 0f, -sign * u.Z);
                if (!TryUnitHorizontal(h1, out z))
                {
                    Vec3 prev = new Vec3(previousForward.X, 0f, previousForward.Z);
                    if (!TryUnitHorizontal(prev, out z)) z = Vec3.UnitZ;
                }
            }
            Vec3 y = Vec3.UnitY;
            Vec3 x = Vec3.Cross(y, z);
            Mat3 m = Mat3.FromRows(x, y, z);

            // The box is taken in the heading axes, not the world's: a world-axis box moves against
            // the body as the user turns, which would break X's yaw invariance (conventions.md).
            Vec3 ph = m * head, pl = m * left, pr = m * right;
            float minX = Math.Min(ph.X, Math.Min(pl.X, pr.X)), maxX = Math.Max(ph.X, Math.Max(pl.X, pr.X));
            float minZ = Math.Min(ph.Z, Math.Min(pl.Z, pr.Z)), maxZ = Math.Max(ph.Z, Math.Max(pl.Z, pr.Z));
            Vec3 c = m.TransposeMultiply(new Vec3(0.5f * (minX + maxX), 0f, 0.5f * (minZ + maxZ)));
            Vec3 origin = new Vec3(c.X, 0f, c.Z);
            if (!origin.IsFinite) origin = Vec3.Zero;
            return new AvatarFrame(origin, m);
        }

        static bool TryUnitHorizontal(Vec3 h, out Vec3 unit)
        {
            float len = (float)Math.Sqrt(h.X * h.X + h.Z * h.Z);
            if (len >= HeadingEpsilon && MathUtil.IsFinite(len))
            {
                unit = new Vec3(h.X / len, 0f, h.Z / len);
                return true;
            }
            unit = Vec3.UnitZ;
            return false;
        }

        /// <summary>Solves the frame of a tracker frame; see the overload.</summary>
        public static AvatarFrame Solve(in TrackerFrame frame, Vec3 previousForward) =>
            Solve(frame.Head.Position, frame.Head.Rotation, frame.Left.Position, frame.Right.Position, previousForward);

        /// <summary>World (tracking-space) point to avatar frame: M (p - a).</summary>
        public Vec3 PointToAvatar(Vec3 pw) => M * (pw - Origin);
        /// <summary>Avatar-frame point to world: M^T p + a.</summary>
        public Vec3 PointToWorld(Vec3 pa) => M.TransposeMultiply(pa) + Origin;
        /// <summary>World rotation to avatar frame: M R.</summary>
        public Mat3 RotationToAvatar(Mat3 rw) => M * rw;
        /// <summary>Avatar-frame rotation to world: M^T R.</summary>
        public Mat3 RotationToWorld(Mat3 ra) => M.TransposeMultiply(ra);
    }
}
