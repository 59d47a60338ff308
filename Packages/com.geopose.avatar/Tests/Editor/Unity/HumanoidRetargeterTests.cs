using GeoPose.Avatar;
using GeoPose.Core;
using NUnit.Framework;
using UnityEngine;

namespace GeoPose.Tests.Unity
{
    // EditMode: the Transform writer over the driver's solve, on a Humanoid built at run time
    // (AvatarBuilder), against values derived by hand from the procedural rig's layout (T-pose, all
    // bone rotations identity, hips at 0.95, head at 1.57).
    public class HumanoidRetargeterTests
    {
        Animator _rig;

        [SetUp]
        public void SetUp() => _rig = ProceduralHumanoid.Build("Retarget Test Rig");

        [TearDown]
        public void TearDown()
        {
            if (_rig == null) return;
            // Edit mode: Destroy would only be scheduled (and never run); the built Avatar is an asset of its own.
            UnityEngine.Avatar avatar = _rig.avatar;
            Object.DestroyImmediate(_rig.gameObject);
            if (avatar != null) Object.DestroyImmediate(avatar);
        }

        // The solve with nothing but the rotations and the hips (no IK, no ground, the rig at its own size).
        static RigSettings Plain() => new RigSettings
        {
            ScaleToUser = false, ArmIK = false, HandRotation = false, HeadRotation = false, HeadPositionMaxShift = 0f,
            GroundContact = false, FloorClamp = false, FootLock = false,
        };

        static RigPose Solve(HumanoidRetargeter r, RigSettings settings, AvatarPose pose, TrackerFrame trackers)
        {
            var solver = new RigSolver(r.Rig, settings);
            var output = new RigPose(r.Rig);
            float eye = r.Rig.StandingEyeHeight; // user = training = the rig standing: positions pass through unscaled
            var input = new RigSolveInput { Pose = pose, Trackers = trackers, InputScale = 1f, UserEyeHeight = eye, TrainingEyeHeight = eye, DeltaTime = 1f / 60f };
            solver.Solve(in input, output);
            r.Apply(output, null);
            return output;
        }

        Transform Bone(HumanBodyBones b) => _rig.GetBoneTransform(b);

        [Test]
        public void TheProceduralRigIsDescribedFromItsHumanoidDefinition()
        {
            var r = new HumanoidRetargeter(_rig);
            Assert.That(r.Problem, Is.Null);
            Assert.That(r.Rig, Is.Not.Null);
            // head at 0.95 + 0.10 + 0.15 + 0.15 + 0.12 + 0.10 = 1.57, eyes 0.08 above; ankles at 0.95 - 0.05 - 0.84 = 0.06
            Assert.That(r.Rig.EyeHeight, Is.EqualTo(1.65f).Within(1e-4f));
            Assert.That(r.Rig.AnkleHeight, Is.EqualTo(0.06f).Within(1e-4f));
            Assert.That(r.Rig.BoneCount, Is.EqualTo(20));
        }

        [Test]
        public void ARigWhoseBonesWereStrippedIsRefusedWithTheFix()
        {
            // What "Optimize Game Objects" does to an imported model, done at run time.
            AnimatorUtility.OptimizeTransformHierarchy(_rig.gameObject, null);
            Assert.That(_rig.GetBoneTransform(HumanBodyBones.Hips), Is.Null);
            Assert.That(HumanoidRig.BonesStripped(_rig), Is.True);
            var r = new HumanoidRetargeter(_rig);
            Assert.That(r.Rig, Is.Null);
            StringAssert.Contains("Optimize Game Objects", r.Problem);
        }

        [Test]
        public void TheRestPoseIsTheHumanoidDefinitionsNotTheCurrentPose()
        {
            // An arm lowered before the rig is described (an A-pose) must not become the reference.
            Bone(HumanBodyBones.LeftUpperArm).localRotation = Quaternion.Euler(0f, 0f, 45f);
            var r = new HumanoidRetargeter(_rig);
            int hand = r.Rig.BoneOf(RigDescription.LeftHandSlot);
            // T-pose left hand: x = -(0.04 + 0.13 + 0.28 + 0.25) = -0.70, y = 0.95 + 0.10 + 0.15 + 0.15 + 0.08 = 1.43
            Assert.That(Vec3.Distance(r.Rig.RestPosition(hand), new Vec3(-0.70f, 1.43f, 0f)), Is.LessThan(1e-4f));
            Assert.That(Quat.AngleDeg(r.Rig.RestRotation(r.Rig.BoneOf(7)), Quat.Identity), Is.LessThan(0.01f));
        }

        [Test]
        public void TheRestPoseReproducesTheRigsTPoseAndPlacesTheHips()
        {
            var r = new HumanoidRetargeter(_rig);
            var pose = new AvatarPose(Skeleton.Canonical());
            pose.PelvisPosition = new Vec3(0.3f, 0.9f, -0.2f);
            Solve(r, Plain(), pose, default);
            Assert.That(Vector3.Distance(Bone(HumanBodyBones.Hips).position, new Vector3(0.3f, 0.9f, -0.2f)), Is.LessThan(1e-5f));
            foreach (var b in HumanoidRig.SlotBones)
                Assert.That(Quaternion.Angle(Bone(b).rotation, Quaternion.identity), Is.LessThan(0.05f), b.ToString());
        }

        [Test]
        public void APelvisYawTurnsTheWholeBodyAndTheWriterMatchesTheSolve()
        {
            var r = new HumanoidRetargeter(_rig);
            var pose = new AvatarPose(Skeleton.Canonical());
            pose.PelvisPosition = new Vec3(0f, 0.95f, 0f);
            Quat yaw = Quat.AngleAxis(90f, Vec3.UnitY);
            pose.PelvisRotation = yaw;
            for (int j = 0; j < pose.GlobalRotations.Length; j++) pose.GlobalRotations[j] = yaw;
            RigPose solved = Solve(r, Plain(), pose, default);
            Vector3 leftHand = Bone(HumanBodyBones.LeftHand).position - Bone(HumanBodyBones.Hips).position;
            // the T-pose left hand (-X of the hips) turned 90 degrees about +Y: Ry(90) maps -X to +Z
            Vector3 expected = Quaternion.Euler(0f, 90f, 0f) * new Vector3(-0.70f, 0.48f, 0f);
            Assert.That(Vector3.Distance(leftHand, expected), Is.LessThan(1e-3f));
            // Unity's hierarchy puts every bone where the engine-free solve said
            for (int b = 0; b < r.Rig.BoneCount; b++)
                Assert.That(Vector3.Distance(r.Bone(b).position, UnityConvert.ToUnity(solved.Positions[b])), Is.LessThan(1e-4f), r.Rig.Name(b));
        }

        [Test]
        public void ArmIKPutsTheWristBehindTheController()
        {
            var r = new HumanoidRetargeter(_rig);
            var pose = new AvatarPose(Skeleton.Canonical());
            pose.PelvisPosition = new Vec3(0f, 0.95f, 0f);
            var ctrl = new Vec3(0.35f, 1.2f, 0.3f);
            var frame = new TrackerFrame(0, default, default, new TrackerSample(ctrl, Quat.Identity, true));
            var settings = Plain();
            settings.ArmIK = true; settings.HandRotation = true;
            Solve(r, settings, pose, frame);
            Vector3 wrist = UnityConvert.ToUnity(ctrl - new Vec3(0.08f, 0f, 0f)); // identity: hand along +X
            Assert.That(Vector3.Distance(Bone(HumanBodyBones.RightHand).position, wrist), Is.LessThan(1e-3f));
            Assert.That(Quaternion.Angle(Bone(HumanBodyBones.RightHand).rotation, Quaternion.identity), Is.LessThan(0.05f));
            // bone lengths survive the IK (0.28 upper arm, 0.25 forearm)
            Vector3 s = Bone(HumanBodyBones.RightUpperArm).position;
            Vector3 e = Bone(HumanBodyBones.RightLowerArm).position;
            Assert.That(Vector3.Distance(s, e), Is.EqualTo(0.28f).Within(1e-4f));
            Assert.That(Vector3.Distance(e, wrist), Is.EqualTo(0.25f).Within(1e-3f));
        }

        [Test]
        public void GroundContactPutsTheFeetOnTheFloorFromHipsTooLowOrTooHigh()
        {
            var r = new HumanoidRetargeter(_rig);
            var settings = Plain();
            settings.GroundContact = true; settings.FloorClamp = true;
            foreach (float hipsY in new[] { 0.70f, 1.0f })
            {
                var pose = new AvatarPose(Skeleton.Canonical());
                pose.PelvisPosition = new Vec3(0f, hipsY, 0f);
                Solve(r, settings, pose, default);
                // rest ankle height 0.06: the soles on y = 0 (1.0 is 5 cm above the rest hips: out of reach, the clamp cannot pull down)
                float ankle = System.Math.Min(Bone(HumanBodyBones.LeftFoot).position.y, Bone(HumanBodyBones.RightFoot).position.y);
                if (hipsY < 0.95f) Assert.That(ankle, Is.EqualTo(0.06f).Within(1e-3f), "hips at " + hipsY);
                else Assert.That(ankle, Is.GreaterThanOrEqualTo(0.06f - 1e-3f), "hips at " + hipsY);
            }
        }
    }
}
