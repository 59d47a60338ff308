using System;

namespace GeoPose.Core
{
    /// <summary>
    /// Device-to-tracker rotations (conventions.md: <c>R_tracker = R_device * offset</c>), so real
    /// device poses match the training convention: in the T-pose every tracker's rotation is the
    /// identity. The HMD needs none (a camera looks along +Z). A controller held in the T-pose
    /// points its forward (+Z) along the arm, to -X for the left hand and +X for the right, so the
    /// defaults are a yaw of +90 degrees (left) and -90 degrees (right).
    /// </summary>
    [Serializable]
    public sealed class DeviceOffsetRotations
    {
        /// <summary>HMD offset.</summary>
        public Quat Head = Quat.Identity;
        /// <summary>Left controller offset (default: yaw +90 degrees).</summary>
        public Quat Left = Euler(0f, DefaultLeftYaw, 0f);
        /// <summary>Right controller offset (default: yaw -90 degrees).</summary>
        public Quat Right = Euler(0f, DefaultRightYaw, 0f);
        /// <summary>The default controller yaws, degrees (the Inspector's <c>DeviceOffsets</c> starts from them too).</summary>
        public const float DefaultLeftYaw = 90f, DefaultRightYaw = -90f;

        /// <summary>
        /// A rotation from Euler degrees in Unity's convention (<c>Quaternion.Euler</c>: roll about Z,
        /// then pitch about X, then yaw about Y, i.e. <c>Ry * Rx * Rz</c>).
        /// </summary>
        public static Quat Euler(float x, float y, float z) =>
            (Quat.AngleAxis(y, Vec3.UnitY) * Quat.AngleAxis(x, Vec3.UnitX) * Quat.AngleAxis(z, Vec3.UnitZ)).Normalized;

        /// <summary>Applies the offsets in place (right-multiplies each device rotation).</summary>
        public void Apply(ref TrackerFrame frame)
        {
            frame.Head.Rotation = frame.Head.Rotation * Head;
            frame.Left.Rotation = frame.Left.Rotation * Left;
            frame.Right.Rotation = frame.Right.Rotation * Right;
        }
    }
}
