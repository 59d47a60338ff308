using GeoPose.Core;
using UnityEngine;
using UnityEngine.XR;
#if GEOPOSE_XR_CORE_UTILS
using Unity.XR.CoreUtils;
#endif
using XRInputDevice = UnityEngine.XR.InputDevice;
using XRUsages = UnityEngine.XR.CommonUsages;

namespace GeoPose.Avatar
{
    /// <summary>
    /// Trackers read straight from <c>UnityEngine.XR.InputDevices</c> (no XR Interaction Toolkit
    /// needed). Device poses are in the XR device's tracking space, the XR Origin's Camera Offset.
    /// With that Camera Offset as <see cref="trackingSpace"/> (and XR Core Utils installed) the
    /// poses are carried into the XR Origin's Origin, where the floor is y = 0 in Floor and Device
    /// mode alike: XROrigin itself lifts the Camera Offset by its Camera Y Offset in Device mode, so
    /// <see cref="floorOffset"/> stays 0. Without an XR Origin, set <see cref="floorOffset"/> to the
    /// height of the device's tracking origin above the floor in Device mode.
    /// The controllers are read as devicePosition / deviceRotation: with Unity's OpenXR plugin the
    /// OpenXR grip pose (<see cref="ControllerConvention.OpenXrGrip"/>); with another provider (the
    /// legacy Oculus or OpenVR plugins) a pose no specification defines, for which GeoPoseAvatar's
    /// controllers setting should be Auto (Documentation~/controllers.md).
    /// </summary>
    [AddComponentMenu("GeoPose/XR Device Tracker Source")]
    public sealed class XRDeviceTrackerSource : GeoPoseTrackerSource
    {
        /// <summary>Transform whose local space the device poses are in (the XR Origin's Camera Offset); null = world.</summary>
        public Transform trackingSpace;
        /// <summary>Height of the device tracking origin above the floor, metres: 0 in Floor mode and with an XR Origin.</summary>
        public float floorOffset;

        /// <inheritdoc/>
        public override Transform TrackingSpace => OriginOf(trackingSpace) ?? trackingSpace;

        Transform _offsetSeen, _origin;

        // The XR Origin's Origin when `offset` is its Camera Offset (looked up once per assignment).
        Transform OriginOf(Transform offset)
        {
            if (offset != _offsetSeen) { _offsetSeen = offset; _origin = FindOrigin(offset); }
            return _origin != null ? _origin : null;
        }

        static Transform FindOrigin(Transform offset)
        {
#if GEOPOSE_XR_CORE_UTILS
            Transform parent = offset != null ? offset.parent : null;
            var origin = parent != null ? parent.GetComponent<XROrigin>() : null;
            if (origin != null && origin.CameraFloorOffsetObject == offset.gameObject) return parent;
#endif
            return null;
        }

        /// <inheritdoc/>
        public override bool TryGetFrame(ref TrackerFrame frame)
        {
            frame.Time = Time.timeAsDouble;
            bool any = false;
            any |= Read(XRNode.Head, true, ref frame.Head);
            any |= Read(XRNode.LeftHand, false, ref frame.Left);
            any |= Read(XRNode.RightHand, false, ref frame.Right);
            return any;
        }

        bool Read(XRNode node, bool isHead, ref TrackerSample sample)
        {
            XRInputDevice device = InputDevices.GetDeviceAtXRNode(node);
            if (!device.isValid) { sample.Tracked = false; return false; }
            bool ok;
            Vector3 p;
            Quaternion r;
            if (isHead && device.TryGetFeatureValue(XRUsages.centerEyePosition, out p)) ok = true;
            else ok = device.TryGetFeatureValue(XRUsages.devicePosition, out p);
            if (!(isHead && device.TryGetFeatureValue(XRUsages.centerEyeRotation, out r)))
                ok &= device.TryGetFeatureValue(XRUsages.deviceRotation, out r);
            bool tracked;
            if (!device.TryGetFeatureValue(XRUsages.isTracked, out tracked)) tracked = ok;
            Transform origin = OriginOf(trackingSpace);
            if (origin != null) // Camera Offset space to the Origin's: the Camera Offset's own local pose
            {
                p = trackingSpace.localPosition + trackingSpace.localRotation * p;
                r = trackingSpace.localRotation * r;
            }
            sample.Position = UnityConvert.ToCore(p + new Vector3(0f, floorOffset, 0f));
            sample.Rotation = UnityConvert.ToCore(r);
            sample.Tracked = ok && tracked;
            return sample.Tracked;
        }
    }
}
