using GeoPose.Core;
using UnityEngine;
using UnityEngine.XR;
using XRInputDevice = UnityEngine.XR.InputDevice;
using XRUsages = UnityEngine.XR.CommonUsages;

namespace GeoPose.Avatar
{
    /// <summary>
    /// Trackers read straight from <c>UnityEngine.XR.InputDevices</c> (no XR Interaction Toolkit
    /// needed). Device poses are in the XR device's tracking space; with the tracking origin in
    /// Floor mode its floor is y = 0. For Device mode set <see cref="floorOffset"/> to the height
    /// of the tracking origin above the floor. <see cref="trackingSpace"/> carries the poses to
    /// the world (the XR Origin's Camera Offset, or null for world space). The controllers are read
    /// as devicePosition / deviceRotation: with Unity's OpenXR plugin the OpenXR grip pose
    /// (<see cref="ControllerConvention.OpenXrGrip"/>); with another provider (the legacy Oculus or
    /// OpenVR plugins) a pose no specification defines, for which GeoPoseAvatar's controllers
    /// setting should be Auto (Documentation~/controllers.md).
    /// </summary>
    [AddComponentMenu("GeoPose/XR Device Tracker Source")]
    public sealed class XRDeviceTrackerSource : GeoPoseTrackerSource
    {
        /// <summary>Transform whose local space the device poses are in; null = world.</summary>
        public Transform trackingSpace;
        /// <summary>Height of the device tracking origin above the floor, metres (0 in Floor mode).</summary>
        public float floorOffset;

        /// <inheritdoc/>
        public override Transform TrackingSpace => trackingSpace;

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
            sample.Position = UnityConvert.ToCore(p + new Vector3(0f, floorOffset, 0f));
            sample.Rotation = UnityConvert.ToCore(r);
            sample.Tracked = ok && tracked;
            return sample.Tracked;
        }
    }
}
