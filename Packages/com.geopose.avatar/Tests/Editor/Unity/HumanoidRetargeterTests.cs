using GeoPose.Avatar;
using GeoPose.Core;
using NUnit.Framework;
using UnityEngine;

namespace GeoPose.Tests.Unity
{
    // EditMode: the retargeter on a Humanoid built at run time (AvatarBuilder), against values
    // derived by hand from the procedural rig's layout (T-pose, all bone rotations identity).
    public class HumanoidRetargeterTests
    {
        Animator _rig;

        [SetUp]
        public void SetUp() => _rig = ProceduralHumanoid.Build("Retarget Test Rig");

        [TearDown]
        public void TearDown() { if (_rig != null) Object.DestroyImmediate(_rig.gameObject); }

        static RigOptions Plain() => new RigOptions { floorClamp = false, footLock = false, headPositionMaxShift = 0f };

        static RetargetInput Input(AvatarPose pose, TrackerFrame trackers) => new RetargetInput
        {
            Pose = pose, Trackers = trackers, TrackingSpace = null, UserScale = 1f, RigScale = 1f, DeltaTime = 1f / 60f,
        };

        [Test]
        public void TheProceduralRigIsAValidHumanoidAndCapturesItsRest()
        {
            Assert.That(_rig.avatar != null && _rig.avatar.isValid && _rig.avatar.isHuman, Is.True);
            var r = new HumanoidRetargeter(_rig, Plain());
            r.CaptureRestPose();
            Assert.That(r.Problem, Is.Null);
            Assert.That(r.IsReady, Is.True);
            // head at 0.95 + 0.10 + 0.15 + 0.15 + 0.12 + 0.10 = 1.57, eyes 0.08 above
            Assert.That(r.RigEyeHeight, Is.EqualTo(1.65f).Within(1e-4f));
        }

        [Test]
        public void TheRestPoseReproducesTheRigsTPoseAndPlacesTheHips()
        {
            var r = new HumanoidRetargeter(_rig, Plain());
            r.CaptureRestPose();
            var pose = new AvatarPose(Skeleton.Canonical());
            pose.PelvisPosition = new Vec3(0.3f, 0.9f, -0.2f);
            r.Apply(Input(pose, default));
            Transform hips = _rig.GetBoneTransform(HumanBodyBones.Hips);
            Assert.That(Vector3.Distance(hips.position, new Vector3(0.3f, 0.9f, -0.2f)), Is.LessThan(1e-5f));
            foreach (var b in HumanoidRetargeter.CanonicalBones)
                Assert.That(Quaternion.Angle(_rig.GetBoneTransform(b).rotation, Quaternion.identity), Is.LessThan(0.05f), b.ToString());
        }

        [Test]
        public void APelvisYawTurnsTheWholeBody()
        {
            var r = new HumanoidRetargeter(_rig, Plain());
            r.CaptureRestPose();
            var pose = new AvatarPose(Skeleton.Canonical());
            Quat yaw = Quat.AngleAxis(90f, Vec3.UnitY);
            pose.PelvisRotation = yaw;
            for (int j = 0; j < pose.GlobalRotations.Length; j++) pose.GlobalRotations[j] = yaw;
            r.Apply(Input(pose, default));
            Vector3 leftHand = _rig.GetBoneTransform(HumanBodyBones.LeftHand).position - _rig.GetBoneTransform(HumanBodyBones.Hips).position;
            // the T-pose left hand (-X of the hips) turned 90 degrees about +Y: Ry(90) maps -X to +Z
            Vector3 expected = Quaternion.Euler(0f, 90f, 0f) * new Vector3(-0.70f, 0.48f, 0f);
            Assert.That(Vector3.Distance(leftHand, expected), Is.LessThan(1e-3f));
        }

        [Test]
        public void ArmIKPutsTheWristBehindTheController()
        {
            var r = new HumanoidRetargeter(_rig, Plain());
            r.CaptureRestPose();
            var pose = new AvatarPose(Skeleton.Canonical());
            pose.PelvisPosition = new Vec3(0f, 0.95f, 0f);
            var ctrl = new Vec3(0.35f, 1.2f, 0.3f);
            var frame = new TrackerFrame(0, default, default, new TrackerSample(ctrl, Quat.Identity, true));
            r.Apply(Input(pose, frame));
            Vector3 wrist = UnityConvert.ToUnity(ctrl - new Vec3(0.08f, 0f, 0f)); // identity: hand along +X
            Assert.That(Vector3.Distance(_rig.GetBoneTransform(HumanBodyBones.RightHand).position, wrist), Is.LessThan(1e-3f));
            Assert.That(Quaternion.Angle(_rig.GetBoneTransform(HumanBodyBones.RightHand).rotation, Quaternion.identity), Is.LessThan(0.05f));
            // bone lengths survive the IK (0.28 upper arm, 0.25 forearm)
            Vector3 s = _rig.GetBoneTransform(HumanBodyBones.RightUpperArm).position;
            Vector3 e = _rig.GetBoneTransform(HumanBodyBones.RightLowerArm).position;
            Assert.That(Vector3.Distance(s, e), Is.EqualTo(0.28f).Within(1e-4f));
            Assert.That(Vector3.Distance(e, wrist), Is.EqualTo(0.25f).Within(1e-3f));
        }

        [Test]
        public void AFloorClampLiftsTheHipsSoNoAnkleIsBelowItsRestHeight()
        {
            var r = new HumanoidRetargeter(_rig, new RigOptions { footLock = false, headPositionMaxShift = 0f });
            r.CaptureRestPose();
            var pose = new AvatarPose(Skeleton.Canonical());
            pose.PelvisPosition = new Vec3(0f, 0.5f, 0f); // far too low for straight legs
            r.Apply(Input(pose, default));
            // rest ankle height 0.95 - 0.05 - 0.84 = 0.06; straight legs: hips back at 0.95
            Assert.That(_rig.GetBoneTransform(HumanBodyBones.Hips).position.y, Is.EqualTo(0.95f).Within(1e-4f));
        }
    }
}
