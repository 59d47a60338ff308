namespace GeoPose.Core
{
    /// <summary>
    /// Retargeting from the canonical skeleton to any rig through the rig's own T-pose.
    /// A canonical global rotation of identity means "T-pose facing +Z" (conventions.md). A rig
    /// bone's rest rotation relative to the rig root, captured while the rig stands in its T-pose
    /// facing the root's +Z, is therefore exactly what identity must produce. So
    /// <c>boneWorld = space * canonicalGlobal * restRelative</c>, where <c>space</c> carries the
    /// tracking space to world. No per-bone axis mapping is needed.
    /// </summary>
    internal static class RetargetMath
    {
        /// <summary>The bone's rest rotation relative to the rig root (captured once, at T-pose).</summary>
        public static Quat RestRelative(Quat rootRestWorld, Quat boneRestWorld) =>
            (SolverMath.Inverse(rootRestWorld) * boneRestWorld).Normalized;

        /// <summary>The bone's world rotation for a predicted canonical global rotation.</summary>
        public static Quat BoneWorld(Quat trackingToWorld, Quat canonicalGlobal, Quat restRelative) =>
            (trackingToWorld * canonicalGlobal * restRelative).Normalized;

        /// <summary>
        /// The canonical global rotation a bone has when its world rotation is <paramref name="boneWorld"/>:
        /// the inverse of <see cref="BoneWorld"/> (used by tests and by the recorder's ground truth).
        /// </summary>
        public static Quat CanonicalFromBone(Quat trackingToWorld, Quat boneWorld, Quat restRelative) =>
            (SolverMath.Inverse(trackingToWorld) * boneWorld * SolverMath.Inverse(restRelative)).Normalized;
    }
}
