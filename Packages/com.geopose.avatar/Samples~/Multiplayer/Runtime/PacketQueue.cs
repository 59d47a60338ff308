using System;

namespace GeoPose.Avatar.Samples.Multiplayer
{
    /// <summary>
    /// A fixed ring of packet slots shared by the transports: preallocated, so receiving never
    /// allocates; when full, the oldest packet is dropped (pose packets are only useful fresh).
    /// </summary>
    public sealed class PacketQueue
    {
        readonly byte[][] _data;
        readonly int[] _length;
        readonly ulong[] _player;
        int _head, _count;

        /// <summary>Packets dropped because the queue was full or the packet too long.</summary>
        public long Dropped { get; private set; }

        /// <summary>Creates a queue of <paramref name="capacity"/> packets of at most <paramref name="maxPacket"/> bytes.</summary>
        public PacketQueue(int capacity, int maxPacket)
        {
            _data = new byte[capacity][];
            for (int i = 0; i < capacity; i++) _data[i] = new byte[maxPacket];
            _length = new int[capacity];
            _player = new ulong[capacity];
        }

        /// <summary>Packets waiting.</summary>
        public int Count => _count;

        /// <summary>Appends a packet (drops the oldest when full).</summary>
        public void Enqueue(ReadOnlySpan<byte> packet, ulong player)
        {
            if (packet.Length > _data[0].Length) { Dropped++; return; }
            if (_count == _data.Length) { _head = (_head + 1) % _data.Length; _count--; Dropped++; }
            int slot = (_head + _count) % _data.Length;
            packet.CopyTo(_data[slot]);
            _length[slot] = packet.Length;
            _player[slot] = player;
            _count++;
        }

        /// <summary>Removes the oldest packet into buffer.</summary>
        public bool TryDequeue(byte[] buffer, out int length, out ulong player)
        {
            length = 0; player = 0;
            if (_count == 0) return false;
            length = Math.Min(_length[_head], buffer.Length);
            Array.Copy(_data[_head], buffer, length);
            player = _player[_head];
            _head = (_head + 1) % _data.Length;
            _count--;
            return true;
        }
    }
}
