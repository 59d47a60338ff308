using System;

namespace GeoPose.Avatar.Samples.Multiplayer
{
    /// <summary>
    /// The sample's networking, as small as it can be: each client sends only its own tracker
    /// packets (Runtime/Core's packet codec: three poses, time, tracked flags) and receives everyone
    /// else's. Every client rebuilds the remote avatars locally with the same model, so what travels
    /// is three poses per player and frame, never a skeleton.
    /// </summary>
    public interface IPoseTransport : IDisposable
    {
        /// <summary>True while packets can be sent and received.</summary>
        bool IsConnected { get; }

        /// <summary>Sends this client's packet to every other client (unreliable, sequenced is enough).</summary>
        void Send(ReadOnlySpan<byte> packet);

        /// <summary>
        /// Takes the next received packet into <paramref name="buffer"/>. Returns false when none is
        /// waiting. Allocation-free: packets are copied into the caller's buffer.
        /// </summary>
        bool TryReceive(byte[] buffer, out int length, out ulong playerId);

        /// <summary>Advances the transport's clock (the loopback's simulated remote players send here).</summary>
        void Tick(double time);
    }
}
