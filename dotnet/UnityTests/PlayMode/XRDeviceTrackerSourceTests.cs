using GeoPose.Avatar;
using GeoPose.Core;
using NUnit.Framework;
using Unity.XR.CoreUtils;
using UnityEngine;
using UnityEngine.Internal.Facade;
using UnityEngine.XR;

namespace GeoPose.Tests.Harness
{
    /// <summary>
    /// XRDeviceTrackerSource on an XR Origin (the facade's XROrigin moves the Camera Offset as XR
    /// Core Utils does): with the Camera Offset as tracking space and floorOffset 0, the poses have
    /// the floor at y = 0 and land in the world where the XR camera is, in Device and Floor mode.
    /// Expected values by hand: world = Origin position + Origin yaw * (device pose + Camera Offset height).
    /// </summary>
    public class XRDeviceTrackerSourceTests
    {
        GameObject _rig;

        [TearDown]
        public void TearDown()
        {
            XRDevices.Clear();
            if (_rig != null) Object.DestroyImmediate(_rig);
        }

        [TestCase(XROrigin.TrackingOriginMode.Device, 0.45f, 1.1176f)]  // device origin at the head's start, lifted by CameraYOffset
        [TestCase(XROrigin.TrackingOriginMode.Floor, 1.60f, 0f)]         // device origin on the floor
        public void TheHeadIsWhereTheXRCameraIsAndTheFloorAtZero(XROrigin.TrackingOriginMode mode, float deviceY, float lift)
        {
            _rig = new GameObject("XR Origin");
            _rig.transform.position = new Vector3(2f, 0.5f, -1f);
            _rig.transform.rotation = Quaternion.Euler(0f, 30f, 0f);
            var offset = new GameObject("Camera Offset");
            offset.transform.SetParent(_rig.transform, false);
            var origin = _rig.AddComponent<XROrigin>();
            origin.Origin = _rig;
            origin.CameraFloorOffsetObject = offset;
            origin.RequestedTrackingOriginMode = mode;
            var source = _rig.AddComponent<XRDeviceTrackerSource>();
            source.trackingSpace = offset.transform;
            Player.Frame(); // XROrigin's Start sets the tracking origin up
            Assert.That(offset.transform.localPosition.y, Is.EqualTo(lift).Within(1e-6f), "the facade's XROrigin moved the Camera Offset");

            var device = new Vector3(0.1f, deviceY, 0.2f);
            Quaternion look = Quaternion.Euler(10f, -20f, 0f);
            XRDevices.Set(XRNode.Head, device, look);
            XRDevices.Set(XRNode.LeftHand, new Vector3(-0.3f, deviceY - 0.4f, 0.3f), Quaternion.identity);
            XRDevices.Set(XRNode.RightHand, new Vector3(0.3f, deviceY - 0.4f, 0.3f), Quaternion.identity);
            var frame = new TrackerFrame();
            Assert.That(source.TryGetFrame(ref frame), Is.True);

            Assert.That(frame.Head.Position.Y, Is.EqualTo(deviceY + lift).Within(1e-5f), "head height above the floor in tracking space");
            UnityConvert.TrackingToWorld(source.TrackingSpace, frame.Head.Position, frame.Head.Rotation, out Vector3 world, out Quaternion worldRot);
            Vector3 expected = new Vector3(2f, 0.5f, -1f) + Quaternion.Euler(0f, 30f, 0f) * new Vector3(0.1f, deviceY + lift, 0.2f);
            Assert.That(Vector3.Distance(world, expected), Is.LessThan(1e-5f), "world head " + world + ", XR camera at " + expected);
            Assert.That(Quaternion.Angle(worldRot, Quaternion.Euler(0f, 30f, 0f) * look), Is.LessThan(0.01f));
        }
    }
}
