using System;
using NUnit.Framework;

namespace GeoPose.Core.Tests
{
    public class SkeletonTests
    {
        [Test]
        public void Canonical_HasTheConventionsOrder()
        {
            Skeleton s = Skeleton.Canonical();
            Assert.That(s.PointCount, Is.EqualTo(22));
            Assert.That(s.RotationJointCount, Is.EqualTo(18));
            Assert.That(s.Name(0), Is.EqualTo("pelvis"));
            Assert.That(s.Name(17), Is.EqualTo("right_ankle"));
            Assert.That(s.Parent(s.IndexOf("left_toe")), Is.EqualTo(s.IndexOf("left_ankle")));
            Assert.That(s.Parent(s.IndexOf("right_wrist")), Is.EqualTo(s.IndexOf("right_elbow")));
            Assert.That(s.Parent(s.IndexOf("right_collar")), Is.EqualTo(s.IndexOf("spine3")));
            Assert.That(s.Parent(s.IndexOf("left_ankle")), Is.EqualTo(s.IndexOf("left_knee")));
        }

        [Test]
        public void Constructor_RejectsBadTopologyByIndex()
        {
            var names = new[] { "a", "b", "c" };
            var offs = new Vec3[3];
            Assert.Throws<ArgumentException>(() => new Skeleton(names, new[] { -1, 2, 0 }, offs, 3));
            Assert.Throws<ArgumentException>(() => new Skeleton(names, new[] { 0, -1, 0 }, offs, 3));
            Assert.Throws<ArgumentException>(() => new Skeleton(names, new[] { -1, 0 }, offs, 3));
            Assert.Throws<ArgumentException>(() => new Skeleton(names, new[] { -1, 0, 1 }, offs, 1)); // parent 1 is an end point
            var bad = new Vec3[] { Vec3.Zero, new Vec3(float.NaN, 0, 0), Vec3.Zero };
            var ex = Assert.Throws<ArgumentException>(() => new Skeleton(names, new[] { -1, 0, 1 }, bad, 3));
            Assert.That(ex.Message, Does.Contain("point 1"));
        }

        [Test]
        public void Constructor_CopiesItsArrays()
        {
            var offs = (Vec3[])CanonicalSkeleton.DefaultOffsets.Clone();
            Skeleton s = Skeleton.CanonicalWithOffsets(offs);
            offs[1] = new Vec3(9, 9, 9);
            Assert.That(s.Offset(1).Y, Is.EqualTo(0.123f)); // spine1 of the default skeleton, not the 9 written after
        }
    }
}
