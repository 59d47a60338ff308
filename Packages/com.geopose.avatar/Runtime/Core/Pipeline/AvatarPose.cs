using System;

namespace GeoPose.Core
{
    /// <summary>
    /// One avatar's output pose in tracking space: the pelvis world pose, the global rotations of
    /// the rotation joints (identity = canonical T-pose facing +Z) and the positions of all points.
    /// Preallocated and overwritten in place each step; always finite.
    /// </summary>
    public sealed class AvatarPose
    {
        /// <summary>Pelvis position, metres.</summary>
        public Vec3 PelvisPosition;
        /// <summary>Pelvis rotation.</summary>
        public Quat PelvisRotation = Quat.Identity;
        /// <summary>Global rotations of the rotation joints (18 for the canonical skeleton), as quaternions.</summary>
        public readonly Quat[] GlobalRotations;
        /// <summary>The same as matrices.</summary>
        public readonly Mat3[] GlobalMatrices;
        /// <summary>Positions of all points (22 for the canonical skeleton).</summary>
        public readonly Vec3[] Positions;
        /// <summary>The pipeline's clock at this pose, seconds: 0 at the avatar's first frame, then the input's time deltas (garbage stamps and gaps absorbed).</summary>
        public double Time;
        /// <summary>How many model steps produced poses so far (0: this is the rest pose).</summary>
        public long Steps;
        /// <summary>True when the last step kept the previous pose (model output unusable, nothing tracked yet).</summary>
        public bool Held;

        /// <summary>Creates a pose for a skeleton, set to its rest pose standing on the floor at the origin.</summary>
        public AvatarPose(Skeleton skeleton)
        {
            if (skeleton == null) throw new ArgumentNullException(nameof(skeleton));
            GlobalRotations = new Quat[skeleton.RotationJointCount];
            GlobalMatrices = new Mat3[skeleton.RotationJointCount];
            Positions = new Vec3[skeleton.PointCount];
            SetRest(skeleton);
        }

        /// <summary>Rest pose (all identities) with the lowest point on the floor under the origin.</summary>
        public void SetRest(Skeleton skeleton)
        {
            var locals = new Mat3[skeleton.RotationJointCount];
            for (int i = 0; i < locals.Length; i++) locals[i] = Mat3.Identity;
            ForwardKinematics.Solve(skeleton, Vec3.Zero, Mat3.Identity, locals, GlobalMatrices, Positions);
            float minY = 0f;
            for (int i = 0; i < Positions.Length; i++) minY = Math.Min(minY, Positions[i].Y);
            Vec3 lift = new Vec3(0f, -minY, 0f);
            for (int i = 0; i < Positions.Length; i++) Positions[i] += lift;
            for (int i = 0; i < GlobalRotations.Length; i++) GlobalRotations[i] = Quat.Identity;
            PelvisPosition = Positions[0];
            PelvisRotation = Quat.Identity;
            Steps = 0;
            Held = true;
        }

        /// <summary>Copies another pose of the same skeleton into this one (allocation-free).</summary>
        public void CopyFrom(AvatarPose other)
        {
            PelvisPosition = other.PelvisPosition; PelvisRotation = other.PelvisRotation;
            Array.Copy(other.GlobalRotations, GlobalRotations, GlobalRotations.Length);
            Array.Copy(other.GlobalMatrices, GlobalMatrices, GlobalMatrices.Length);
            Array.Copy(other.Positions, Positions, Positions.Length);
            Time = other.Time; Steps = other.Steps; Held = other.Held;
        }
    }
}
