using System;
using GeoPose.Core;

namespace GeoPose.Replay
{
    /// <summary>
    /// The replay metrics, computed here from positions only so the parity test does not reuse the
    /// pipeline's code: root-aligned MPJPE over all points and pelvis position error, cm, mean over
    /// frames (the definitions of Training~/geopose/metrics.py per_frame + summarize).
    /// </summary>
    public static class PoseMetrics
    {
        /// <summary>Root-aligned mean per-joint position error of one frame, cm.</summary>
        public static double MpjpeCm(Vec3[] pred, Vec3[] truth)
        {
            double sum = 0;
            for (int j = 0; j < truth.Length; j++)
            {
                double dx = (pred[j].X - pred[0].X) - (double)(truth[j].X - truth[0].X);
                double dy = (pred[j].Y - pred[0].Y) - (double)(truth[j].Y - truth[0].Y);
                double dz = (pred[j].Z - pred[0].Z) - (double)(truth[j].Z - truth[0].Z);
                sum += Math.Sqrt(dx * dx + dy * dy + dz * dz);
            }
            return sum / truth.Length * 100.0;
        }

        /// <summary>Pelvis position error of one frame, cm.</summary>
        public static double RootPeCm(Vec3[] pred, Vec3[] truth)
        {
            double dx = pred[0].X - (double)truth[0].X, dy = pred[0].Y - (double)truth[0].Y, dz = pred[0].Z - (double)truth[0].Z;
            return Math.Sqrt(dx * dx + dy * dy + dz * dz) * 100.0;
        }

        /// <summary>Both metrics averaged over the first frames frames.</summary>
        public static (double mpjpeCm, double rootPeCm) Mean(Vec3[][] pred, Vec3[][] truth, int frames)
        {
            double a = 0, b = 0;
            for (int t = 0; t < frames; t++) { a += MpjpeCm(pred[t], truth[t]); b += RootPeCm(pred[t], truth[t]); }
            return (a / frames, b / frames);
        }
    }
}
