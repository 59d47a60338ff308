using System;

namespace GeoPose.Core
{
    /// <summary>
    /// Where one avatar's head has been facing, as extra network inputs (the Python twin is
    /// Training~'s features.heading_history): for each time constant tau, the (sin, cos) of the angle
    /// from the current heading to an exponential average of the headings over tau seconds, in the
    /// current avatar frame. The avatar frame turns with the head, so the 27 tracker columns cannot
    /// say that the head has just turned while the body stayed. An average, not a turn rate: tracker
    /// noise differentiated at the model's rate would drown a turn rate. Allocation-free after
    /// construction; <see cref="Reset"/> when the model's own history restarts.
    /// </summary>
    internal sealed class HeadingHistory
    {
        /// <summary>Floats per time constant.</summary>
        public const int PerTimeConstant = 2;

        readonly float[] _alpha;
        readonly Vec3[] _average;
        bool _started;

        /// <summary>An average per time constant (seconds, each > 0), stepped once per model tick at rateHz.</summary>
        public HeadingHistory(float[] timeConstantsSeconds, float rateHz)
        {
            if (timeConstantsSeconds == null) throw new ArgumentNullException(nameof(timeConstantsSeconds));
            if (!(rateHz > 0f) || float.IsInfinity(rateHz)) throw new ArgumentOutOfRangeException(nameof(rateHz), rateHz, "the model's rate must be > 0 Hz");
            _alpha = new float[timeConstantsSeconds.Length];
            _average = new Vec3[timeConstantsSeconds.Length];
            for (int k = 0; k < _alpha.Length; k++)
            {
                float tau = timeConstantsSeconds[k];
                if (!(tau > 0f) || float.IsInfinity(tau))
                    throw new ArgumentOutOfRangeException(nameof(timeConstantsSeconds), tau, "time constant " + k + " must be > 0 s");
                _alpha[k] = (float)(1.0 - Math.Exp(-1.0 / (rateHz * (double)tau)));
            }
        }

        /// <summary>Floats <see cref="Write"/> fills.</summary>
        public int Size => _alpha.Length * PerTimeConstant;

        /// <summary>Starts again: the next frame's heading starts every average.</summary>
        public void Reset() => _started = false;

        /// <summary>Steps every average to this tick's avatar frame and writes the (sin, cos) pairs into dst[0..Size).</summary>
        public void Write(in AvatarFrame frame, Span<float> dst)
        {
            if (dst.Length < Size) throw new ArgumentException("the heading history needs " + Size + " floats", nameof(dst));
            Vec3 x = frame.M.Row(0), z = frame.M.Row(2);
            for (int k = 0; k < _alpha.Length; k++)
            {
                Vec3 avg = _started ? _average[k] : z;
                float a = _alpha[k];
                avg = new Vec3((1f - a) * avg.X + a * z.X, (1f - a) * avg.Y + a * z.Y, (1f - a) * avg.Z + a * z.Z);
                float len = avg.Length;
                // opposite headings average to nothing: the current one takes over
                avg = len > 1e-9f ? new Vec3(avg.X / len, avg.Y / len, avg.Z / len) : z;
                _average[k] = avg;
                dst[PerTimeConstant * k] = Vec3.Dot(avg, x);
                dst[PerTimeConstant * k + 1] = Vec3.Dot(avg, z);
            }
            _started = true;
        }
    }
}
