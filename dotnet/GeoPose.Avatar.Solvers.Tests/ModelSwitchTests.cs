using System;
using GeoPose.Avatar;
using GeoPose.Core;
using GeoPose.Core.Tests;
using NUnit.Framework;

namespace GeoPose.Tests.Editor
{
    // Runtime/ModelSwitch: what GeoPoseAvatar does with an Inspector change of mode, backend or
    // device in Play mode. Applied: the new model runs and the old one is disposed, the user's height
    // kept. Refused (no model, a throwing loader, a model the driver rejects): the running driver and
    // model go on, and the reason comes back.
    public class ModelSwitchTests
    {
        sealed class Model : IPoseModel
        {
            readonly FakePoseModel _inner;
            public bool Disposed;
            public Model(PoseModelKind kind, bool constants = true)
            {
                _inner = new FakePoseModel(kind) { NaNEvery = 0, ThrowEvery = 0 }; // no failure injection: the refusals come from the loader
                if (!constants) _inner.Constants = null;
            }
            public long Calls => _inner.Calls;
            public PoseModelKind Kind => _inner.Kind;
            public ModelConstants Constants => _inner.Constants;
            public void RunWindowed(int batch, ReadOnlySpan<float> x, Span<float> y) => _inner.RunWindowed(batch, x, y);
            public void RunStreaming(int batch, ReadOnlySpan<float> x, ReadOnlySpan<float> h, ReadOnlySpan<float> c, Span<float> y, Span<float> hOut, Span<float> cOut) =>
                _inner.RunStreaming(batch, x, h, c, y, hOut, cOut);
            public void Dispose() => Disposed = true;
        }

        static AvatarDriver Running(Model model)
        {
            var driver = new AvatarDriver(model, RigDescription.Canonical(), new AvatarDriverSettings(), 1, ownsModel: true);
            Run(driver, 0);
            return driver;
        }

        static void Run(AvatarDriver driver, double t0)
        {
            foreach (TrackerFrame f in SyntheticTrackers.Stream(30, 72.0, t0: t0)) driver.Step(f);
        }

        [Test]
        public void AChangeThatLoadsReplacesTheModelAndKeepsTheHeight()
        {
            var old = new Model(PoseModelKind.Streaming);
            AvatarDriver driver = Running(old);
            Assert.That(driver.CalibrateHeight(1.80f, 0), Is.True);
            AvatarDriver before = driver;
            var next = new Model(PoseModelKind.Windowed);

            string problem = ModelSwitch.Rebuild(ref driver, (out string p) => { p = null; return next; }, new AvatarDriverSettings());

            Assert.That(problem, Is.Null);
            Assert.That(driver, Is.Not.SameAs(before));
            Assert.That(old.Disposed, Is.True, "the driver owned the old model");
            Assert.That(driver.Height(0).IsCalibrated && driver.Height(0).UserEyeHeight == 1.80f, Is.True, "the user's height carried over");
            long oldCalls = old.Calls;
            Run(driver, 1.0);
            Assert.That(next.Calls, Is.GreaterThan(0), "the new model runs");
            Assert.That(old.Calls, Is.EqualTo(oldCalls), "the old one no more");
            driver.Dispose();
        }

        [Test]
        public void AChangeThatCannotLoadKeepsTheRunningModel()
        {
            var rejected = new Model(PoseModelKind.Windowed, constants: false);
            var cases = new (string what, ModelSwitch.CreateModel create, string expect)[]
            {
                ("no model", (out string p) => { p = "the resource set has no Windowed model"; return null; }, "no Windowed model"),
                ("a throwing loader", (out string p) => throw new InvalidOperationException("worker failed"), "worker failed"),
                ("a model the driver rejects", (out string p) => { p = null; return rejected; }, "no constants"),
            };
            foreach (var c in cases)
            {
                var old = new Model(PoseModelKind.Streaming);
                AvatarDriver driver = Running(old);
                AvatarDriver before = driver;
                long calls = old.Calls;

                string problem = ModelSwitch.Rebuild(ref driver, c.create, new AvatarDriverSettings());

                Assert.That(problem, Does.Contain(c.expect), c.what);
                Assert.That(driver, Is.SameAs(before), c.what + ": the running driver is kept");
                Assert.That(old.Disposed, Is.False, c.what + ": its model too");
                Run(driver, 1.0);
                Assert.That(old.Calls, Is.GreaterThan(calls), c.what + ": and it goes on running");
                driver.Dispose();
            }
            Assert.That(rejected.Disposed, Is.True, "a model the driver rejected is disposed");
        }
    }
}
