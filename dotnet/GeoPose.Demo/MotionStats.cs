using System;
using System.Collections.Generic;
using GeoPose.Core;

namespace GeoPose.Demo
{
    /// <summary>Plausibility statistics of generated motion that need no ground truth (the replay summary).</summary>
    static class MotionStats
    {
        static readonly string[] FootPoints = { "left_ankle", "right_ankle", "left_toe", "right_toe" };

        /// <summary>Pelvis height (m) mean/min/max.</summary>
        public static (double mean, double min, double max) PelvisHeight(Vec3[][] p)
        {
            double s = 0, mn = double.MaxValue, mx = double.MinValue;
            foreach (var f in p) { s += f[0].Y; mn = Math.Min(mn, f[0].Y); mx = Math.Max(mx, f[0].Y); }
            return (s / p.Length, mn, mx);
        }

        /// <summary>
        /// Lowest foot point per frame: mean height (m), the deepest floor penetration (m, >= 0) and the
        /// fraction of frames with a foot within 5 cm of the floor (contact, Training~ metrics' threshold).
        /// </summary>
        public static (double meanLowest, double maxPenetration, double contactFraction) Feet(Skeleton s, Vec3[][] p)
        {
            var idx = new List<int>();
            foreach (var n in FootPoints) { int i = s.IndexOf(n); if (i >= 0) idx.Add(i); }
            double sum = 0, pen = 0; int contact = 0;
            foreach (var f in p)
            {
                double low = double.MaxValue;
                foreach (int i in idx) low = Math.Min(low, f[i].Y);
                sum += low; pen = Math.Max(pen, -low);
                if (low < 0.05) contact++;
            }
            return (sum / p.Length, pen, contact / (double)p.Length);
        }

        /// <summary>Jitter: mean norm of the third difference of positions * fps^3 (m/s^3), Training~ metrics' definition.</summary>
        public static double Jitter(Vec3[][] p, double fps = 60)
        {
            if (p.Length < 4) return double.NaN;
            double sum = 0; int n = 0;
            for (int t = 3; t < p.Length; t++)
            {
                double fr = 0;
                for (int j = 0; j < p[t].Length; j++)
                {
                    Vec3 d = p[t][j] - 3f * p[t - 1][j] + 3f * p[t - 2][j] - p[t - 3][j];
                    fr += d.Length;
                }
                sum += fr / p[t].Length * fps * fps * fps; n++;
            }
            return sum / n;
        }
    }
}
