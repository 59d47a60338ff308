using System;
using GeoPose.Core;
using UnityEngine;

namespace GeoPose.Avatar
{
    /// <summary>
    /// The Inspector's face of <see cref="DeviceOffsetRotations"/>: device-to-tracker rotations as
    /// Euler degrees (conventions.md: <c>R_tracker = R_device * offset</c>). The HMD needs none. The
    /// controllers' angles are used with GeoPoseAvatar's Controllers = Custom; they start at the
    /// OpenXR grip pose's offsets, a roll of +90 (left) and -90 degrees (right) about Z
    /// (Documentation~/controllers.md; the summary.json of a replay with <c>--controllers auto</c>
    /// prints an estimate in these angles).
    /// </summary>
    [Serializable]
    public sealed class DeviceOffsets
    {
        /// <summary>HMD offset, Euler degrees (Unity order: Z, then X, then Y).</summary>
        [Tooltip("HMD offset, Euler degrees (none needed: a camera looks along +Z).")]
        public Vector3 headEuler = new Vector3(0f, 0f, 0f);
        /// <summary>Left controller offset, Euler degrees (Controllers = Custom).</summary>
        [Tooltip("Left controller offset, Euler degrees, used with Controllers = Custom (default: the OpenXR grip pose's, roll +90).")]
        public Vector3 leftEuler = new Vector3(0f, 0f, 90f);
        /// <summary>Right controller offset, Euler degrees (Controllers = Custom).</summary>
        [Tooltip("Right controller offset, Euler degrees, used with Controllers = Custom (default: the OpenXR grip pose's, roll -90).")]
        public Vector3 rightEuler = new Vector3(0f, 0f, -90f);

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
