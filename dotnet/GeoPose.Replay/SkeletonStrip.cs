using System;
using GeoPose.Core;

namespace GeoPose.Replay
{
    /// <summary>
    /// A PNG strip of predicted vs true skeletons: one column per chosen frame, front view (x right,
    /// y up, looking along +Z) on the top row and side view (z right, y up) below; both views centred
    /// on the true pelvis of that frame, floor drawn at y = 0. Orange = predicted, blue = truth.
    /// </summary>
    public static class SkeletonStrip
    {
        /// <summary>Predicted colour.</summary>
        public static readonly (byte, byte, byte) Predicted = (235, 110, 20);
        /// <summary>Ground-truth colour.</summary>
        public static readonly (byte, byte, byte) Truth = (30, 100, 220);

        /// <summary>Renders frames (indices into both series) into a PNG; truth may be null (prediction only).</summary>
        public static void Save(string path, Skeleton skeleton, Vec3[][] predicted, Vec3[][] truth, int[] frames, int panel = 240)
        {
            var bg = ((byte)250, (byte)250, (byte)248);
            int legend = 18;
            var c = new Canvas(panel * frames.Length, panel * 2 + legend, bg);
            double scale = panel / 2.3;   // 2.3 m of height per panel
            for (int k = 0; k < frames.Length; k++)
            {
                int f = frames[k];
                Vec3 centre = (truth ?? predicted)[f][0];
                for (int view = 0; view < 2; view++)
                {
                    int ox = k * panel, oy = view * panel;
                    // panel frame and floor
                    for (int x = ox; x < ox + panel; x++) { c.Set(x, oy, (200, 200, 200)); }
                    for (int y = oy; y < oy + panel; y++) { c.Set(ox, y, (200, 200, 200)); }
                    double floorY = oy + panel - 12;
                    c.Line(ox + 4, floorY, ox + panel - 4, floorY, 1.5, (150, 150, 150));
                    if (truth != null) Draw(c, skeleton, truth[f], centre, view, ox, floorY, panel, scale, Truth);
                    Draw(c, skeleton, predicted[f], centre, view, ox, floorY, panel, scale, Predicted);
                }
            }
            // legend: a predicted swatch then a truth swatch
            int ly = panel * 2 + 4;
            c.Rect(6, ly, 30, 10, Predicted);
            if (truth != null) c.Rect(44, ly, 30, 10, Truth);
            c.SavePng(path);
        }

        static void Draw(Canvas c, Skeleton s, Vec3[] p, Vec3 centre, int view, int ox, double floorY, int panel, double scale, (byte, byte, byte) col)
        {
            (double, double) Px(Vec3 v)
            {
                double h = view == 0 ? v.X - centre.X : v.Z - centre.Z;
                return (ox + panel / 2.0 + h * scale, floorY - v.Y * scale);
            }
            for (int j = 1; j < s.PointCount; j++)
            {
                var (x0, y0) = Px(p[s.Parent(j)]);
                var (x1, y1) = Px(p[j]);
                c.Line(x0, y0, x1, y1, 3.0, col);
            }
            for (int j = 0; j < s.PointCount; j++) { var (x, y) = Px(p[j]); c.Disc(x, y, 2.5, col); }
        }
    }
}
