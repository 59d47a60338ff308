using System;

namespace GeoPose.Core
{
    /// <summary>Tuning of the per-frame pipeline; the defaults are what the tests measure.</summary>
    [Serializable]
    public sealed class PipelineSettings
    {
        /// <summary>A head jump longer than this in one frame (metres) is a teleport: the model's history restarts.</summary>
        public float TeleportDistance = 1.0f;
        /// <summary>A controller further than this from the HMD (metres) is a tracking glitch and counts as lost.</summary>
        public float MaxReach = 1.5f;
        /// <summary>Coordinates beyond this (metres) count as lost tracking.</summary>
        public float MaxCoordinate = 1000f;
        /// <summary>A pose repeated bit for bit this many input frames in a row is a frozen tracker (lost).</summary>
        public int FrozenFrames = 30;
        /// <summary>Input frames over which a tracker that comes back blends from its held pose to the live one.</summary>
        public int RecoveryBlendFrames = 8;
        /// <summary>After this many frames in a row whose time does not advance, the clock advances by NominalFrameSeconds instead.</summary>
        public int StalledClockFrames = 3;
        /// <summary>Assumed frame interval when the time stamps are unusable (NaN, stalled).</summary>
        public double NominalFrameSeconds = 1.0 / 72.0;
        /// <summary>A gap in time longer than this (seconds) restarts the model's history instead of bridging it.</summary>
        public double MaxGapSeconds = 0.5;
        /// <summary>Output smoothing (one-euro filter on the pelvis and local rotations). Mild by default.</summary>
        public bool Smoothing = true;
        /// <summary>One-euro minimum cutoff, Hz: lower = smoother at rest, more lag.</summary>
        public float SmoothingMinCutoffHz = 4f;
        /// <summary>One-euro speed coefficient: higher = less lag in fast motion.</summary>
        public float SmoothingBeta = 0.7f;
        /// <summary>One-euro derivative cutoff, Hz.</summary>
        public float SmoothingDerivativeCutoffHz = 1f;
    }
}
