using GeoPose.Avatar.Editor;
using NUnit.Framework;

namespace GeoPose.Tests.Editor
{
    // Editor/PackageCheck's decision, outside Unity (the [InitializeOnLoad] reporter around it
    // needs the Editor: see unity-integration.md, "To verify in the Editor").
    public class PackageCheckTests
    {
        // The fix names packages by id: com.unity.ai.inference 2.4's package.json displayName is
        // "Sentis", so "Sentis > Remove" could point at the package to keep.
        [TestCase(InferencePackages.BothInstalled)]
        [TestCase(InferencePackages.NoneSupported)]
        public void TheFixNamesPackagesByTheirId(string message)
        {
            int fix = message.IndexOf("Fix:", System.StringComparison.Ordinal);
            Assert.That(fix, Is.GreaterThan(0), message);
            string text = message.Substring(fix);
            StringAssert.Contains("com.unity.ai.inference", text);
            StringAssert.Contains("com.unity.sentis", text);
            foreach (string displayed in new[] { "> Sentis", "> Inference Engine" })
                StringAssert.DoesNotContain(displayed, text, "a menu path through a display name");
        }

        [Test]
        public void BothPackagesInstalledIsReportedWithTheFix()
        {
            // whatever versions: both register the .onnx importer
            foreach (bool ieOk in new[] { true, false })
            foreach (bool seOk in new[] { true, false })
            {
                string p = InferencePackages.Problem(true, true, ieOk, seOk);
                Assert.That(p, Is.EqualTo(InferencePackages.BothInstalled));
            }
            StringAssert.Contains("Remove", InferencePackages.BothInstalled);
            StringAssert.Contains("com.unity.sentis", InferencePackages.BothInstalled);
        }

        [Test]
        public void OneSupportedPackageIsFine()
        {
            Assert.That(InferencePackages.Problem(true, false, true, false), Is.Null);
            Assert.That(InferencePackages.Problem(false, true, false, true), Is.Null);
        }

        [Test]
        public void NoSupportedPackageIsReported()
        {
            Assert.That(InferencePackages.Problem(false, false, false, false), Is.EqualTo(InferencePackages.NoneSupported));
            Assert.That(InferencePackages.Problem(false, true, false, false), Is.EqualTo(InferencePackages.NoneSupported)); // Sentis 1.x
            Assert.That(InferencePackages.Problem(true, false, false, false), Is.EqualTo(InferencePackages.NoneSupported)); // too old
        }
    }
}
