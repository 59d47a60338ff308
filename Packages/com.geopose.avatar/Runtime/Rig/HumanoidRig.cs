using System.Collections.Generic;
using GeoPose.Core;
using UnityEngine;

namespace GeoPose.Avatar
{
    /// <summary>
    /// A Humanoid Animator described for the avatar driver (<see cref="RigDescription"/>): the
    /// bones Unity's Humanoid maps to the canonical joints and the hands, and their rest pose taken
    /// from the Avatar's human description (<c>Avatar.humanDescription.skeleton</c>: the pose the
    /// Avatar was configured in, its T-pose), not from whatever pose the rig is in now. Bones the
    /// rig lacks (UpperChest, Neck, Shoulders are optional in Unity's Humanoid) are left out: their
    /// children hang from the nearest mapped ancestor.
    /// </summary>
    internal static class HumanoidRig
    {
        /// <summary>The Humanoid bone of each driver slot: the canonical joints (conventions.md order), then the hands.</summary>
        public static readonly HumanBodyBones[] SlotBones =
        {
            HumanBodyBones.Hips, HumanBodyBones.Spine, HumanBodyBones.Chest, HumanBodyBones.UpperChest,
            HumanBodyBones.Neck, HumanBodyBones.Head,
            HumanBodyBones.LeftShoulder, HumanBodyBones.LeftUpperArm, HumanBodyBones.LeftLowerArm,
            HumanBodyBones.RightShoulder, HumanBodyBones.RightUpperArm, HumanBodyBones.RightLowerArm,
            HumanBodyBones.LeftUpperLeg, HumanBodyBones.LeftLowerLeg,
            HumanBodyBones.RightUpperLeg, HumanBodyBones.RightLowerLeg,
            HumanBodyBones.LeftFoot, HumanBodyBones.RightFoot,
            HumanBodyBones.LeftHand, HumanBodyBones.RightHand,
        };

        /// <summary>
        /// The problem of a Humanoid whose bones have no Transforms: its model was imported with Rig >
        /// Optimize Game Objects, which strips the bones' GameObjects (GetBoneTransform returns null).
        /// </summary>
        public const string StrippedBonesProblem =
            "the Animator's bones have no Transforms: the model was imported with Rig > Optimize Game Objects, which removes them. " +
            "Select the model asset, untick Rig > Optimize Game Objects and press Apply (GeoPose Avatar writes every Humanoid bone's Transform)";

        /// <summary>True for a valid Humanoid whose hips have no Transform ("Optimize Game Objects" on its model).</summary>
        public static bool BonesStripped(Animator animator)
        {
            if (animator == null) return false;
            UnityEngine.Avatar avatar = animator.avatar;
            return avatar != null && avatar.isHuman && avatar.isValid && animator.GetBoneTransform(HumanBodyBones.Hips) == null;
        }

        /// <summary>
        /// Describes the rig. Returns null and a problem (the missing bone, an invalid Avatar) when it
        /// cannot be driven. <paramref name="bones"/>[i] is the Transform of rig bone i. The rest
        /// positions are in the Animator transform's space times its local scale (world metres for
        /// an unscaled parent), feet on its y = 0.
        /// </summary>
        public static RigDescription Describe(Animator animator, out Transform[] bones, out string problem)
        {
            bones = null;
            if (animator == null) { problem = "no Animator"; return null; }
            UnityEngine.Avatar avatar = animator.avatar;
            if (avatar == null || !avatar.isHuman || !avatar.isValid) { problem = "the Animator has no valid Humanoid Avatar"; return null; }
            if (BonesStripped(animator)) { problem = StrippedBonesProblem; return null; }
            Transform root = animator.transform;

            // The mapped transforms, parents first (by depth below the root).
            var list = new List<Transform>();
            var slotOf = new Dictionary<Transform, int>();
            for (int s = 0; s < SlotBones.Length; s++)
            {
                Transform t = animator.GetBoneTransform(SlotBones[s]);
                if (t == null || slotOf.ContainsKey(t)) continue;
                slotOf[t] = s;
                list.Add(t);
            }
            list.Sort((a, b) => Depth(a, root).CompareTo(Depth(b, root)));

            // Rest locals from the human description; a transform it does not list keeps its current local pose.
            var rest = new Dictionary<string, SkeletonBone>();
            SkeletonBone[] skeleton = avatar.humanDescription.skeleton;
            if (skeleton != null) foreach (var sb in skeleton) if (sb.name != null && !rest.ContainsKey(sb.name)) rest[sb.name] = sb;
            bool fromDescription = rest.Count > 0;

            int n = list.Count;
            var names = new string[n];
            var parents = new int[n];
            var positions = new Vec3[n];
            var rotations = new Quat[n];
            var slots = new int[RigDescription.SlotCount];
            for (int s = 0; s < slots.Length; s++) slots[s] = -1;
            Vector3 rootScale = root.localScale;
            for (int i = 0; i < n; i++)
            {
                Transform t = list[i];
                names[i] = t.name;
                slots[slotOf[t]] = i;
                parents[i] = -1;
                for (Transform a = t.parent; a != null && a != root; a = a.parent)
                {
                    int k = list.IndexOf(a);
                    if (k >= 0) { parents[i] = k; break; }
                }
                RestInRoot(t, root, rest, rootScale, out positions[i], out rotations[i]);
            }
            bones = list.ToArray();
            try
            {
                var rig = new RigDescription(names, parents, positions, rotations, slots);
                problem = null;
                if (!fromDescription)
                    Debug.LogWarning("GeoPose: the Avatar of '" + animator.name + "' has no skeleton in its human description (made before Unity 2019.1?): its current pose is taken as its T-pose. Reimport the model to fix this.", animator);
                return rig;
            }
            catch (System.ArgumentException e)
            {
                problem = e.Message;
                bones = null;
                return null;
            }
        }

        static int Depth(Transform t, Transform root)
        {
            int d = 0;
            for (Transform a = t; a != null && a != root; a = a.parent) d++;
            return d;
        }

        // Composes the rest local poses from just below the root down to t (uniform scale assumed below the root).
        static void RestInRoot(Transform t, Transform root, Dictionary<string, SkeletonBone> rest, Vector3 rootScale, out Vec3 position, out Quat rotation)
        {
            var chain = new List<Transform>();
            for (Transform a = t; a != null && a != root; a = a.parent) chain.Add(a);
            Vec3 p = Vec3.Zero;
            Quat r = Quat.Identity;
            Vec3 scale = UnityConvert.ToCore(rootScale);
            for (int i = chain.Count - 1; i >= 0; i--)
            {
                Transform c = chain[i];
                Vector3 lp, ls; Quaternion lr;
                if (rest.TryGetValue(c.name, out SkeletonBone sb)) { lp = sb.position; lr = sb.rotation; ls = sb.scale; }
                else { lp = c.localPosition; lr = c.localRotation; ls = c.localScale; }
                p = p + r * new Vec3(lp.x * scale.X, lp.y * scale.Y, lp.z * scale.Z);
                r = (r * UnityConvert.ToCore(lr)).Normalized;
                scale = new Vec3(scale.X * Nonzero(ls.x), scale.Y * Nonzero(ls.y), scale.Z * Nonzero(ls.z));
            }
            position = p;
            rotation = r;
        }

        // A SkeletonBone written without a scale has (0, 0, 0): read that as 1.
        static float Nonzero(float s) => s == 0f ? 1f : s;
    }
}
