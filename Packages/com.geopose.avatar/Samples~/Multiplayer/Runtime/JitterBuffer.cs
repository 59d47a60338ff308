using GeoPose.Core;

namespace GeoPose.Avatar.Samples.Multiplayer
{
    /// <summary>
    /// Per remote player: received tracker frames ordered by their sender time stamps, played out
    /// <see cref="Delay"/> seconds behind the sender's clock, interpolated between the two frames
    /// around the playout time (lerp positions, slerp rotations). A late packet older than what was
    /// already played is dropped; a gap (lost packets) is bridged by interpolation; past the newest
    /// frame the last one is held for <see cref="HoldSeconds"/>, then the trackers are reported
    /// lost, which Runtime/Core's guard turns into a held pose. Never NaN: only decoded (finite)
    /// frames enter. Allocation-free.
    /// <para>
    /// Hostile or broken senders: the clock offset (local minus sender time) is the median of the
    /// last <see cref="OffsetWindow"/> accepted packets' offsets; a packet more than
    /// <see cref="ResyncSeconds"/> off it (stamped +60 s or +3600 s) is dropped as an outlier and
    /// does not move playout at all. When <see cref="ResyncPackets"/> packets in a row agree on a
    /// new offset (the sender restarted, or its clock was set), the buffer resynchronises to it
    /// instead of dropping everything as late forever; the 2^32-tick wrap of
    /// the packet's time field (<see cref="TrackerPacket.TimeWrap"/>) is unwrapped seamlessly. A
    /// frame whose tracked poses moved faster than <see cref="MaxSpeed"/> from both the previous
    /// packet and the last accepted one is dropped as physically impossible (a corrupted packet
    /// that passed the CRC), while a real jump (recentring) is accepted from its second packet on.
    /// </para>
    /// </summary>
    public sealed class JitterBuffer
    {
        /// <summary>Accepted packets whose offsets form the clock estimate (odd: a true median).</summary>
        public const int OffsetWindow = 15;
        /// <summary>Consecutive packets that must agree on a new clock before the buffer follows it.</summary>
        public const int ResyncPackets = 8;

        readonly TrackerFrame[] _frames;
        readonly double[] _offsets = new double[OffsetWindow];
        readonly double[] _sorted = new double[OffsetWindow];
        int _count, _offsetCount, _offsetNext, _candidates;
        double _candidateOffset;
        double _lastPlayed = double.NegativeInfinity;
        double _offset = double.NaN; // local clock minus sender clock, the median of recent packets
        double _unwrap;              // added to sender times: a multiple of TrackerPacket.TimeWrap
        TrackerFrame _previous, _accepted;
        bool _hasPrevious, _hasAccepted;

        /// <summary>Playout delay behind the sender's clock (plus the median latency), seconds: absorbs network jitter.</summary>
        public double Delay = 0.1;

        /// <summary>How long the last frame is held once the buffer runs dry, seconds.</summary>
        public double HoldSeconds = 0.5;

        /// <summary>
        /// A packet whose clock offset differs from the estimate by more than this is an outlier
        /// (dropped), unless <see cref="ResyncPackets"/> in a row agree on a new offset. Seconds.
        /// </summary>
        public double ResyncSeconds = 1.0;

        /// <summary>
        /// Fastest plausible tracker motion, m/s (a hand's fastest throw is about 15 m/s; 0 or
        /// less turns the check off). Checked with <see cref="JumpSlack"/> added for tracking noise.
        /// </summary>
        public float MaxSpeed = 20f;

        /// <summary>Distance any tracker may move between two packets regardless of their time difference, metres.</summary>
        public float JumpSlack = 0.05f;

        /// <summary>Frames dropped for arriving too late, as duplicates, or with a non-finite time.</summary>
        public long Late { get; private set; }
        /// <summary>Frames dropped because their time stamp disagreed with the sender's clock (future or past stamps).</summary>
        public long ClockOutliers { get; private set; }
        /// <summary>Frames dropped as physically impossible jumps.</summary>
        public long Implausible { get; private set; }
        /// <summary>Times the buffer resynchronised to a new sender clock (restart, clock set).</summary>
        public long Resyncs { get; private set; }
        /// <summary>Local time of the last frame that entered the buffer (NaN before the first).</summary>
        public double LastArrival { get; private set; } = double.NaN;

        /// <summary>Creates a buffer of <paramref name="capacity"/> frames.</summary>
        public JitterBuffer(int capacity = 64)
        {
            if (capacity < 2) throw new System.ArgumentOutOfRangeException(nameof(capacity), "at least 2 frames");
            _frames = new TrackerFrame[capacity];
        }

        /// <summary>Frames buffered.</summary>
        public int Count => _count;

        /// <summary>The current clock offset estimate (local minus sender seconds), NaN before the first frame.</summary>
        public double ClockOffset => _offset;

        /// <summary>Whether no frame has entered for more than <paramref name="seconds"/> at local time <paramref name="now"/> (or none ever did).</summary>
        public bool SilentFor(double now, double seconds) => double.IsNaN(LastArrival) || now - LastArrival > seconds;

        /// <summary>Forgets everything (a player left; the slot is reused): counters stay.</summary>
        public void Reset()
        {
            _count = 0;
            _offsetCount = 0;
            _offsetNext = 0;
            _candidates = 0;
            _lastPlayed = double.NegativeInfinity;
            _offset = double.NaN;
            _unwrap = 0;
            _hasPrevious = _hasAccepted = false;
            LastArrival = double.NaN;
        }

        /// <summary>Adds a received frame (sender clock) at local time <paramref name="now"/>.</summary>
        public void Add(in TrackerFrame received, double now)
        {
            if (!IsFinite(received.Time) || !IsFinite(now)) { Late++; return; }
            TrackerFrame frame = received;
            double unwrap = Unwrapped(received.Time);
            frame.Time += unwrap;
            double offset = now - frame.Time;
            if (double.IsNaN(_offset)) _offset = offset;
            if (System.Math.Abs(offset - _offset) > ResyncSeconds)
            {
                // Off the sender's clock: a hostile or corrupted stamp, unless the next packets agree
                // with it (the sender restarted or its clock was set): then follow the new clock.
                if (_candidates > 0 && System.Math.Abs(offset - _candidateOffset) <= ResyncSeconds) _candidates++;
                else { _candidateOffset = offset; _candidates = 1; }
                if (_candidates < ResyncPackets) { ClockOutliers++; return; }
                Resyncs++;
                _count = 0;
                _offsetCount = _offsetNext = 0;
                _lastPlayed = double.NegativeInfinity;
                _hasPrevious = _hasAccepted = false;
                _offset = offset;
            }
            _candidates = 0;
            _unwrap = unwrap; // a packet that agrees with the clock confirms a wrap

            // A copy of a frame already played or buffered (a network duplicate, often late) is
            // dropped before it can move the clock: its late arrival says nothing about the
            // sender's clock, and counted in the median it pushes playout back and forth.
            if (frame.Time <= _lastPlayed || IsBuffered(frame.Time)) { Late++; return; }

            bool jumpFromPrevious = _hasPrevious && Jumps(in _previous, in frame);
            bool jumpFromAccepted = _hasAccepted && Jumps(in _accepted, in frame);
            _previous = frame; _hasPrevious = true;
            // Away from both the previous packet and the last accepted one: a corrupted packet. Away
            // from the accepted one only: a real jump (recentring), confirmed by its second packet.
            if (jumpFromPrevious && (jumpFromAccepted || !_hasAccepted)) { Implausible++; return; }
            PushOffset(offset);
            _offset = Median();

            // insertion by time (frames mostly arrive in order: a short backwards walk)
            int i = _count;
            while (i > 0 && _frames[i - 1].Time > frame.Time) i--;
            if (_count == _frames.Length)
            {
                System.Array.Copy(_frames, 1, _frames, 0, _count - 1); // full: forget the oldest
                _count--;
                if (--i < 0) { Late++; return; }
            }
            for (int k = _count; k > i; k--) _frames[k] = _frames[k - 1];
            _frames[i] = frame;
            _count++;
            _accepted = frame; _hasAccepted = true;
            LastArrival = now;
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

        bool IsBuffered(double time)
        {
            for (int i = _count - 1; i >= 0; i--)
            {
                if (_frames[i].Time == time) return true;
                if (_frames[i].Time < time) return false;
            }
            return false;
        }

        // The wrap correction for a sender time: the current one, or one period more when the time
        // fell back by over half the period (the 32-bit tick counter wrapped). Committed only when
        // the packet is accepted, so one hostile stamp cannot shift every later packet by a period.
        double Unwrapped(double senderTime)
        {
            if (!_hasAccepted) return _unwrap;
            double t = senderTime + _unwrap;
            if (t < _accepted.Time - TrackerPacket.TimeWrap * 0.5) return _unwrap + TrackerPacket.TimeWrap;
            if (t > _accepted.Time + TrackerPacket.TimeWrap * 0.5 && _unwrap >= TrackerPacket.TimeWrap) return _unwrap - TrackerPacket.TimeWrap;
            return _unwrap;
        }

        void PushOffset(double offset)
        {
            _offsets[_offsetNext] = offset;
            _offsetNext = (_offsetNext + 1) % OffsetWindow;
            if (_offsetCount < OffsetWindow) _offsetCount++;
        }

        // Median of the recent offsets (the lower middle for an even count), by insertion sort of a copy.
        double Median()
        {
            int n = _offsetCount;
            for (int i = 0; i < n; i++)
            {
                double v = _offsets[i];
                int j = i;
                while (j > 0 && _sorted[j - 1] > v) { _sorted[j] = _sorted[j - 1]; j--; }
                _sorted[j] = v;
            }
            return _sorted[(n - 1) / 2];
        }

        bool Jumps(in TrackerFrame from, in TrackerFrame to)
        {
            if (!(MaxSpeed > 0f)) return false;
            double dt = System.Math.Abs(to.Time - from.Time);
            double allowed = MaxSpeed * dt + JumpSlack;
            for (int s = 0; s < 3; s++)
            {
                TrackerSample a = from[s], b = to[s];
                if (!a.Tracked || !b.Tracked) continue;
                Vec3 d = b.Position - a.Position;
                if ((double)d.X * d.X + (double)d.Y * d.Y + (double)d.Z * d.Z > allowed * allowed) return true;
            }
            return false;
        }

        static bool IsFinite(double v) => !double.IsNaN(v) && !double.IsInfinity(v);

        static TrackerSample Lerp(in TrackerSample a, in TrackerSample b, float w)
        {
            if (!a.Tracked || !b.Tracked) return w < 0.5f ? a : b; // never blend with a lost pose
            return new TrackerSample(Vec3.Lerp(a.Position, b.Position, w), Quat.Slerp(a.Rotation, b.Rotation, w), true);
        }
    }
}
