using System;

namespace GeoPose.Core
{
    /// <summary>
    /// The user's standing eye height and the scale factors it implies. Inputs are scaled to the
    /// model's training scale (<c>trainingEyeHeight / userEyeHeight</c>); outputs to the rig's
    /// (<c>rigEyeHeight / trainingEyeHeight</c>).
    /// Automatic calibration: the running maximum of the HMD height while the head is level
    /// (|pitch| under 20 degrees), held for at least <see cref="SettleSeconds"/> so a brief stretch
    /// on tiptoe does not count; a crouching start never shrinks the estimate. Until then the latest
    /// level HMD height is used provisionally (it moves only when the height changes by more than
    /// 2 cm), so a tall or short player is not drawn at the training size for the first half second.
    /// An explicit <see cref="Calibrate"/> replaces it.
    /// </summary>
    public sealed class HeightCalibration
    {
        /// <summary>Plausible standing eye heights, metres; anything else is ignored.</summary>
        public const float MinEyeHeight = 0.9f, MaxEyeHeight = 2.3f;

        /// <summary>How long a candidate height must be held before it is accepted, seconds.</summary>
        public const float SettleSeconds = 0.5f;

        float _candidate, _heldFor;

        /// <summary>The eye height the model was trained at (the resource set's constant), metres.</summary>
        public float TrainingEyeHeight { get; }

        /// <summary>The current estimate of the user's standing eye height, metres.</summary>
        public float UserEyeHeight { get; private set; }

        /// <summary>True once a height has been measured or set.</summary>
        public bool IsCalibrated { get; private set; }

        /// <summary>Multiply tracking-space input positions by this to reach the training scale.</summary>
        public float InputScale => TrainingEyeHeight / UserEyeHeight;

        /// <summary>Creates a calibration that starts at the training height (scale 1).</summary>
        public HeightCalibration(float trainingEyeHeight)
        {
            if (!(trainingEyeHeight >= MinEyeHeight && trainingEyeHeight <= MaxEyeHeight))
                throw new ArgumentOutOfRangeException(nameof(trainingEyeHeight), trainingEyeHeight,
                    "training eye height must be within [" + MinEyeHeight + ", " + MaxEyeHeight + "] m");
            TrainingEyeHeight = trainingEyeHeight;
            UserEyeHeight = trainingEyeHeight;
        }

        /// <summary>Sets the user's eye height explicitly (button / API). Returns false for an implausible value.</summary>
        public bool Calibrate(float userEyeHeight)
        {
            if (!(userEyeHeight >= MinEyeHeight && userEyeHeight <= MaxEyeHeight)) return false;
            UserEyeHeight = userEyeHeight;
            IsCalibrated = true;
            _candidate = userEyeHeight;
            _heldFor = 0f;
            return true;
        }

        /// <summary>Forgets the measurement (scale back to 1 until the next one).</summary>
        public void Reset()
        {
            UserEyeHeight = TrainingEyeHeight;
            IsCalibrated = false;
            _candidate = 0f;
            _heldFor = 0f;
        }

        /// <summary>
        /// Feeds one HMD sample for automatic calibration. <paramref name="headForward"/> is the HMD's
        /// forward direction in tracking space. Returns true when the estimate changed.
        /// </summary>
        public bool AddSample(float hmdHeight, Vec3 headForward, float dt)
        {
            if (!MathUtil.IsFinite(hmdHeight) || !headForward.IsFinite || !(dt > 0f) || !MathUtil.IsFinite(dt)) return false;
            if (!(hmdHeight >= MinEyeHeight && hmdHeight <= MaxEyeHeight)) return false;
            float len = headForward.Length;
            if (!(len > 1e-6f) || Math.Abs(headForward.Y / len) > 0.342f) { _heldFor = 0f; return false; } // sin 20 deg
            if (IsCalibrated && hmdHeight <= UserEyeHeight + 0.01f) return false;
            if (Math.Abs(hmdHeight - _candidate) > 0.02f)
            {
                _candidate = hmdHeight;
                _heldFor = 0f;
                if (IsCalibrated) return false;
                UserEyeHeight = hmdHeight;      // provisional until it has settled
                return true;
            }
            _heldFor += dt;
            if (_heldFor < SettleSeconds) return false;
            UserEyeHeight = Math.Max(IsCalibrated ? UserEyeHeight : 0f, _candidate);
            IsCalibrated = true;
            return true;
        }
    }
}
