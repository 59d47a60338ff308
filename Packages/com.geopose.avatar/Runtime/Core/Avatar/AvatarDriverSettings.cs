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
        /// <summary>Device-to-tracker rotations (<see cref="DeviceOffsetRotations.UseConvention"/> sets a controller convention's).</summary>
        public DeviceOffsetRotations DeviceOffsets = new DeviceOffsetRotations();
        /// <summary>
        /// The <see cref="ControllerConvention.Auto"/> convention: estimate the controllers' offsets
        /// while the user plays (<see cref="ControllerOffsetEstimator"/>, against <see cref="ControllerPrior"/>);
        /// DeviceOffsets' Left and Right are then only the starting point. Applies with <see cref="ApplyDeviceOffsets"/>.
        /// </summary>
        public bool EstimateControllerOffsets;
        /// <summary>The training trackers' prior the estimate fits against (the resource set's geopose-controller-prior.csv).</summary>
        public ControllerPrior ControllerPrior;
        /// <summary>Measure the user's standing eye height automatically (see <see cref="HeightCalibration"/>).</summary>
        public bool AutoCalibrateHeight = true;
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
            if (EstimateControllerOffsets && ControllerPrior == null) return "EstimateControllerOffsets needs a ControllerPrior (" + ControllerPrior.FileName + " beside the models)";
            if (!DeviceOffsets.Head.IsFinite || !DeviceOffsets.Left.IsFinite || !DeviceOffsets.Right.IsFinite || !(DeviceOffsets.Head.NormSquared > 0.5f) || !(DeviceOffsets.Left.NormSquared > 0.5f) || !(DeviceOffsets.Right.NormSquared > 0.5f))
                return "DeviceOffsets must be unit rotations";
            return Pipeline.Validate() ?? Rig.Validate();
        }
    }
}
