using System;
using GeoPose.Core;
using UnityEngine;

namespace GeoPose.Avatar
{
    /// <summary>
    /// Device-to-tracker rotations (conventions.md: <c>R_tracker = R_device * offset</c>), so real
    /// device poses match the training convention: in the T-pose every tracker's rotation is the
    /// identity in the avatar frame. The HMD needs none (a Unity camera looks along +Z). A controller
    /// held in the T-pose points its forward (+Z) along the arm, i.e. to -X for the left hand and +X
    /// for the right, so the defaults are a yaw of +90 degrees (left) and -90 degrees (right). Tune
    /// pitch for controllers that are held tilted.
    /// </summary>
    [Serializable]
    public sealed class DeviceOffsets
    {
        /// <summary>HMD offset, Euler degrees (Unity order: Z, then X, then Y).</summary>
        public Vector3 headEuler = new Vector3(0f, 0f, 0f);
        /// <summary>Left controller offset, Euler degrees.</summary>
        public Vector3 leftEuler = new Vector3(0f, 90f, 0f);
        /// <summary>Right controller offset, Euler degrees.</summary>
        public Vector3 rightEuler = new Vector3(0f, -90f, 0f);

        /// <summary>
        /// A rotation from Euler degrees in Unity's convention (<c>Quaternion.Euler</c>: roll about Z,
        /// then pitch about X, then yaw about Y, i.e. <c>Ry * Rx * Rz</c>), computed in Core so it is
        /// testable without the engine.
        /// </summary>
        public static Quat Euler(Vector3 deg) =>
            (Quat.AngleAxis(deg.y, Vec3.UnitY) * Quat.AngleAxis(deg.x, Vec3.UnitX) * Quat.AngleAxis(deg.z, Vec3.UnitZ)).Normalized;

        /// <summary>Applies the offsets in place (right-multiplies each device rotation).</summary>
        public void Apply(ref TrackerFrame frame)
        {
            frame.Head.Rotation = frame.Head.Rotation * Euler(headEuler);
            frame.Left.Rotation = frame.Left.Rotation * Euler(leftEuler);
            frame.Right.Rotation = frame.Right.Rotation * Euler(rightEuler);
        }
    }
}
