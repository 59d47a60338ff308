using System;
using System.Collections.Generic;
using NUnit.Framework;

namespace GeoPose.Core.Tests.Avatar
{
    /// <summary>
    /// The driver with the component's defaults on the bundled 60 Hz recording and on scaled copies
    /// of it (players of 1.50, 1.75 and 2.00 m eye height): hands on the controllers' wrist targets
    /// and the eye point on the HMD (IK on), feet on the floor while the player stands upright, the
    /// calibrated eye height against the truth, no NaN. What each case measured is printed.
    /// </summary>
    public class AvatarDriverReplayTests
    {
        const int Settle = 60; // 1 s: the automatic calibration needs 0.5 s of a level head

        static IEnumerable<TestCaseData> Players()
        {
            yield return new TestCaseData(0f).SetName("TheRecordedPlayer");
            yield return new TestCaseData(1.50f).SetName("APlayerOf1_50m");
            yield return new TestCaseData(1.75f).SetName("APlayerOf1_75m");
            yield return new TestCaseData(2.00f).SetName("APlayerOf2_00m");
        }

        [TestCaseSource(nameof(Players))]
        public void HandsHeadAndFeetMeetTheirTargets(float eyeHeight)
        {
            var recorded = DriverRun.Replay();
            float trueEye = DriverRun.TrueEyeHeight(recorded);
            float k = eyeHeight > 0f ? eyeHeight / trueEye : 1f;
            var frames = DriverRun.Scaled(recorded, k);
            bool[] upright = DriverRun.Upright(0.9f);
            var rigs = new[] { RigDescription.Canonical(), TestRigs.Procedural() };
            var rigNames = new[] { "canonical rig", "procedural rig" };
            for (int r = 0; r < rigs.Length; r++)
            {
                RigDescription rig = rigs[r];
                DriverStats st;
                using (var d = DriverRun.Driver(null, rig)) st = DriverRun.Measure(d, frames, Settle, i => i < upright.Length && upright[i]);
                TestContext.WriteLine(rigNames[r] + ", true eye height " + (trueEye * k).ToString("0.000") + " m: " + st);
                Assert.That(st.NaNFrames, Is.EqualTo(0));
                Assert.That(st.HandErrorMean, Is.LessThanOrEqualTo(AvatarBounds.Max("hands_to_controllers_mean_m")), "hand to wrist target, mean m");
                Assert.That(st.HeadErrorMean, Is.LessThanOrEqualTo(AvatarBounds.Max("eyes_to_hmd_mean_m")), "eye point to HMD, mean m");
                Assert.That(st.StandingFrames, Is.GreaterThan(100));
                Assert.That((double)st.ContactFrames / st.StandingFrames, Is.GreaterThanOrEqualTo(AvatarBounds.Min("foot_contact_fraction_standing")), "upright frames with the lower sole within 2 cm of the floor");
                Assert.That(Math.Abs(st.LowestSoleMeanStanding), Is.LessThanOrEqualTo(AvatarBounds.Max("lowest_sole_mean_standing_m")), "lowest sole height while upright, mean m");
                Assert.That(st.PenetrationMax, Is.LessThanOrEqualTo(AvatarBounds.Max("floor_penetration_max_m")), "no sinking");
                Assert.That(st.EyeHeight, Is.EqualTo(trueEye * k).Within(AvatarBounds.Max("calibrated_eye_height_error_m")), "calibrated eye height, m");
            }
        }

        [Test]
        public void TheWindowedModelMeetsTheSameTargets()
        {
            var frames = DriverRun.Replay();
            DriverStats st;
            using (var d = DriverRun.Driver(kind: PoseModelKind.Windowed)) st = DriverRun.Measure(d, frames, Settle);
            TestContext.WriteLine("windowed: " + st);
            Assert.That(st.NaNFrames, Is.EqualTo(0));
            Assert.That(st.HandErrorMean, Is.LessThanOrEqualTo(AvatarBounds.Max("hands_to_controllers_mean_m")));
            Assert.That(st.HeadErrorMean, Is.LessThanOrEqualTo(AvatarBounds.Max("eyes_to_hmd_mean_m")));
        }

        [Test]
        public void FarFromTheTrackingOriginTheBodyIsTheSame()
        {
            // The training scale is taken about the tracking origin, so a new height calibration
            // moves the model's pose by the scale change times its distance from the origin; the
            // rig must not show it (it blended the last tick at the old scale into the first at the
            // new: 0.75 m off for a frame at 12 m from the origin, and its stance planted elsewhere).
            var frames = DriverRun.Replay();
            var offset = new Vec3(10f, 0f, -7f);
            var moved = new TrackerFrame[frames.Count];
            for (int i = 0; i < frames.Count; i++)
            {
                moved[i] = frames[i];
                moved[i].Head.Position += offset; moved[i].Left.Position += offset; moved[i].Right.Position += offset;
            }
            double eye = 0, hips = 0, bones = 0;
            using (var a = DriverRun.Driver())
            using (var b = DriverRun.Driver())
            {
                for (int i = 0; i < frames.Count; i++)
                {
                    RigPose pa = a.Step(frames[i]), pb = b.Step(moved[i]);
                    eye = Math.Max(eye, Vec3.Distance(pa.EyePoint + offset, pb.EyePoint));
                    hips = Math.Max(hips, Vec3.Distance(pa.HipsPosition + offset, pb.HipsPosition));
                    for (int j = 0; j < pa.Positions.Length; j++) bones = Math.Max(bones, Vec3.Distance(pa.Positions[j] + offset, pb.Positions[j]));
                }
            }
            TestContext.WriteLine($"12 m from the origin, worst frame: eyes {eye * 1000:0.000} mm, hips {hips * 1000:0.000} mm, any bone {bones * 1000:0.000} mm");
            Assert.That(eye, Is.LessThanOrEqualTo(0.001), "eye point, m");
            Assert.That(hips, Is.LessThanOrEqualTo(0.001), "hips, m");
            // float rounding 12 m out can tip a step decision: a plant a few millimetres elsewhere
            Assert.That(bones, Is.LessThanOrEqualTo(0.005), "any bone, m");
        }

        [Test]
        public void OffTheHeadShiftTheHipsAreTheModelsPelvisOnTheUsersScale()
        {
            // The head shift moves the body to the HMD; without it (and without the foot logic) the
            // hips are the model's pelvis scaled back to the user: within hips_over_root_error_m
            // (avatar-bounds.json) of the shipped model's root error on this clip as the Python
            // evaluation measured it (the truth file's "expected").
            var frames = DriverRun.Replay();
            Vec3[] truth = DriverRun.TruthPelvis();
            var s = DriverRun.RecordingSettings();
            s.Rig.HeadPositionMaxShift = 0f; s.Rig.GroundContact = false; s.Rig.FloorClamp = false; s.Rig.FootLock = false;
            // the tick interpolation shows the model's pose one tick late, and the smoothing lags it,
            // which a comparison with the truth at the same time counts as error (Python's number is
            // the raw network's): this test is about where the hips are put
            s.InterpolateTicks = false;
            s.Pipeline.Smoothing = false; s.Pipeline.InputSmoothing = false;
            DriverStats st;
            using (var d = DriverRun.Driver(s)) st = DriverRun.Measure(d, frames, Settle, null, truth);
            TestContext.WriteLine("no head shift, no foot logic: " + st);
            double expected = DriverRun.ExpectedRootError();
            Assert.That(st.HipsErrorMean, Is.LessThanOrEqualTo(expected + AvatarBounds.Max("hips_over_root_error_m")), "hips to the true pelvis, mean m (Python: " + expected + " m)");
        }
    }
}
