using GeoPose.Core;
using UnityEngine;

namespace GeoPose.Avatar
{
    /// <summary>Everything a retargeter needs for one frame (values, no allocation).</summary>
    public struct RetargetInput
    {
        /// <summary>The model's pose in tracking space, at the model's training scale.</summary>
        public AvatarPose Pose;
        /// <summary>The tracker poses (device offsets applied) in tracking space, at the user's scale.</summary>
        public TrackerFrame Trackers;
        /// <summary>Carries tracking space to world (null = world).</summary>
        public Transform TrackingSpace;
        /// <summary>Training scale to user scale (1 / input scale): horizontal positions.</summary>
        public float UserScale;
        /// <summary>Training scale to the rig's scale (rig eye height / training eye height): heights.</summary>
        public float RigScale;
        /// <summary>Seconds since the last frame.</summary>
        public float DeltaTime;
    }

    /// <summary>
    /// Writes a GeoPose pose onto a rig (UniVRM-style small interface): swap it to drive a
    /// non-Humanoid rig or to add your own IK. The default is <see cref="HumanoidRetargeter"/>.
    /// </summary>
    public interface IPoseRetargeter
    {
        /// <summary>True once the rest pose is captured and the required bones exist.</summary>
        bool IsReady { get; }

        /// <summary>The rig's standing eye height above its root, metres (for the rig scale).</summary>
        float RigEyeHeight { get; }

        /// <summary>Records the rig's current pose as its T-pose (call while it stands in T-pose facing +Z).</summary>
        void CaptureRestPose();

        /// <summary>Drives the rig for one frame. Must not allocate or throw on finite input.</summary>
        void Apply(in RetargetInput input);
    }
}
