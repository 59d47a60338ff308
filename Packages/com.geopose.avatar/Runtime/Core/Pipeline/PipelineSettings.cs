using System;

namespace GeoPose.Core
{
    /// <summary>Tuning of the per-frame pipeline; the defaults are what the tests measure.</summary>
    [Serializable]
    public sealed class PipelineSettings
    {
        /// <summary>A head jump longer than this in one frame (metres) is a teleport: the model's history restarts. 0 turns teleport detection off.</summary>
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

        /// <summary>
        /// Null when every value is usable, else a message naming the first bad field. Out-of-range
        /// values would otherwise fail silently (a negative teleport distance restarts the model
        /// every frame, a zero cutoff freezes the pose).
        /// </summary>
        public string Validate()
        {
            if (!(TeleportDistance >= 0f && TeleportDistance <= 100f)) return "TeleportDistance must be within [0, 100] m, 0 = off (is " + TeleportDistance + ")";
            if (!(MaxReach >= 0.3f && MaxReach <= 10f)) return "MaxReach must be within [0.3, 10] m (is " + MaxReach + ")";
            if (!(MaxCoordinate >= 1f && MaxCoordinate <= 1e6f)) return "MaxCoordinate must be within [1, 1e6] m (is " + MaxCoordinate + ")";
            if (FrozenFrames < 2 || FrozenFrames > 100000) return "FrozenFrames must be within [2, 100000] (is " + FrozenFrames + ")";
            if (RecoveryBlendFrames < 0 || RecoveryBlendFrames > 1000) return "RecoveryBlendFrames must be within [0, 1000] (is " + RecoveryBlendFrames + ")";
            if (StalledClockFrames < 1 || StalledClockFrames > 1000) return "StalledClockFrames must be within [1, 1000] (is " + StalledClockFrames + ")";
            if (!(NominalFrameSeconds >= 1.0 / 1000.0 && NominalFrameSeconds <= 0.5)) return "NominalFrameSeconds must be within [0.001, 0.5] s (is " + NominalFrameSeconds + ")";
            if (!(MaxGapSeconds >= 1.0 / 60.0 && MaxGapSeconds <= 60.0)) return "MaxGapSeconds must be within [1/60, 60] s (is " + MaxGapSeconds + ")";
            if (!(SmoothingMinCutoffHz >= 0.01f && SmoothingMinCutoffHz <= 100f)) return "SmoothingMinCutoffHz must be within [0.01, 100] Hz (is " + SmoothingMinCutoffHz + ")";
            if (!(SmoothingBeta >= 0f && SmoothingBeta <= 100f)) return "SmoothingBeta must be within [0, 100] (is " + SmoothingBeta + ")";
            if (!(SmoothingDerivativeCutoffHz >= 0.01f && SmoothingDerivativeCutoffHz <= 100f)) return "SmoothingDerivativeCutoffHz must be within [0.01, 100] Hz (is " + SmoothingDerivativeCutoffHz + ")";
            return null;
        }
    }
}
