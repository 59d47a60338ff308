using System;
using NUnit.Framework;

namespace GeoPose.Core.Tests.Avatar
{
    /// <summary>
    /// The retarget solve on the procedural rig's layout, against values derived by hand (T-pose,
    /// every rest rotation identity, hips at 0.95, head at 1.57, ankles at 0.06, arm 0.28 + 0.25).
    /// The same cases run on real Transforms in the Unity tests (HumanoidRetargeterTests).
    /// </summary>
    public class RigSolverTests
    {
        static RigSettings Plain() => new RigSettings
        {
            ScaleToUser = false, ArmIK = false, HandRotation = false, HeadRotation = false, HeadPositionMaxShift = 0f,
            GroundContact = false, FloorClamp = false, FootLock = false,
        };

        static RigPose Solve(RigDescription rig, RigSettings settings, AvatarPose pose, TrackerFrame trackers, RigSolver solver = null, RigPose output = null)
        {
            solver = solver ?? new RigSolver(rig, settings);
            output = output ?? new RigPose(rig);
            float eye = rig.StandingEyeHeight; // user = training = the rig standing: heights pass through unscaled
            var input = new RigSolveInput { Pose = pose, Trackers = trackers, InputScale = 1f, UserEyeHeight = eye, TrainingEyeHeight = eye, DeltaTime = 1f / 60f };
            solver.Solve(in input, output);
            return output;
        }

        [Test]
        public void TheDescriptionMeasuresTheRig()
        {
            RigDescription rig = TestRigs.Procedural();
            Assert.That(rig.EyeHeight, Is.EqualTo(1.65f).Within(1e-4f));
            Assert.That(rig.AnkleHeight, Is.EqualTo(0.06f).Within(1e-4f));
            Assert.That(rig.SlotOf(17), Is.EqualTo(-1), "toes follow the feet");
            RigDescription canonical = RigDescription.Canonical();
            // canonical (the reference adult of golden-frame.json): ankle 0.085 above the floor (its toe
            // point 0.027 below the ankle, so 0.058 up: the sole is under the ball of the foot); shin
            // 0.434, thigh 0.405, hip 0.100 below the pelvis; spine 0.123 + 0.132 + 0.112, neck
            // 0.093, head 0.091; the eye 0.08 above the head joint
            Assert.That(canonical.AnkleHeight, Is.EqualTo(0.085f).Within(1e-4f));
            Assert.That(canonical.EyeHeight, Is.EqualTo(0.085f + 0.434f + 0.405f + 0.100f + 0.123f + 0.132f + 0.112f + 0.093f + 0.091f + 0.08f).Within(1e-4f));
        }

        [Test]
        public void BadRigsAreRefusedWithTheBoneOrSlotNamed()
        {
            var names = new[] { "a", "b" };
            var e = Assert.Throws<ArgumentException>(() => new RigDescription(names, new[] { -1, 0 }, new Vec3[2], new[] { Quat.Identity, Quat.Identity }, new int[5]));
            StringAssert.Contains("slotBones", e.Message);
            var slots = new int[RigDescription.SlotCount];
            for (int i = 0; i < slots.Length; i++) slots[i] = -1;
            slots[0] = 0;
            e = Assert.Throws<ArgumentException>(() => new RigDescription(names, new[] { -1, 0 }, new Vec3[2], new[] { Quat.Identity, Quat.Identity }, slots));
            StringAssert.Contains("spine1", e.Message);
            e = Assert.Throws<ArgumentException>(() => new RigDescription(names, new[] { 1, -1 }, new Vec3[2], new[] { Quat.Identity, Quat.Identity }, slots));
            StringAssert.Contains("must precede", e.Message);
            e = Assert.Throws<ArgumentException>(() => new RigDescription(names, new[] { -1, 0 }, new Vec3[2], new[] { Quat.Identity, new Quat(0f, 0f, 0f, 0f) }, slots));
            StringAssert.Contains("rest rotation", e.Message);
        }

        [Test]
        public void TheRestPoseReproducesTheTPoseAndPlacesTheHips()
        {
            RigDescription rig = TestRigs.Procedural();
            var pose = new AvatarPose(Skeleton.Canonical());
            pose.PelvisPosition = new Vec3(0.3f, 0.9f, -0.2f);
            RigPose p = Solve(rig, Plain(), pose, default);
            Assert.That(Vec3.Distance(p.HipsPosition, pose.PelvisPosition), Is.LessThan(1e-5f));
            for (int b = 0; b < rig.BoneCount; b++)
            {
                Assert.That(Quat.AngleDeg(p.Rotations[b], Quat.Identity), Is.LessThan(0.01f), rig.Name(b));
                Vec3 expected = rig.RestPosition(b) - rig.RestPosition(0) + pose.PelvisPosition;
                Assert.That(Vec3.Distance(p.Positions[b], expected), Is.LessThan(1e-5f), rig.Name(b));
            }
        }

        [Test]
        public void APelvisYawTurnsTheWholeBody()
        {
            RigDescription rig = TestRigs.Procedural();
            var pose = new AvatarPose(Skeleton.Canonical());
            pose.PelvisPosition = new Vec3(0f, 0.95f, 0f);
            Quat yaw = Quat.AngleAxis(90f, Vec3.UnitY);
            pose.PelvisRotation = yaw;
            for (int j = 0; j < pose.GlobalRotations.Length; j++) pose.GlobalRotations[j] = yaw;
            RigPose p = Solve(rig, Plain(), pose, default);
            // the T-pose left hand (-0.70, +0.48 from the hips) turned 90 degrees about +Y (left-handed): -X goes to +Z
            Vec3 hand = p.Positions[rig.BoneOf(RigDescription.LeftHandSlot)] - p.HipsPosition;
            Assert.That(Vec3.Distance(hand, new Vec3(0f, 0.48f, 0.70f)), Is.LessThan(1e-4f));
        }

        [Test]
        public void ArmIKPutsTheWristBehindTheControllerAndKeepsTheBones()
        {
            RigDescription rig = TestRigs.Procedural();
            var pose = new AvatarPose(Skeleton.Canonical());
            pose.PelvisPosition = new Vec3(0f, 0.95f, 0f);
            var ctrl = new Vec3(0.35f, 1.2f, 0.3f);
            var frame = new TrackerFrame(0, default, default, new TrackerSample(ctrl, Quat.Identity, true));
            var s = Plain();
            s.ArmIK = true; s.HandRotation = true;
            RigPose p = Solve(rig, s, pose, frame);
            Vec3 wrist = ctrl - new Vec3(0.08f, 0f, 0f); // identity: the right hand points +X
            int hand = rig.BoneOf(RigDescription.RightHandSlot);
            Assert.That(Vec3.Distance(p.RightWristTarget, wrist), Is.LessThan(1e-6f));
            Assert.That(Vec3.Distance(p.Positions[hand], wrist), Is.LessThan(1e-4f));
            Assert.That(Quat.AngleDeg(p.Rotations[hand], Quat.Identity), Is.LessThan(0.01f));
            Assert.That(Vec3.Distance(p.Positions[rig.BoneOf(10)], p.Positions[rig.BoneOf(11)]), Is.EqualTo(0.28f).Within(1e-4f));
            Assert.That(Vec3.Distance(p.Positions[rig.BoneOf(11)], p.Positions[hand]), Is.EqualTo(0.25f).Within(1e-4f));
        }

        [Test]
        public void ARigThatKeepsItsSizeMapsTheUsersHeightsOntoIt()
        {
            // scaling off, a user standing twice as tall as the rig: every tracked height is halved
            RigDescription rig = TestRigs.Procedural();
            var pose = new AvatarPose(Skeleton.Canonical());
            pose.PelvisPosition = new Vec3(0f, 0.95f, 0f);
            var hmd = new TrackerFrame(0, new TrackerSample(new Vec3(0f, 3.0f, 0.10f), Quat.Identity), default, default);
            var solver = new RigSolver(rig, Plain());
            var o = new RigPose(rig);
            float user = 2f * rig.StandingEyeHeight;
            var input = new RigSolveInput { Pose = pose, Trackers = hmd, InputScale = 0.5f, UserEyeHeight = user, TrainingEyeHeight = rig.StandingEyeHeight, DeltaTime = 1f / 60f };
            solver.Solve(in input, o);
            Assert.That(o.HeightMap, Is.EqualTo(0.5f).Within(1e-6f));
            Assert.That(o.HeadTarget.Y, Is.EqualTo(1.5f).Within(1e-5f));
        }

        [Test]
        public void TheHeadShiftPutsTheEyesOnTheHmdWithinItsBound()
        {
            RigDescription rig = TestRigs.Procedural();
            var pose = new AvatarPose(Skeleton.Canonical());
            pose.PelvisPosition = new Vec3(0f, 0.95f, 0f); // eyes at (0, 1.65, 0)
            var s = Plain();
            s.HeadPositionMaxShift = 0.25f;
            var near = new TrackerFrame(0, new TrackerSample(new Vec3(0.05f, 1.60f, 0.10f), Quat.Identity), default, default);
            RigPose p = Solve(rig, s, pose, near);
            Assert.That(Vec3.Distance(p.EyePoint, new Vec3(0.05f, 1.60f, 0.10f)), Is.LessThan(1e-5f));
            var far = new TrackerFrame(0, new TrackerSample(new Vec3(0f, 1.65f, 1.0f), Quat.Identity), default, default);
            p = Solve(rig, s, pose, far);
            Assert.That(p.EyePoint.Z, Is.EqualTo(0.10f + 0.25f).Within(1e-4f), "moved by the bound (from the eye offset's 0.10), no further");
        }

        [Test]
        public void GroundContactPutsTheLowerSoleOnTheFloorFromHipsTooLow()
        {
            RigDescription rig = TestRigs.Procedural();
            var s = Plain();
            s.GroundContact = true; s.FloorClamp = true;
            foreach (float hipsY in new[] { 0.60f, 0.85f, 0.93f })
            {
                var pose = new AvatarPose(Skeleton.Canonical());
                pose.PelvisPosition = new Vec3(0f, hipsY, 0f);
                RigPose p = Solve(rig, s, pose, default);
                Assert.That(p.LowestSoleHeight, Is.EqualTo(0f).Within(1e-3f), "hips at " + hipsY);
                Assert.That(p.HipsPosition.Y, Is.EqualTo(hipsY).Within(1e-3f), "the knees bend; the hips stay");
                Assert.That(p.LeftFootGrounded && p.RightFootGrounded, Is.True);
            }
            // hips 5 cm above the standing height: the body drops by at most RigSolver.MaxContactDrop
            // (3 cm on this unscaled rig) towards the floor, the feet hang by the rest (no stretching;
            // the soft reach holds the knee short of straight by at most its last fraction of the leg)
            var high = new AvatarPose(Skeleton.Canonical());
            high.PelvisPosition = new Vec3(0f, 1.00f, 0f);
            RigPose hung = Solve(rig, s, high, default);
            float leg = rig.RestPosition(rig.BoneOf(12)).Y - rig.RestPosition(rig.BoneOf(16)).Y;
            Assert.That(hung.LowestSoleHeight, Is.InRange(0.05f - RigSolver.MaxContactDrop - 1e-3f, 0.05f - RigSolver.MaxContactDrop + (1f - RigSolver.SoftReachStart) * leg));
            Assert.That(hung.HipsPosition.Y, Is.EqualTo(1.00f - RigSolver.MaxContactDrop).Within(1e-3f));
            // off the floor further than the contact range (a jump): left in the air
            high.PelvisPosition = new Vec3(0f, 1.30f, 0f);
            Assert.That(Solve(rig, s, high, default).LowestSoleHeight, Is.EqualTo(0.35f).Within(1e-3f));
        }

        [Test]
        public void TheFloorClampKeepsALyingBodyAboveTheFloor()
        {
            // lying on the back with the legs up: the torso horizontal (90 degrees about X), the legs
            // pointing up (180 degrees), the pelvis 0.32 m under the floor, the soles well above it
            RigDescription rig = TestRigs.Procedural();
            var s = Plain();
            s.FloorClamp = true;
            var pose = new AvatarPose(Skeleton.Canonical());
            Quat back = Quat.AngleAxis(-90f, Vec3.UnitX), up = Quat.AngleAxis(180f, Vec3.UnitX);
            for (int j = 0; j < pose.GlobalRotations.Length; j++) pose.GlobalRotations[j] = j >= 12 && j <= 17 ? up : back;
            pose.PelvisRotation = back;
            pose.PelvisPosition = new Vec3(0f, -0.32f, 0f);
            RigPose p = Solve(rig, s, pose, default);
            Assert.That(p.LowestSoleHeight, Is.GreaterThan(0.3f), "the soles alone would not lift it");
            float lowest = float.MaxValue;
            bool[] body = RigSolver.BodyBones(rig);
            for (int b = 0; b < rig.BoneCount; b++) if (body[b]) lowest = Math.Min(lowest, p.Positions[b].Y);
            Assert.That(lowest, Is.EqualTo(0f).Within(1e-4f), "the lowest body joint rests on the floor");
            Assert.That(p.HipsPosition.Y, Is.GreaterThanOrEqualTo(0f));
            Assert.That(RigSolver.BodyBelowFloor(p.Positions, body, 0f), Is.EqualTo(0f));
            // the feet are not body bones: the soles are clamped at the ankle height instead
            Assert.That(body[rig.BoneOf(16)] || body[rig.BoneOf(17)], Is.False);
            Assert.That(body[rig.Hips] && body[rig.BoneOf(5)], Is.True);
        }

        [Test]
        public void TheFloorClampAloneLiftsTheHips()
        {
            RigDescription rig = TestRigs.Procedural();
            var s = Plain();
            s.FloorClamp = true;
            var pose = new AvatarPose(Skeleton.Canonical());
            pose.PelvisPosition = new Vec3(0f, 0.5f, 0f);
            RigPose p = Solve(rig, s, pose, default);
            Assert.That(p.HipsPosition.Y, Is.EqualTo(0.95f).Within(1e-4f));
        }

        [Test]
        public void AStillFootIsPinnedUntilItDriftsTooFar()
        {
            RigDescription rig = TestRigs.Procedural();
            var s = Plain();
            s.GroundContact = true; s.FootLock = true; s.FloorClamp = true;
            var solver = new RigSolver(rig, s);
            var output = new RigPose(rig);
            var pose = new AvatarPose(Skeleton.Canonical());
            int ankle = rig.BoneOf(16);
            Vec3 first = default;
            for (int i = 0; i < 40; i++)
            {
                // the model's body slides 2 mm a frame (0.12 m/s: slow enough to lock)
                pose.PelvisPosition = new Vec3(0.002f * i, 0.90f, 0f);
                Solve(rig, s, pose, default, solver, output);
                if (i == 0) first = output.Positions[ankle];
                float drift = (float)Math.Sqrt(Math.Pow(output.Positions[ankle].X - first.X, 2) + Math.Pow(output.Positions[ankle].Z - first.Z, 2));
                if (0.002f * i < 0.11f) Assert.That(drift, Is.LessThan(2e-3f), "frame " + i + ": pinned");
            }
            // 0.078 m of slide so far; at 0.12 m the lock lets go and the foot catches up
            for (int i = 40; i < 80; i++) { pose.PelvisPosition = new Vec3(0.002f * i, 0.90f, 0f); Solve(rig, s, pose, default, solver, output); }
            Assert.That(output.Positions[ankle].X - first.X, Is.GreaterThan(0.12f));
        }
    }
}
