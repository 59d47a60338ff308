using System;
using GeoPose.Core;

namespace GeoPose.Avatar.Samples.Multiplayer
{
    /// <summary>
    /// Which remote player drives which avatar slot, engine-free: a new player takes a free slot, a
    /// player silent for <see cref="LeaveSeconds"/> (or leaving) frees it, each slot has its jitter
    /// buffer. Whenever the person behind a slot may have changed, the avatar is reset (its height
    /// calibration, filters and model history): when a new player takes the slot, and when the
    /// slot's buffer resynchronises to a new sender clock, which is what a player id reused by a new
    /// sender looks like (a restarted sender gets a reset it does not need, and recalibrates in half
    /// a second). Allocation-free after construction.
    /// </summary>
    public sealed class PlayerSlots
    {
        readonly ulong[] _player;
        readonly bool[] _used;
        readonly JitterBuffer[] _buffers;
        readonly Action<int> _resetAvatar;

        /// <summary>A player whose packets stop for this long has left: its slot is freed for the next new player. Seconds.</summary>
        public double LeaveSeconds = 5.0;

        /// <summary>Slots for <paramref name="count"/> players; <paramref name="resetAvatar"/>(slot) resets that slot's avatar.</summary>
        public PlayerSlots(int count, Action<int> resetAvatar)
        {
            if (count < 1) throw new ArgumentOutOfRangeException(nameof(count), "at least one slot");
            _resetAvatar = resetAvatar ?? throw new ArgumentNullException(nameof(resetAvatar));
            _player = new ulong[count];
            _used = new bool[count];
            _buffers = new JitterBuffer[count];
            for (int i = 0; i < count; i++) _buffers[i] = new JitterBuffer();
        }

        /// <summary>Slots.</summary>
        public int Count => _used.Length;
        /// <summary>Slots in use.</summary>
        public int Active { get; private set; }
        /// <summary>Whether a slot has a player.</summary>
        public bool Used(int slot) => _used[slot];
        /// <summary>The player of a slot (meaningful while <see cref="Used"/>).</summary>
        public ulong Player(int slot) => _player[slot];
        /// <summary>A slot's jitter buffer.</summary>
        public JitterBuffer Buffer(int slot) => _buffers[slot];

        /// <summary>Queues a decoded frame of a player; returns its slot, or -1 when it has none and none is free.</summary>
        public int Receive(ulong player, in TrackerFrame frame, double now)
        {
            int slot = Find(player);
            if (slot < 0) return -1;
            JitterBuffer b = _buffers[slot];
            long resyncs = b.Resyncs;
            b.Add(frame, now);
            if (b.Resyncs != resyncs) _resetAvatar(slot);
            return slot;
        }

        /// <summary>Frees the slot of a player who left (a transport's disconnect event); false when the player has none.</summary>
        public bool Leave(ulong player)
        {
            for (int i = 0; i < _used.Length; i++)
                if (_used[i] && _player[i] == player) { Free(i); return true; }
            return false;
        }

        /// <summary>Frees the slots of players silent for <see cref="LeaveSeconds"/> at local time <paramref name="now"/> (left without a goodbye).</summary>
        public void Expire(double now)
        {
            for (int i = 0; i < _used.Length; i++)
                if (_used[i] && _buffers[i].SilentFor(now, LeaveSeconds)) Free(i);
        }

        int Find(ulong player)
        {
            int free = -1;
            for (int i = 0; i < _used.Length; i++)
            {
                if (_used[i] && _player[i] == player) return i;
                if (!_used[i] && free < 0) free = i;
            }
            if (free < 0) return -1;
            _used[free] = true;
            _player[free] = player;
            _buffers[free].Reset();
            Active++;
            _resetAvatar(free); // a new player: its own calibration and history
            return free;
        }

        void Free(int slot)
        {
            _used[slot] = false;
            _buffers[slot].Reset();
            Active--;
        }
    }
}
