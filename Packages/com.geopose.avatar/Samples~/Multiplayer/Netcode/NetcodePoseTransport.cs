#if GEOPOSE_NETCODE
using System;
using Unity.Collections;
using Unity.Netcode;
using UnityEngine;

namespace GeoPose.Avatar.Samples.Multiplayer.Netcode
{
    /// <summary>
    /// <see cref="IPoseTransport"/> over Netcode for GameObjects named messages (compiled only when
    /// com.unity.netcode.gameobjects is installed: the asmdef's versionDefines set GEOPOSE_NETCODE).
    /// Clients send their packet to the server; the server relays it to everyone, tagged with the
    /// sender's client id; each client drops its own, and a host ignores its own relay coming back
    /// (routing and header in <see cref="PoseRelayRules"/>). Unreliable sequenced delivery: a lost pose
    /// packet is bridged by the jitter buffer, a resent one would only arrive too late.
    /// Add it beside the scene's NetworkManager and start a host/client as usual.
    /// </summary>
    [AddComponentMenu("GeoPose/Samples/Netcode Pose Transport")]
    public sealed class NetcodePoseTransport : MonoBehaviour, IPoseTransport
    {
        const string Message = "GeoPose.Pose";
        const int MaxPacket = 256;

        readonly PacketQueue _queue = new PacketQueue(256, MaxPacket);
        readonly byte[] _scratch = new byte[MaxPacket]; // received packet
        readonly byte[] _send = new byte[MaxPacket];    // outgoing copy: a host's send re-enters OnMessage
        NetworkManager _manager;

        /// <inheritdoc/>
        public bool IsConnected => _manager != null && _manager.IsListening && _manager.CustomMessagingManager != null;

        void OnEnable()
        {
            _manager = NetworkManager.Singleton;
        }

        /// <inheritdoc/>
        public void Tick(double time)
        {
            if (_manager == null) _manager = NetworkManager.Singleton;
            if (!IsConnected) return;
            // Netcode makes a new CustomMessagingManager on every StartHost/StartServer/StartClient:
            // a handler registered on the previous one would never hear this session.
            CustomMessagingManager messaging = _manager.CustomMessagingManager;
            if (messaging == _registeredWith) return;
            messaging.RegisterNamedMessageHandler(Message, OnMessage);
            _registeredWith = messaging;
        }

        CustomMessagingManager _registeredWith;

        void OnMessage(ulong sender, FastBufferReader reader)
        {
            // Never throw in here (it runs inside Netcode's dispatch): check lengths before reading.
            if (!PoseRelayRules.HeaderFits(reader.Length - reader.Position)) return;
            reader.ReadValueSafe(out byte kind);
            reader.ReadValueSafe(out ulong origin);
            reader.ReadValueSafe(out ushort length);
            if (!PoseRelayRules.PacketFits(length, reader.Length - reader.Position, MaxPacket)) return;
            var route = PoseRelayRules.Route(_manager.IsServer, _manager.LocalClientId, sender, kind, origin, out ulong player);
            if (route == PoseRoute.Ignore) return;
            byte[] data = _scratch;
            reader.ReadBytesSafe(ref data, length, 0);
            var packet = new ReadOnlySpan<byte>(_scratch, 0, length);
            _queue.Enqueue(packet, player);
            if (route == PoseRoute.RelayAndDeliver) Write(PoseRelayRules.FromServer, player, packet);
        }

        /// <inheritdoc/>
        public void Send(ReadOnlySpan<byte> packet)
        {
            if (!IsConnected || packet.Length == 0 || packet.Length > MaxPacket) return;
            if (_manager.IsServer) Write(PoseRelayRules.FromServer, _manager.LocalClientId, packet);
            else Write(PoseRelayRules.ToServer, 0UL, packet);
        }

        void Write(byte kind, ulong origin, ReadOnlySpan<byte> packet)
        {
            packet.CopyTo(_send);
            var writer = new FastBufferWriter(MaxPacket + PoseRelayRules.HeaderBytes, Allocator.Temp);
            try
            {
                writer.WriteValueSafe(kind);
                writer.WriteValueSafe(origin);
                writer.WriteValueSafe((ushort)packet.Length);
                writer.WriteBytesSafe(_send, packet.Length, 0);
                if (kind == PoseRelayRules.FromServer) _manager.CustomMessagingManager.SendNamedMessageToAll(Message, writer, NetworkDelivery.UnreliableSequenced);
                else _manager.CustomMessagingManager.SendNamedMessage(Message, NetworkManager.ServerClientId, writer, NetworkDelivery.UnreliableSequenced);
            }
            finally
            {
                writer.Dispose();
            }
        }

        /// <inheritdoc/>
        public bool TryReceive(byte[] buffer, out int length, out ulong playerId) => _queue.TryDequeue(buffer, out length, out playerId);

        /// <inheritdoc/>
        public void Dispose()
        {
            _registeredWith?.UnregisterNamedMessageHandler(Message);
            _registeredWith = null;
        }

        void OnDisable() => Dispose();
    }
}
#endif
