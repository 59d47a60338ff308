using System;
using System.Globalization;

namespace GeoPose.Core
{
    /// <summary>
    /// Tuning of the per-frame pipeline; the defaults are what the tests measure. Each field's
    /// accepted range is the pair of constants next to it: <see cref="Validate"/> checks them and the
    /// Inspector's sliders are built from them, so there is one range per field.
    /// </summary>
    [Serializable]
    public sealed class PipelineSettings
    {
        /// <summary>A head jump longer than this in one frame (metres) is a teleport: the model's history restarts. 0 turns teleport detection off.</summary>
        public float TeleportDistance = 1.0f;
        /// <summary>Range of <see cref="TeleportDistance"/>, metres.</summary>
        public const float TeleportDistanceMin = 0f, TeleportDistanceMax = 100f;
        /// <summary>A controller further than this from the HMD (metres) is a tracking glitch and counts as lost.</summary>
        public float MaxReach = 1.5f;
        /// <summary>Range of <see cref="MaxReach"/>, metres.</summary>
        public const float MaxReachMin = 0.3f, MaxReachMax = 10f;
        /// <summary>Coordinates beyond this (metres) count as lost tracking.</summary>
        public float MaxCoordinate = 1000f;
        /// <summary>Range of <see cref="MaxCoordinate"/>, metres.</summary>
        public const float MaxCoordinateMin = 1f, MaxCoordinateMax = 1e6f;
        /// <summary>A pose repeated bit for bit this many input frames in a row is a frozen tracker (lost).</summary>
        public int FrozenFrames = 30;
        /// <summary>Range of <see cref="FrozenFrames"/>.</summary>
        public const int FrozenFramesMin = 2, FrozenFramesMax = 100000;
        /// <summary>Input frames over which a tracker that comes back blends from its held pose to the live one.</summary>
        public int RecoveryBlendFrames = 8;
        /// <summary>Range of <see cref="RecoveryBlendFrames"/>.</summary>
        public const int RecoveryBlendFramesMin = 0, RecoveryBlendFramesMax = 1000;
        /// <summary>After this many frames in a row whose time does not advance, the clock advances by NominalFrameSeconds instead.</summary>
        public int StalledClockFrames = 3;
        /// <summary>Range of <see cref="StalledClockFrames"/>.</summary>
        public const int StalledClockFramesMin = 1, StalledClockFramesMax = 1000;
        /// <summary>Assumed frame interval when the time stamps are unusable (NaN, stalled).</summary>
        public double NominalFrameSeconds = 1.0 / 72.0;
        /// <summary>Range of <see cref="NominalFrameSeconds"/>, seconds.</summary>
        public const double NominalFrameSecondsMin = 1.0 / 1000.0, NominalFrameSecondsMax = 0.5;
        /// <summary>A gap in time longer than this (seconds) restarts the model's history instead of bridging it.</summary>
        public double MaxGapSeconds = 0.5;
        /// <summary>Range of <see cref="MaxGapSeconds"/>, seconds (from one 60 Hz model tick).</summary>
        public const double MaxGapSecondsMin = 1.0 / 60.0, MaxGapSecondsMax = 60.0;
        /// <summary>
        /// Output smoothing (one-euro filter on the pelvis and local rotations). Its defaults and the input
        /// filter's are one pair, validated together on the shipped network under tracker noise.
        /// </summary>
        public bool Smoothing = true;
        /// <summary>One-euro minimum cutoff, Hz: lower = smoother at rest, more lag.</summary>
        public float SmoothingMinCutoffHz = 1f;
        /// <summary>Range of <see cref="SmoothingMinCutoffHz"/>, Hz.</summary>
        public const float SmoothingMinCutoffHzMin = 0.01f, SmoothingMinCutoffHzMax = 100f;
        /// <summary>One-euro speed coefficient: higher = less lag in fast motion.</summary>
        public float SmoothingBeta = 3f;
        /// <summary>Range of <see cref="SmoothingBeta"/>.</summary>
        public const float SmoothingBetaMin = 0f, SmoothingBetaMax = 100f;
        /// <summary>One-euro derivative cutoff, Hz.</summary>
        public float SmoothingDerivativeCutoffHz = 1f;
        /// <summary>Range of <see cref="SmoothingDerivativeCutoffHz"/>, Hz.</summary>
        public const float SmoothingDerivativeCutoffHzMin = 0.01f, SmoothingDerivativeCutoffHzMax = 100f;
        /// <summary>
        /// Input smoothing: the same one-euro filter on each tracker's position and rotation before the
        /// avatar frame and the model's features. Tracker noise reaches the model's output amplified, so
        /// on noisy trackers it is taken out here, on three smooth paths, rather than only on the body. On
        /// by default, with the output filter's defaults the pair chosen under tracker noise: of the pairs
        /// whose body jerks at most 1.2 times as much as the true motion for 95 % of the validation sets
        /// drawn person by person, the one with the least pelvis error. Turning it
        /// off leaves the output filter alone, tuned for this pair. The rig's IK always places the head
        /// and hands on the raw trackers.
        /// </summary>
        public bool InputSmoothing = true;
        /// <summary>Input filter's minimum cutoff, Hz: lower = steadier body under tracker noise, more lag.</summary>
        public float InputSmoothingMinCutoffHz = 0.5f;
        /// <summary>Range of <see cref="InputSmoothingMinCutoffHz"/>: the output filter's.</summary>
        public const float InputSmoothingMinCutoffHzMin = SmoothingMinCutoffHzMin, InputSmoothingMinCutoffHzMax = SmoothingMinCutoffHzMax;
        /// <summary>Input filter's speed coefficient (per m/s and per rad/s): higher = less lag in fast motion.</summary>
        public float InputSmoothingBeta = 3f;
        /// <summary>Range of <see cref="InputSmoothingBeta"/>: the output filter's.</summary>
        public const float InputSmoothingBetaMin = SmoothingBetaMin, InputSmoothingBetaMax = SmoothingBetaMax;
        /// <summary>Input filter's derivative cutoff, Hz.</summary>
        public float InputSmoothingDerivativeCutoffHz = 1f;
        /// <summary>Range of <see cref="InputSmoothingDerivativeCutoffHz"/>: the output filter's.</summary>
        public const float InputSmoothingDerivativeCutoffHzMin = SmoothingDerivativeCutoffHzMin, InputSmoothingDerivativeCutoffHzMax = SmoothingDerivativeCutoffHzMax;

        /// <summary>
        /// Null when every value is usable, else a message naming the first bad field. Out-of-range
        /// values would otherwise fail silently (a negative teleport distance restarts the model
        /// every frame, a zero cutoff freezes the pose).
        /// </summary>
        public string Validate()
        {
            if (!(TeleportDistance >= TeleportDistanceMin && TeleportDistance <= TeleportDistanceMax)) return OutOfRange(nameof(TeleportDistance), TeleportDistance, TeleportDistanceMin, TeleportDistanceMax, " m, 0 = off");
            if (!(MaxReach >= MaxReachMin && MaxReach <= MaxReachMax)) return OutOfRange(nameof(MaxReach), MaxReach, MaxReachMin, MaxReachMax, " m");
            if (!(MaxCoordinate >= MaxCoordinateMin && MaxCoordinate <= MaxCoordinateMax)) return OutOfRange(nameof(MaxCoordinate), MaxCoordinate, MaxCoordinateMin, MaxCoordinateMax, " m");
            if (FrozenFrames < FrozenFramesMin || FrozenFrames > FrozenFramesMax) return OutOfRange(nameof(FrozenFrames), FrozenFrames, FrozenFramesMin, FrozenFramesMax, "");
            if (RecoveryBlendFrames < RecoveryBlendFramesMin || RecoveryBlendFrames > RecoveryBlendFramesMax) return OutOfRange(nameof(RecoveryBlendFrames), RecoveryBlendFrames, RecoveryBlendFramesMin, RecoveryBlendFramesMax, "");
            if (StalledClockFrames < StalledClockFramesMin || StalledClockFrames > StalledClockFramesMax) return OutOfRange(nameof(StalledClockFrames), StalledClockFrames, StalledClockFramesMin, StalledClockFramesMax, "");
            if (!(NominalFrameSeconds >= NominalFrameSecondsMin && NominalFrameSeconds <= NominalFrameSecondsMax)) return OutOfRange(nameof(NominalFrameSeconds), NominalFrameSeconds, NominalFrameSecondsMin, NominalFrameSecondsMax, " s");
            if (!(MaxGapSeconds >= MaxGapSecondsMin && MaxGapSeconds <= MaxGapSecondsMax)) return OutOfRange(nameof(MaxGapSeconds), MaxGapSeconds, MaxGapSecondsMin, MaxGapSecondsMax, " s");
            if (!(SmoothingMinCutoffHz >= SmoothingMinCutoffHzMin && SmoothingMinCutoffHz <= SmoothingMinCutoffHzMax)) return OutOfRange(nameof(SmoothingMinCutoffHz), SmoothingMinCutoffHz, SmoothingMinCutoffHzMin, SmoothingMinCutoffHzMax, " Hz");
            if (!(SmoothingBeta >= SmoothingBetaMin && SmoothingBeta <= SmoothingBetaMax)) return OutOfRange(nameof(SmoothingBeta), SmoothingBeta, SmoothingBetaMin, SmoothingBetaMax, "");
            if (!(SmoothingDerivativeCutoffHz >= SmoothingDerivativeCutoffHzMin && SmoothingDerivativeCutoffHz <= SmoothingDerivativeCutoffHzMax)) return OutOfRange(nameof(SmoothingDerivativeCutoffHz), SmoothingDerivativeCutoffHz, SmoothingDerivativeCutoffHzMin, SmoothingDerivativeCutoffHzMax, " Hz");
            if (!(InputSmoothingMinCutoffHz >= InputSmoothingMinCutoffHzMin && InputSmoothingMinCutoffHz <= InputSmoothingMinCutoffHzMax)) return OutOfRange(nameof(InputSmoothingMinCutoffHz), InputSmoothingMinCutoffHz, InputSmoothingMinCutoffHzMin, InputSmoothingMinCutoffHzMax, " Hz");
            if (!(InputSmoothingBeta >= InputSmoothingBetaMin && InputSmoothingBeta <= InputSmoothingBetaMax)) return OutOfRange(nameof(InputSmoothingBeta), InputSmoothingBeta, InputSmoothingBetaMin, InputSmoothingBetaMax, "");
            if (!(InputSmoothingDerivativeCutoffHz >= InputSmoothingDerivativeCutoffHzMin && InputSmoothingDerivativeCutoffHz <= InputSmoothingDerivativeCutoffHzMax)) return OutOfRange(nameof(InputSmoothingDerivativeCutoffHz), InputSmoothingDerivativeCutoffHz, InputSmoothingDerivativeCutoffHzMin, InputSmoothingDerivativeCutoffHzMax, " Hz");
            return null;
        }

        internal static string OutOfRange(string field, double value, double min, double max, string unit) =>
            field + " must be within [" + min.ToString("G7", CultureInfo.InvariantCulture) + ", " + max.ToString("G7", CultureInfo.InvariantCulture) + "]" + unit + " (is " + value.ToString("G7", CultureInfo.InvariantCulture) + ")";
    }
}
