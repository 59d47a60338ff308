namespace GeoPose.Core.Tests.Avatar
{
    /// <summary>Rigs written out by hand for the driver tests.</summary>
    static class TestRigs
    {
        /// <summary>
        /// The layout of the Unity tests' procedural Humanoid (ProceduralHumanoid, 1.75 m): T-pose,
        /// every rest rotation identity, hips at 0.95, head at 1.57, ankles at 0.06, with toes that
        /// only follow the feet. Bone order: hips, spine, chest, upper chest, neck, head, left
        /// shoulder, upper arm, lower arm, hand, right ditto, left upper leg, lower leg, foot, toes,
        /// right ditto.
        /// </summary>
        public static RigDescription Procedural(float scale = 1f)
        {
            string[] names =
            {
                "Hips", "Spine", "Chest", "UpperChest", "Neck", "Head",
                "LeftShoulder", "LeftUpperArm", "LeftLowerArm", "LeftHand",
                "RightShoulder", "RightUpperArm", "RightLowerArm", "RightHand",
                "LeftUpperLeg", "LeftLowerLeg", "LeftFoot", "LeftToes",
                "RightUpperLeg", "RightLowerLeg", "RightFoot", "RightToes",
            };
            int[] parents = { -1, 0, 1, 2, 3, 4, 3, 6, 7, 8, 3, 10, 11, 12, 0, 14, 15, 16, 0, 18, 19, 20 };
            Vec3[] local =
            {
                new Vec3(0f, 0.95f, 0f), new Vec3(0f, 0.10f, 0f), new Vec3(0f, 0.15f, 0f), new Vec3(0f, 0.15f, 0f),
                new Vec3(0f, 0.12f, 0f), new Vec3(0f, 0.10f, 0f),
                new Vec3(-0.04f, 0.08f, 0f), new Vec3(-0.13f, 0f, 0f), new Vec3(-0.28f, 0f, 0f), new Vec3(-0.25f, 0f, 0f),
                new Vec3(0.04f, 0.08f, 0f), new Vec3(0.13f, 0f, 0f), new Vec3(0.28f, 0f, 0f), new Vec3(0.25f, 0f, 0f),
                new Vec3(-0.09f, -0.05f, 0f), new Vec3(0f, -0.42f, 0f), new Vec3(0f, -0.42f, 0f), new Vec3(0f, -0.05f, 0.13f),
                new Vec3(0.09f, -0.05f, 0f), new Vec3(0f, -0.42f, 0f), new Vec3(0f, -0.42f, 0f), new Vec3(0f, -0.05f, 0.13f),
            };
            var positions = new Vec3[names.Length];
            var rotations = new Quat[names.Length];
            for (int i = 0; i < names.Length; i++)
            {
                positions[i] = (parents[i] < 0 ? Vec3.Zero : positions[parents[i]]) + local[i] * scale;
                rotations[i] = Quat.Identity;
            }
            // slots: canonical joints 0..17, then the hands
            int[] slots = { 0, 1, 2, 3, 4, 5, 6, 7, 8, 10, 11, 12, 14, 15, 18, 19, 16, 20, 9, 13 };
            return new RigDescription(names, parents, positions, rotations, slots);
        }
    }
}
