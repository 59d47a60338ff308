namespace GeoPose.Avatar.Samples.Multiplayer.Netcode
{
    /// <summary>What a peer does with one received pose message.</summary>
    public enum PoseRoute
    {
        /// <summary>Drop it: malformed, our own, or not meant for this role.</summary>
        Ignore,
        /// <summary>Queue it as the pose of <c>player</c>.</summary>
        Deliver,
        /// <summary>Server: send it on to every client as <c>player</c>'s, and queue it locally.</summary>
        RelayAndDeliver,
    }

    /// <summary>
    /// The Netcode transport's wire header and routing, kept free of Netcode types so they are
    /// tested outside Unity. Header: byte kind, ulong origin (the player the pose belongs to;
    /// unused in <see cref="ToServer"/>), ushort length, then the packet.
    /// The kind byte is what tells a client's message from a relayed one. The origin cannot: on a
    /// host the server's own client id is 0 too, and Netcode hands a host its own message back
    /// synchronously, from inside the send, with the host as the sender, so a relay keyed on
    /// "origin == 0" relays itself forever.
    /// </summary>
    public static class PoseRelayRules
    {
        /// <summary>A client's own pose, sent to the server.</summary>
        public const byte ToServer = 1;
        /// <summary>A pose the server sends to every client, tagged with its player.</summary>
        public const byte FromServer = 2;
        /// <summary>Bytes before the packet: kind, origin, length.</summary>
        public const int HeaderBytes = 1 + 8 + 2;

        /// <summary>True when <paramref name="remaining"/> unread bytes hold the header.</summary>
        public static bool HeaderFits(int remaining) => remaining >= HeaderBytes;

        /// <summary>True when a packet of <paramref name="length"/> bytes is allowed and present.</summary>
        public static bool PacketFits(int length, int remainingAfterHeader, int maxPacket) =>
            length > 0 && length <= maxPacket && length <= remainingAfterHeader;

        /// <summary>
        /// Decides what to do with a message of <paramref name="kind"/> from
        /// <paramref name="sender"/>; <paramref name="player"/> is whose pose it is.
        /// </summary>
        public static PoseRoute Route(bool isServer, ulong localClientId, ulong sender, byte kind, ulong origin, out ulong player)
        {
            player = origin;
            // Our own message coming back (a host receives what it sends to all): already handled.
            if (sender == localClientId) return PoseRoute.Ignore;
            if (kind == ToServer)
            {
                if (!isServer) return PoseRoute.Ignore;
                player = sender; // who sent it, not what it claims
                return PoseRoute.RelayAndDeliver;
            }
            if (kind == FromServer)
            {
                // Only the server relays; a client claiming to be it is ignored by the server.
                if (isServer || origin == localClientId) return PoseRoute.Ignore;
                return PoseRoute.Deliver;
            }
            return PoseRoute.Ignore;
        }
    }
}
