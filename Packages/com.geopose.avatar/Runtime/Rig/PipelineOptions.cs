using System;
using GeoPose.Core;
using UnityEngine;

namespace GeoPose.Avatar
{
    /// <summary>The Inspector's face of <see cref="PipelineSettings"/>: the input guard and the output smoothing.</summary>
    [Serializable]
    public sealed class PipelineOptions
    {
        /// <summary>A head jump longer than this in one frame is a teleport (the model restarts), metres; 0 = off.</summary>
        [Tooltip("A head jump longer than this in one frame is a teleport: the model's history restarts. Metres; 0 = off.")]
        [Range(0f, 100f)] public float teleportDistance = 1.0f;

        /// <summary>A controller further than this from the HMD is a tracking glitch (lost), metres.</summary>
        [Tooltip("A controller further than this from the HMD is a tracking glitch and counts as lost, metres (training scale).")]
        [Range(0.3f, 10f)] public float maxReach = 1.5f;

        /// <summary>Coordinates beyond this count as lost tracking, metres.</summary>
        [Tooltip("Coordinates beyond this count as lost tracking, metres.")]
        [Range(1f, 1000000f)] public float maxCoordinate = 1000f;

        /// <summary>A pose repeated bit for bit this many frames in a row is a frozen tracker (lost).</summary>
        [Tooltip("A pose repeated bit for bit this many input frames in a row is a frozen tracker (lost).")]
        [Range(2, 1000)] public int frozenFrames = 30;

        /// <summary>Frames over which a tracker that comes back blends from its held pose to the live one.</summary>
        [Tooltip("Input frames over which a tracker that comes back blends from its held pose to the live one.")]
        [Range(0, 120)] public int recoveryBlendFrames = 8;

        /// <summary>After this many frames whose time does not advance, the clock advances by the nominal frame time.</summary>
        [Tooltip("After this many frames in a row whose time stamp does not advance, the clock advances by the nominal frame time instead.")]
        [Range(1, 100)] public int stalledClockFrames = 3;

        /// <summary>Assumed frame interval when the time stamps are unusable, seconds.</summary>
        [Tooltip("Assumed frame interval when the time stamps are unusable (NaN, stalled), seconds.")]
        [Range(0.001f, 0.5f)] public float nominalFrameSeconds = 1f / 72f;

        /// <summary>A gap in time longer than this restarts the model's history instead of bridging it, seconds.</summary>
        [Tooltip("A gap in time longer than this restarts the model's history instead of bridging it, seconds.")]
        [Range(0.017f, 60f)] public float maxGapSeconds = 0.5f;

        /// <summary>One-euro smoothing of the pelvis and the joint rotations.</summary>
        [Tooltip("One-euro smoothing of the pelvis and the joint rotations (mild by default).")]
        public bool smoothing = true;

        /// <summary>One-euro minimum cutoff, Hz: lower = smoother at rest, more lag.</summary>
        [Tooltip("One-euro minimum cutoff, Hz: lower = smoother at rest, more lag.")]
        [Range(0.01f, 100f)] public float smoothingMinCutoff = 4f;

        /// <summary>One-euro speed coefficient: higher = less lag in fast motion.</summary>
        [Tooltip("One-euro speed coefficient: higher = less lag in fast motion.")]
        [Range(0f, 100f)] public float smoothingBeta = 0.7f;

        /// <summary>One-euro derivative cutoff, Hz.</summary>
        [Tooltip("One-euro derivative cutoff, Hz.")]
        [Range(0.01f, 100f)] public float smoothingDerivativeCutoff = 1f;

        /// <summary>Copies the values into the driver's settings (validate them with <see cref="PipelineSettings.Validate"/>).</summary>
        public void CopyTo(PipelineSettings s)
        {
            s.TeleportDistance = teleportDistance; s.MaxReach = maxReach; s.MaxCoordinate = maxCoordinate;
            s.FrozenFrames = frozenFrames; s.RecoveryBlendFrames = recoveryBlendFrames; s.StalledClockFrames = stalledClockFrames;
            s.NominalFrameSeconds = nominalFrameSeconds; s.MaxGapSeconds = maxGapSeconds;
            s.Smoothing = smoothing; s.SmoothingMinCutoffHz = smoothingMinCutoff; s.SmoothingBeta = smoothingBeta;
            s.SmoothingDerivativeCutoffHz = smoothingDerivativeCutoff;
        }
    }
}
