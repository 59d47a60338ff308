using System;
using GeoPose.Core;
using UnityEngine;

namespace GeoPose.Avatar
{
    /// <summary>
    /// The Inspector's face of <see cref="PipelineSettings"/>: the input guard and the input and
    /// output smoothing. Defaults and slider ranges are Core's (its fields and their Min/Max constants).
    /// </summary>
    [Serializable]
    public sealed class PipelineOptions
    {
        static readonly PipelineSettings Defaults = new PipelineSettings();

        /// <summary>A head jump longer than this in one frame is a teleport (the model restarts), metres; 0 = off.</summary>
        [Tooltip("A head jump longer than this in one frame is a teleport: the model's history restarts. Metres; 0 = off.")]
        [Range(PipelineSettings.TeleportDistanceMin, PipelineSettings.TeleportDistanceMax)] public float teleportDistance = Defaults.TeleportDistance;

        /// <summary>A controller further than this from the HMD is a tracking glitch (lost), metres.</summary>
        [Tooltip("A controller further than this from the HMD is a tracking glitch and counts as lost, metres (training scale).")]
        [Range(PipelineSettings.MaxReachMin, PipelineSettings.MaxReachMax)] public float maxReach = Defaults.MaxReach;

        /// <summary>Coordinates beyond this count as lost tracking, metres.</summary>
        [Tooltip("Coordinates beyond this count as lost tracking, metres.")]
        [Range(PipelineSettings.MaxCoordinateMin, PipelineSettings.MaxCoordinateMax)] public float maxCoordinate = Defaults.MaxCoordinate;

        /// <summary>A pose repeated bit for bit this many frames in a row is a frozen tracker (lost).</summary>
        [Tooltip("A pose repeated bit for bit this many input frames in a row is a frozen tracker (lost).")]
        [Range(PipelineSettings.FrozenFramesMin, PipelineSettings.FrozenFramesMax)] public int frozenFrames = Defaults.FrozenFrames;

        /// <summary>Frames over which a tracker that comes back blends from its held pose to the live one.</summary>
        [Tooltip("Input frames over which a tracker that comes back blends from its held pose to the live one.")]
        [Range(PipelineSettings.RecoveryBlendFramesMin, PipelineSettings.RecoveryBlendFramesMax)] public int recoveryBlendFrames = Defaults.RecoveryBlendFrames;

        /// <summary>After this many frames whose time does not advance, the clock advances by the nominal frame time.</summary>
        [Tooltip("After this many frames in a row whose time stamp does not advance, the clock advances by the nominal frame time instead.")]
        [Range(PipelineSettings.StalledClockFramesMin, PipelineSettings.StalledClockFramesMax)] public int stalledClockFrames = Defaults.StalledClockFrames;

        /// <summary>Assumed frame interval when the time stamps are unusable, seconds.</summary>
        [Tooltip("Assumed frame interval when the time stamps are unusable (NaN, stalled), seconds.")]
        [Range((float)PipelineSettings.NominalFrameSecondsMin, (float)PipelineSettings.NominalFrameSecondsMax)] public float nominalFrameSeconds = (float)Defaults.NominalFrameSeconds;

        /// <summary>A gap in time longer than this restarts the model's history instead of bridging it, seconds.</summary>
        [Tooltip("A gap in time longer than this restarts the model's history instead of bridging it, seconds.")]
        [Range((float)PipelineSettings.MaxGapSecondsMin, (float)PipelineSettings.MaxGapSecondsMax)] public float maxGapSeconds = (float)Defaults.MaxGapSeconds;

        /// <summary>One-euro smoothing of the pelvis and the joint rotations.</summary>
        [Tooltip("One-euro smoothing of the pelvis and the joint rotations. Its defaults are chosen together with the input smoothing's.")]
        public bool smoothing = Defaults.Smoothing;

        /// <summary>One-euro minimum cutoff, Hz: lower = smoother at rest, more lag.</summary>
        [Tooltip("One-euro minimum cutoff, Hz: lower = smoother at rest, more lag.")]
        [Range(PipelineSettings.SmoothingMinCutoffHzMin, PipelineSettings.SmoothingMinCutoffHzMax)] public float smoothingMinCutoff = Defaults.SmoothingMinCutoffHz;

        /// <summary>One-euro speed coefficient: higher = less lag in fast motion.</summary>
        [Tooltip("One-euro speed coefficient: higher = less lag in fast motion.")]
        [Range(PipelineSettings.SmoothingBetaMin, PipelineSettings.SmoothingBetaMax)] public float smoothingBeta = Defaults.SmoothingBeta;

        /// <summary>One-euro derivative cutoff, Hz.</summary>
        [Tooltip("One-euro derivative cutoff, Hz.")]
        [Range(PipelineSettings.SmoothingDerivativeCutoffHzMin, PipelineSettings.SmoothingDerivativeCutoffHzMax)] public float smoothingDerivativeCutoff = Defaults.SmoothingDerivativeCutoffHz;

        /// <summary>One-euro smoothing of the trackers the model reads (not those the head and hands follow).</summary>
        [Tooltip("One-euro smoothing of the trackers the model reads: a steadier body under noisy tracking. On by default, its settings and the output filter's chosen as one pair under tracker noise. The head and hands always follow the raw trackers.")]
        public bool inputSmoothing = Defaults.InputSmoothing;

        /// <summary>Input filter's minimum cutoff, Hz: lower = steadier body under tracker noise, more lag.</summary>
        [Tooltip("Input filter's minimum cutoff, Hz: lower = steadier body under tracker noise, more lag.")]
        [Range(PipelineSettings.InputSmoothingMinCutoffHzMin, PipelineSettings.InputSmoothingMinCutoffHzMax)] public float inputSmoothingMinCutoff = Defaults.InputSmoothingMinCutoffHz;

        /// <summary>Input filter's speed coefficient: higher = less lag in fast motion.</summary>
        [Tooltip("Input filter's speed coefficient: higher = less lag in fast motion.")]
        [Range(PipelineSettings.InputSmoothingBetaMin, PipelineSettings.InputSmoothingBetaMax)] public float inputSmoothingBeta = Defaults.InputSmoothingBeta;

        /// <summary>Input filter's derivative cutoff, Hz.</summary>
        [Tooltip("Input filter's derivative cutoff, Hz.")]
        [Range(PipelineSettings.InputSmoothingDerivativeCutoffHzMin, PipelineSettings.InputSmoothingDerivativeCutoffHzMax)] public float inputSmoothingDerivativeCutoff = Defaults.InputSmoothingDerivativeCutoffHz;

        /// <summary>Copies the values into the driver's settings (validate them with <see cref="PipelineSettings.Validate"/>).</summary>
        public void CopyTo(PipelineSettings s)
        {
            s.TeleportDistance = teleportDistance; s.MaxReach = maxReach; s.MaxCoordinate = maxCoordinate;
            s.FrozenFrames = frozenFrames; s.RecoveryBlendFrames = recoveryBlendFrames; s.StalledClockFrames = stalledClockFrames;
            s.NominalFrameSeconds = nominalFrameSeconds; s.MaxGapSeconds = maxGapSeconds;
            s.Smoothing = smoothing; s.SmoothingMinCutoffHz = smoothingMinCutoff; s.SmoothingBeta = smoothingBeta;
            s.SmoothingDerivativeCutoffHz = smoothingDerivativeCutoff;
            s.InputSmoothing = inputSmoothing; s.InputSmoothingMinCutoffHz = inputSmoothingMinCutoff;
            s.InputSmoothingBeta = inputSmoothingBeta; s.InputSmoothingDerivativeCutoffHz = inputSmoothingDerivativeCutoff;
        }
    }
}
