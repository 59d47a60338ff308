using System;

namespace GeoPose.Core
{
    /// <summary>
    /// Device-to-tracker rotations (conventions.md: <c>R_tracker = R_device * offset</c>), so real
    /// device poses match the training convention: in the T-pose every tracker's rotation is the
    /// identity. The HMD needs none (a camera looks along +Z). The controllers default to the
    /// OpenXR grip pose's offsets (<see cref="ControllerConvention.OpenXrGrip"/>, what Unity's
    /// deviceRotation is with the OpenXR plugin); <see cref="UseConvention"/> sets another's.
    /// </summary>
    [Serializable]
    public sealed class DeviceOffsetRotations
    {
        /// <summary>HMD offset.</summary>
        public Quat Head = Quat.Identity;
        /// <summary>Left controller offset (default: the OpenXR grip pose's).</summary>
        public Quat Left = ControllerConventions.LeftOffset(ControllerConvention.OpenXrGrip);
        /// <summary>Right controller offset (default: the OpenXR grip pose's).</summary>
        public Quat Right = ControllerConventions.RightOffset(ControllerConvention.OpenXrGrip);

        /// <summary>Sets both controller offsets to a convention's (the head's is kept).</summary>
        public void UseConvention(ControllerConvention c)
        {
            Left = ControllerConventions.LeftOffset(c);
            Right = ControllerConventions.RightOffset(c);
        }

        /// <summary>
        /// A rotation from Euler degrees in Unity's convention (<c>Quaternion.Euler</c>: roll about Z,
        /// then pitch about X, then yaw about Y, i.e. <c>Ry * Rx * Rz</c>).
        /// </summary>
        public static Quat Euler(float x, float y, float z) =>
            (Quat.AngleAxis(y, Vec3.UnitY) * Quat.AngleAxis(x, Vec3.UnitX) * Quat.AngleAxis(z, Vec3.UnitZ)).Normalized;

        /// <summary>The Euler degrees (x, y, z) of a rotation in the convention of <see cref="Euler"/>, x within [-90, 90], y and z within (-180, 180].</summary>
        public static Vec3 ToEuler(Quat q)
        {
            Mat3 m = q.Normalized.ToMat3();
            const double deg = 180.0 / Math.PI;
            double x = Math.Asin(Math.Max(-1f, Math.Min(1f, -m.M12)));
            double y = Math.Atan2(m.M02, m.M22), z = Math.Atan2(m.M10, m.M11);
            if (Math.Abs(m.M12) > 0.99999f) { y = Math.Atan2(-m.M20, m.M00); z = 0.0; }   // gimbal lock: all of it in y
            return new Vec3((float)(x * deg), (float)(y * deg), (float)(z * deg));
        }

        /// <summary>Applies the offsets in place (right-multiplies each device rotation).</summary>
        public void Apply(ref TrackerFrame frame)
        {
            frame.Head.Rotation = frame.Head.Rotation * Head;
            frame.Left.Rotation = frame.Left.Rotation * Left;
            frame.Right.Rotation = frame.Right.Rotation * Right;
        }
    }
}
