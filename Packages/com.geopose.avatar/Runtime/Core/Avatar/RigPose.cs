using System;

namespace GeoPose.Core
{
    /// <summary>
    /// The rig as the user sees it for one frame, in tracking space (metres, floor at
    /// <see cref="RigSettings.FloorHeight"/>): every bone's global rotation and position, the hips
    /// position, the uniform scale the rig is drawn at, and the targets the solve aimed at (for
    /// measuring). A writer sets the rotations of the mapped bones and the hips position.
    /// Preallocated and overwritten in place; always finite.
    /// </summary>
    public sealed class RigPose
    {
        /// <summary>Global rotation of each rig bone (rig bone order).</summary>
        public readonly Quat[] Rotations;
        /// <summary>Position of each rig bone (bones outside the hips' subtree stay at their rest position times <see cref="Scale"/>).</summary>
        public readonly Vec3[] Positions;
        /// <summary>The hips bone's position.</summary>
        public Vec3 HipsPosition;
        /// <summary>Uniform scale of the rig relative to its description (1 unless <see cref="RigSettings.ScaleToUser"/>).</summary>
        public float Scale = 1f;
        /// <summary>Tracking heights to the rig's heights above the floor this frame (1 when the rig is scaled to the user): the map the head and wrist targets went through, for a measure of them.</summary>
        public float HeightMap = 1f;
        /// <summary>The rig's eye point (head bone plus the eye offset).</summary>
        public Vec3 EyePoint;
        /// <summary>Where the eye point was aimed: the HMD (mapped to the rig's heights when it keeps its size). Valid when <see cref="HeadTracked"/>.</summary>
        public Vec3 HeadTarget;
        /// <summary>The wrist targets implied by the controllers (the tracked point minus the controller-to-wrist offset). Valid when the side is tracked.</summary>
        public Vec3 LeftWristTarget, RightWristTarget;
        /// <summary>Whether the HMD / each controller was usable this frame.</summary>
        public bool HeadTracked, LeftTracked, RightTracked;
        /// <summary>Height of each sole above the floor (ankle bone minus the rig's ankle height), metres, signed.</summary>
        public float LeftSoleHeight, RightSoleHeight;
        /// <summary>Whether each foot is held on the floor by ground contact / foot lock this frame.</summary>
        public bool LeftFootGrounded, RightFootGrounded;
        /// <summary>The input frame's time, seconds (the pipeline's clock).</summary>
        public double Time;
        /// <summary>Number of frames solved so far (0: the rest pose).</summary>
        public long Frames;

        /// <summary>The lower sole's height above the floor, metres, signed.</summary>
        public float LowestSoleHeight => Math.Min(LeftSoleHeight, RightSoleHeight);

        /// <summary>Creates a pose for a rig, at its rest pose.</summary>
        public RigPose(RigDescription rig)
        {
            if (rig == null) throw new ArgumentNullException(nameof(rig));
            Rotations = new Quat[rig.BoneCount];
            Positions = new Vec3[rig.BoneCount];
            for (int i = 0; i < rig.BoneCount; i++) { Rotations[i] = rig.RestRotation(i); Positions[i] = rig.RestPosition(i); }
            HipsPosition = Positions[rig.Hips];
            EyePoint = Positions[rig.BoneOf(5)] + rig.EyeOffset;
        }
    }
}
