using NUnit.Framework;

namespace GeoPose.Core.Tests
{
    // The shared made-up motion keeps the tracker convention: identity is the T-pose hand along the
    // arm (left towards -X, right towards +X), so hanging hands point down, by hand: Rz(+70) maps
    // -X to (-cos 70, -sin 70, 0) and Rz(-70) maps +X to (cos 70, -sin 70, 0).
    public class SyntheticTrackersTests
    {
        [Test]
        public void HandsHangDownAndOutOnBothSides()
        {
            Vec3 l = SyntheticTrackers.LeftHandDown * new Vec3(-1f, 0f, 0f);
            Vec3 r = SyntheticTrackers.RightHandDown * new Vec3(1f, 0f, 0f);
            Assert.That(l.Y, Is.EqualTo(-0.9397f).Within(1e-4f));
            Assert.That(l.X, Is.EqualTo(-0.3420f).Within(1e-4f));
            Assert.That(r.Y, Is.EqualTo(-0.9397f).Within(1e-4f));
            Assert.That(r.X, Is.EqualTo(0.3420f).Within(1e-4f));
            // and so do the streamed controllers, whatever the swing and the body's turn
            foreach (TrackerFrame f in SyntheticTrackers.Stream(600, 60))
            {
                Assert.That((f.Left.Rotation * new Vec3(-1f, 0f, 0f)).Y, Is.LessThan(-0.6f), "left at t = " + f.Time);
                Assert.That((f.Right.Rotation * new Vec3(1f, 0f, 0f)).Y, Is.LessThan(-0.6f), "right at t = " + f.Time);
                Assert.That(f.Left.Position.Y, Is.LessThan(f.Head.Position.Y - 0.5f));
            }
        }

        [Test]
        public void StreamIsSeededAndOnItsClock()
        {
            var a = SyntheticTrackers.Stream(100, 90, jitter: 0.002, seed: 4);
            var b = SyntheticTrackers.Stream(100, 90, jitter: 0.002, seed: 4);
            for (int i = 0; i < a.Length; i++)
            {
                Assert.That(a[i].Time, Is.EqualTo(b[i].Time));
                Assert.That(a[i].Time, Is.EqualTo(i / 90.0).Within(0.002 + 1e-12));
            }
        }
    }
}
