using System;

namespace GeoPose.Core
{
    /// <summary>
    /// Everything an <see cref="AvatarDriver"/> is tuned by: the input side (device offsets,
    /// height calibration), the pipeline (guard, smoothing) and the retarget solve. The defaults are
    /// the component's Inspector defaults. What belongs to the model (the training eye height, the
    /// canonical skeleton) is not here: the driver reads it from the model (<see cref="IPoseModel.Constants"/>).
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
            return Pipeline.Validate() ?? Rig.Validate();
        }
    }
}
