namespace GeoPose.Core
{
    /// <summary>The 22-point skeleton of conventions.md: names, parents and default offsets, in Y order.</summary>
    public static class CanonicalSkeleton
    {
        /// <summary>Joints with a predicted rotation (indices 0..17).</summary>
        public const int RotationJointCount = 18;
        /// <summary>All points including the four end points (indices 18..21).</summary>
        public const int PointCount = 22;

        /// <summary>Point names; the first 18 are the rotation joints in Y order.</summary>
        public static readonly string[] Names =
        {
            "pelvis", "spine1", "spine2", "spine3", "neck", "head",
            "left_collar", "left_shoulder", "left_elbow",
            "right_collar", "right_shoulder", "right_elbow",
            "left_hip", "left_knee", "right_hip", "right_knee", "left_ankle", "right_ankle",
            "left_wrist", "right_wrist", "left_toe", "right_toe",
        };

        /// <summary>Parent of each point (-1 for the pelvis).</summary>
        public static readonly int[] Parents =
        {
            -1, 0, 1, 2, 3, 4,
            3, 6, 7,
            3, 9, 10,
            0, 12, 0, 14, 13, 15,
            8, 11, 16, 17,
        };

        /// <summary>
        /// Default rest offsets (metres, parent frame, T-pose facing +Z; left is -X): the reference adult
        /// of the training data, about 1.70 m standing, pelvis 0.966 m and the HMD point 1.60 m above
        /// the toes. The same numbers as Training~'s skeleton.REFERENCE_OFFSETS, which
        /// golden-frame.json carries and GoldenFrameTests compares with these: one definition, copied
        /// here so the runtime reads no file. Only used until a rig or a clip supplies its own, and by tests.
        /// </summary>
        public static readonly Vec3[] DefaultOffsets =
        {
            new Vec3(0f, 0f, 0f),              // pelvis (root, unused)
            new Vec3(0f, 0.123f, 0.027f),      // spine1
            new Vec3(0f, 0.132f, 0f),          // spine2
            new Vec3(0f, 0.112f, 0f),          // spine3
            new Vec3(0f, 0.093f, 0f),          // neck
            new Vec3(0f, 0.091f, 0f),          // head
            new Vec3(0f, 0.002f, 0f),          // left_collar
            new Vec3(-0.218f, 0f, 0f),         // left_shoulder
            new Vec3(-0.283f, 0f, 0f),         // left_elbow
            new Vec3(0f, 0.002f, 0f),          // right_collar
            new Vec3(0.218f, 0f, 0f),          // right_shoulder
            new Vec3(0.283f, 0f, 0f),          // right_elbow
            new Vec3(-0.086f, -0.1f, 0.041f),  // left_hip
            new Vec3(0f, -0.405f, 0f),         // left_knee
            new Vec3(0.086f, -0.1f, 0.041f),   // right_hip
            new Vec3(0f, -0.405f, 0f),         // right_knee
            new Vec3(0f, -0.434f, 0f),         // left_ankle
            new Vec3(0f, -0.434f, 0f),         // right_ankle
            new Vec3(-0.186f, 0f, 0f),         // left_wrist
            new Vec3(0.186f, 0f, 0f),          // right_wrist
            new Vec3(0f, -0.027f, 0.136f),     // left_toe
            new Vec3(0f, -0.027f, 0.136f),     // right_toe
        };

        /// <summary>
        /// Where the reference adult's ankles stand above the floor, metres (Training~'s
        /// skeleton.REFERENCE_ANKLE_HEIGHT, which golden-frame.json carries): the median standing ankle
        /// of the training data. A mocap ankle is a joint centre and the toe point the ball of the
        /// foot, so a skeleton stood on its toe point stands its ankles 5-6 cm lower than the
        /// network's legs reach; <see cref="RigDescription.FromSkeleton"/> stands its rigs on this.
        /// </summary>
        public const float DefaultAnkleHeight = 0.085f;

        /// <summary>
        /// A standing player's eye (HMD) height over the eye height of their own rest pose stood on
        /// <see cref="DefaultAnkleHeight"/> (Training~'s skeleton.STANDING_EYE_SHARE, which
        /// golden-frame.json carries): the median over the still, upright stretches of the training
        /// clips, 0.96-0.97 in each of CMU, HDM05 and ReActIdle. People stand a few percent below
        /// their rest pose (head forward, spine curved, knees not locked), so a rig whose rest eye
        /// is put at the user's standing eye is that much smaller than the user, and its legs are
        /// short of the network's pelvis; <see cref="RigDescription.StandingEyeHeight"/> applies it.
        /// </summary>
        public const float StandingEyeShare = 0.967f;
    }
}
