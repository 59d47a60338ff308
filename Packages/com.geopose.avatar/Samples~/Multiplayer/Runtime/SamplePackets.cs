using System;
using GeoPose.Core;

namespace GeoPose.Avatar.Samples.Multiplayer
{
    /// <summary>
    /// The sample's one place that calls Runtime/Core's packet codec (<see cref="TrackerPacket"/>:
    /// three poses, time and tracked flags, quantised, versioned, CRC-checked).
    /// </summary>
    public static class SamplePackets
    {
        /// <summary>Bytes per packet.</summary>
        public const int MaxSize = TrackerPacket.Size;

        /// <summary>Encodes a frame; returns the byte count (0 when the buffer is too short).</summary>
        public static int Encode(in TrackerFrame frame, Span<byte> packet) =>
            packet.Length < TrackerPacket.Size ? 0 : TrackerPacket.Encode(in frame, packet);

        /// <summary>Decodes a packet; false (no exception) for a short, long, wrong-version or garbage packet.</summary>
        public static bool TryDecode(ReadOnlySpan<byte> packet, out TrackerFrame frame) =>
            TrackerPacket.Decode(packet, out frame) == PacketStatus.Ok;
    }
}
