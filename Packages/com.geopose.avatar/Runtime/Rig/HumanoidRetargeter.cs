using GeoPose.Core;
using UnityEngine;

namespace GeoPose.Avatar
{
    /// <summary>
    /// The Transform writer of a Humanoid rig (Animation Rigging style: <see cref="RigSolver"/> is
    /// the solver, <see cref="RigDescription"/> the data, this the engine side). It describes the
    /// rig once from the Avatar's human description (<see cref="HumanoidRig"/>) and per frame writes
    /// the solved world rotations of the mapped bones, the hips position and, when the rig is scaled
    /// to the user, the Animator transform's scale. Allocation-free per frame.
    /// </summary>
    public sealed class HumanoidRetargeter : IPoseRetargeter
    {
        readonly Transform _root;
        readonly Transform[] _bones;
        readonly Vector3 _baseScale;
        float _writtenScale = 1f;

        /// <summary>Describes the Animator's Humanoid now; check <see cref="Problem"/>.</summary>
        public HumanoidRetargeter(Animator animator)
        {
            Rig = HumanoidRig.Describe(animator, out _bones, out string problem);
            Problem = problem;
            if (Rig != null)
            {
                _root = animator.transform;
                _baseScale = _root.localScale;
            }
        }

        /// <inheritdoc/>
        public RigDescription Rig { get; }

        /// <inheritdoc/>
        public string Problem { get; }

        /// <summary>The Transform of each rig bone (rig bone order); null when the rig cannot be driven.</summary>
        public Transform Bone(int bone) => _bones?[bone];

        /// <inheritdoc/>
        public void Apply(RigPose pose, Transform trackingSpace)
        {
            if (Rig == null || pose == null || _root == null) return;
            Quat toWorld = trackingSpace != null ? UnityConvert.ToCore(trackingSpace.rotation) : Quat.Identity;
            Vec3 origin = trackingSpace != null ? UnityConvert.ToCore(trackingSpace.position) : Vec3.Zero;
            if (pose.Scale != _writtenScale && MathUtil.IsFinite(pose.Scale) && pose.Scale > 0f)
            {
                _root.localScale = _baseScale * pose.Scale;
                _writtenScale = pose.Scale;
            }
            // Parents first (the description's order), so a bone's world rotation is final when its children are set.
            for (int b = 0; b < _bones.Length; b++)
            {
                if (Rig.SlotOf(b) < 0) continue;
                _bones[b].rotation = UnityConvert.ToUnity((toWorld * pose.Rotations[b]).Normalized);
            }
            _bones[Rig.Hips].position = UnityConvert.ToUnity(toWorld * pose.HipsPosition + origin);
        }
    }
}
