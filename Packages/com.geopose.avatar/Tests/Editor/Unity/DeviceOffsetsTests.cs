using GeoPose.Avatar;
using GeoPose.Core;
using NUnit.Framework;

namespace GeoPose.Tests.Unity
{
    // EditMode: the Inspector's DeviceOffsets start at Core's DeviceOffsetRotations. The option
    // classes with ranges are checked outside Unity (dotnet OptionRangesTests); this one needs
    // Unity's Vector3, which the compile-only facade cannot construct.
    public class DeviceOffsetsTests
    {
        [Test]
        public void InspectorDefaultsAreCoreDefaults()
        {
            var core = new DeviceOffsetRotations();
            var fromInspector = new DeviceOffsetRotations { Head = new Quat(0f, 0f, 0f, 0f), Left = new Quat(0f, 0f, 0f, 0f), Right = new Quat(0f, 0f, 0f, 0f) };
            new DeviceOffsets().CopyTo(fromInspector);
            AssertSameRotation(fromInspector.Head, core.Head, "head");
            AssertSameRotation(fromInspector.Left, core.Left, "left");
            AssertSameRotation(fromInspector.Right, core.Right, "right");
        }

        static void AssertSameRotation(Quat a, Quat b, string what)
        {
            float dot = a.X * b.X + a.Y * b.Y + a.Z * b.Z + a.W * b.W;
            Assert.That(System.Math.Abs(dot), Is.GreaterThan(1f - 1e-6f), what + ": " + a + " in the Inspector, " + b + " in Core");
        }
    }
}
