using GeoPose.Core;
using GeoPose.Replay;
using NUnit.Framework;

namespace GeoPose.Integration.Tests
{
    /// <summary><see cref="FrameMeasures.KneeBend"/> on legs whose angle is known by construction.</summary>
    [TestFixture]
    public class KneeBendTests
    {
        [Test]
        public void AStraightLegIsZeroAndARightAngleIsNinety()
        {
            Vec3 hip = new Vec3(0f, 1f, 0f), knee = new Vec3(0f, 0.55f, 0f);
            Assert.That(FrameMeasures.KneeBend(hip, knee, new Vec3(0f, 0.1f, 0f)), Is.EqualTo(0).Within(1e-3));
            Assert.That(FrameMeasures.KneeBend(hip, knee, new Vec3(0f, 0.55f, -0.45f)), Is.EqualTo(90).Within(1e-3));
            // the shin 30 degrees back from the thigh's line: sin 30 = 0.5
            Assert.That(FrameMeasures.KneeBend(hip, knee, new Vec3(0f, 0.55f - 0.45f * 0.8660254f, -0.45f * 0.5f)), Is.EqualTo(30).Within(1e-3));
            Assert.That(FrameMeasures.KneeBend(hip, hip, knee), Is.EqualTo(0), "a degenerate leg is not NaN");
        }
    }
}
