using System;

namespace GeoPose.Core
{
    /// <summary>Outcome of <see cref="TrackerPacket.Decode"/>.</summary>
    public enum PacketStatus
    {
        /// <summary>Decoded.</summary>
        Ok,
        /// <summary>Fewer bytes than a packet.</summary>
        TooShort,
        /// <summary>More bytes than a packet (the transport must frame packets).</summary>
        TooLong,
        /// <summary>A version this build does not read.</summary>
        WrongVersion,
        /// <summary>Reserved flag bits set: not a packet of this format.</summary>
        ReservedBitsSet,
        /// <summary>The CRC-32 does not match: corrupted or not a packet.</summary>
        BadChecksum,
        /// <summary>Time, poses and rotations are all zero bytes: a zeroed buffer, not a sender's pose ("everyone at the origin").</summary>
        EmptyPayload,
        /// <summary>A tracker flagged as tracked sits exactly at the origin (all position bytes zero): a zeroed field, not a pose.</summary>
        TrackedAtOrigin,
    }

    /// <summary>
    /// The multiplayer wire format: a client sends its three tracker poses, time and tracked flags;
    /// every receiver rebuilds the body locally with the same model. Version 2, 40 bytes, little-endian:
    /// <list type="table">
    /// <item><term>0</term><description>version (2)</description></item>
    /// <item><term>1</term><description>flags: bit 0 head, 1 left, 2 right tracked; bits 3-7 reserved (0)</description></item>
    /// <item><term>2-5</term><description>time, uint32 in 0.1 ms: wraps every 429,496.7296 s (~5 days); a receiver uses differences</description></item>
    /// <item><term>6-23</term><description>positions head, left, right (x, y, z): int16, +-16 m room (a step of 0.49 mm); a tracker beyond it goes untracked, a tracked one within half a step of the origin one step up</description></item>
    /// <item><term>24-35</term><description>rotations head, left, right: smallest-three, uint32 each: 2 bits index of the largest
    /// component (made positive), 3 x 10 bits for the others in [-1/sqrt2, 1/sqrt2]</description></item>
    /// <item><term>36-39</term><description>CRC-32 (IEEE 802.3, the zlib/PNG one: reflected polynomial 0xEDB88320,
    /// initial value and final xor 0xFFFFFFFF) of bytes 0-35, little-endian</description></item>
    /// </list>
    /// Version 1 had a CRC-8 in byte 36 (37 bytes), which lets 1 in 256 random corruptions through;
    /// the CRC-32 catches every burst of up to 32 bits and all but 1 in 2^32 of the rest, for 3 more
    /// bytes a packet (180 B/s at 60 Hz, 270 B/s at 90 Hz per player). A payload of all zero bytes, or
    /// a tracked tracker at exactly the origin, is refused even with a good CRC: that is a zeroed
    /// buffer, not a pose. Non-finite poses are sent as untracked (origin, identity). Decoding never
    /// throws: a hostile packet gives a status, and any packet that passes decodes to finite
    /// positions and unit quaternions. Measured in the tests: round-trip error under 0.25 mm per axis
    /// and 0.25 deg (mean 0.08 deg). Physically impossible jumps between packets are the
    /// receiver's check (it knows the previous packet).
    /// </summary>
    public static class TrackerPacket
    {
        /// <summary>The format version written.</summary>
        public const byte Version = 2;
        /// <summary>Bytes per packet.</summary>
        public const int Size = 40;
        /// <summary>Bytes covered by the CRC (all but the CRC itself).</summary>
        const int Body = Size - 4;
        /// <summary>Half-extent of the room positions are quantised in, metres.</summary>
        public const float RoomHalfExtent = 16f;
        /// <summary>Seconds per time tick.</summary>
        public const double TimeTick = 1e-4;
        /// <summary>Seconds after which the time field wraps to 0 (2^32 ticks); receivers unwrap by differences.</summary>
        public const double TimeWrap = 4294967296.0 * TimeTick;

        const float PosScale = 32767f / RoomHalfExtent;
        const float QuatRange = 0.70710678f;   // the three smallest components lie in [-1/sqrt2, 1/sqrt2]
        const int QuatSteps = 1023;

        /// <summary>Encodes a frame into dst (at least Size bytes); returns Size. Throws only for a short buffer (a programming error).</summary>
        public static int Encode(in TrackerFrame frame, Span<byte> dst)
        {
            if (dst.Length < Size) throw new ArgumentException("a tracker packet needs " + Size + " bytes", nameof(dst));
            int flags = 0;
            double t = frame.Time;
            double ticks = MathUtil.IsFinite(t) && t > 0 ? Math.Floor(t / TimeTick + 0.5) % 4294967296.0 : 0.0;
            WriteU32(dst, 2, (uint)ticks);
            for (int s = 0; s < 3; s++)
            {
                TrackerSample sample = frame[s];
                Quat q = Quat.Identity;
                // a pose outside the room the codec spans would arrive clamped, a wrong pose: it
                // goes as untracked instead, which the receiver holds
                bool ok = sample.Tracked && sample.Position.IsFinite && InRoom(sample.Position) && Quat.TryNormalize(sample.Rotation, out q);
                if (!ok) q = Quat.Identity;
                Vec3 p = ok ? sample.Position : Vec3.Zero;
                if (ok) flags |= 1 << s;
                short x = Quantise(p.X), y = Quantise(p.Y), z = Quantise(p.Z);
                // a tracked pose within half a step of the origin would read as a zeroed field
                // (TrackedAtOrigin): it goes one step (0.49 mm) up instead
                if (ok && x == 0 && y == 0 && z == 0) y = 1;
                WriteI16(dst, 6 + s * 6, x);
                WriteI16(dst, 8 + s * 6, y);
                WriteI16(dst, 10 + s * 6, z);
                WriteU32(dst, 24 + s * 4, PackQuat(q));
            }
            dst[0] = Version;
            dst[1] = (byte)flags;
            WriteU32(dst, Body, Crc32(dst.Slice(0, Body)));
            return Size;
        }

        /// <summary>Decodes a packet. Never throws; on any status but Ok, frame is default.</summary>
        public static PacketStatus Decode(ReadOnlySpan<byte> packet, out TrackerFrame frame)
        {
            frame = default(TrackerFrame);
            if (packet.Length < Size) return packet.Length >= 1 && packet[0] != Version ? PacketStatus.WrongVersion : PacketStatus.TooShort;
            if (packet[0] != Version) return PacketStatus.WrongVersion;
            if (packet.Length > Size) return PacketStatus.TooLong;
            if ((packet[1] & 0xF8) != 0) return PacketStatus.ReservedBitsSet;
            if (Crc32(packet.Slice(0, Body)) != ReadU32(packet, Body)) return PacketStatus.BadChecksum;
            int flags = packet[1];
            bool empty = true;
            for (int i = 2; i < Body && empty; i++) empty = packet[i] == 0;
            if (empty) return PacketStatus.EmptyPayload;
            for (int s = 0; s < 3; s++)
            {
                if ((flags & (1 << s)) == 0) continue;
                bool zero = true;
                for (int i = 6 + s * 6; i < 12 + s * 6 && zero; i++) zero = packet[i] == 0;
                if (zero) return PacketStatus.TrackedAtOrigin;
            }
            frame.Time = ReadU32(packet, 2) * TimeTick;
            for (int s = 0; s < 3; s++)
            {
                var p = new Vec3(ReadI16(packet, 6 + s * 6) / PosScale, ReadI16(packet, 8 + s * 6) / PosScale, ReadI16(packet, 10 + s * 6) / PosScale);
                frame[s] = new TrackerSample(p, UnpackQuat(ReadU32(packet, 24 + s * 4)), (flags & (1 << s)) != 0);
            }
            return PacketStatus.Ok;
        }

        static bool InRoom(Vec3 p) =>
            Math.Abs(p.X) <= RoomHalfExtent && Math.Abs(p.Y) <= RoomHalfExtent && Math.Abs(p.Z) <= RoomHalfExtent;

        static short Quantise(float v)
        {
            float q = (float)Math.Round(v * PosScale);
            if (q > 32767f) q = 32767f; else if (q < -32767f) q = -32767f;
            return (short)q;
        }

        static uint PackQuat(Quat q)
        {
            int largest = 0;
            float ax = Math.Abs(q.X), ay = Math.Abs(q.Y), az = Math.Abs(q.Z), aw = Math.Abs(q.W), m = ax;
            if (ay > m) { m = ay; largest = 1; }
            if (az > m) { m = az; largest = 2; }
            if (aw > m) { largest = 3; }
            float sign = Component(q, largest) < 0f ? -1f : 1f;   // q and -q are the same rotation
            uint bits = (uint)largest << 30;
            int shift = 20;
            for (int i = 0; i < 4; i++)
            {
                if (i == largest) continue;
                float v = Component(q, i) * sign;
                float u = (v + QuatRange) / (2f * QuatRange);
                int k = (int)Math.Round(MathUtil.Clamp(u, 0f, 1f) * QuatSteps);
                bits |= (uint)k << shift;
                shift -= 10;
            }
            return bits;
        }

        static Quat UnpackQuat(uint bits)
        {
            int largest = (int)(bits >> 30);
            float a = 0f, b = 0f, c = 0f;
            int shift = 20;
            for (int n = 0; n < 3; n++)
            {
                float v = ((bits >> shift) & 0x3FF) / (float)QuatSteps * 2f * QuatRange - QuatRange;
                if (n == 0) a = v; else if (n == 1) b = v; else c = v;
                shift -= 10;
            }
            float l = (float)Math.Sqrt(Math.Max(0.0, 1.0 - a * a - b * b - c * c));
            Quat q;
            switch (largest)
            {
                case 0: q = new Quat(l, a, b, c); break;
                case 1: q = new Quat(a, l, b, c); break;
                case 2: q = new Quat(a, b, l, c); break;
                default: q = new Quat(a, b, c, l); break;
            }
            return q.Normalized;
        }

        static float Component(Quat q, int i) => i == 0 ? q.X : i == 1 ? q.Y : i == 2 ? q.Z : q.W;

        /// <summary>CRC-8, polynomial 0x07, initial value 0 (version 1's check; kept to measure it against the CRC-32).</summary>
        public static byte Crc8(ReadOnlySpan<byte> data)
        {
            int crc = 0;
            for (int i = 0; i < data.Length; i++)
            {
                crc ^= data[i];
                for (int k = 0; k < 8; k++) crc = (crc & 0x80) != 0 ? ((crc << 1) ^ 0x07) & 0xFF : (crc << 1) & 0xFF;
            }
            return (byte)crc;
        }

        /// <summary>CRC-32 (IEEE 802.3 / zlib): reflected polynomial 0xEDB88320, initial value and final xor 0xFFFFFFFF.</summary>
        public static uint Crc32(ReadOnlySpan<byte> data)
        {
            uint[] table = Crc32Table;
            uint crc = 0xFFFFFFFFu;
            for (int i = 0; i < data.Length; i++) crc = table[(crc ^ data[i]) & 0xFF] ^ (crc >> 8);
            return ~crc;
        }

        static readonly uint[] Crc32Table = MakeCrc32Table();

        static uint[] MakeCrc32Table()
        {
            var t = new uint[256];
            for (uint n = 0; n < 256; n++)
            {
                uint c = n;
                for (int k = 0; k < 8; k++) c = (c & 1) != 0 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
                t[n] = c;
            }
            return t;
        }

        static void WriteU32(Span<byte> d, int o, uint v) { d[o] = (byte)v; d[o + 1] = (byte)(v >> 8); d[o + 2] = (byte)(v >> 16); d[o + 3] = (byte)(v >> 24); }
        static uint ReadU32(ReadOnlySpan<byte> d, int o) => (uint)(d[o] | d[o + 1] << 8 | d[o + 2] << 16 | d[o + 3] << 24);
        static void WriteI16(Span<byte> d, int o, short v) { d[o] = (byte)v; d[o + 1] = (byte)(v >> 8); }
        static short ReadI16(ReadOnlySpan<byte> d, int o) => (short)(d[o] | d[o + 1] << 8);
    }
}
