using System;
using System.Collections.Generic;
using System.IO;
using NUnit.Framework;

namespace GeoPose.Core.Tests.Avatar
{
    /// <summary>
    /// The stance (still feet on fixed plants, procedural steps) and the tick interpolation (the rig
    /// moves every display frame, not at the model's 60 Hz). The stance cases are hand-built poses
    /// whose answer is geometry: a foot planted on the floor stays where it was put whatever the
    /// network's foot does; the cadence case replays a 90 Hz headset recording.
    /// </summary>
    [TestFixture]
    public class StanceAndCadenceTests
    {
        static RigSettings Feet() => new RigSettings { ScaleToUser = false, HeadPositionMaxShift = 0.25f };

        // A standing canonical pose at the rest rotations with the pelvis at (x, z), 3.6 cm below where
        // straight legs put it on the rig (its ankles at the default ankle height), its ankles moved
        // horizontally by the given offsets (the network's feet wandering).
        static AvatarPose Standing(Skeleton sk, float x, float z, Vec3 leftFoot, Vec3 rightFoot)
        {
            var pose = new AvatarPose(sk);
            float y = pose.PelvisPosition.Y + CanonicalSkeleton.DefaultAnkleHeight - pose.Positions[16].Y - 0.036f;
            Vec3 d = new Vec3(x, y, z) - pose.PelvisPosition;
            for (int i = 0; i < pose.Positions.Length; i++) pose.Positions[i] += d;
            pose.Positions[16] += leftFoot; pose.Positions[17] += rightFoot;
            pose.PelvisPosition = pose.Positions[0];
            return pose;
        }

        static TrackerFrame HeadAt(RigDescription rig, Vec3 pelvis, Vec3 restPelvis)
        {
            var t = new TrackerFrame();
            t.Head = new TrackerSample(new Vec3(pelvis.X, 0f, pelvis.Z) + new Vec3(0f, rig.EyeHeight, 0f) + new Vec3(rig.EyeOffset.X, 0f, rig.EyeOffset.Z) - new Vec3(restPelvis.X, 0f, restPelvis.Z), Quat.Identity, true);
            return t;
        }

        // the user and the training subjects as tall as the canonical rig: heights map one to one
        static readonly float Eye = RigDescription.Canonical().StandingEyeHeight;

        static RigSolveInput Input(AvatarPose pose, TrackerFrame t, double time) => new RigSolveInput
        {
            Pose = pose, Trackers = t, InputScale = 1f, UserEyeHeight = Eye, TrainingEyeHeight = Eye, DeltaTime = 1f / 90f,
        };

        [Test]
        public void APlantedFootStaysWhileTheNetworksFootWandersAndStepsWhenTheHipsLeave()
        {
            Skeleton sk = Skeleton.Canonical();
            RigDescription rig = RigDescription.FromSkeleton(sk);
            var solver = new RigSolver(rig, Feet());
            var o = new RigPose(rig);
            Vec3 rest = new AvatarPose(sk).PelvisPosition;
            var rng = new Random(3);
            int lAnkle = rig.BoneOf(16), rAnkle = rig.BoneOf(17);
            Vec3 firstL = default, firstR = default;
            // 2 s of standing with the network's feet thrashing by up to 8 cm each frame
            for (int i = 0; i < 180; i++)
            {
                Vec3 jl = new Vec3((float)(rng.NextDouble() - 0.5) * 0.16f, 0f, (float)(rng.NextDouble() - 0.5) * 0.16f);
                Vec3 jr = new Vec3((float)(rng.NextDouble() - 0.5) * 0.16f, 0f, (float)(rng.NextDouble() - 0.5) * 0.16f);
                AvatarPose pose = Standing(sk, 0f, 0f, jl, jr);
                solver.Solve(Input(pose, HeadAt(rig, pose.PelvisPosition, rest), i / 90.0), o);
                if (i == 60) { firstL = o.Positions[lAnkle]; firstR = o.Positions[rAnkle]; }
                if (i > 60)
                {
                    // once the stance holds (after its blend-in), the ankles do not move over the
                    // floor (a heel may rise a little onto the toes)
                    Assert.That(Horizontal(o.Positions[lAnkle] - firstL), Is.LessThan(1e-3f), "left ankle, frame " + i);
                    Assert.That(Horizontal(o.Positions[rAnkle] - firstR), Is.LessThan(1e-3f), "right ankle, frame " + i);
                    Assert.That(o.LowestSoleHeight, Is.InRange(-1e-4f, RigSolver.HeelRise + 0.01f));
                }
            }
            // the body moves 0.6 m sideways at a slow 0.3 m/s (no walk) and stays: at least one foot
            // steps (it lifts, then lands under the body again, both on the floor)
            float maxLift = 0f;
            for (int i = 0; i < 360; i++)
            {
                AvatarPose pose = Standing(sk, 0.6f * Math.Min(1f, i / 180f), 0f, Vec3.Zero, Vec3.Zero);
                solver.Solve(Input(pose, HeadAt(rig, pose.PelvisPosition, rest), 2.0 + i / 90.0), o);
                maxLift = Math.Max(maxLift, Math.Max(o.LeftSoleHeight, o.RightSoleHeight));
            }
            Assert.That(maxLift, Is.GreaterThan(0.03f), "a step lifts the foot");
            Assert.That(o.LeftSoleHeight, Is.InRange(-1e-4f, RigSolver.HeelRise + 0.01f));
            Assert.That(o.RightSoleHeight, Is.InRange(-1e-4f, RigSolver.HeelRise + 0.01f));
            float midX = 0.5f * (o.Positions[lAnkle].X + o.Positions[rAnkle].X);
            Assert.That(Math.Abs(midX - o.HipsPosition.X), Is.LessThan(FootStance.SupportDistance), "the feet came back under the body");
        }

        [Test]
        public void TurnedOutFeetStayWhileTheBodyTurnsLessThanTheThresholdAndStepAfterMore()
        {
            // the network's feet stand turned out by 30 degrees each; the body turns 40 degrees (one
            // foot then points 70 degrees from it, the other 10, and neither foot has to move), then
            // 80 degrees from where the feet landed (past FootStance.TurnDegrees: both feet follow)
            var stance = new FootStance();
            Quat leftOut = Quat.AngleAxis(30f, Vec3.UnitY), rightOut = Quat.AngleAxis(-30f, Vec3.UnitY);
            bool leftStepped = false, rightStepped = false;
            int frame = 0;
            void Run(float fromDeg, float toDeg, int frames)
            {
                for (int i = 0; i < frames; i++, frame++)
                {
                    float yaw = fromDeg + (toDeg - fromDeg) * Math.Min(1f, i / 90f);
                    Quat body = Quat.AngleAxis(yaw, Vec3.UnitY);
                    var x = new FootStance.Input
                    {
                        Hips = new Vec3(0f, 0.9f, 0f), Pelvis = body,
                        LeftHip = body * new Vec3(0.09f, 0f, 0f) + new Vec3(0f, 0.9f, 0f), RightHip = body * new Vec3(-0.09f, 0f, 0f) + new Vec3(0f, 0.9f, 0f),
                        LeftAnkle = new Vec3(0.09f, 0.085f, 0f), RightAnkle = new Vec3(-0.09f, 0.085f, 0f),
                        LeftFoot = body * leftOut, RightFoot = body * rightOut, LeftLeg = 0.85f, RightLeg = 0.85f,
                        Head = new Vec3(0f, 1.6f, 0f), HeadTracked = true, UprightHeight = 0.96f,
                        AnkleY = 0.085f, Floor = 0f, MaxDrop = 0.03f, Scale = 1f, DeltaTime = 1f / 90f,
                    };
                    stance.Update(in x, out _, out _, out _, out _);
                    leftStepped |= stance.Left.Stepping; rightStepped |= stance.Right.Stepping;
                }
            }
            Run(0f, 0f, 90);
            Assert.That(stance.Weight, Is.EqualTo(1f), "the stance holds a still player");
            Run(0f, 40f, 270);
            Assert.That(leftStepped || rightStepped, Is.False, "a 40 degree turn of the body over turned-out feet is no step");
            Run(40f, 80f, 270);
            Assert.That(leftStepped && rightStepped, Is.True, "both feet follow an 80 degree turn");
            Assert.That(Quat.AngleDeg(stance.Left.Heading, Quat.AngleAxis(110f, Vec3.UnitY)), Is.LessThan(1f), "the left foot lands turned out from the new heading");
            Assert.That(Quat.AngleDeg(stance.Right.Heading, Quat.AngleAxis(50f, Vec3.UnitY)), Is.LessThan(1f), "the right foot lands turned out from the new heading");
        }

        static float Horizontal(Vec3 d) => (float)Math.Sqrt(d.X * d.X + d.Z * d.Z);

        [Test]
        public void ALyingBodyStaysAboveTheFloor()
        {
            Skeleton sk = Skeleton.Canonical();
            RigDescription rig = RigDescription.FromSkeleton(sk);
            var solver = new RigSolver(rig, Feet());
            var o = new RigPose(rig);
            var pose = new AvatarPose(sk);
            // lying on the back: every joint turned 90 degrees about X, the pelvis 5 cm above the floor
            Quat lie = Quat.AngleAxis(-90f, Vec3.UnitX);
            pose.PelvisRotation = lie;
            for (int j = 0; j < pose.GlobalRotations.Length; j++) pose.GlobalRotations[j] = lie;
            pose.PelvisPosition = new Vec3(0f, 0.05f, 0f);
            var t = new TrackerFrame();
            t.Head = new TrackerSample(new Vec3(0f, 0.1f, 0.6f), lie, true);
            for (int i = 0; i < 30; i++) solver.Solve(Input(pose, t, i / 90.0), o);
            for (int b = 0; b < rig.BoneCount; b++)
                if (rig.UnderHips[b]) Assert.That(o.Positions[b].Y, Is.GreaterThanOrEqualTo(-1e-4f), rig.Name(b));
        }

        // Frames where the legs move less than 15 % of what they move in a neighbouring frame while
        // the HMD moved: a display frame that (nearly) repeats the legs.
        static int HeldFrames(bool interpolate, out int frames)
        {
            string path = TestData.Find(Path.Combine("headset", "eye175-90hz.csv"));
            if (path == null) TestData.Missing("Tests/Data~/headset/eye175-90hz.csv not found (`make headset-recordings`)");
            List<TrackerFrame> input;
            using (var r = new StreamReader(path)) input = TrackerCsvReader.ReadAll(r, path);
            var s = DriverRun.RecordingSettings();
            s.InterpolateTicks = interpolate;
            // the network's legs as the rig shows them: planted feet (the stance, foot lock, ground
            // contact) rightly hold still, which is not a cadence
            s.Rig.Stance = false; s.Rig.GroundContact = false; s.Rig.FootLock = false; s.Rig.FloorClamp = false;
            var legs = new List<double>();
            using (var d = DriverRun.Driver(s))
            {
                RigDescription rig = d.Rig(0);
                int[] bones = { rig.Hips, rig.BoneOf(13), rig.BoneOf(15), rig.BoneOf(16), rig.BoneOf(17) };
                var prev = new Vec3[bones.Length];
                Vec3 prevHead = default;
                for (int i = 0; i < input.Count; i++)
                {
                    RigPose p = d.Step(input[i]);
                    double move = 0;
                    for (int k = 0; k < bones.Length; k++) { move += Vec3.Distance(p.Positions[bones[k]], prev[k]); prev[k] = p.Positions[bones[k]]; }
                    bool headMoved = Vec3.Distance(input[i].Head.Position, prevHead) > 1e-4f;
                    prevHead = input[i].Head.Position;
                    legs.Add(i > 60 && headMoved ? move : double.NaN);   // from the second second on
                }
            }
            int held = 0; frames = 0;
            for (int i = 1; i + 1 < legs.Count; i++)
            {
                if (double.IsNaN(legs[i]) || double.IsNaN(legs[i - 1]) || double.IsNaN(legs[i + 1])) continue;
                frames++;
                if (legs[i] < 0.15 * Math.Max(legs[i - 1], legs[i + 1])) held++;
            }
            return held;
        }

        [Test]
        public void At90HzTheLegsMoveEveryDisplayFrame()
        {
            int on = HeldFrames(true, out int frames);
            int off = HeldFrames(false, out _);
            TestContext.WriteLine("eye175-90hz: held frames " + on + " of " + frames + " with the tick interpolation, " + off + " without");
            Assert.That(off, Is.GreaterThanOrEqualTo(5), "without the interpolation the 60 Hz cadence shows (the test can fail)");
            Assert.That(on, Is.EqualTo(0));
        }
    }
}
