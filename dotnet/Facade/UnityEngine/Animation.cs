using UnityEngine.Internal.Facade;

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

    public class Avatar : Object
    {
        public bool isValid => throw F.X();
        public bool isHuman => throw F.X();
        // avatar driver (rest pose from the Humanoid definition)
        public HumanDescription humanDescription => throw F.X();
    }

    public class Animator : Behaviour
    {
        public Avatar avatar { get => throw F.X(); set => throw F.X(); }
        public bool isHuman => throw F.X();
        public bool applyRootMotion { get => throw F.X(); set => throw F.X(); }
        public Transform GetBoneTransform(HumanBodyBones humanBoneId) => throw F.X();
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
        public bool useDefaultValues { get => throw F.X(); set => throw F.X(); }
    }

    public struct HumanBone
    {
        public HumanLimit limit;
        public string boneName { get => throw F.X(); set => throw F.X(); }
        public string humanName { get => throw F.X(); set => throw F.X(); }
    }

    public struct HumanDescription
    {
        public HumanBone[] human;
        public SkeletonBone[] skeleton;
        public float upperArmTwist { get => throw F.X(); set => throw F.X(); }
        public float lowerArmTwist { get => throw F.X(); set => throw F.X(); }
        public float upperLegTwist { get => throw F.X(); set => throw F.X(); }
        public float lowerLegTwist { get => throw F.X(); set => throw F.X(); }
        public float armStretch { get => throw F.X(); set => throw F.X(); }
        public float legStretch { get => throw F.X(); set => throw F.X(); }
        public float feetSpacing { get => throw F.X(); set => throw F.X(); }
        public bool hasTranslationDoF { get => throw F.X(); set => throw F.X(); }
    }

    public class AvatarBuilder
    {
        public static Avatar BuildHumanAvatar(GameObject go, HumanDescription humanDescription) => throw F.X();
    }

    public class HumanTrait
    {
        public static string[] BoneName => throw F.X();
    }
}
