using System;
using UnityEngine;

namespace GeoPose.Avatar
{
    /// <summary>How the rig follows the trackers after retargeting. Defaults suit a seated or standing user.</summary>
    [Serializable]
    public sealed class RigOptions
    {
        /// <summary>Two-bone arm IK so the hands sit on the controllers.</summary>
        [Tooltip("Two-bone arm IK so the hands sit on the controllers.")]
        public bool armIK = true;

        /// <summary>Rotate the hands to the controllers' rotation.</summary>
        [Tooltip("Rotate the hands to the controllers.")]
        public bool handRotation = true;

        /// <summary>Rotate the head to the HMD's rotation.</summary>
        [Tooltip("Rotate the head to the HMD.")]
        public bool headRotation = true;

        /// <summary>Shift the hips (at most this far, metres) so the eyes land on the HMD; 0 turns it off.</summary>
        [Tooltip("Max hips shift so the eyes land on the HMD, metres (0 = off).")]
        [Range(0f, 0.5f)] public float headPositionMaxShift = 0.15f;

        /// <summary>Keep the feet above the floor (y = 0 of the tracking space) by lifting the hips.</summary>
        [Tooltip("Lift the hips so no foot goes below the floor.")]
        public bool floorClamp = true;

        /// <summary>Pin a foot that is (nearly) still on the floor, with two-bone leg IK, to stop foot sliding.</summary>
        [Tooltip("Pin a foot that is still on the floor (leg IK), to stop foot sliding.")]
        public bool footLock = true;

        /// <summary>Horizontal foot speed below which a foot on the floor locks, m/s.</summary>
        [Tooltip("Horizontal foot speed below which a foot on the floor locks, m/s.")]
        public float footLockSpeed = 0.25f;

        /// <summary>How far the predicted foot may drift from its lock before it is released, metres.</summary>
        [Tooltip("How far the predicted foot may drift from its lock before it is released, metres.")]
        public float footLockRelease = 0.12f;

        /// <summary>Distance from the wrist to the controller's tracked point along the hand, metres (conventions.md: 0.08).</summary>
        [Tooltip("Wrist to controller distance along the hand, metres (training: 0.08).")]
        public float controllerToWrist = 0.08f;
    }
}
