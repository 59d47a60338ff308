using System;
using System.IO;
using NUnit.Framework;

namespace GeoPose.Core.Tests
{
    /// <summary>
    /// Finds the package's Tests/Data~ folder from wherever the tests run: the repo (dotnet test,
    /// the package embedded under Packages/), or a Unity project that installed the package
    /// (Library/PackageCache/com.geopose.avatar@hash/). Walks up from the test assembly's folder and
    /// from the working directory.
    /// </summary>
    static class TestData
    {
        public const string PackageName = "com.geopose.avatar";

        /// <summary>Full path of a file in Tests/Data~, or null when no candidate folder holds it.</summary>
        public static string Find(string fileName)
        {
            string[] starts = { TestContext.CurrentContext.TestDirectory, Directory.GetCurrentDirectory() };
            foreach (string start in starts)
            {
                if (string.IsNullOrEmpty(start)) continue;
                for (var dir = new DirectoryInfo(start); dir != null; dir = dir.Parent)
                {
                    string hit = Probe(Path.Combine(dir.FullName, "Packages", PackageName), fileName);
                    if (hit != null) return hit;
                    if (dir.Name == PackageName || dir.Name.StartsWith(PackageName + "@", StringComparison.Ordinal))
                    {
                        hit = Probe(dir.FullName, fileName);
                        if (hit != null) return hit;
                    }
                    string cache = Path.Combine(dir.FullName, "Library", "PackageCache");
                    if (Directory.Exists(cache))
                        foreach (string pkg in Directory.GetDirectories(cache, PackageName + "@*"))
                        {
                            hit = Probe(pkg, fileName);
                            if (hit != null) return hit;
                        }
                }
            }
            return null;
        }

        /// <summary>Full path of a file elsewhere in the package (e.g. "Runtime/Models/geopose-weights.bytes"), or null.</summary>
        public static string FindInPackage(string packageRelativePath) => Find(Path.Combine("..", "..", packageRelativePath));

        /// <summary>
        /// A test whose data file is missing: ignored on a developer's machine, failed in CI
        /// (environment variable CI=true, as CI services set it), where nothing may pass silently.
        /// </summary>
        public static void Missing(string why)
        {
            string ci = Environment.GetEnvironmentVariable("CI");
            if (ci != null && (ci.Trim().Equals("true", StringComparison.OrdinalIgnoreCase) || ci.Trim() == "1"))
                Assert.Fail(why + " (CI=true: this file is required)");
            Assert.Ignore(why);
        }

        static string Probe(string packageDir, string fileName)
        {
            string p = Path.GetFullPath(Path.Combine(packageDir, "Tests", "Data~", fileName));
            return File.Exists(p) ? p : null;
        }
    }
}
