using System;
using System.Collections.Generic;
using System.IO;
using NUnit.Framework;

namespace GeoPose.Core.Tests
{
    /// <summary>
    /// Parity with the Python side (Training~, `make golden`): avatar frame, X, 6D and decode + FK
    /// from Tests/Data~/golden-frame.json, within 1e-5. Ignored, with a message, when the file is absent.
    /// </summary>
    public class GoldenFrameTests
    {
        const double Tol = 1e-5;
        static Dictionary<string, object> _root;

        static Dictionary<string, object> Root()
        {
            if (_root != null) return _root;
            string path = TestData.Find("golden-frame.json");
            if (path == null) TestData.Missing("Tests/Data~/golden-frame.json not found (run `make golden`); parity with Python is not checked");
            _root = MiniJson.Obj(MiniJson.Parse(File.ReadAllText(path)), "golden-frame.json");
            return _root;
        }

        static List<object> Cases(string key) => MiniJson.Arr(MiniJson.Get(Root(), key), key);

        static double Num(Dictionary<string, object> c, string key) =>
            Convert.ToDouble(MiniJson.Get(c, key), System.Globalization.CultureInfo.InvariantCulture);

        static Vec3 V(object o, string what) { double[] a = MiniJson.Numbers(o, what); return new Vec3((float)a[0], (float)a[1], (float)a[2]); }

        static Mat3 Rows(object o, string what)
        {
            List<object> r = MiniJson.Arr(o, what);
            return Mat3.FromRows(V(r[0], what), V(r[1], what), V(r[2], what));
        }

        static TrackerSample Tracker(Dictionary<string, object> c, string name)
        {
            var t = MiniJson.Obj(MiniJson.Get(c, name), name);
            double[] q = MiniJson.Numbers(MiniJson.Get(t, "q"), name + ".q");
            return new TrackerSample(V(MiniJson.Get(t, "p"), name + ".p"), new Quat((float)q[0], (float)q[1], (float)q[2], (float)q[3]));
        }

        static Skeleton GoldenSkeleton()
        {
            var s = MiniJson.Obj(MiniJson.Get(Root(), "skeleton"), "skeleton");
            List<object> names = MiniJson.Arr(MiniJson.Get(s, "points"), "points");
            double[] parents = MiniJson.Numbers(MiniJson.Get(s, "parents"), "parents");
            List<object> offs = MiniJson.Arr(MiniJson.Get(s, "offsets"), "offsets");
            var n = new string[names.Count]; var p = new int[names.Count]; var o = new Vec3[names.Count];
            for (int i = 0; i < n.Length; i++) { n[i] = (string)names[i]; p[i] = (int)parents[i]; o[i] = V(offs[i], "offsets"); }
            return new Skeleton(n, p, o, CanonicalSkeleton.RotationJointCount);
        }

        static void Near(double actual, double expected, string what)
        {
            Assert.That(Math.Abs(actual - expected), Is.LessThanOrEqualTo(Tol), what + ": " + actual + " vs " + expected);
        }

        [Test]
        public void Skeleton_MatchesTheCanonicalOrder()
        {
            Skeleton s = GoldenSkeleton();
            for (int i = 0; i < s.PointCount; i++)
            {
                Assert.That(s.Name(i), Is.EqualTo(CanonicalSkeleton.Names[i]));
                Assert.That(s.Parent(i), Is.EqualTo(CanonicalSkeleton.Parents[i]));
            }
        }

        [Test]
        public void Skeleton_DefaultOffsetsAreThePythonReference()
        {
            // One default skeleton: Python's skeleton.REFERENCE_OFFSETS, written to the golden file,
            // and the C# copy the runtime uses without reading a file.
            Skeleton s = GoldenSkeleton();
            Assert.That(s.PointCount, Is.EqualTo(CanonicalSkeleton.DefaultOffsets.Length));
            for (int i = 0; i < s.PointCount; i++)
            {
                Vec3 py = s.Offset(i), cs = CanonicalSkeleton.DefaultOffsets[i];
                Near(cs.X, py.X, s.Name(i) + ".x");
                Near(cs.Y, py.Y, s.Name(i) + ".y");
                Near(cs.Z, py.Z, s.Name(i) + ".z");
            }
        }

        [Test]
        public void Skeleton_DefaultAnkleHeightIsThePythonReference()
        {
            var s = MiniJson.Obj(MiniJson.Get(Root(), "skeleton"), "skeleton");
            Near(CanonicalSkeleton.DefaultAnkleHeight, (double)MiniJson.Get(s, "ankle_height"), "ankle_height");
            // and the default rig stands its ankles there, its toe points above the floor
            RigDescription rig = RigDescription.Canonical();
            Assert.That(rig.AnkleHeight, Is.EqualTo(CanonicalSkeleton.DefaultAnkleHeight).Within(1e-5f));
        }

        [Test]
        public void Skeleton_StandingEyeShareIsThePythonReference()
        {
            var s = MiniJson.Obj(MiniJson.Get(Root(), "skeleton"), "skeleton");
            Near(CanonicalSkeleton.StandingEyeShare, (double)MiniJson.Get(s, "standing_eye_share"), "standing_eye_share");
            // the default rig: rest eye at the toes + ankle + legs + hip + spine + neck + head + the HMD point (by hand from the offsets)
            RigDescription rig = RigDescription.Canonical();
            double rest = 0.085 + 0.434 + 0.405 + 0.1 + 0.123 + 0.132 + 0.112 + 0.093 + 0.091 + 0.08;
            Assert.That(rig.EyeHeight, Is.EqualTo(rest).Within(1e-4));
            Assert.That(rig.StandingEyeHeight, Is.EqualTo(rest * (double)MiniJson.Get(s, "standing_eye_share")).Within(1e-4));
        }

        [Test]
        public void FrameCases_OriginRotationAndX()
        {
            int n = 0;
            foreach (object o in Cases("frame_cases"))
            {
                var c = MiniJson.Obj(o, "frame case");
                string name = (string)MiniJson.Get(c, "name");
                var f = new TrackerFrame(0, Tracker(c, "head"), Tracker(c, "left"), Tracker(c, "right"));
                AvatarFrame a = AvatarFrame.Solve(f, V(MiniJson.Get(c, "previous_heading"), "previous_heading"));
                Vec3 origin = V(MiniJson.Get(c, "origin"), "origin");
                Mat3 m = Rows(MiniJson.Get(c, "m_rows"), "m_rows");
                for (int k = 0; k < 3; k++) Near(a.Origin[k], origin[k], name + " origin[" + k + "]");
                Assert.That(Mat3.MaxAbsDiff(a.M, m), Is.LessThanOrEqualTo(Tol), name + " M");
                double[] x = MiniJson.Numbers(MiniJson.Get(c, "x"), "x");
                var mine = new float[27];
                Features.Compute(f, a, mine);
                for (int k = 0; k < 27; k++) Near(mine[k], x[k], name + " x[" + k + "]");
                n++;
            }
            TestContext.WriteLine(n + " frame cases within " + Tol);
            Assert.That(n, Is.GreaterThan(0));
        }

        [Test]
        public void SixDCases_EncodeAndDecode()
        {
            var s = MiniJson.Obj(MiniJson.Get(Root(), "sixd_cases"), "sixd_cases");
            var d = new float[6];
            int n = 0;
            foreach (object o in MiniJson.Arr(MiniJson.Get(s, "encode"), "encode"))
            {
                var c = MiniJson.Obj(o, "encode case");
                SixD.Encode(Rows(MiniJson.Get(c, "matrix_rows"), "matrix_rows"), d);
                double[] e = MiniJson.Numbers(MiniJson.Get(c, "sixd"), "sixd");
                for (int k = 0; k < 6; k++) Near(d[k], e[k], "encode " + n + " [" + k + "]");
                n++;
            }
            foreach (object o in MiniJson.Arr(MiniJson.Get(s, "decode"), "decode"))
            {
                var c = MiniJson.Obj(o, "decode case");
                double[] e = MiniJson.Numbers(MiniJson.Get(c, "sixd"), "sixd");
                for (int k = 0; k < 6; k++) d[k] = (float)e[k];
                Assert.That(Mat3.MaxAbsDiff(SixD.Decode(d), Rows(MiniJson.Get(c, "matrix_rows"), "matrix_rows")), Is.LessThanOrEqualTo(Tol), "decode " + n);
                n++;
            }
            Assert.That(n, Is.GreaterThan(0));
        }

        [Test]
        public void DecodeCases_PositionsAndGlobalRotations()
        {
            Skeleton sk = GoldenSkeleton();
            var locals = new Mat3[18]; var g = new Mat3[18]; var pos = new Vec3[22];
            int n = 0;
            foreach (object o in Cases("decode_cases"))
            {
                var c = MiniJson.Obj(o, "decode case");
                string name = (string)MiniJson.Get(c, "name");
                double[] yd = MiniJson.Numbers(MiniJson.Get(c, "y"), "y");
                var y = new float[yd.Length];
                for (int k = 0; k < y.Length; k++) y[k] = (float)yd[k];
                var frame = new AvatarFrame(V(MiniJson.Get(c, "origin"), "origin"), Rows(MiniJson.Get(c, "m_rows"), "m_rows"));
                PoseDecoder.Decode(y, frame, sk, locals, g, pos);
                List<object> ep = MiniJson.Arr(MiniJson.Get(c, "positions"), "positions");
                for (int j = 0; j < 22; j++)
                {
                    Vec3 e = V(ep[j], "positions");
                    for (int k = 0; k < 3; k++) Near(pos[j][k], e[k], name + " point " + j + "[" + k + "]");
                }
                List<object> er = MiniJson.Arr(MiniJson.Get(c, "rotations"), "rotations");
                for (int j = 0; j < 18; j++)
                {
                    double[] q = MiniJson.Numbers(er[j], "rotations");
                    Mat3 e = new Quat((float)q[0], (float)q[1], (float)q[2], (float)q[3]).ToMat3();
                    Assert.That(Mat3.MaxAbsDiff(g[j], e), Is.LessThanOrEqualTo(Tol), name + " rotation " + j);
                }
                n++;
            }
            Assert.That(n, Is.GreaterThan(0));
        }

        [Test]
        public void Smoothing_MatchesPython()
        {
            // The pipeline's one-euro filter, one state for the pelvis position and one per rotation,
            // as PosePipeline runs them, against Training~/geopose/smoothing.py.
            int n = 0;
            foreach (object o in Cases("smoothing_cases"))
            {
                var c = new FilterCase(o, "smoothing_cases");
                string name = c.Name; float dt = c.Dt, mc = c.MinCutoff, beta = c.Beta, dc = c.DerivativeCutoff;
                // the evaluation's "-smoothed" rows claim the runtime's defaults
                var defaults = new PipelineSettings();
                c.AssertSettings(defaults.SmoothingMinCutoffHz, defaults.SmoothingBeta, defaults.SmoothingDerivativeCutoffHz);
                List<object> ps = c.Positions, qs = c.Rotations, eps = c.FilteredPositions, eqs = c.FilteredRotations;
                var pf = new OneEuroVec3();
                OneEuroQuat[] rf = null;
                for (int t = 0; t < ps.Count; t++)
                {
                    Vec3 p = pf.Filter(V(ps[t], "positions"), t == 0 ? 0f : dt, mc, beta, dc);
                    Vec3 ep = V(eps[t], "filtered_positions");
                    for (int k = 0; k < 3; k++)
                        Assert.That(Math.Abs(p[k] - ep[k]), Is.LessThanOrEqualTo(1e-4), name + " frame " + t + " pelvis[" + k + "]");
                    List<object> row = MiniJson.Arr(qs[t], "rotations"), erow = MiniJson.Arr(eqs[t], "filtered_rotations");
                    if (rf == null) rf = new OneEuroQuat[row.Count];
                    for (int j = 0; j < row.Count; j++)
                    {
                        double[] q = MiniJson.Numbers(row[j], "rotations"), e = MiniJson.Numbers(erow[j], "filtered_rotations");
                        Quat f = rf[j].Filter(new Quat((float)q[0], (float)q[1], (float)q[2], (float)q[3]), t == 0 ? 0f : dt, mc, beta, dc);
                        var expected = new Quat((float)e[0], (float)e[1], (float)e[2], (float)e[3]);
                        Assert.That(Quat.AngleDeg(f, expected), Is.LessThanOrEqualTo(0.01), name + " frame " + t + " joint " + j);
                    }
                }
                n++;
            }
            Assert.That(n, Is.GreaterThan(0));
        }

        [Test]
        public void InputSmoothing_MatchesPython()
        {
            // The pipeline's input filter (OneEuroTrackers, as PosePipeline runs it on each tick) against
            // smoothing.py's filter of the trackers, with the input defaults the evaluation claims.
            Assert.That(new PipelineSettings().InputSmoothing, Is.EqualTo((bool)MiniJson.Get(Root(), "input_smoothing_on")),
                "PipelineSettings.InputSmoothing's default is smoothing.INPUT_ON, which the evaluation's -smoothed rows assume");
            int n = 0;
            foreach (object o in Cases("input_smoothing_cases"))
            {
                var c = new FilterCase(o, "input_smoothing_cases");
                string name = c.Name; float dt = c.Dt, mc = c.MinCutoff, beta = c.Beta, dc = c.DerivativeCutoff;
                var defaults = new PipelineSettings();
                c.AssertSettings(defaults.InputSmoothingMinCutoffHz, defaults.InputSmoothingBeta, defaults.InputSmoothingDerivativeCutoffHz);
                List<object> ps = c.Positions, qs = c.Rotations, eps = c.FilteredPositions, eqs = c.FilteredRotations;
                var filter = new OneEuroTrackers();
                for (int t = 0; t < ps.Count; t++)
                {
                    List<object> prow = MiniJson.Arr(ps[t], "positions"), qrow = MiniJson.Arr(qs[t], "rotations");
                    List<object> eprow = MiniJson.Arr(eps[t], "filtered_positions"), eqrow = MiniJson.Arr(eqs[t], "filtered_rotations");
                    var f = new TrackerFrame(t * dt, Sample(prow[0], qrow[0]), Sample(prow[1], qrow[1]), Sample(prow[2], qrow[2]));
                    TrackerFrame g = filter.Filter(f, t == 0 ? 0f : dt, mc, beta, dc);
                    for (int s = 0; s < TrackerIndex.Count; s++)
                    {
                        TrackerSample e = Sample(eprow[s], eqrow[s]);
                        Assert.That(TestMath.MaxAbsDiff(g[s].Position, e.Position), Is.LessThanOrEqualTo(1e-4), name + " frame " + t + " tracker " + s);
                        Assert.That(Quat.AngleDeg(g[s].Rotation, e.Rotation), Is.LessThanOrEqualTo(0.01), name + " frame " + t + " tracker " + s + " rotation");
                        Assert.That(g[s].Tracked, Is.True);
                    }
                }
                n++;
            }
            Assert.That(n, Is.GreaterThan(0));
        }

        [Test]
        public void HeadingHistory_MatchesPython()
        {
            // HeadingHistory stepped over each stream of avatar frames against features.heading_history.
            int n = 0;
            foreach (object o in Cases("heading_history_cases"))
            {
                var c = MiniJson.Obj(o, "heading_history_cases");
                double[] taus = MiniJson.Numbers(MiniJson.Get(c, "tau_s"), "tau_s");
                var hh = new HeadingHistory(Array.ConvertAll(taus, t => (float)t), (float)Num(c, "rate_hz"));
                List<object> frames = MiniJson.Arr(MiniJson.Get(c, "m_rows"), "m_rows"), want = MiniJson.Arr(MiniJson.Get(c, "history"), "history");
                var h = new float[hh.Size];
                Assert.That(hh.Size, Is.EqualTo(2 * taus.Length));
                for (int t = 0; t < frames.Count; t++)
                {
                    hh.Write(new AvatarFrame(Vec3.Zero, Rows(frames[t], "m_rows")), h);
                    double[] e = MiniJson.Numbers(want[t], "history");
                    for (int k = 0; k < e.Length; k++) Near(h[k], e[k], "case " + n + " frame " + t + " column " + k);
                }
                n++;
            }
            Assert.That(n, Is.GreaterThan(0));
        }

        // One golden case of smoothing.py's one-euro filter: its settings, input and filtered output.
        sealed class FilterCase
        {
            public readonly string Name;
            public readonly float Dt, MinCutoff, Beta, DerivativeCutoff;
            public readonly List<object> Positions, Rotations, FilteredPositions, FilteredRotations;

            public FilterCase(object o, string what)
            {
                var c = MiniJson.Obj(o, what);
                Name = (string)MiniJson.Get(c, "name");
                Dt = (float)Num(c, "dt");
                MinCutoff = (float)Num(c, "min_cutoff_hz");
                Beta = (float)Num(c, "beta");
                DerivativeCutoff = (float)Num(c, "derivative_cutoff_hz");
                Positions = MiniJson.Arr(MiniJson.Get(c, "positions"), "positions");
                Rotations = MiniJson.Arr(MiniJson.Get(c, "rotations"), "rotations");
                FilteredPositions = MiniJson.Arr(MiniJson.Get(c, "filtered_positions"), "filtered_positions");
                FilteredRotations = MiniJson.Arr(MiniJson.Get(c, "filtered_rotations"), "filtered_rotations");
            }

            // the rows that use these cases claim the runtime's settings
            public void AssertSettings(float minCutoff, float beta, float derivativeCutoff)
            {
                Assert.That(MinCutoff, Is.EqualTo(minCutoff), "min cutoff default");
                Assert.That(Beta, Is.EqualTo(beta), "beta default");
                Assert.That(DerivativeCutoff, Is.EqualTo(derivativeCutoff), "derivative cutoff default");
            }
        }

        static TrackerSample Sample(object p, object q)
        {
            double[] r = MiniJson.Numbers(q, "rotations");
            return new TrackerSample(V(p, "positions"), new Quat((float)r[0], (float)r[1], (float)r[2], (float)r[3]));
        }

        [Test]
        public void TestData_IsFoundFromTheTestDirectory()
        {
            string p = TestData.Find("golden-frame.json");
            if (p == null) TestData.Missing("golden-frame.json not present");
            Assert.That(p.Replace('\\', '/'), Does.Contain("Tests/Data~/golden-frame.json"));
        }
    }
}
