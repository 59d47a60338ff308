using System;

namespace GeoPose.Core
{
    /// <summary>
    /// The windowed model's input for one avatar: a ring of the last 35 feature frames at 60 Hz.
    /// Before 35 frames have been seen, and after a discontinuity, the window is filled with the
    /// newest frame repeated (a person standing still) rather than zeros, which the model never saw
    /// in training.
    /// </summary>
    internal sealed class WindowedHistory
    {
        readonly float[] _ring;
        readonly int _window, _size;
        int _next;   // slot the next frame goes to = the oldest frame once full
        bool _primed;

        /// <summary>Creates an empty history of window frames (<see cref="ModelShape.Window"/>) of frameSize floats (the model's <see cref="ModelConstants.FeatureSize"/>).</summary>
        public WindowedHistory(int window, int frameSize)
        {
            if (window < 1 || frameSize < 1) throw new ArgumentOutOfRangeException(nameof(window));
            _window = window; _size = frameSize;
            _ring = new float[window * frameSize];
        }

        /// <summary>Frames in the window.</summary>
        public int Window => _window;
        /// <summary>False until the first frame arrives.</summary>
        public bool IsPrimed => _primed;

        /// <summary>Appends a frame (the first one fills the whole window).</summary>
        public void Push(ReadOnlySpan<float> frame)
        {
            if (!_primed) { Fill(frame); return; }
            frame.Slice(0, _size).CopyTo(new Span<float>(_ring, _next * _size, _size));
            _next = (_next + 1) % _window;
        }

        /// <summary>Replaces the whole window by the frame repeated (start, teleport, long gap).</summary>
        public void Fill(ReadOnlySpan<float> frame)
        {
            for (int i = 0; i < _window; i++) frame.Slice(0, _size).CopyTo(new Span<float>(_ring, i * _size, _size));
            _next = 0;
            _primed = true;
        }

        /// <summary>Forgets everything; the next Push fills the window.</summary>
        public void Clear() { _primed = false; _next = 0; Array.Clear(_ring, 0, _ring.Length); }

        /// <summary>Writes the window oldest frame first into dst (window * frameSize floats).</summary>
        public void CopyTo(Span<float> dst)
        {
            int tail = (_window - _next) * _size;
            new ReadOnlySpan<float>(_ring, _next * _size, tail).CopyTo(dst);
            new ReadOnlySpan<float>(_ring, 0, _next * _size).CopyTo(dst.Slice(tail));
        }
    }
}
