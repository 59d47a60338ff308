using System;
using NUnit.Framework;

namespace GeoPose.Core.Tests
{
    public class TrackerGuardTests
    {
        static TrackerFrame F(double t) => TestMotion.At(t);

        [Test]
        public void FirstFrameOfZeros_GivesTheStandingDefault()
        {
            var g = new TrackerGuard(new PipelineSettings());
            TrackerFrame clean;
            Assert.That(g.Process(default(TrackerFrame), out clean), Is.EqualTo(GuardVerdict.Accepted));
            Assert.That(g.LostMask, Is.EqualTo(7));
            Assert.That(TestMath.MaxAbsDiff(clean.Head.Position, TrackerGuard.DefaultHeadPosition), Is.EqualTo(0f));
            Assert.That(clean.Left.Position.Y, Is.LessThan(clean.Head.Position.Y));
            Assert.That(clean.Head.Rotation.IsFinite && clean.Left.Rotation.IsFinite, Is.True);
        }

        [Test]
        public void DeviceAtTheExactOriginFlaggedTracked_CountsAsLost()
        {
            var g = new TrackerGuard(new PipelineSettings());
            TrackerFrame zero = default;
            zero.Head = new TrackerSample(Vec3.Zero, Quat.Identity, true);
            zero.Left = new TrackerSample(Vec3.Zero, Quat.Identity, true);
            zero.Right = new TrackerSample(Vec3.Zero, Quat.Identity, true);
            TrackerFrame clean;
            g.Process(zero, out clean);
            Assert.That(g.LostMask, Is.EqualTo(7), "an XR runtime's not-yet-posed devices");
            Assert.That(TestMath.MaxAbsDiff(clean.Head.Position, TrackerGuard.DefaultHeadPosition), Is.EqualTo(0f));
            TrackerFrame f = F(0.02);
            g.Process(f, out clean);
            Assert.That(g.LostMask, Is.EqualTo(0), "the first real pose is taken at once");
        }

        [Test]
        public void LostController_FollowsTheHeadHeading()
        {
            var g = new TrackerGuard(new PipelineSettings());
            TrackerFrame clean;
            TrackerFrame f = F(1.0);
            g.Process(f, out clean);
            Vec3 rel = clean.Left.Position - clean.Head.Position;
            // Next frame: head turned 90 deg and moved, left controller lost.
            TrackerFrame h = f;
            h.Time = 1.011;
            h.Head = new TrackerSample(f.Head.Position + new Vec3(0.1f, 0f, 0f), TestMath.Yaw(90f) * f.Head.Rotation);
            h.Left = new TrackerSample(f.Left.Position, f.Left.Rotation, false);
            g.Process(h, out clean);
            Assert.That(g.LostMask, Is.EqualTo(2));
            Quat dyaw = TestMath.Yaw(90f);
            // The heading of the original head is some yaw; after the turn the held offset turned by 90 deg.
            Vec3 expected = h.Head.Position + dyaw * rel;
            Assert.That(TestMath.MaxAbsDiff(clean.Left.Position, expected), Is.LessThan(2e-3f));
        }

        [Test]
        public void FrozenTracker_IsLostAfter30RepeatedFrames()
        {
            var g = new TrackerGuard(new PipelineSettings());
            TrackerFrame clean;
            TrackerFrame first = F(1.0);
            for (int i = 0; i < 40; i++)
            {
                TrackerFrame f = F(1.0 + i / 90.0);
                f.Right = first.Right;
                g.Process(f, out clean);
                Assert.That((g.LostMask & 4) != 0, Is.EqualTo(i >= 30), "frame " + i);
            }
        }

        [Test]
        public void ControllerOutOfReach_IsLost_HeadTeleport_IsADiscontinuity()
        {
            var g = new TrackerGuard(new PipelineSettings());
            TrackerFrame clean;
            g.Process(F(1.0), out clean);
            TrackerFrame f = F(1.011);
            f.Right = new TrackerSample(f.Head.Position + new Vec3(3f, 0f, 0f), f.Right.Rotation);
            Assert.That(g.Process(f, out clean), Is.EqualTo(GuardVerdict.Accepted));
            Assert.That(g.LostMask, Is.EqualTo(4));
            TrackerFrame t = F(1.022);
            for (int s = 0; s < 3; s++) { TrackerSample x = t[s]; x.Position += new Vec3(5f, 0f, 0f); t[s] = x; }
            Assert.That(g.Process(t, out clean), Is.EqualTo(GuardVerdict.Discontinuity));
            Assert.That(TestMath.MaxAbsDiff(clean.Head.Position, t.Head.Position), Is.EqualTo(0f), "a teleport snaps, no blend");
        }

        [Test]
        public void Clock_DuplicatesDropped_BackwardsRecoversNextFrame_StalledAdvancesNominally_GapRestarts()
        {
            var s = new PipelineSettings();
            var g = new TrackerGuard(s);
            TrackerFrame clean;
            Assert.That(g.Process(F(5.0), out clean), Is.EqualTo(GuardVerdict.Accepted));
            Assert.That(clean.Time, Is.EqualTo(0.0));
            Assert.That(g.Process(F(5.0), out clean), Is.EqualTo(GuardVerdict.Dropped));
            Assert.That(g.Process(F(4.0), out clean), Is.EqualTo(GuardVerdict.Dropped));
            Assert.That(g.Process(F(4.01), out clean), Is.EqualTo(GuardVerdict.Accepted), "one frame after a backward jump");
            Assert.That(clean.Time, Is.EqualTo(0.01).Within(1e-9));
            // Stalled: two dropped, then nominal steps.
            Assert.That(g.Process(F(4.01), out clean), Is.EqualTo(GuardVerdict.Dropped));
            Assert.That(g.Process(F(4.01), out clean), Is.EqualTo(GuardVerdict.Dropped));
            Assert.That(g.Process(F(4.01), out clean), Is.EqualTo(GuardVerdict.Accepted));
            Assert.That(clean.Time, Is.EqualTo(0.01 + s.NominalFrameSeconds).Within(1e-9));
            TrackerFrame nan = F(4.02); nan.Time = double.NaN;
            Assert.That(g.Process(nan, out clean), Is.EqualTo(GuardVerdict.Accepted));
            Assert.That(g.Process(F(1e30), out clean), Is.EqualTo(GuardVerdict.Discontinuity));
            double before = clean.Time;
            Assert.That(g.Process(F(1e30 + 1e15), out clean), Is.EqualTo(GuardVerdict.Discontinuity));
            Assert.That(clean.Time, Is.GreaterThan(before), "the clean clock keeps advancing after garbage stamps");
        }

        [Test]
        public void ReturningTracker_BlendsOver8Frames()
        {
            var g = new TrackerGuard(new PipelineSettings());
            TrackerFrame clean;
            g.Process(F(1.0), out clean);
            TrackerFrame lost = F(1.011); lost.Head = new TrackerSample(lost.Head.Position, new Quat(0, 0, 0, 0));
            g.Process(lost, out clean);
            Vec3 held = clean.Head.Position;
            // It comes back 20 cm away: the output closes the gap linearly, reaching it on the 8th frame.
            for (int i = 1; i <= 8; i++)
            {
                TrackerFrame f = F(1.011 + i * 0.011);
                f.Head = new TrackerSample(held + new Vec3(0.2f, 0f, 0f), f.Head.Rotation);
                g.Process(f, out clean);
                float moved = clean.Head.Position.X - held.X;
                Assert.That(moved, Is.EqualTo(0.2f * i / 8f).Within(1e-4f), "frame " + i);
            }
        }
    }
}
