using System;

namespace GeoPose.Core
{
    /// <summary>
    /// How the retarget solve fits the rig to the trackers (<see cref="RigSolver"/>). The defaults
    /// are what the driver's tests measure and what the component ships; each range is the pair of
    /// constants next to its field, checked by <see cref="Validate"/> and used by the Inspector. Lengths and speeds are
    /// at the training eye height and scale with the user (a 2 m player moves further than a
    /// 1.5 m one), except <see cref="FloorHeight"/>, which is in tracking space.
    /// </summary>
    [Serializable]
    public sealed class RigSettings
    {
        /// <summary>Scale the rig uniformly so that it stands as tall as the user (its <see cref="RigDescription.StandingEyeHeight"/> at the user's eye height; default): head, hands and feet can then all meet their targets. Off: the rig keeps its size and heights follow it.</summary>
        public bool ScaleToUser = true;
        /// <summary>Two-bone arm IK so the hands sit on the controllers.</summary>
        public bool ArmIK = true;
        /// <summary>Rotate the hands to the controllers.</summary>
        public bool HandRotation = true;
        /// <summary>Rotate the head to the HMD.</summary>
        public bool HeadRotation = true;
        /// <summary>Shift the hips at most this far (metres at the training eye height; scaled with the user) so the eyes land on the HMD; 0 turns it off.</summary>
        public float HeadPositionMaxShift = 0.25f;
        /// <summary>Range of <see cref="HeadPositionMaxShift"/>, metres.</summary>
        public const float HeadPositionMaxShiftMin = 0f, HeadPositionMaxShiftMax = 1f;
        /// <summary>Put the lower foot on the floor (leg IK) while it is within <see cref="GroundContactRange"/> of it: no floating, no sinking while the user stands.</summary>
        public bool GroundContact = true;
        /// <summary>Height above the floor (metres at the training eye height; scaled with the user) under which the lower foot is taken to stand on it; higher (a jump) it is left in the air.</summary>
        public float GroundContactRange = 0.15f;
        /// <summary>Range of <see cref="GroundContactRange"/>, metres.</summary>
        public const float GroundContactRangeMin = 0f, GroundContactRangeMax = 1f;
        /// <summary>Lift the hips so no foot goes below the floor.</summary>
        public bool FloorClamp = true;
        /// <summary>Pin a foot that stands still on the floor (leg IK), to stop foot sliding.</summary>
        public bool FootLock = true;
        /// <summary>Horizontal foot speed below which a foot on the floor locks, m/s at the training eye height (scaled with the user).</summary>
        public float FootLockSpeed = 0.25f;
        /// <summary>Range of <see cref="FootLockSpeed"/>, m/s.</summary>
        public const float FootLockSpeedMin = 0f, FootLockSpeedMax = 10f;
        /// <summary>How far the predicted foot may drift from its lock before it is released, metres at the training eye height (scaled with the user).</summary>
        public float FootLockRelease = 0.12f;
        /// <summary>Range of <see cref="FootLockRelease"/>, metres.</summary>
        public const float FootLockReleaseMin = 0f, FootLockReleaseMax = 1f;
        /// <summary>While the player stands, keep the feet on fixed plants and step procedurally (<see cref="FootStance"/>); the network's feet lead while the player walks. Needs <see cref="GroundContact"/>.</summary>
        public bool Stance = true;
        /// <summary>Distance from the wrist to the controller's tracked point along the hand at the training scale, metres (conventions.md: 0.08).</summary>
        public float ControllerToWrist = 0.08f;
        /// <summary>Range of <see cref="ControllerToWrist"/>, metres.</summary>
        public const float ControllerToWristMin = 0f, ControllerToWristMax = 0.3f;
        /// <summary>Height of the floor in tracking space, metres (0: the XR origin's floor).</summary>
        public float FloorHeight = 0f;
        /// <summary>Range of <see cref="FloorHeight"/>, metres.</summary>
        public const float FloorHeightMin = -10f, FloorHeightMax = 10f;

        /// <summary>Null when every value is usable, else a message naming the first bad field.</summary>
        public string Validate()
        {
            if (!InRange(HeadPositionMaxShift, HeadPositionMaxShiftMin, HeadPositionMaxShiftMax)) return PipelineSettings.OutOfRange(nameof(HeadPositionMaxShift), HeadPositionMaxShift, HeadPositionMaxShiftMin, HeadPositionMaxShiftMax, " m");
            if (!InRange(GroundContactRange, GroundContactRangeMin, GroundContactRangeMax)) return PipelineSettings.OutOfRange(nameof(GroundContactRange), GroundContactRange, GroundContactRangeMin, GroundContactRangeMax, " m");
            if (!InRange(FootLockSpeed, FootLockSpeedMin, FootLockSpeedMax)) return PipelineSettings.OutOfRange(nameof(FootLockSpeed), FootLockSpeed, FootLockSpeedMin, FootLockSpeedMax, " m/s");
            if (!InRange(FootLockRelease, FootLockReleaseMin, FootLockReleaseMax)) return PipelineSettings.OutOfRange(nameof(FootLockRelease), FootLockRelease, FootLockReleaseMin, FootLockReleaseMax, " m");
            if (!InRange(ControllerToWrist, ControllerToWristMin, ControllerToWristMax)) return PipelineSettings.OutOfRange(nameof(ControllerToWrist), ControllerToWrist, ControllerToWristMin, ControllerToWristMax, " m");
            if (!InRange(FloorHeight, FloorHeightMin, FloorHeightMax)) return PipelineSettings.OutOfRange(nameof(FloorHeight), FloorHeight, FloorHeightMin, FloorHeightMax, " m");
            return null;
        }

        /// <summary>A copy (settings objects are shared by reference otherwise).</summary>
        public RigSettings Clone() => (RigSettings)MemberwiseClone();

        internal static bool InRange(float v, float lo, float hi) => MathUtil.IsFinite(v) && v >= lo && v <= hi;
    }
}
