using System;

namespace GeoPose.Core
{
    /// <summary>
    /// Everything an <see cref="AvatarDriver"/> is tuned by: the input side (device offsets,
    /// height calibration), the pipeline (guard, smoothing) and the retarget solve. The defaults are
    /// the component's Inspector defaults.
    /// </summary>
    [Serializable]
    public sealed class AvatarDriverSettings
    {
        /// <summary>Apply <see cref="DeviceOffsets"/> to the input (raw device poses, the XR sources); off for recordings, which hold tracker poses.</summary>
        public bool ApplyDeviceOffsets = true;
        /// <summary>Device-to-tracker rotations.</summary>
        public DeviceOffsetRotations DeviceOffsets = new DeviceOffsetRotations();
        /// <summary>Measure the user's standing eye height automatically (see <see cref="HeightCalibration"/>).</summary>
        public bool AutoCalibrateHeight = true;
        /// <summary>Standing eye height of the training data, metres: inputs are scaled to it (the resource set's constant).</summary>
        public float TrainingEyeHeight = 1.555f;
        /// <summary>Solve the rig every display frame on the pose between the last two model ticks (one 60 Hz tick late), not on the latest tick: no 60 Hz cadence on 72/90/120 Hz displays.</summary>
        public bool InterpolateTicks = true;
        /// <summary>Guard and smoothing of the pose pipeline.</summary>
        public PipelineSettings Pipeline = new PipelineSettings();
        /// <summary>The retarget solve.</summary>
        public RigSettings Rig = new RigSettings();

        /// <summary>Null when every value is usable, else a message naming the first bad field.</summary>
        public string Validate()
        {
            if (DeviceOffsets == null) return "DeviceOffsets is null";
            if (Pipeline == null) return "Pipeline is null";
            if (Rig == null) return "Rig is null";
            if (!DeviceOffsets.Head.IsFinite || !DeviceOffsets.Left.IsFinite || !DeviceOffsets.Right.IsFinite || !(DeviceOffsets.Head.NormSquared > 0.5f) || !(DeviceOffsets.Left.NormSquared > 0.5f) || !(DeviceOffsets.Right.NormSquared > 0.5f))
                return "DeviceOffsets must be unit rotations";
            if (!(TrainingEyeHeight >= HeightCalibration.MinEyeHeight && TrainingEyeHeight <= HeightCalibration.MaxEyeHeight))
                return "TrainingEyeHeight must be within [" + HeightCalibration.MinEyeHeight + ", " + HeightCalibration.MaxEyeHeight + "] m (is " + TrainingEyeHeight + ")";
            return Pipeline.Validate() ?? Rig.Validate();
        }
    }
}
