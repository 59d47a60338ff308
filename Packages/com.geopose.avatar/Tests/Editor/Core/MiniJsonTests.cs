using System;
using System.Collections.Generic;
using NUnit.Framework;

namespace GeoPose.Core.Tests
{
    public class MiniJsonTests
    {
        [Test]
        public void Parses_NestedValues_Escapes_Numbers()
        {
            var o = MiniJson.Obj(MiniJson.Parse(" {\"a\": [1, -2.5e-3, 3E2], \"s\": \"x\\\"y\\u0041\\n\", \"t\": true, \"n\": null, \"o\": {}} "), "root");
            double[] a = MiniJson.Numbers(o["a"], "a");
            Assert.That(a, Is.EqualTo(new[] { 1.0, -2.5e-3, 300.0 }));
            Assert.That(o["s"], Is.EqualTo("x\"yA\n"));
            Assert.That(o["t"], Is.EqualTo(true));
            Assert.That(o["n"], Is.Null);
            Assert.That(((Dictionary<string, object>)o["o"]).Count, Is.EqualTo(0));
        }

        [Test]
        public void BadJson_NamesTheOffset()
        {
            var ex = Assert.Throws<FormatException>(() => MiniJson.Parse("{\"a\": [1, 2,, 3]}"));
            Assert.That(ex.Message, Does.Contain("offset 12"));
            Assert.Throws<FormatException>(() => MiniJson.Parse("[1] x"));
            Assert.Throws<FormatException>(() => MiniJson.Get(new Dictionary<string, object>(), "missing"));
        }
    }
}
