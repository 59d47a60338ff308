using System;
using GeoPose.Core;
using UnityEngine;

namespace GeoPose.Avatar
{
    /// <summary>
    /// The Inspector's face of <see cref="RigSettings"/> (the retarget solve). Lengths and speeds
    /// are at the training eye height and scale with the user, except the floor height. Defaults and
    /// slider ranges are Core's (its fields and their Min/Max constants).
    /// </summary>
    [Serializable]
    public sealed class RigOptions
    {
        static readonly RigSettings Defaults = new RigSettings();

        /// <summary>Scale the rig uniformly so that it stands as tall as the user (the Animator's transform is scaled).</summary>
        [Tooltip("Scale the rig so that it stands as tall as the user: head, hands and feet can all meet their targets. Off: the rig keeps its size and follows at its own heights.")]
        public bool scaleToUser = Defaults.ScaleToUser;

        /// <summary>Two-bone arm IK so the hands sit on the controllers.</summary>
        [Tooltip("Two-bone arm IK so the hands sit on the controllers.")]
        public bool armIK = Defaults.ArmIK;

        /// <summary>Rotate the hands to the controllers.</summary>
        [Tooltip("Rotate the hands to the controllers.")]
        public bool handRotation = Defaults.HandRotation;

        /// <summary>Rotate the head to the HMD.</summary>
        [Tooltip("Rotate the head to the HMD.")]
        public bool headRotation = Defaults.HeadRotation;

        /// <summary>Max hips shift so the eyes land on the HMD, metres; 0 turns it off.</summary>
        [Tooltip("Max hips shift so the eyes land on the HMD, metres at the training height (0 = off).")]
        [Range(RigSettings.HeadPositionMaxShiftMin, RigSettings.HeadPositionMaxShiftMax)] public float headPositionMaxShift = Defaults.HeadPositionMaxShift;

        /// <summary>Put the lower foot on the floor while the user stands (leg IK).</summary>
        [Tooltip("Put the lower foot on the floor (leg IK) while it is near it: no floating, no sinking.")]
        public bool groundContact = Defaults.GroundContact;

        /// <summary>Height under which the lower foot counts as standing, metres.</summary>
        [Tooltip("Height above the floor under which the lower foot counts as standing, metres at the training height (higher: a jump).")]
        [Range(RigSettings.GroundContactRangeMin, RigSettings.GroundContactRangeMax)] public float groundContactRange = Defaults.GroundContactRange;

        /// <summary>Lift the hips so no foot goes below the floor.</summary>
        [Tooltip("Lift the hips so no foot goes below the floor.")]
        public bool floorClamp = Defaults.FloorClamp;

        /// <summary>While the player stands, keep the feet on fixed plants and step procedurally (needs groundContact).</summary>
        [Tooltip("While the player stands, keep the feet on fixed plants and step when the body leaves them (needs Ground Contact); the network's legs lead while the player walks.")]
        public bool stance = Defaults.Stance;

        /// <summary>Pin a foot that stands still on the floor, to stop foot sliding.</summary>
        [Tooltip("Pin a foot that stands still on the floor (leg IK), to stop foot sliding.")]
        public bool footLock = Defaults.FootLock;

        /// <summary>Horizontal foot speed below which a foot on the floor locks, m/s.</summary>
        [Tooltip("Horizontal foot speed below which a foot on the floor locks, m/s at the training height.")]
        [Range(RigSettings.FootLockSpeedMin, RigSettings.FootLockSpeedMax)] public float footLockSpeed = Defaults.FootLockSpeed;

        /// <summary>How far the predicted foot may drift from its lock before it is released, metres.</summary>
        [Tooltip("How far the predicted foot may drift from its lock before it is released, metres at the training height.")]
        [Range(RigSettings.FootLockReleaseMin, RigSettings.FootLockReleaseMax)] public float footLockRelease = Defaults.FootLockRelease;

        /// <summary>Wrist to the controller's tracked point along the hand, metres.</summary>
        [Tooltip("Wrist to the controller's tracked point along the hand, metres at the training height (training data: 0.08).")]
        [Range(RigSettings.ControllerToWristMin, RigSettings.ControllerToWristMax)] public float controllerToWrist = Defaults.ControllerToWrist;

        /// <summary>Height of the floor in tracking space, metres.</summary>
        [Tooltip("Height of the floor in tracking space, metres (0: the XR origin's floor).")]
        [Range(RigSettings.FloorHeightMin, RigSettings.FloorHeightMax)] public float floorHeight = Defaults.FloorHeight;

        /// <summary>Copies the values into the driver's settings (validate them with <see cref="RigSettings.Validate"/>).</summary>
        public void CopyTo(RigSettings s)
        {
            s.ScaleToUser = scaleToUser; s.ArmIK = armIK; s.HandRotation = handRotation; s.HeadRotation = headRotation;
            s.HeadPositionMaxShift = headPositionMaxShift; s.GroundContact = groundContact; s.GroundContactRange = groundContactRange;
            s.FloorClamp = floorClamp; s.Stance = stance; s.FootLock = footLock; s.FootLockSpeed = footLockSpeed; s.FootLockRelease = footLockRelease;
            s.ControllerToWrist = controllerToWrist; s.FloorHeight = floorHeight;
        }
    }
}
