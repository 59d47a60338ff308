using System;
using System.Globalization;
using GeoPose.Core;

namespace GeoPose.OnnxRuntime
{
    /// <summary>How far two backends' answers lie apart on <see cref="BackendAgreement"/>'s probe.</summary>
    public readonly struct BackendAgreementResult
    {
        /// <summary>Largest distance between the two pipelines' joint positions over the probe, metres.</summary>
        public readonly double MaxPositionDifference;
        /// <summary>Largest absolute difference of the raw model outputs (y, 111 per frame) on the probe inputs.</summary>
        public readonly double MaxOutputDifference;
        /// <summary>Probe frames pushed through each pipeline.</summary>
        public readonly int Frames;

        /// <summary>Creates a result.</summary>
        public BackendAgreementResult(double maxPositionDifference, double maxOutputDifference, int frames)
        {
            MaxPositionDifference = maxPositionDifference;
            MaxOutputDifference = maxOutputDifference;
            Frames = frames;
        }

        /// <summary>Whether the positions agree within <see cref="BackendAgreement.ToleranceMetres"/> (NaN never agrees).</summary>
        public bool Agrees => MaxPositionDifference <= BackendAgreement.ToleranceMetres;

        /// <summary>One line for a log: "a vs b: positions within 0.004 mm (y 1.2e-06) over 120 probe frames", or a WARNING line.</summary>
        public string Describe(string a, string b)
        {
            string mm = (MaxPositionDifference * 1000.0).ToString("0.######", CultureInfo.InvariantCulture);
            string y = MaxOutputDifference.ToString("0.##e+0", CultureInfo.InvariantCulture);
            return Agrees
                ? $"{a} vs {b}: positions within {mm} mm (y {y}) over {Frames} probe frames"
                : $"WARNING: {a} and {b} disagree by {mm} mm (more than {BackendAgreement.ToleranceMetres * 1000.0:0.###} mm; y differs by {y}) " +
                  $"on {Frames} probe frames: one of the model files is damaged or they come from different checkpoints; export both again";
        }
    }

    /// <summary>
    /// Compares two backends of the same graph kind (the managed C# one and ONNX Runtime, say) on a
    /// fixed probe at load: a known synthetic tracker motion through two <see cref="PosePipeline"/>s,
    /// and fixed pseudo-random features straight into the models. Both are generated here, so the
    /// check needs no file. The shipped backends agree to a few micrometres; more than
    /// <see cref="ToleranceMetres"/> means a damaged or mismatched model file. Costs about
    /// <c>frames</c> model calls of each backend (a fraction of a second for the windowed graph).
    /// </summary>
    public static class BackendAgreement
    {
        /// <summary>Position difference above which the backends disagree: 1 mm.</summary>
        public const double ToleranceMetres = 0.001;

        /// <summary>
        /// Runs the probe through both backends (each must accept batch 1; same <see cref="PoseModelKind"/>)
        /// and returns the largest differences. Never throws for a model's numbers: NaN outputs give
        /// a NaN difference, which does not agree.
        /// </summary>
        public static BackendAgreementResult Compare(IPoseModel a, IPoseModel b, int frames = 120)
        {
            if (a == null) throw new ArgumentNullException(nameof(a));
            if (b == null) throw new ArgumentNullException(nameof(b));
            if (a.Kind != b.Kind) throw new ArgumentException($"backends run different graphs ({a.Kind}, {b.Kind})");
            if (frames < 1) throw new ArgumentOutOfRangeException(nameof(frames));

            double worstPosition = 0;
            var skeleton = Skeleton.Canonical();
            using (var pa = new PosePipeline(a, skeleton))
            using (var pb = new PosePipeline(b, skeleton))
            {
                for (int i = 0; i < frames; i++)
                {
                    TrackerFrame f = Probe(i / (double)ModelShape.RateHz);
                    AvatarPose qa = pa.Push(f), qb = pb.Push(f);
                    for (int j = 0; j < qa.Positions.Length; j++)
                        worstPosition = Worse(worstPosition, Vec3.Distance(qa.Positions[j], qb.Positions[j]));
                }
            }

            // The raw outputs on fixed features (no pipeline in between): the models' own numbers.
            var rng = new Random(20251);
            double worstY = 0;
            var ya = new float[ModelShape.OutputSize];
            var yb = new float[ModelShape.OutputSize];
            if (a.Kind == PoseModelKind.Windowed)
            {
                var x = new float[ModelShape.Window * a.Constants.FeatureSize];
                for (int k = 0; k < x.Length; k++) x[k] = (float)(rng.NextDouble() * 2 - 1);
                a.RunWindowed(1, x, ya);
                b.RunWindowed(1, x, yb);
                for (int k = 0; k < ya.Length; k++) worstY = Worse(worstY, Math.Abs(ya[k] - yb[k]));
            }
            else
            {
                int s = ModelShape.StateSize(1);
                float[] ha = new float[s], ca = new float[s], hb = new float[s], cb = new float[s];
                float[] ha2 = new float[s], ca2 = new float[s], hb2 = new float[s], cb2 = new float[s];
                var x = new float[a.Constants.FeatureSize];
                for (int step = 0; step < ModelShape.Window; step++)
                {
                    for (int k = 0; k < x.Length; k++) x[k] = (float)(rng.NextDouble() * 2 - 1);
                    a.RunStreaming(1, x, ha, ca, ya, ha2, ca2);
                    b.RunStreaming(1, x, hb, cb, yb, hb2, cb2);
                    for (int k = 0; k < ya.Length; k++) worstY = Worse(worstY, Math.Abs(ya[k] - yb[k]));
                    (ha, ha2) = (ha2, ha); (ca, ca2) = (ca2, ca); (hb, hb2) = (hb2, hb); (cb, cb2) = (cb2, cb);
                }
            }
            return new BackendAgreementResult(worstPosition, worstY, frames);
        }

        // max that lets NaN win: a NaN difference must never read as agreement
        static double Worse(double worst, double d) => double.IsNaN(worst) || double.IsNaN(d) ? double.NaN : Math.Max(worst, d);

        /// <summary>The probe's tracker motion at time t: a person turning, bobbing and waving (headset 1.65 m).</summary>
        public static TrackerFrame Probe(double t)
        {
            float yaw = (float)(30 * Math.Sin(0.7 * t));
            Quat heading = Quat.AngleAxis(yaw, Vec3.UnitY);
            var head = new Vec3((float)(0.2 * Math.Sin(0.5 * t)), 1.65f + (float)(0.03 * Math.Sin(3.0 * t)), (float)(0.1 * Math.Cos(0.4 * t)));
            Vec3 left = head + heading * new Vec3(-0.25f, -0.55f + (float)(0.2 * Math.Sin(2.1 * t)), 0.2f);
            Vec3 right = head + heading * new Vec3(0.25f, -0.5f + (float)(0.25 * Math.Cos(1.7 * t)), 0.25f);
            return new TrackerFrame(t,
                new TrackerSample(head, heading * Quat.AngleAxis((float)(10 * Math.Sin(t)), Vec3.UnitX)),
                new TrackerSample(left, heading * Quat.AngleAxis(70f, Vec3.UnitZ)),
                new TrackerSample(right, heading * Quat.AngleAxis(-70f, Vec3.UnitZ)));
        }
    }
}
