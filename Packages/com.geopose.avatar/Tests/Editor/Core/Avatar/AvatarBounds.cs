using System;
using System.Globalization;
using System.IO;

namespace GeoPose.Core.Tests.Avatar
{
    /// <summary>The avatar's bounds from Tests/Data~/avatar-bounds.json, the copy every test and report reads.</summary>
    static class AvatarBounds
    {
        public const string File = "avatar-bounds.json";

        /// <summary>The "max" (or "min") of a bound; a missing file or bound fails the test.</summary>
        public static double Max(string name) => Value(name, "max");

        /// <summary>The "min" of a bound.</summary>
        public static double Min(string name) => Value(name, "min");

        static double Value(string name, string kind)
        {
            string path = TestData.Find(File);
            if (path == null) TestData.Missing("Tests/Data~/" + File + " not found");
            var root = MiniJson.Obj(MiniJson.Parse(System.IO.File.ReadAllText(path)), File);
            var bounds = MiniJson.Obj(MiniJson.Get(root, "bounds"), "bounds");
            var bound = MiniJson.Obj(MiniJson.Get(bounds, name), "bounds." + name);
            object v = MiniJson.Get(bound, kind);
            if (MiniJson.Get(bound, "reason") is not string) throw new InvalidDataException(path + ": bounds." + name + " has no reason");
            return Convert.ToDouble(v, CultureInfo.InvariantCulture);
        }
    }
}
