using System;
using System.Collections.Generic;
using GeoPose.Core;
using ScottPlot;

namespace GeoPose.Replay
{
    /// <summary>
    /// The replay's pictures, readable without the console (ScottPlot): a timeline per mode (heights:
    /// pelvis, HMD, lowest foot point; errors: each hand to its controller, eyes to the HMD) and a strip of
    /// the avatar at a few moments, front and side, with the ground truth when there is one. Series
    /// are thinned to a fixed number of points so a long recording costs no more memory.
    /// </summary>
    public sealed class ReplayPlots
    {
        /// <summary>Most points kept per timeline series.</summary>
        public const int MaxPoints = 4000;

        readonly long _stride;
        long _frame;
        readonly List<double> _t = new List<double>(), _pelvis = new List<double>(), _hmd = new List<double>(),
            _foot = new List<double>(), _left = new List<double>(), _right = new List<double>(), _head = new List<double>();
        readonly List<(double t, Vec3[] rig, Vec3[] truth)> _strip = new List<(double, Vec3[], Vec3[])>();
        readonly long[] _stripRows;
        int _nextStrip;

        /// <summary>Prepares for a recording of `rows` rows; `stripFrames` moments go into the strip.</summary>
        public ReplayPlots(long rows, int stripFrames = 6)
        {
            _stride = Math.Max(1, (rows + MaxPoints - 1) / MaxPoints);
            int n = (int)Math.Min(stripFrames, Math.Max(1, rows));
            _stripRows = new long[n];
            for (int i = 0; i < n; i++) _stripRows[i] = (long)((i + 0.5) * rows / n);
        }

        /// <summary>Adds a frame: replay time, the rig's pose and what it was measured against (NaN: not tracked).</summary>
        public void Add(double time, RigPose pose, int hips, float floor, double hmdHeight, double lowestFoot,
                        double leftError, double rightError, double headError, Vec3[] truth)
        {
            if (_frame % _stride == 0)
            {
                _t.Add(time);
                _pelvis.Add(pose.Positions[hips].Y - floor);
                _hmd.Add(hmdHeight);
                _foot.Add(lowestFoot);
                _left.Add(leftError * 100); _right.Add(rightError * 100); _head.Add(headError * 100);
            }
            if (_nextStrip < _stripRows.Length && _frame >= _stripRows[_nextStrip])
            {
                _strip.Add((time, (Vec3[])pose.Positions.Clone(), truth != null ? (Vec3[])truth.Clone() : null));
                _nextStrip++;
            }
            _frame++;
        }

        /// <summary>Writes the timeline PNG.</summary>
        public void SaveTimeline(string path, string title)
        {
            var mp = new Multiplot();
            mp.AddPlots(2);
            Plot h = mp.GetPlot(0), e = mp.GetPlot(1);
            h.Title(title);
            Line(h, _pelvis, "pelvis height", Colors.DarkOrange);
            Line(h, _hmd, "HMD height", Colors.Gray);
            Line(h, _foot, "lowest foot point (sole)", Colors.SteelBlue);
            h.Add.HorizontalLine(0, 1, Colors.Black, LinePattern.Dashed).LegendText = "floor (y = 0)";
            h.YLabel("height above the floor (m)");
            h.XLabel("time (s)");
            h.ShowLegend(Alignment.UpperRight);
            Line(e, _left, "left hand to its controller's wrist target", Colors.SeaGreen);
            Line(e, _right, "right hand to its controller's wrist target", Colors.Purple);
            Line(e, _head, "eyes to the HMD", Colors.FireBrick);
            e.YLabel("distance (cm)");
            e.XLabel("time (s)");
            e.ShowLegend(Alignment.UpperRight);
            mp.SavePng(path, 1200, 800);
        }

        void Line(Plot p, List<double> y, string label, Color c)
        {
            var ts = new List<double>(); var ys = new List<double>();
            for (int i = 0; i < y.Count; i++) if (!double.IsNaN(y[i]) && !double.IsInfinity(y[i])) { ts.Add(_t[i]); ys.Add(y[i]); }
            if (ts.Count == 0) return;
            var s = p.Add.ScatterLine(ts.ToArray(), ys.ToArray(), c);
            s.LegendText = label;
            s.LineWidth = 1.5f;
        }

        /// <summary>Writes the skeleton strip: front view (x, y) above, side view (z, y) below, one panel per moment.</summary>
        public void SaveStrip(string path, string title, RigDescription rig, Skeleton truthSkeleton)
        {
            var mp = new Multiplot();
            mp.AddPlots(2);
            const double spacing = 1.4;
            for (int view = 0; view < 2; view++)
            {
                Plot p = mp.GetPlot(view);
                var ticks = new ScottPlot.TickGenerators.NumericManual();
                bool first = true;
                for (int k = 0; k < _strip.Count; k++)
                {
                    var (t, pos, truth) = _strip[k];
                    Vec3 centre = (truth ?? pos)[truth != null ? 0 : rig.Hips];
                    double ox = k * spacing;
                    double H(Vec3 v) => ox + (view == 0 ? v.X - centre.X : v.Z - centre.Z);
                    if (truth != null && truthSkeleton != null)
                        for (int j = 1; j < truthSkeleton.PointCount; j++)
                            Bone(p, H(truth[truthSkeleton.Parent(j)]), truth[truthSkeleton.Parent(j)].Y, H(truth[j]), truth[j].Y, Colors.RoyalBlue,
                                 first && j == 1 ? "ground truth" : null);
                    for (int b = 0; b < rig.BoneCount; b++)
                    {
                        int par = rig.Parent(b);
                        if (par < 0) continue;
                        Bone(p, H(pos[par]), pos[par].Y, H(pos[b]), pos[b].Y, Colors.DarkOrange, first && b == 1 ? "avatar (as the user sees it)" : null);
                    }
                    ticks.AddMajor(ox, "t = " + t.ToString("F2") + " s");
                    first = false;
                }
                p.Add.HorizontalLine(0, 1, Colors.Gray, LinePattern.Dashed).LegendText = "floor";
                p.Axes.Bottom.TickGenerator = ticks;
                p.Axes.SquareUnits();
                p.YLabel("height (m)");
                p.XLabel(view == 0 ? "front view (x, looking along +Z), panels 1.4 m apart" : "side view (z, forward to the right), panels 1.4 m apart");
                if (view == 0) p.Title(title);
                p.ShowLegend(Alignment.UpperRight);
            }
            mp.SavePng(path, Math.Max(700, 230 * Math.Max(1, _strip.Count)), 900);
        }

        static void Bone(Plot p, double x0, double y0, double x1, double y1, Color c, string label)
        {
            var l = p.Add.Line(x0, y0, x1, y1);
            l.Color = c;
            l.LineWidth = 3;
            l.MarkerSize = 4;
            l.MarkerColor = c;
            if (label != null) l.LegendText = label;
        }
    }
}
