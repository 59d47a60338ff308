using GeoPose.Avatar;
using GeoPose.Core;
using NUnit.Framework;
using UnityEngine;

namespace GeoPose.Tests.Unity
{
    // EditMode: the Unity-side conversions, checked against Unity's own native math (an
    // independent implementation of the same quaternion conventions).
    public class UnityConvertTests
    {
        [Test]
        public void VectorsAndQuaternionsCopyComponentForComponent()
        {
            var v = new Vector3(1.5f, -2f, 0.25f);
            Vec3 c = UnityConvert.ToCore(v);
            Assert.That(c.X, Is.EqualTo(1.5f)); Assert.That(c.Y, Is.EqualTo(-2f)); Assert.That(c.Z, Is.EqualTo(0.25f));
            Quaternion q = Quaternion.Euler(10f, 20f, 30f);
            Quaternion back = UnityConvert.ToUnity(UnityConvert.ToCore(q));
            Assert.That(back.x, Is.EqualTo(q.x)); Assert.That(back.w, Is.EqualTo(q.w));
        }

        [Test]
        public void CoreRotationOfAVectorMatchesUnity()
        {
            Quaternion q = Quaternion.Euler(-35f, 120f, 15f);
            var v = new Vector3(0.3f, -0.7f, 1.1f);
            Vector3 unity = q * v;
            Vec3 core = UnityConvert.ToCore(q) * UnityConvert.ToCore(v);
            Assert.That(Vector3.Distance(unity, UnityConvert.ToUnity(core)), Is.LessThan(1e-5f));
        }

        [Test]
        public void DeviceOffsetEulerMatchesQuaternionEuler()
        {
            var angles = new[] { new Vector3(0f, 90f, 0f), new Vector3(30f, -90f, 10f), new Vector3(-45f, 170f, -60f) };
            foreach (var e in angles)
            {
                Quat mine = DeviceOffsets.Euler(e);
                Quaternion unity = Quaternion.Euler(e);
                Assert.That(Quaternion.Angle(UnityConvert.ToUnity(mine), unity), Is.LessThan(0.05f), e.ToString());
            }
        }

        [Test]
        public void DefaultControllerOffsetsMakeTPoseGripPosesIdentity()
        {
            // A grip pose held in the T-pose, palms down: its forward (Unity +Z, OpenXR's -Z: little
            // finger to thumb) points ahead, its up along the arm towards the body.
            var frame = new TrackerFrame(0, new TrackerSample(Vec3.Zero, Quat.Identity),
                new TrackerSample(Vec3.Zero, UnityConvert.ToCore(Quaternion.LookRotation(new Vector3(0f, 0f, 1f), Vector3.right))),
                new TrackerSample(Vec3.Zero, UnityConvert.ToCore(Quaternion.LookRotation(new Vector3(0f, 0f, 1f), Vector3.left))));
            new DeviceOffsets().Apply(ref frame);
            Assert.That(Quat.AngleDeg(frame.Head.Rotation, Quat.Identity), Is.LessThan(0.05f));
            Assert.That(Quat.AngleDeg(frame.Left.Rotation, Quat.Identity), Is.LessThan(0.05f));
            Assert.That(Quat.AngleDeg(frame.Right.Rotation, Quat.Identity), Is.LessThan(0.05f));
        }

        [Test]
        public void TrackingSpaceRoundTripsAndMatchesInverseTransformPoint()
        {
            var go = new GameObject("space");
            try
            {
                go.transform.position = new Vector3(3f, 0.5f, -2f);
                go.transform.rotation = Quaternion.Euler(0f, 73f, 0f);
                var world = new Vector3(3.4f, 1.7f, -1.2f);
                Quaternion worldRot = Quaternion.Euler(5f, 40f, -3f);
                UnityConvert.WorldToTracking(go.transform, world, worldRot, out Vec3 p, out Quat r);
                Assert.That(Vector3.Distance(UnityConvert.ToUnity(p), go.transform.InverseTransformPoint(world)), Is.LessThan(1e-5f));
                UnityConvert.TrackingToWorld(go.transform, p, r, out Vector3 w2, out Quaternion r2);
                Assert.That(Vector3.Distance(w2, world), Is.LessThan(1e-5f));
                Assert.That(Quaternion.Angle(r2, worldRot), Is.LessThan(0.05f));
            }
            finally
            {
                Object.DestroyImmediate(go);
            }
        }
    }
}
