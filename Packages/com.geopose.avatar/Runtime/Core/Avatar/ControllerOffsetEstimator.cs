using System;

namespace GeoPose.Core
{
    /// <summary>
    /// The <see cref="ControllerConvention.Auto"/> convention: estimates, while the user plays, the
    /// constant rotation O per hand with <c>R_tracker = R_device * O</c>, for controllers whose pose
    /// convention is not known. Each frame, the hand's position relative to the HMD picks a cube of
    /// the <see cref="ControllerPrior"/>, whose mean training tracker rotation P says how a hand
    /// there is usually turned; the frame's evidence is the rotation <c>O_t = R_device^-1 P</c>
    /// (both in avatar axes). The estimate is their weighted quaternion average (Davenport's
    /// q-method: the top eigenvector of <c>K = sum w q q^T</c>, by power iteration from the last
    /// estimate), with weights = the cube's agreement x seconds. It is in use after
    /// <see cref="ReadySeconds"/> of evidence and refines from then on, ever more slowly: every
    /// second of play counts the same, so a session's estimate settles instead of following the
    /// last minute's moves (a changed grip needs <see cref="Reset"/>).
    /// Turning every device rotation by a constant C (<c>R_device * C</c>) turns the estimate into
    /// exactly <c>C^-1 * estimate</c> (the fit is equivariant); what it cannot know is how far one player's hands differ
    /// from the training trackers' mean, which is its error (Documentation~/controllers.md).
    /// Engine-free, allocation-free after construction.
    /// </summary>
    public sealed class ControllerOffsetEstimator
    {
        /// <summary>Weighted seconds of evidence before the estimate replaces the starting offsets.</summary>
        public const float ReadySeconds = 2f;
        const int FirstIterations = 40, Iterations = 3;

        readonly ControllerPrior _prior;
        readonly double[] _k = new double[32];          // per hand a 4x4 matrix, row-major
        readonly float[] _evidence = new float[2];
        readonly Quat[] _estimate = new Quat[2], _start = new Quat[2];
        readonly bool[] _solved = new bool[2];
        Vec3 _forward = Vec3.UnitZ;

        /// <summary>An estimator against a prior, starting from the given offsets (used until there is evidence).</summary>
        public ControllerOffsetEstimator(ControllerPrior prior, Quat startLeft, Quat startRight)
        {
            _prior = prior ?? throw new ArgumentNullException(nameof(prior));
            Reset(startLeft, startRight);
        }

        /// <summary>The prior it fits against.</summary>
        public ControllerPrior Prior => _prior;

        /// <summary>The current offset of a hand (0 left, 1 right): the estimate once <see cref="IsReady"/>, else the starting offset.</summary>
        public Quat Offset(int hand) => _solved[hand] ? _estimate[hand] : _start[hand];

        /// <summary>Whether a hand has <see cref="ReadySeconds"/> of evidence and its estimate is in use.</summary>
        public bool IsReady(int hand) => _solved[hand];

        /// <summary>A hand's weighted seconds of evidence.</summary>
        public float Evidence(int hand) => _evidence[hand];

        /// <summary>Forgets everything and starts again from the given offsets.</summary>
        public void Reset(Quat startLeft, Quat startRight)
        {
            Array.Clear(_k, 0, _k.Length);
            _evidence[0] = _evidence[1] = 0f;
            _solved[0] = _solved[1] = false;
            _start[0] = startLeft.Normalized;
            _start[1] = startRight.Normalized;
            _estimate[0] = _start[0];
            _estimate[1] = _start[1];
            _forward = Vec3.UnitZ;
        }

        /// <summary>
        /// Adds one frame: the HMD pose (its own offset applied) and the raw controller poses in
        /// tracking space, the input scale to the training size and the seconds since the last frame.
        /// Untracked or non-finite trackers and hands outside the prior add nothing. Never throws.
        /// </summary>
        public void Add(in TrackerFrame frame, float inputScale, float dt)
        {
            if (!(dt > 0f) || !(inputScale > 0f) || !MathUtil.IsFinite(dt) || !MathUtil.IsFinite(inputScale)) return;
            TrackerSample head = frame.Head;
            if (!head.Tracked || !head.Position.IsFinite || !Quat.TryNormalize(head.Rotation, out Quat headRotation)) return;
            AvatarFrame af = AvatarFrame.Solve(head.Position, headRotation, head.Position, head.Position, _forward);
            _forward = af.Forward;
            Quat toAvatar = Quat.FromMat3(af.M);
            for (int hand = 0; hand < 2; hand++)
            {
                TrackerSample s = hand == 0 ? frame.Left : frame.Right;
                if (!s.Tracked || !s.Position.IsFinite || !Quat.TryNormalize(s.Rotation, out Quat device)) continue;
                Vec3 relative = af.M * (s.Position - head.Position) * inputScale;
                if (!_prior.TryLookup(hand, relative, out Quat mean, out float weight)) continue;
                Quat q = (toAvatar * device).Conjugate * mean;
                double w = weight * dt;
                int o = hand * 16;
                double x = q.X, y = q.Y, z = q.Z, u = q.W;
                _k[o + 0] += w * x * x; _k[o + 1] += w * x * y; _k[o + 2] += w * x * z; _k[o + 3] += w * x * u;
                _k[o + 5] += w * y * y; _k[o + 6] += w * y * z; _k[o + 7] += w * y * u;
                _k[o + 10] += w * z * z; _k[o + 11] += w * z * u;
                _k[o + 15] += w * u * u;
                _k[o + 4] = _k[o + 1]; _k[o + 8] = _k[o + 2]; _k[o + 12] = _k[o + 3];
                _k[o + 9] = _k[o + 6]; _k[o + 13] = _k[o + 7]; _k[o + 14] = _k[o + 11];
                _evidence[hand] += (float)w;
                if (_evidence[hand] >= ReadySeconds) Solve(hand);
            }
        }

        /// <summary>Right-multiplies each controller rotation by its current <see cref="Offset"/>.</summary>
        public void Apply(ref TrackerFrame frame)
        {
            frame.Left.Rotation = frame.Left.Rotation * Offset(0);
            frame.Right.Rotation = frame.Right.Rotation * Offset(1);
        }

        // Power iteration on the positive semi-definite K: from the last estimate it needs a few
        // steps a frame; the first solve starts from K's largest diagonal entry's column, which is
        // never orthogonal to the top eigenvector.
        void Solve(int hand)
        {
            int o = hand * 16;
            double v0, v1, v2, v3;
            int iterations;
            if (_solved[hand])
            {
                Quat e = _estimate[hand];
                v0 = e.X; v1 = e.Y; v2 = e.Z; v3 = e.W;
                iterations = Iterations;
            }
            else
            {
                int best = 0;
                for (int i = 1; i < 4; i++) if (_k[o + i * 5] > _k[o + best * 5]) best = i;
                v0 = _k[o + best]; v1 = _k[o + 4 + best]; v2 = _k[o + 8 + best]; v3 = _k[o + 12 + best];
                iterations = FirstIterations;
            }
            for (int it = 0; it < iterations; it++)
            {
                double a = _k[o + 0] * v0 + _k[o + 1] * v1 + _k[o + 2] * v2 + _k[o + 3] * v3;
                double b = _k[o + 4] * v0 + _k[o + 5] * v1 + _k[o + 6] * v2 + _k[o + 7] * v3;
                double c = _k[o + 8] * v0 + _k[o + 9] * v1 + _k[o + 10] * v2 + _k[o + 11] * v3;
                double d = _k[o + 12] * v0 + _k[o + 13] * v1 + _k[o + 14] * v2 + _k[o + 15] * v3;
                double n = Math.Sqrt(a * a + b * b + c * c + d * d);
                if (!(n > 1e-30) || double.IsInfinity(n)) return;
                v0 = a / n; v1 = b / n; v2 = c / n; v3 = d / n;
            }
            if (v3 < 0) { v0 = -v0; v1 = -v1; v2 = -v2; v3 = -v3; }
            _estimate[hand] = new Quat((float)v0, (float)v1, (float)v2, (float)v3).Normalized;
            _solved[hand] = true;
        }
    }
}
