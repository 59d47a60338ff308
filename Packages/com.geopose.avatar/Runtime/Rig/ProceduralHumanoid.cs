using UnityEngine;

namespace GeoPose.Avatar
{
    /// <summary>
    /// Builds a Humanoid rig at run time from a plain transform hierarchy (AvatarBuilder), standing
    /// in T-pose facing +Z with its feet on y = 0: the PlayMode tests' rig and the multiplayer
    /// sample's avatars, so neither needs imported art. Proportions are a 1.75 m adult scaled to
    /// <c>height</c>. Bones only, no meshes: the Animation module (declared in package.json) is all
    /// it needs; the sample adds its own boxes (and with them the Physics module's colliders).
    /// </summary>
    internal static class ProceduralHumanoid
    {
        struct BoneDef
        {
            public HumanBodyBones Bone;
            public int Parent; // index into Defs, -1 = the rig root
            public Vector3 Local; // at 1.75 m
            public BoneDef(HumanBodyBones bone, int parent, float x, float y, float z) { Bone = bone; Parent = parent; Local = new Vector3(x, y, z); }
        }

        static readonly BoneDef[] Defs =
        {
            new BoneDef(HumanBodyBones.Hips, -1, 0f, 0.95f, 0f),              // 0
            new BoneDef(HumanBodyBones.Spine, 0, 0f, 0.10f, 0f),              // 1
            new BoneDef(HumanBodyBones.Chest, 1, 0f, 0.15f, 0f),              // 2
            new BoneDef(HumanBodyBones.UpperChest, 2, 0f, 0.15f, 0f),         // 3
            new BoneDef(HumanBodyBones.Neck, 3, 0f, 0.12f, 0f),               // 4
            new BoneDef(HumanBodyBones.Head, 4, 0f, 0.10f, 0f),               // 5
            new BoneDef(HumanBodyBones.LeftShoulder, 3, -0.04f, 0.08f, 0f),   // 6
            new BoneDef(HumanBodyBones.LeftUpperArm, 6, -0.13f, 0f, 0f),      // 7
            new BoneDef(HumanBodyBones.LeftLowerArm, 7, -0.28f, 0f, 0f),      // 8
            new BoneDef(HumanBodyBones.LeftHand, 8, -0.25f, 0f, 0f),          // 9
            new BoneDef(HumanBodyBones.RightShoulder, 3, 0.04f, 0.08f, 0f),   // 10
            new BoneDef(HumanBodyBones.RightUpperArm, 10, 0.13f, 0f, 0f),     // 11
            new BoneDef(HumanBodyBones.RightLowerArm, 11, 0.28f, 0f, 0f),     // 12
            new BoneDef(HumanBodyBones.RightHand, 12, 0.25f, 0f, 0f),         // 13
            new BoneDef(HumanBodyBones.LeftUpperLeg, 0, -0.09f, -0.05f, 0f),  // 14
            new BoneDef(HumanBodyBones.LeftLowerLeg, 14, 0f, -0.42f, 0f),     // 15
            new BoneDef(HumanBodyBones.LeftFoot, 15, 0f, -0.42f, 0f),         // 16
            new BoneDef(HumanBodyBones.LeftToes, 16, 0f, -0.05f, 0.13f),      // 17
            new BoneDef(HumanBodyBones.RightUpperLeg, 0, 0.09f, -0.05f, 0f),  // 18
            new BoneDef(HumanBodyBones.RightLowerLeg, 18, 0f, -0.42f, 0f),    // 19
            new BoneDef(HumanBodyBones.RightFoot, 19, 0f, -0.42f, 0f),        // 20
            new BoneDef(HumanBodyBones.RightToes, 20, 0f, -0.05f, 0.13f),     // 21
        };

        /// <summary>The rig's standing height at scale 1, metres.</summary>
        public const float ReferenceHeight = 1.75f;

        /// <summary>
        /// Creates the rig: a root GameObject with an Animator whose Humanoid Avatar was built from
        /// the hierarchy. Each bone's GameObject is named after its <see cref="HumanBodyBones"/>
        /// value and created in parent-before-child order.
        /// </summary>
        public static Animator Build(string name, float height = ReferenceHeight)
        {
            float s = height / ReferenceHeight;
            var root = new GameObject(name);
            var bones = new Transform[Defs.Length];
            for (int i = 0; i < Defs.Length; i++)
            {
                var go = new GameObject(Defs[i].Bone.ToString());
                bones[i] = go.transform;
                bones[i].SetParent(Defs[i].Parent < 0 ? root.transform : bones[Defs[i].Parent], false);
                bones[i].localPosition = Defs[i].Local * s;
                bones[i].localRotation = Quaternion.identity;
            }

            string[] humanNames = HumanTrait.BoneName;
            var human = new HumanBone[Defs.Length];
            for (int i = 0; i < Defs.Length; i++)
            {
                var hb = new HumanBone();
                hb.boneName = bones[i].name;
                hb.humanName = humanNames[(int)Defs[i].Bone];
                hb.limit.useDefaultValues = true;
                human[i] = hb;
            }
            var skeleton = new SkeletonBone[Defs.Length + 1];
            skeleton[0] = new SkeletonBone { name = root.name, position = Vector3.zero, rotation = Quaternion.identity, scale = Vector3.one };
            for (int i = 0; i < Defs.Length; i++)
                skeleton[i + 1] = new SkeletonBone { name = bones[i].name, position = bones[i].localPosition, rotation = Quaternion.identity, scale = Vector3.one };

            var description = new HumanDescription
            {
                human = human,
                skeleton = skeleton,
                upperArmTwist = 0.5f, lowerArmTwist = 0.5f, upperLegTwist = 0.5f, lowerLegTwist = 0.5f,
                armStretch = 0.05f, legStretch = 0.05f, feetSpacing = 0f, hasTranslationDoF = false,
            };
            UnityEngine.Avatar avatar = AvatarBuilder.BuildHumanAvatar(root, description);
            avatar.name = name + " Avatar";
            var animator = root.AddComponent<Animator>();
            animator.avatar = avatar;
            animator.applyRootMotion = false;
            return animator;
        }
    }
}
