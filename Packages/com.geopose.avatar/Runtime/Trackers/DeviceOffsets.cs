using System;
using GeoPose.Core;
using UnityEngine;

namespace GeoPose.Avatar
{
    /// <summary>
    /// The Inspector's face of <see cref="DeviceOffsetRotations"/>: device-to-tracker rotations as
    /// Euler degrees (conventions.md: <c>R_tracker = R_device * offset</c>). The HMD needs none; a
    /// controller held in the T-pose points its forward (+Z) along the arm, so the defaults are a
    /// yaw of +90 degrees (left) and -90 degrees (right). Tune pitch for controllers held tilted.
    /// </summary>
    [Serializable]
    public sealed class DeviceOffsets
    {
        /// <summary>HMD offset, Euler degrees (Unity order: Z, then X, then Y).</summary>
        [Tooltip("HMD offset, Euler degrees (none needed: a camera looks along +Z).")]
        public Vector3 headEuler = new Vector3(0f, 0f, 0f);
        /// <summary>Left controller offset, Euler degrees.</summary>
        [Tooltip("Left controller offset, Euler degrees (default yaw +90: its forward along the arm in the T-pose).")]
        public Vector3 leftEuler = new Vector3(0f, DeviceOffsetRotations.DefaultLeftYaw, 0f);
        /// <summary>Right controller offset, Euler degrees.</summary>
        [Tooltip("Right controller offset, Euler degrees (default yaw -90).")]
        public Vector3 rightEuler = new Vector3(0f, DeviceOffsetRotations.DefaultRightYaw, 0f);

        /// <summary>A rotation from Euler degrees in Unity's convention (<c>Quaternion.Euler</c>, i.e. <c>Ry * Rx * Rz</c>), computed in Core.</summary>
        public static Quat Euler(Vector3 deg) => DeviceOffsetRotations.Euler(deg.x, deg.y, deg.z);

        /// <summary>Copies the offsets into the driver's settings.</summary>
        public void CopyTo(DeviceOffsetRotations r)
        {
            r.Head = Euler(headEuler);
            r.Left = Euler(leftEuler);
            r.Right = Euler(rightEuler);
        }

        /// <summary>Applies the offsets in place (right-multiplies each device rotation).</summary>
        public void Apply(ref TrackerFrame frame)
        {
            frame.Head.Rotation = frame.Head.Rotation * Euler(headEuler);
            frame.Left.Rotation = frame.Left.Rotation * Euler(leftEuler);
            frame.Right.Rotation = frame.Right.Rotation * Euler(rightEuler);
        }
    }
}
