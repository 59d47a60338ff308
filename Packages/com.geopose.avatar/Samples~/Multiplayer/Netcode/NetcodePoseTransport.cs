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
    /// Clients send their packet to the server; the server relays it to everyone, prefixed with the
    /// sender's client id; each client drops its own. Unreliable sequenced delivery: a lost pose
    /// packet is bridged by the jitter buffer, a resent one would only arrive too late.
    /// Add it beside the scene's NetworkManager and start a host/client as usual.
    /// </summary>
    [AddComponentMenu("GeoPose/Samples/Netcode Pose Transport")]
    public sealed class NetcodePoseTransport : MonoBehaviour, IPoseTransport
    {
        const string Message = "GeoPose.Pose";
        const int MaxPacket = 256;

        readonly PacketQueue _queue = new PacketQueue(256, MaxPacket);
        readonly byte[] _scratch = new byte[MaxPacket];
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
            if (_registered || !IsConnected) return;
            _manager.CustomMessagingManager.RegisterNamedMessageHandler(Message, OnMessage);
            _registered = true;
        }

        bool _registered;

        void OnMessage(ulong sender, FastBufferReader reader)
        {
            // Payload: ulong origin (0 when sent by a client to the server), ushort length, bytes.
            reader.ReadValueSafe(out ulong origin);
            reader.ReadValueSafe(out ushort length);
            if (length > MaxPacket || length > reader.Length - reader.Position) return; // malformed: ignored
            byte[] data = _scratch;
            reader.ReadBytesSafe(ref data, length, 0);
            if (_manager.IsServer && origin == 0)
            {
                origin = sender == NetworkManager.ServerClientId ? _manager.LocalClientId : sender;
                Relay(origin, new ReadOnlySpan<byte>(_scratch, 0, length));
            }
            if (origin != _manager.LocalClientId) _queue.Enqueue(new ReadOnlySpan<byte>(_scratch, 0, length), origin);
        }

        /// <inheritdoc/>
        public void Send(ReadOnlySpan<byte> packet)
        {
            if (!IsConnected || packet.Length > MaxPacket) return;
            if (_manager.IsServer) { Relay(_manager.LocalClientId, packet); return; }
            Write(0UL, packet, false);
        }

        void Relay(ulong origin, ReadOnlySpan<byte> packet) => Write(origin, packet, true);

        void Write(ulong origin, ReadOnlySpan<byte> packet, bool toAll)
        {
            packet.CopyTo(_scratch);
            var writer = new FastBufferWriter(MaxPacket + 16, Allocator.Temp);
            try
            {
                writer.WriteValueSafe(origin);
                writer.WriteValueSafe((ushort)packet.Length);
                writer.WriteBytesSafe(_scratch, packet.Length, 0);
                if (toAll) _manager.CustomMessagingManager.SendNamedMessageToAll(Message, writer, NetworkDelivery.UnreliableSequenced);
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
            if (_registered && _manager != null && _manager.CustomMessagingManager != null)
                _manager.CustomMessagingManager.UnregisterNamedMessageHandler(Message);
            _registered = false;
        }

        void OnDisable() => Dispose();
    }
}
#endif
