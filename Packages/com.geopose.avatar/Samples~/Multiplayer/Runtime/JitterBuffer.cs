using GeoPose.Core;

namespace GeoPose.Avatar.Samples.Multiplayer
{
    /// <summary>
    /// Per remote player: received tracker frames ordered by their sender time stamps, played out
    /// <see cref="Delay"/> seconds behind the newest one, interpolated between the two frames around
    /// the playout time (lerp positions, slerp rotations). A late packet older than what was already
    /// played is dropped; a gap (lost packets) is bridged by interpolation; past the newest frame
    /// the last one is held for <see cref="HoldSeconds"/>, then the trackers are reported lost,
    /// which Runtime/Core's guard turns into a held pose. Never NaN: only decoded (finite) frames
    /// enter. Allocation-free.
    /// </summary>
    public sealed class JitterBuffer
    {
        readonly TrackerFrame[] _frames;
        int _count;
        double _lastPlayed = double.NegativeInfinity;
        double _offset = double.NaN; // local clock minus sender clock, smoothed

        /// <summary>Playout delay behind the newest frame, seconds (absorbs network jitter).</summary>
        public double Delay = 0.1;

        /// <summary>How long the last frame is held once the buffer runs dry, seconds.</summary>
        public double HoldSeconds = 0.5;

        /// <summary>Frames dropped for arriving too late or out of order beyond repair.</summary>
        public long Late { get; private set; }

        /// <summary>Creates a buffer of <paramref name="capacity"/> frames.</summary>
        public JitterBuffer(int capacity = 64) { _frames = new TrackerFrame[capacity]; }

        /// <summary>Frames buffered.</summary>
        public int Count => _count;

        /// <summary>Adds a received frame (sender clock) at local time <paramref name="now"/>.</summary>
        public void Add(in TrackerFrame frame, double now)
        {
            if (double.IsNaN(frame.Time) || double.IsInfinity(frame.Time)) { Late++; return; }
            if (frame.Time <= _lastPlayed) { Late++; return; }
            double offset = now - frame.Time;
            _offset = double.IsNaN(_offset) || offset < _offset ? offset : _offset + 0.01 * (offset - _offset);
            // insertion by time (frames mostly arrive in order: a short backwards walk)
            int i = _count;
            while (i > 0 && _frames[i - 1].Time > frame.Time) i--;
            if (i > 0 && _frames[i - 1].Time == frame.Time) { Late++; return; } // duplicate
            if (_count == _frames.Length)
            {
                System.Array.Copy(_frames, 1, _frames, 0, _count - 1); // full: forget the oldest
                _count--;
                if (--i < 0) { Late++; return; }
            }
            for (int k = _count; k > i; k--) _frames[k] = _frames[k - 1];
            _frames[i] = frame;
            _count++;
        }

        /// <summary>
        /// The frame to show at local time <paramref name="now"/>, stamped with the playout time on
        /// the sender's clock. Returns false before the first frame.
        /// </summary>
        public bool TrySample(double now, out TrackerFrame frame)
        {
            frame = default;
            if (_count == 0 || double.IsNaN(_offset)) return false;
            double t = now - _offset - Delay;
            // drop frames that are entirely in the past (keep one before t for interpolation)
            int drop = 0;
            while (drop + 1 < _count && _frames[drop + 1].Time <= t) drop++;
            if (drop > 0)
            {
                System.Array.Copy(_frames, drop, _frames, 0, _count - drop);
                _count -= drop;
            }
            TrackerFrame a = _frames[0];
            if (t <= a.Time || _count == 1)
            {
                frame = a;
                if (t > a.Time + HoldSeconds) { frame.Head.Tracked = frame.Left.Tracked = frame.Right.Tracked = false; }
                frame.Time = t > a.Time ? t : a.Time;
                _lastPlayed = a.Time;
                return true;
            }
            TrackerFrame b = _frames[1];
            float w = (float)((t - a.Time) / (b.Time - a.Time));
            frame.Time = t;
            frame.Head = Lerp(a.Head, b.Head, w);
            frame.Left = Lerp(a.Left, b.Left, w);
            frame.Right = Lerp(a.Right, b.Right, w);
            _lastPlayed = a.Time;
            return true;
        }

        static TrackerSample Lerp(in TrackerSample a, in TrackerSample b, float w)
        {
            if (!a.Tracked || !b.Tracked) return w < 0.5f ? a : b; // never blend with a lost pose
            return new TrackerSample(Vec3.Lerp(a.Position, b.Position, w), Quat.Slerp(a.Rotation, b.Rotation, w), true);
        }
    }
}
