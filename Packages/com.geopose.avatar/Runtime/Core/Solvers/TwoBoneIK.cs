using System;

namespace GeoPose.Core
{
    /// <summary>
    /// Analytic two-bone IK (upper/lower arm or leg): the chain root stays put, the lower bone bends
    /// so the tip reaches the target (clamped to the chain's reach), and the bend plane turns about
    /// the root-target axis towards the hint (the elbow or knee direction). Pure and allocation-free.
    /// </summary>
    internal static class TwoBoneIK
    {
        /// <summary>
        /// Computes world-space rotation deltas. Apply them as
        /// <c>upperWorld' = rootDelta * upperWorld</c> and <c>lowerWorld' = rootDelta * midDelta * lowerWorld</c>.
        /// Returns false (identity deltas) for degenerate input: zero-length bones or non-finite points.
        /// </summary>
        /// <param name="root">The chain root (shoulder / hip) position.</param>
        /// <param name="mid">The middle joint (elbow / knee) position.</param>
        /// <param name="tip">The end (wrist / ankle) position.</param>
        /// <param name="target">Where the tip should go.</param>
        /// <param name="hint">A point the middle joint should bend towards.</param>
        /// <param name="rootDelta">World rotation to pre-multiply onto the upper bone (and the lower one).</param>
        /// <param name="midDelta">World rotation at the middle joint, applied under rootDelta to the lower bone.</param>
        public static bool Solve(Vec3 root, Vec3 mid, Vec3 tip, Vec3 target, Vec3 hint, out Quat rootDelta, out Quat midDelta)
        {
            rootDelta = Quat.Identity;
            midDelta = Quat.Identity;
            if (!root.IsFinite || !mid.IsFinite || !tip.IsFinite || !target.IsFinite || !hint.IsFinite) return false;
            Vec3 u = root - mid, v = tip - mid;
            float a = u.Length, b = v.Length;
            if (!(a > 1e-5f) || !(b > 1e-5f)) return false;

            // 1. Bend: the interior angle at the middle joint that puts the tip at distance c.
            float c = MathUtil.Clamp((target - root).Length, Math.Abs(a - b) + 1e-4f, a + b - 1e-4f);
            float cosWanted = MathUtil.Clamp((a * a + b * b - c * c) / (2f * a * b), -1f, 1f);
            float wanted = (float)Math.Acos(cosWanted);
            float current = SolverMath.Angle(u, v);
            Vec3 axis = Vec3.Cross(u, v);
            if (axis.LengthSquared < 1e-10f)
            {
                // Straight chain: bend in the plane of the hint (any perpendicular axis as a last resort).
                axis = Vec3.Cross(u, hint - mid);
                if (axis.LengthSquared < 1e-10f) axis = Vec3.Cross(u, Vec3.UnitY);
                if (axis.LengthSquared < 1e-10f) axis = Vec3.Cross(u, Vec3.UnitX);
            }
            axis = SolverMath.NormalizeOr(axis, Vec3.UnitX);
            // Rotating v about cross(u, v) by a positive angle moves it away from u (opens the joint).
            midDelta = Quat.AngleAxis((wanted - current) * (180f / (float)Math.PI), axis);
            Vec3 bentTip = mid + midDelta * v;

            // 2. Swing the whole chain so the tip points at the target.
            Quat swing = SolverMath.FromTo(bentTip - root, target - root);
            Vec3 swungMid = root + swing * (mid - root);

            // 3. Twist about the root-target axis so the middle joint faces the hint.
            Vec3 d = SolverMath.NormalizeOr(target - root, Vec3.Zero);
            Quat twist = Quat.Identity;
            if (d.LengthSquared > 0f)
            {
                Vec3 e = swungMid - root; e = e - d * Vec3.Dot(e, d);
                Vec3 h = hint - root; h = h - d * Vec3.Dot(h, d);
                if (e.LengthSquared > 1e-8f && h.LengthSquared > 1e-8f) twist = SolverMath.FromTo(e, h);
            }
            rootDelta = (twist * swing).Normalized;
            midDelta = midDelta.Normalized;
            return rootDelta.IsFinite && midDelta.IsFinite;
        }
    }
}
