using System;
using System.Collections.Generic;

namespace UnityEngine
{
    public enum HumanBodyBones
    {
        Hips = 0, LeftUpperLeg = 1, RightUpperLeg = 2, LeftLowerLeg = 3, RightLowerLeg = 4, LeftFoot = 5,
        RightFoot = 6, Spine = 7, Chest = 8, Neck = 9, Head = 10, LeftShoulder = 11, RightShoulder = 12,
        LeftUpperArm = 13, RightUpperArm = 14, LeftLowerArm = 15, RightLowerArm = 16, LeftHand = 17,
        RightHand = 18, LeftToes = 19, RightToes = 20, LeftEye = 21, RightEye = 22, Jaw = 23,
        LeftThumbProximal = 24, LeftThumbIntermediate = 25, LeftThumbDistal = 26,
        LeftIndexProximal = 27, LeftIndexIntermediate = 28, LeftIndexDistal = 29,
        LeftMiddleProximal = 30, LeftMiddleIntermediate = 31, LeftMiddleDistal = 32,
        LeftRingProximal = 33, LeftRingIntermediate = 34, LeftRingDistal = 35,
        LeftLittleProximal = 36, LeftLittleIntermediate = 37, LeftLittleDistal = 38,
        RightThumbProximal = 39, RightThumbIntermediate = 40, RightThumbDistal = 41,
        RightIndexProximal = 42, RightIndexIntermediate = 43, RightIndexDistal = 44,
        RightMiddleProximal = 45, RightMiddleIntermediate = 46, RightMiddleDistal = 47,
        RightRingProximal = 48, RightRingIntermediate = 49, RightRingDistal = 50,
        RightLittleProximal = 51, RightLittleIntermediate = 52, RightLittleDistal = 53,
        UpperChest = 54, LastBone = 55,
    }

    // An Avatar as AvatarBuilder makes it: the human description, copied, and whether its human
    // bones were all found below the GameObject (BEHAVIOUR.md, "Humanoid").
    public class Avatar : Object
    {
        internal HumanDescription m_Description;
        internal bool m_Valid, m_Human;

        public bool isValid => ((Avatar)Alive()).m_Valid;
        public bool isHuman => ((Avatar)Alive()).m_Human;
        // avatar driver (rest pose from the Humanoid definition)
        public HumanDescription humanDescription => Copy(((Avatar)Alive()).m_Description);

        internal static HumanDescription Copy(HumanDescription d)
        {
            d.human = d.human != null ? (HumanBone[])d.human.Clone() : null;
            d.skeleton = d.skeleton != null ? (SkeletonBone[])d.skeleton.Clone() : null;
            return d;
        }
    }

    // GetBoneTransform follows the Avatar's human bone names to the Transforms of that name below
    // the Animator (bound when the Avatar is assigned, as Animator.Rebind does).
    public class Animator : Behaviour
    {
        Avatar m_Avatar;
        Transform[] m_Bones;

        public Avatar avatar
        {
            get => ((Animator)Alive()).m_Avatar;
            set { Alive(); m_Avatar = value; m_Bones = null; }
        }

        public bool isHuman => m_Avatar != null && m_Avatar.isHuman;
        public bool applyRootMotion { get; set; }

        public Transform GetBoneTransform(HumanBodyBones humanBoneId)
        {
            Alive();
            if (humanBoneId < 0 || humanBoneId >= HumanBodyBones.LastBone)
                throw new IndexOutOfRangeException("humanBoneId must be between 0 and " + HumanBodyBones.LastBone);
            if (!isHuman || !m_Avatar.isValid) return null;
            if (m_Bones == null) m_Bones = Bind(m_Avatar.m_Description, transform);
            Transform t = m_Bones[(int)humanBoneId];
            return t != null ? t : null; // a stripped or destroyed bone is null
        }

        internal static Transform[] Bind(HumanDescription d, Transform root)
        {
            var bones = new Transform[(int)HumanBodyBones.LastBone];
            string[] names = HumanTrait.BoneName;
            if (d.human == null) return bones;
            foreach (HumanBone hb in d.human)
            {
                int id = Array.IndexOf(names, hb.humanName);
                if (id >= 0) bones[id] = Find(root, hb.boneName);
            }
            return bones;
        }

        internal static Transform Find(Transform t, string name)
        {
            if (t.name == name) return t;
            for (int i = 0; i < t.childCount; i++)
            {
                Transform found = Find(t.GetChild(i), name);
                if (found != null) return found;
            }
            return null;
        }
    }

    public struct SkeletonBone
    {
        public string name;
        public Vector3 position;
        public Quaternion rotation;
        public Vector3 scale;
    }

    public struct HumanLimit
    {
        int m_UseDefaultValues;
        public bool useDefaultValues { get => m_UseDefaultValues != 0; set => m_UseDefaultValues = value ? 1 : 0; }
    }

    public struct HumanBone
    {
        string m_BoneName;
        string m_HumanName;
        public HumanLimit limit;
        public string boneName { get => m_BoneName; set => m_BoneName = value; }
        public string humanName { get => m_HumanName; set => m_HumanName = value; }
    }

    public struct HumanDescription
    {
        public HumanBone[] human;
        public SkeletonBone[] skeleton;
        internal float m_ArmTwist, m_ForeArmTwist, m_UpperLegTwist, m_LegTwist, m_ArmStretch, m_LegStretch, m_FeetSpacing;
        internal bool m_HasTranslationDoF;
        public float upperArmTwist { get => m_ArmTwist; set => m_ArmTwist = value; }
        public float lowerArmTwist { get => m_ForeArmTwist; set => m_ForeArmTwist = value; }
        public float upperLegTwist { get => m_UpperLegTwist; set => m_UpperLegTwist = value; }
        public float lowerLegTwist { get => m_LegTwist; set => m_LegTwist = value; }
        public float armStretch { get => m_ArmStretch; set => m_ArmStretch = value; }
        public float legStretch { get => m_LegStretch; set => m_LegStretch = value; }
        public float feetSpacing { get => m_FeetSpacing; set => m_FeetSpacing = value; }
        public bool hasTranslationDoF { get => m_HasTranslationDoF; set => m_HasTranslationDoF = value; }
    }

    public class AvatarBuilder
    {
        // Valid when every required human bone is mapped and each mapped bone is found below go.
        public static Avatar BuildHumanAvatar(GameObject go, HumanDescription humanDescription)
        {
            if (go == null) throw new ArgumentNullException(nameof(go));
            var avatar = new Avatar { m_Description = Avatar.Copy(humanDescription), m_Human = true };
            Transform[] bones = Animator.Bind(humanDescription, go.transform);
            bool valid = true;
            if (humanDescription.human != null)
                foreach (HumanBone hb in humanDescription.human)
                    if (Animator.Find(go.transform, hb.boneName) == null) valid = false;
            foreach (HumanBodyBones required in HumanTrait.Required)
                if (bones[(int)required] == null) valid = false;
            avatar.m_Valid = valid;
            if (!valid) Debug.LogError("AvatarBuilder: the human description of '" + go.name + "' does not map every required bone to a Transform below it");
            return avatar;
        }
    }

    public class HumanTrait
    {
        static readonly string[] s_BoneName =
        {
            "Hips", "LeftUpperLeg", "RightUpperLeg", "LeftLowerLeg", "RightLowerLeg", "LeftFoot", "RightFoot",
            "Spine", "Chest", "Neck", "Head", "LeftShoulder", "RightShoulder", "LeftUpperArm", "RightUpperArm",
            "LeftLowerArm", "RightLowerArm", "LeftHand", "RightHand", "LeftToes", "RightToes", "LeftEye", "RightEye", "Jaw",
            "Left Thumb Proximal", "Left Thumb Intermediate", "Left Thumb Distal",
            "Left Index Proximal", "Left Index Intermediate", "Left Index Distal",
            "Left Middle Proximal", "Left Middle Intermediate", "Left Middle Distal",
            "Left Ring Proximal", "Left Ring Intermediate", "Left Ring Distal",
            "Left Little Proximal", "Left Little Intermediate", "Left Little Distal",
            "Right Thumb Proximal", "Right Thumb Intermediate", "Right Thumb Distal",
            "Right Index Proximal", "Right Index Intermediate", "Right Index Distal",
            "Right Middle Proximal", "Right Middle Intermediate", "Right Middle Distal",
            "Right Ring Proximal", "Right Ring Intermediate", "Right Ring Distal",
            "Right Little Proximal", "Right Little Intermediate", "Right Little Distal",
            "UpperChest",
        };

        // HumanTrait.RequiredBone: the 15 bones a Humanoid Avatar cannot do without.
        internal static readonly HumanBodyBones[] Required =
        {
            HumanBodyBones.Hips, HumanBodyBones.LeftUpperLeg, HumanBodyBones.RightUpperLeg, HumanBodyBones.LeftLowerLeg,
            HumanBodyBones.RightLowerLeg, HumanBodyBones.LeftFoot, HumanBodyBones.RightFoot, HumanBodyBones.Spine,
            HumanBodyBones.Head, HumanBodyBones.LeftUpperArm, HumanBodyBones.RightUpperArm, HumanBodyBones.LeftLowerArm,
            HumanBodyBones.RightLowerArm, HumanBodyBones.LeftHand, HumanBodyBones.RightHand,
        };

        public static string[] BoneName => (string[])s_BoneName.Clone();
    }

    // "Optimize Game Objects" at run time: the bones' GameObjects are removed (the Animator keeps
    // them internally), except the ones named in exposedTransforms, which move to the root.
    public class AnimatorUtility
    {
        public static void OptimizeTransformHierarchy(GameObject go, string[] exposedTransforms)
        {
            var keep = new HashSet<string>(exposedTransforms ?? Array.Empty<string>());
            Transform root = go.transform;
            var stripped = new List<Transform>();
            var exposed = new List<Transform>();
            Collect(root, keep, stripped, exposed);
            foreach (Transform t in exposed) t.SetParent(root, true);
            foreach (Transform t in stripped) if (t != null) Object.DestroyImmediate(t.gameObject);
        }

        static void Collect(Transform t, HashSet<string> keep, List<Transform> stripped, List<Transform> exposed)
        {
            for (int i = 0; i < t.childCount; i++)
            {
                Transform c = t.GetChild(i);
                if (keep.Contains(c.name)) exposed.Add(c);
                Collect(c, keep, stripped, exposed);
                if (t == t.root) stripped.Add(c);
            }
        }
    }
}
