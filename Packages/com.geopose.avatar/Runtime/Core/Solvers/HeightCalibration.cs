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
    /// <para>
    /// A level HMD held outside the supported eye heights (<see cref="MinEyeHeight"/> to
    /// <see cref="MaxEyeHeight"/>: children from about 1.0 m to tall adults) but within
    /// <see cref="MinMeasuredHeight"/> to <see cref="MaxMeasuredHeight"/> (a small child, a very
    /// tall player, a floor set wrong) is calibrated at the nearest supported height and reported
    /// (<see cref="IsClamped"/>, <see cref="MeasuredEyeHeight"/>): the avatar is then drawn at that
    /// height, not the user's, and the component and the replay say so. A later level height inside
    /// the range replaces it as usual.
    /// </para>
    /// </summary>
    public sealed class HeightCalibration
    {
        /// <summary>Plausible standing eye heights, metres; anything else is ignored.</summary>
        public const float MinEyeHeight = 0.9f, MaxEyeHeight = 2.3f;

        /// <summary>Level HMD heights outside this range are not a standing eye height at all (lying, a broken floor), metres.</summary>
        public const float MinMeasuredHeight = 0.5f, MaxMeasuredHeight = 3.0f;

        /// <summary>How long a candidate height must be held before it is accepted, seconds.</summary>
        public const float SettleSeconds = 0.5f;

        float _candidate, _candidateMeasured, _heldFor;

        /// <summary>The eye height the model was trained at (the resource set's constant), metres.</summary>
        public float TrainingEyeHeight { get; }

        /// <summary>The current estimate of the user's standing eye height, metres.</summary>
        public float UserEyeHeight { get; private set; }

        /// <summary>True once a height has been measured or set.</summary>
        public bool IsCalibrated { get; private set; }

        /// <summary>
        /// True while <see cref="UserEyeHeight"/> is a measured height clamped into the supported
        /// range: the user's eye height is <see cref="MeasuredEyeHeight"/>, the avatar is drawn at
        /// <see cref="UserEyeHeight"/>.
        /// </summary>
        public bool IsClamped { get; private set; }

        /// <summary>The level HMD height the estimate came from, before clamping, metres (the user eye height when set explicitly).</summary>
        public float MeasuredEyeHeight { get; private set; }

        /// <summary>Multiply tracking-space input positions by this to reach the training scale.</summary>
        public float InputScale => TrainingEyeHeight / UserEyeHeight;

        /// <summary>Creates a calibration that starts at the training height (scale 1).</summary>
        public HeightCalibration(float trainingEyeHeight)
        {
            if (!(trainingEyeHeight >= MinEyeHeight && trainingEyeHeight <= MaxEyeHeight))
                throw new ArgumentOutOfRangeException(nameof(trainingEyeHeight), trainingEyeHeight,
                    "training eye height must be within [" + MinEyeHeight + ", " + MaxEyeHeight + "] m");
            TrainingEyeHeight = trainingEyeHeight;
            UserEyeHeight = MeasuredEyeHeight = trainingEyeHeight;
        }

        /// <summary>Sets the user's eye height explicitly (button / API). Returns false for an implausible value.</summary>
        public bool Calibrate(float userEyeHeight)
        {
            if (!(userEyeHeight >= MinEyeHeight && userEyeHeight <= MaxEyeHeight)) return false;
            UserEyeHeight = MeasuredEyeHeight = userEyeHeight;
            IsCalibrated = true;
            IsClamped = false;
            _candidate = _candidateMeasured = userEyeHeight;
            _heldFor = 0f;
            return true;
        }

        /// <summary>Forgets the measurement (scale back to 1 until the next one).</summary>
        public void Reset()
        {
            UserEyeHeight = MeasuredEyeHeight = TrainingEyeHeight;
            IsCalibrated = false;
            IsClamped = false;
            _candidate = _candidateMeasured = 0f;
            _heldFor = 0f;
        }

        /// <summary>
        /// Feeds one HMD sample for automatic calibration. <paramref name="headForward"/> is the HMD's
        /// forward direction in tracking space. Returns true when the estimate changed.
        /// </summary>
        public bool AddSample(float hmdHeight, Vec3 headForward, float dt)
        {
            if (!MathUtil.IsFinite(hmdHeight) || !headForward.IsFinite || !(dt > 0f) || !MathUtil.IsFinite(dt)) return false;
            if (!(hmdHeight >= MinMeasuredHeight && hmdHeight <= MaxMeasuredHeight)) return false;
            float len = headForward.Length;
            if (!(len > 1e-6f) || Math.Abs(headForward.Y / len) > 0.342f) { _heldFor = 0f; return false; } // sin 20 deg
            float measured = hmdHeight;
            hmdHeight = Math.Min(Math.Max(hmdHeight, MinEyeHeight), MaxEyeHeight);
            // the running maximum is of the measured heights: a clamped estimate gives way to any
            // higher one (a child's crouching start, then standing up)
            if (IsCalibrated && measured <= MeasuredEyeHeight + 0.01f) return false;
            if (Math.Abs(measured - _candidateMeasured) > 0.02f)
            {
                _candidate = hmdHeight;
                _candidateMeasured = measured;
                _heldFor = 0f;
                if (IsCalibrated) return false;
                Set(hmdHeight, measured);      // provisional until it has settled
                return true;
            }
            _heldFor += dt;
            if (_heldFor < SettleSeconds) return false;
            Set(_candidate, _candidateMeasured);
            IsCalibrated = true;
            return true;
        }

        void Set(float eyeHeight, float measured)
        {
            UserEyeHeight = eyeHeight;
            MeasuredEyeHeight = measured;
            IsClamped = measured != eyeHeight;
        }
    }
}
