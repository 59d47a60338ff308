using System;
using System.Collections.Generic;
using NUnit.Framework;

namespace GeoPose.Core.Tests.Avatar
{
    /// <summary>
    /// The driver on synthetic input: hostile frames (NaN, lost trackers, teleports, broken clocks)
    /// never reach the rig as NaN; the calibration's three ways (automatic, API, explicit); settings
    /// validation; many avatars on one model; no allocation per frame.
    /// </summary>
    public class AvatarDriverTests
    {
        static AvatarDriver Fake(AvatarDriverSettings settings = null, int avatars = 1, RigDescription rig = null) =>
            new AvatarDriver(new FakePoseModel(PoseModelKind.Streaming), rig ?? RigDescription.Canonical(), settings ?? DriverRun.RecordingSettings(), avatars, ownsModel: true);

        static TrackerFrame Standing(double t, float eye, Vec3 at)
        {
            // A player standing still, arms hanging a little forward, looking ahead.
            var head = new TrackerSample(at + new Vec3(0f, eye, 0f), Quat.Identity);
            var left = new TrackerSample(at + new Vec3(-0.25f, eye * 0.55f, 0.15f), Quat.AngleAxis(-80f, Vec3.UnitZ));
            var right = new TrackerSample(at + new Vec3(0.25f, eye * 0.55f, 0.15f), Quat.AngleAxis(80f, Vec3.UnitZ));
            return new TrackerFrame(t, head, left, right);
        }

        [Test]
        public void HostileFramesNeverPutNaNIntoTheRig()
        {
            var rnd = new Random(7);
            using (var d = DriverRun.Driver(new AvatarDriverSettings()))
            {
                for (int i = 0; i < 600; i++)
                {
                    float bad = (i % 7) switch { 0 => float.NaN, 1 => float.PositiveInfinity, 2 => 1e30f, 3 => 0f, _ => (float)rnd.NextDouble() * 4f - 2f };
                    var q = (i % 5) switch { 0 => new Quat(0f, 0f, 0f, 0f), 1 => new Quat(float.NaN, 0f, 0f, 1f), 2 => new Quat(3f, 1f, 0f, 0f), _ => Quat.Identity };
                    double t = (i % 11) switch { 0 => double.NaN, 1 => i * 0.01 - 5.0, 2 => double.PositiveInfinity, _ => i / 72.0 };
                    var s = new TrackerSample(new Vec3(bad, 1.6f, bad), q, i % 3 != 0);
                    var frame = new TrackerFrame(t, s, new TrackerSample(new Vec3(-0.4f, bad, 0.3f), q, i % 4 != 0), s);
                    RigPose p = d.Step(frame);
                    Assert.That(DriverRun.Finite(p), Is.True, "frame " + i);
                }
            }
        }

        [Test]
        public void LostTrackingAndATeleportOnTheRecordingStayFiniteAndTheBodyFollows()
        {
            var frames = DriverRun.Replay();
            var hostile = new List<TrackerFrame>(frames);
            for (int i = 120; i < 180; i++) { var f = hostile[i]; f.Left.Tracked = false; f.Right.Position = new Vec3(float.NaN, 0f, 0f); hostile[i] = f; } // a second lost
            for (int i = 200; i < 210; i++) { var f = hostile[i]; f.Head.Tracked = false; hostile[i] = f; }
            var jump = new Vec3(5f, 0f, -3f);
            for (int i = 300; i < hostile.Count; i++)
            {
                var f = hostile[i];
                f.Head.Position += jump; f.Left.Position += jump; f.Right.Position += jump;
                hostile[i] = f;
            }
            using (var d = DriverRun.Driver())
            {
                for (int i = 0; i < hostile.Count; i++)
                {
                    RigPose p = d.Step(hostile[i]);
                    Assert.That(DriverRun.Finite(p), Is.True, "frame " + i);
                    if (i > 200 && i < 210) Assert.That(p.HeadTracked, Is.False);
                    if (i >= 360)
                    {
                        // a second after the teleport the body stands under the HMD again
                        Vec3 h = hostile[i].Head.Position, hips = p.HipsPosition;
                        Assert.That(Math.Sqrt((h.X - hips.X) * (h.X - hips.X) + (h.Z - hips.Z) * (h.Z - hips.Z)), Is.LessThan(0.5), "frame " + i);
                    }
                }
            }
        }

        [Test]
        public void TheThreeWaysToCalibrateTheHeight()
        {
            // automatic: a 1.80 m eye height held level for a second
            using (var d = Fake())
            {
                for (int i = 0; i < 90; i++) d.Step(Standing(i / 60.0, 1.80f, Vec3.Zero));
                Assert.That(d.Height().IsCalibrated, Is.True);
                Assert.That(d.Height().UserEyeHeight, Is.EqualTo(1.80f).Within(0.02f));
                Assert.That(d.Height().InputScale, Is.EqualTo(1.555f / d.Height().UserEyeHeight).Within(1e-5f));
            }
            // API: from the HMD now; explicit: a number; implausible values are refused
            var s = DriverRun.RecordingSettings();
            s.AutoCalibrateHeight = false;
            using (var d = Fake(s))
            {
                for (int i = 0; i < 90; i++) d.Step(Standing(i / 60.0, 1.70f, Vec3.Zero));
                Assert.That(d.Height().IsCalibrated, Is.False, "automatic calibration is off");
                Assert.That(d.Height().UserEyeHeight, Is.EqualTo(1.555f));
                Assert.That(d.CalibrateHeight(), Is.True);
                Assert.That(d.Height().UserEyeHeight, Is.EqualTo(1.70f).Within(1e-5f));
                Assert.That(d.CalibrateHeight(1.9f), Is.True);
                Assert.That(d.Height().UserEyeHeight, Is.EqualTo(1.9f));
                Assert.That(d.CalibrateHeight(3.5f), Is.False);
                Assert.That(d.CalibrateHeight(float.NaN), Is.False);
                Assert.That(d.Height().UserEyeHeight, Is.EqualTo(1.9f));
                // the rig follows the calibration: scaled so that it stands as tall as the user (its
                // rest pose 1 / StandingEyeShare taller), its eye at the HMD
                RigPose p = d.Step(Standing(2.0, 1.9f, Vec3.Zero));
                Assert.That(p.Scale, Is.EqualTo(1.9f / (d.Rig(0).EyeHeight * 0.967f)).Within(1e-4f));
                Assert.That(p.HeightMap, Is.EqualTo(1f).Within(1e-5f), "scaled to the user, tracking heights are the rig's");
            }
        }

        [Test]
        public void AFloorAboveZeroIsWhereTheFeetStand()
        {
            var s = DriverRun.RecordingSettings();
            s.Rig.FloorHeight = 0.10f; // tracking space's floor 10 cm up
            using (var d = DriverRun.Driver(s))
            {
                var frames = DriverRun.Scaled(DriverRun.Replay(), 1f);
                for (int i = 0; i < frames.Count; i++)
                {
                    var f = frames[i];
                    f.Head.Position.Y += 0.10f; f.Left.Position.Y += 0.10f; f.Right.Position.Y += 0.10f;
                    frames[i] = f;
                }
                var st = DriverRun.Measure(d, frames, 60);
                TestContext.WriteLine("floor at 0.10 m: " + st);
                Assert.That(Math.Abs(st.LowestSoleMeanStanding), Is.LessThan(0.03), "sole heights are above the given floor");
                Assert.That(st.EyeHeight, Is.EqualTo(DriverRun.TrueEyeHeight(DriverRun.Replay())).Within(0.03), "eye height above the given floor");
            }
        }

        [Test]
        public void BadSettingsAreRefusedWithTheFieldNamed()
        {
            var s = new AvatarDriverSettings();
            s.Pipeline.TeleportDistance = -1f;
            var e = Assert.Throws<ArgumentException>(() => Fake(s));
            StringAssert.Contains("TeleportDistance", e.Message);
            s = new AvatarDriverSettings();
            s.Rig.HeadPositionMaxShift = float.NaN;
            e = Assert.Throws<ArgumentException>(() => Fake(s));
            StringAssert.Contains("HeadPositionMaxShift", e.Message);
            Assert.That(new AvatarDriverSettings().Validate(), Is.Null, "the defaults are valid");
        }

        [Test]
        public void TheTrainingEyeHeightAndSkeletonComeFromTheModel()
        {
            var model = new FakePoseModel(PoseModelKind.Streaming) { Constants = FakePoseModel.Reference(1.70f) };
            using (var d = new AvatarDriver(model, RigDescription.Canonical(), DriverRun.RecordingSettings(), 1, ownsModel: true))
            {
                Assert.That(d.Height().TrainingEyeHeight, Is.EqualTo(1.70f));
                d.CalibrateHeight(1.87f);
                Assert.That(d.Height().InputScale, Is.EqualTo(1.70f / 1.87f).Within(1e-6f));
                Assert.That(d.Pipeline.Skeleton.Offset(7), Is.EqualTo(model.Constants.RestOffsets[7]));
            }
        }

        [Test]
        public void ATeleportDistanceOfZeroTurnsDetectionOffInsteadOfRestartingEveryFrame()
        {
            var s = DriverRun.RecordingSettings();
            s.Pipeline.TeleportDistance = 0f;
            using (var d = Fake(s))
            {
                for (int i = 0; i < 120; i++) d.Step(Standing(i / 60.0, 1.6f, new Vec3(0.01f * i, 0f, 0f)));
                Assert.That(d.Pipeline.Stats.Discontinuities, Is.LessThanOrEqualTo(1), "restarts (the calibration may restart once)");
            }
        }

        [Test]
        public void ManyAvatarsShareOneModelCallAndKeepTheirOwnCalibration()
        {
            var model = new FakePoseModel(PoseModelKind.Streaming);
            using (var d = new AvatarDriver(model, RigDescription.Canonical(), DriverRun.RecordingSettings(), 4, ownsModel: true))
            {
                for (int i = 0; i < 90; i++)
                {
                    for (int a = 0; a < 4; a++) d.Submit(a, Standing(i / 60.0, 1.5f + 0.15f * a, new Vec3(2f * a, 0f, 0f)));
                    d.Update();
                }
                Assert.That(d.Pipeline.Stats.ModelCalls, Is.EqualTo(90), "one batched call per tick for all four");
                for (int a = 0; a < 4; a++)
                {
                    Assert.That(d.Height(a).UserEyeHeight, Is.EqualTo(1.5f + 0.15f * a).Within(0.02f), "avatar " + a);
                    Assert.That(d.Output(a).HipsPosition.X, Is.EqualTo(2f * a).Within(0.3f), "avatar " + a + " stands in its own place");
                    Assert.That(DriverRun.Finite(d.Output(a)), Is.True);
                }
                d.ResetAvatar(2);
                Assert.That(d.Height(2).IsCalibrated, Is.False);
            }
        }

        [Test]
        public void TheDriverAllocatesNothingPerFrame()
        {
            var frames = DriverRun.Replay();
            using (var d = DriverRun.Driver(new AvatarDriverSettings { ApplyDeviceOffsets = true }))
            using (var crowd = DriverRun.Driver(avatars: 32))
            {
                int k = 0;
                Action frame = () =>
                {
                    TrackerFrame f = frames[k % frames.Count];
                    f.Time = k / 60.0; // keeps advancing while the recording loops
                    d.Step(f);
                    for (int a = 0; a < 32; a++) crowd.Submit(a, f);
                    crowd.Update();
                    k++;
                };
                for (int i = 0; i < 120; i++) frame(); // warm-up
                long best = long.MaxValue;
                for (int attempt = 0; attempt < 3 && best != 0; attempt++)
                {
                    var before = Allocations.Start();
                    for (int i = 0; i < 600; i++) frame();
                    best = Math.Min(best, before.Stop());
                }
                Assert.That(best, Is.EqualTo(0), "bytes over 600 frames (1 + 32 avatars)");
            }
        }
    }
}
