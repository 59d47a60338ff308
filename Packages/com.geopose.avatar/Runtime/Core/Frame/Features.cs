using System;

namespace GeoPose.Core
{
    /// <summary>
    /// The network input X (27 floats per frame), the one feature function of the live path (the
    /// Python twin is Training~'s features module, held equal by the golden vectors): for each tracker
    /// s = head, left, right: p_a(s) (3) then 6D(R_a(s)) (6).
    /// </summary>
    internal static class Features
    {
        /// <summary>Floats per frame.</summary>
        public const int Size = 27;
        /// <summary>Floats per tracker.</summary>
        public const int PerTracker = 9;

        /// <summary>Writes X of the frame, expressed in the given avatar frame, into dst[0..27).</summary>
        public static void Compute(in TrackerFrame frame, in AvatarFrame avatar, Span<float> dst)
        {
            if (dst.Length < Size) throw new ArgumentException("X needs 27 floats", nameof(dst));
            Write(frame.Head, avatar, dst.Slice(0, PerTracker));
            Write(frame.Left, avatar, dst.Slice(PerTracker, PerTracker));
            Write(frame.Right, avatar, dst.Slice(2 * PerTracker, PerTracker));
        }

        static void Write(in TrackerSample s, in AvatarFrame avatar, Span<float> dst)
        {
            Vec3 p = avatar.PointToAvatar(s.Position);
            dst[0] = p.X; dst[1] = p.Y; dst[2] = p.Z;
            SixD.Encode(avatar.RotationToAvatar(s.Rotation.ToMat3()), dst.Slice(3, 6));
        }
    }
}
