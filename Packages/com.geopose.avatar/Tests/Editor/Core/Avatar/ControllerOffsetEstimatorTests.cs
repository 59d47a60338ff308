using System;
using System.Collections.Generic;
using System.IO;
using NUnit.Framework;

namespace GeoPose.Core.Tests.Avatar
{
    /// <summary>
    /// The auto convention's estimate (<see cref="ControllerOffsetEstimator"/>) on recordings made from
    /// mocap, whose controllers are the training trackers themselves: turned by a known offset, the
    /// estimate must find it. The shipped prior (Runtime/Models) is what it fits against.
    /// </summary>
    public class ControllerOffsetEstimatorTests
    {
        static ControllerPrior Prior()
        {
            string path = TestData.FindInPackage("Runtime/Models/" + ControllerPrior.FileName);
            if (path == null) TestData.Missing("Runtime/Models/" + ControllerPrior.FileName + " not found");
            return ControllerPrior.Parse(File.ReadAllText(path), path);
        }

        static List<TrackerFrame> Recording(string file)
        {
            string path = TestData.Find(file);
            if (path == null) TestData.Missing("Tests/Data~/" + file + " not found");
            using (var r = new StreamReader(path)) return TrackerCsvReader.ReadAll(r, path);
        }

        // The controllers as a device of convention O would report them: R_device = R_tracker * O^-1.
        static ControllerOffsetEstimator Estimate(List<TrackerFrame> frames, Quat left, Quat right, ControllerPrior prior)
        {
            var e = new ControllerOffsetEstimator(prior, Quat.Identity, Quat.Identity);
            for (int i = 1; i < frames.Count; i++)
            {
                TrackerFrame f = frames[i];
                f.Left.Rotation = f.Left.Rotation * left.Conjugate;
                f.Right.Rotation = f.Right.Rotation * right.Conjugate;
                e.Add(in f, 1f, (float)(frames[i].Time - frames[i - 1].Time));
            }
            return e;
        }

        static Quat RandomOffset(Random rng, float minDeg, float maxDeg)
        {
            var axis = new Vec3((float)(rng.NextDouble() * 2 - 1), (float)(rng.NextDouble() * 2 - 1), (float)(rng.NextDouble() * 2 - 1));
            return Quat.AngleAxis(minDeg + (float)rng.NextDouble() * (maxDeg - minDeg), axis);
        }

        // The bias of each committed mocap recording, degrees (left, right): what the estimate is
        // off by with no offset at all, i.e. how this clip's hands differ from the training
        // trackers' mean where they are. Measured by this test (its message prints them); the bound
        // keeps them from growing, Documentation~/controllers.md reports them against the 10 deg aim.
        [TestCase("train-clip.csv", 40f)]
        [TestCase("replay.csv", 20f)]
        public void AKnownOffset_IsFoundUpToTheClipsOwnBias(string file, float maxBiasDeg)
        {
            ControllerPrior prior = Prior();
            List<TrackerFrame> frames = Recording(file);
            ControllerOffsetEstimator none = Estimate(frames, Quat.Identity, Quat.Identity, prior);
            float biasLeft = Quat.AngleDeg(none.Offset(0), Quat.Identity), biasRight = Quat.AngleDeg(none.Offset(1), Quat.Identity);
            string bias = file + ": bias left " + biasLeft.ToString("F1") + ", right " + biasRight.ToString("F1") + " deg";
            TestContext.WriteLine(bias);
            var rng = new Random(17);
            for (int k = 0; k < 6; k++)
            {
                // any offset O moves the estimate to exactly O * estimate(no offset): the error stays the bias
                Quat left = RandomOffset(rng, 40f, 90f), right = RandomOffset(rng, 40f, 90f);
                ControllerOffsetEstimator e = Estimate(frames, left, right, prior);
                Assert.That(e.IsReady(0) && e.IsReady(1), Is.True);
                Assert.That(Quat.AngleDeg(e.Offset(0), left * none.Offset(0)), Is.LessThan(0.5f), "left, case " + k);
                Assert.That(Quat.AngleDeg(e.Offset(1), right * none.Offset(1)), Is.LessThan(0.5f), "right, case " + k);
                Assert.That(Quat.AngleDeg(e.Offset(0), left), Is.EqualTo(biasLeft).Within(0.5f), "left, case " + k);
                Assert.That(Quat.AngleDeg(e.Offset(1), right), Is.EqualTo(biasRight).Within(0.5f), "right, case " + k);
            }
            Assert.That(Math.Max(biasLeft, biasRight), Is.LessThan(maxBiasDeg), bias);
        }

        [Test]
        public void BeforeTwoSecondsOfEvidence_TheStartingOffsetsHold_AndBadFramesAddNothing()
        {
            ControllerPrior prior = Prior();
            List<TrackerFrame> frames = Recording("train-clip.csv");
            Quat start = ControllerConventions.LeftOffset(ControllerConvention.OpenXrGrip);
            var e = new ControllerOffsetEstimator(prior, start, start);
            var nan = new TrackerFrame(0, new TrackerSample(new Vec3(float.NaN, 1f, 0f), Quat.Identity),
                new TrackerSample(Vec3.Zero, new Quat(float.NaN, 0, 0, 1)), new TrackerSample(Vec3.Zero, default(Quat)));
            for (int i = 0; i < 100; i++) e.Add(in nan, 1f, 1f / 60f);
            var lost = frames[10];
            lost.Left.Tracked = lost.Right.Tracked = false;
            for (int i = 0; i < 100; i++) e.Add(in lost, 1f, 1f / 60f);
            TrackerFrame good = frames[10];
            e.Add(in good, float.NaN, 1f / 60f);
            e.Add(in good, 1f, -1f);
            Assert.That(e.Evidence(0) + e.Evidence(1), Is.EqualTo(0f));
            for (int i = 0; i < 60; i++) e.Add(frames[i], 1f, 1f / 60f);
            Assert.That(e.IsReady(0), Is.False, "one second is not enough");
            Assert.That(Quat.AngleDeg(e.Offset(0), start), Is.LessThan(1e-3f));
            for (int i = 60; i < frames.Count; i++) e.Add(frames[i], 1f, 1f / 60f);
            Assert.That(e.IsReady(0) && e.IsReady(1), Is.True);
            Assert.That(e.Offset(0).IsFinite && e.Offset(1).IsFinite, Is.True);
        }

        [Test]
        public void Add_AllocatesNothing()
        {
            ControllerPrior prior = Prior();
            List<TrackerFrame> frames = Recording("train-clip.csv");
            var e = new ControllerOffsetEstimator(prior, Quat.Identity, Quat.Identity);
            TrackerFrame[] input = frames.ToArray();
            for (int i = 0; i < input.Length; i++) e.Add(in input[i], 1f, 1f / 60f);
            // the test host can put a few bytes on this thread once; an allocation of Add shows in every window
            long best = long.MaxValue;
            for (int window = 0; window < 3; window++)
            {
                long before = GC.GetAllocatedBytesForCurrentThread();
                for (int r = 0; r < 10; r++)
                    for (int i = 0; i < input.Length; i++)
                    {
                        e.Add(in input[i], 1f, 1f / 60f);
                        e.Apply(ref input[i]);
                    }
                best = Math.Min(best, GC.GetAllocatedBytesForCurrentThread() - before);
            }
            Assert.That(best, Is.EqualTo(0));
        }

        [TestCase("hand,ix,iy,iz,frames,qx,qy,qz,qw,weight\n", "cell_m")]
        [TestCase("# cell_m: 0.15\n# grid: 0 0 0 2 2 2\nhand,ix,iy,iz,frames,qx,qy,qz,qw,weight\nleft,0,0,0,10,0,0,0,1,x\n", ":4: field 'weight'")]
        [TestCase("# cell_m: 0.15\n# grid: 0 0 0 2 2 2\nhand,ix,iy,iz,frames,qx,qy,qz,qw,weight\nleft,5,0,0,10,0,0,0,1,1\n", ":4: cell (5, 0, 0) is outside")]
        [TestCase("# cell_m: 0.15\n# grid: 0 0 0 2 2 2\nhand,ix,iy,iz,frames,qx,qy,qz,qw,weight\nleft,0,0,0,10,0,0,0,2,1\n", "not a unit quaternion")]
        [TestCase("# cell_m: 0.15\n# grid: 0 0 0 2 2 2\nhand,ix,iy,iz,frames,qx,qy,qz,qw,weight\nmiddle,0,0,0,10,0,0,0,1,1\n", "hand must be left or right")]
        [TestCase("t,head_px\n", "expected the header")]
        public void ABadPrior_IsRefusedNamingTheLine(string text, string expected)
        {
            var e = Assert.Throws<InvalidDataException>(() => ControllerPrior.Parse(text, "p.csv"));
            StringAssert.Contains(expected, e.Message);
            StringAssert.StartsWith("p.csv", e.Message);
        }
    }
}
