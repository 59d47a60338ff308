using System.Globalization;
using System.IO;
using NUnit.Framework;

namespace GeoPose.Tests.Unity
{
    /// <summary>
    /// The avatar's bounds from Tests/Data~/avatar-bounds.json, the copy every test and report reads
    /// (read without a JSON library: the number after the bound's "max" or "min").
    /// </summary>
    public static class AvatarBounds
    {
        /// <summary>The file, relative to the project folder.</summary>
        public const string Path = "Packages/com.geopose.avatar/Tests/Data~/avatar-bounds.json";

        /// <summary>A bound's "max" (or, with kind "min", its "min"); a missing file or bound fails the test.</summary>
        public static double Get(string name, string kind = "max")
        {
            string full = System.IO.Path.GetFullPath(Path);
            if (!File.Exists(full)) Assert.Fail("no " + Path);
            string json = File.ReadAllText(full);
            int at = json.IndexOf("\"" + name + "\"", System.StringComparison.Ordinal);
            int end = at < 0 ? -1 : json.IndexOf('}', at);
            int k = at < 0 ? -1 : json.IndexOf("\"" + kind + "\"", at, end - at, System.StringComparison.Ordinal);
            if (k < 0) Assert.Fail(Path + ": no bounds." + name + "." + kind);
            int i = json.IndexOf(':', k) + 1;
            while (json[i] == ' ') i++;
            int j = i;
            while ("+-.eE0123456789".IndexOf(json[j]) >= 0) j++;
            return double.Parse(json.Substring(i, j - i), CultureInfo.InvariantCulture);
        }
    }
}
