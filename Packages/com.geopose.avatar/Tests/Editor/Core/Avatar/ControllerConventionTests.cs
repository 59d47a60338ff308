using System;
using System.Collections.Generic;
using System.IO;
using NUnit.Framework;

namespace GeoPose.Core.Tests.Avatar
{
    /// <summary>
    /// The controller conventions against their specifications. The device pose a hand would report
    /// is built from the specification's words alone: the hand's anatomy comes from the training
    /// trackers of a mocap recording (conventions.md: in the T-pose the hand lies palm down, its
    /// fingers along the arm), the axes from OpenXR's "Standard pose identifiers" (built with cross
    /// products in OpenXR's right-handed space) and Unity's OpenXR plugin conversion (quaternion
    /// x and y negated). Never from the offset table: the table must then turn each device pose
    /// back into the training tracker.
    /// </summary>
    public class ControllerConventionTests
    {
        // OpenXR's space is Unity's with z negated (Unity's plugin: XrVector3f (x, y, -z)).
        static Vec3 ToOpenXr(Vec3 v) => new Vec3(v.X, v.Y, -v.Z);

        // Unity's OpenXR plugin: XrQuaternionf.AsQuaternion() = (-x, -y, z, w).
        static Quat FromOpenXr(Mat3 columnsInOpenXr)
        {
            Quat q = Quat.FromMat3(columnsInOpenXr);
            return new Quat(-q.X, -q.Y, q.Z, q.W);
        }

        // The hand of a training tracker, in words (Unity space): where the fingers point, where the
        // palm faces, where the thumb is (for a flat hand: across the knuckles, little finger to
        // index; the left hand is the right one's mirror image, so the cross product turns round).
        static void Hand(Quat tracker, bool left, out Vec3 fingers, out Vec3 palm, out Vec3 thumb)
        {
            fingers = tracker * new Vec3(left ? -1f : 1f, 0f, 0f);
            palm = tracker * new Vec3(0f, -1f, 0f);
            thumb = left ? Vec3.Cross(fingers, palm) : Vec3.Cross(palm, fingers);
        }

        /// <summary>
        /// /input/grip/pose: +X normal to the palm, away from the palm in the left hand and into it in
        /// the right; -Z through the tube of the closed non-thumb fingers, little finger to thumb;
        /// +Y = Z x X by the right-hand rule.
        /// </summary>
        static Quat GripPose(Quat tracker, bool left)
        {
            Hand(tracker, left, out Vec3 fingers, out Vec3 palm, out Vec3 thumb);
            Vec3 x = ToOpenXr(left ? palm : -palm);
            Vec3 z = -ToOpenXr(thumb);
            Vec3 y = Vec3.Cross(z, x);
            return FromOpenXr(Mat3.FromColumns(x, y, z));
        }

        /// <summary>/input/aim/pose for a hand pointing: -Z forward (where the fingers point), +Y up (the thumb's side), +X right.</summary>
        static Quat AimPose(Quat tracker, bool left)
        {
            Hand(tracker, left, out Vec3 fingers, out Vec3 palm, out Vec3 thumb);
            Vec3 z = -ToOpenXr(fingers);
            Vec3 y = ToOpenXr(thumb);
            Vec3 x = Vec3.Cross(y, z);
            return FromOpenXr(Mat3.FromColumns(x, y, z));
        }

        static List<TrackerFrame> MocapTrackers() => DriverRun.Replay();

        [TestCase(ControllerConvention.OpenXrGrip)]
        [TestCase(ControllerConvention.OpenXrAim)]
        public void DevicePoseBuiltFromTheSpecification_OffsetsGiveTheTrainingTracker(ControllerConvention c)
        {
            var offsets = new DeviceOffsetRotations();
            offsets.UseConvention(c);
            float worst = 0f;
            int n = 0;
            foreach (TrackerFrame f in MocapTrackers())
            {
                for (int hand = 0; hand < 2; hand++)
                {
                    bool left = hand == 0;
                    Quat tracker = (left ? f.Left : f.Right).Rotation.Normalized;
                    Quat device = c == ControllerConvention.OpenXrGrip ? GripPose(tracker, left) : AimPose(tracker, left);
                    var frame = new TrackerFrame(f.Time, f.Head, new TrackerSample(Vec3.Zero, device), new TrackerSample(Vec3.Zero, device));
                    offsets.Apply(ref frame);
                    worst = Math.Max(worst, Quat.AngleDeg(left ? frame.Left.Rotation : frame.Right.Rotation, tracker));
                    n++;
                }
            }
            Assert.That(n, Is.GreaterThan(900));
            Assert.That(worst, Is.LessThan(1f), ControllerConventions.Name(c) + ": worst frame off by " + worst + " deg");
        }

        [Test]
        public void TheFormerYawDefault_MatchesNeitherPose()
        {
            // yaw +90 / -90 (a device's forward along the fingers, its up the back of the hand) was
            // the default before the conventions were derived: it is more than 45 deg off both poses
            Quat left = DeviceOffsetRotations.Euler(0f, 90f, 0f), right = DeviceOffsetRotations.Euler(0f, -90f, 0f);
            float best = float.MaxValue;
            foreach (TrackerFrame f in MocapTrackers())
                for (int hand = 0; hand < 2; hand++)
                {
                    bool l = hand == 0;
                    Quat tracker = (l ? f.Left : f.Right).Rotation.Normalized;
                    foreach (Quat device in new[] { GripPose(tracker, l), AimPose(tracker, l) })
                        best = Math.Min(best, Quat.AngleDeg(device * (l ? left : right), tracker));
                }
            Assert.That(best, Is.GreaterThan(45f));
        }

        [Test]
        public void TrackerConvention_IsNoOffset_AutoStartsAtTheGrip()
        {
            Assert.That(Quat.AngleDeg(ControllerConventions.LeftOffset(ControllerConvention.Tracker), Quat.Identity), Is.LessThan(1e-3f));
            Assert.That(Quat.AngleDeg(ControllerConventions.RightOffset(ControllerConvention.Tracker), Quat.Identity), Is.LessThan(1e-3f));
            Assert.That(Quat.AngleDeg(ControllerConventions.LeftOffset(ControllerConvention.Auto), ControllerConventions.LeftOffset(ControllerConvention.OpenXrGrip)), Is.LessThan(1e-3f));
            var d = new DeviceOffsetRotations();
            Assert.That(Quat.AngleDeg(d.Left, ControllerConventions.LeftOffset(ControllerConvention.OpenXrGrip)), Is.LessThan(1e-3f), "the default is the grip pose's");
        }

        [Test]
        public void Names_RoundTrip_AndUnknownNamesAreRefused()
        {
            foreach (ControllerConvention c in Enum.GetValues(typeof(ControllerConvention)))
            {
                Assert.That(ControllerConventions.TryParse(" " + ControllerConventions.Name(c).ToUpperInvariant() + " ", out var back), Is.True);
                Assert.That(back, Is.EqualTo(c));
            }
            Assert.That(ControllerConventions.TryParse("openxr", out _), Is.False);
            Assert.That(ControllerConventions.TryParse(null, out _), Is.False);
        }

        [Test]
        public void ToEuler_InvertsEuler()
        {
            var rng = new Random(5);
            for (int i = 0; i < 200; i++)
            {
                float x = (float)(rng.NextDouble() * 180 - 90), y = (float)(rng.NextDouble() * 360 - 180), z = (float)(rng.NextDouble() * 360 - 180);
                Quat q = DeviceOffsetRotations.Euler(x, y, z);
                Vec3 e = DeviceOffsetRotations.ToEuler(q);
                Assert.That(Quat.AngleDeg(DeviceOffsetRotations.Euler(e.X, e.Y, e.Z), q), Is.LessThan(0.05f), x + " " + y + " " + z);
            }
            Vec3 g = DeviceOffsetRotations.ToEuler(DeviceOffsetRotations.Euler(90f, 30f, 0f));
            Assert.That(Quat.AngleDeg(DeviceOffsetRotations.Euler(g.X, g.Y, g.Z), DeviceOffsetRotations.Euler(90f, 30f, 0f)), Is.LessThan(0.05f), "gimbal lock");
        }

        [Test]
        public void Recording_DeclaresItsConvention_InAHeaderComment()
        {
            var text = new StringWriter();
            using (var w = new TrackerCsvWriter(text))
            {
                w.WriteComment("made by a test");
                w.WriteControllers(ControllerConvention.OpenXrAim);
                w.WriteFrame(new TrackerFrame(0, new TrackerSample(new Vec3(0, 1.6f, 0), Quat.Identity), new TrackerSample(Vec3.UnitX, Quat.Identity), new TrackerSample(Vec3.UnitX, Quat.Identity)));
                Assert.Throws<InvalidOperationException>(() => w.WriteControllers(ControllerConvention.Tracker));
            }
            StringAssert.Contains("# controllers: openxr-aim\n", text.ToString());
            using (var r = new TrackerCsvReader(new StringReader(text.ToString())))
                Assert.That(r.Controllers, Is.EqualTo(ControllerConvention.OpenXrAim));
            using (var r = new TrackerCsvReader(new StringReader(TrackerCsv.Header(true) + "\n")))
                Assert.That(r.Controllers, Is.Null, "a file that declares none");
        }

        [Test]
        public void Recording_WithAnUnknownConvention_IsRefusedNamingTheLine()
        {
            string text = "# a comment\n# controllers: vive-wand\n" + TrackerCsv.Header(true) + "\n";
            var e = Assert.Throws<TrackerCsvException>(() => new TrackerCsvReader(new StringReader(text), "x.csv"));
            Assert.That(e.Error.Kind, Is.EqualTo(TrackerCsvErrorKind.BadControllers));
            Assert.That(e.Error.Line, Is.EqualTo(2));
            StringAssert.Contains("vive-wand", e.Message);
        }
    }
}
