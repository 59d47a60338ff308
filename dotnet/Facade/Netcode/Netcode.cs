using System;
using System.Collections.Generic;
using System.Runtime.InteropServices;
using Unity.Collections;
using UnityEngine;

namespace Unity.Netcode
{
    public enum NetworkDelivery
    {
        Unreliable,
        UnreliableSequenced,
        Reliable,
        ReliableSequenced,
        ReliableFragmentedSequenced,
    }

    // A growable byte buffer: the facade's writer owns a managed array (NGO's owns native memory).
    public struct FastBufferWriter : IDisposable
    {
        public struct ForPrimitives { }

        sealed class Buffer { public byte[] Bytes; public int Length; public int Max; }
        Buffer m_Buffer;

        public FastBufferWriter(int size, Allocator allocator, int maxSize = -1)
        {
            m_Buffer = new Buffer { Bytes = new byte[Math.Max(size, 0)], Max = Math.Max(size, maxSize) };
        }

        void Reserve(int n)
        {
            if (m_Buffer == null) throw new ObjectDisposedException(nameof(FastBufferWriter));
            int need = m_Buffer.Length + n;
            if (need > m_Buffer.Max) throw new OverflowException("Writing past the end of the buffer");
            if (need > m_Buffer.Bytes.Length) Array.Resize(ref m_Buffer.Bytes, Math.Max(need, m_Buffer.Bytes.Length * 2));
        }

        public void WriteValueSafe<T>(in T value, ForPrimitives unused = default) where T : unmanaged, IComparable, IConvertible, IComparable<T>, IEquatable<T>
        {
            int n = Marshal.SizeOf<T>();
            Reserve(n);
            T v = value;
            MemoryMarshal.Write(new Span<byte>(m_Buffer.Bytes, m_Buffer.Length, n), ref v);
            m_Buffer.Length += n;
        }

        public void WriteBytesSafe(byte[] value, int size = -1, int offset = 0)
        {
            int n = size < 0 ? value.Length : size;
            Reserve(n);
            Array.Copy(value, offset, m_Buffer.Bytes, m_Buffer.Length, n);
            m_Buffer.Length += n;
        }

        public void WriteBytesSafe(NativeArray<byte> value, int size = -1, int offset = 0) => throw new NotSupportedException("NativeArray is compile-only in the facade");
        // In Unity.Collections: any call to WriteBytesSafe needs that assembly referenced (CS0012).
        public void WriteBytesSafe(NativeList<byte> value, int size = -1, int offset = 0) => throw new NotSupportedException("NativeList is compile-only in the facade");

        public void Dispose() => m_Buffer = null;

        internal byte[] ToArray()
        {
            var b = new byte[m_Buffer.Length];
            Array.Copy(m_Buffer.Bytes, b, b.Length);
            return b;
        }
    }

    public struct FastBufferReader : IDisposable
    {
        readonly byte[] m_Bytes;
        int m_Position;

        internal FastBufferReader(byte[] bytes) { m_Bytes = bytes; m_Position = 0; }

        public int Position => m_Position;
        public int Length => m_Bytes.Length;

        public void ReadValueSafe<T>(out T value, FastBufferWriter.ForPrimitives unused = default) where T : unmanaged, IComparable, IConvertible, IComparable<T>, IEquatable<T>
        {
            int n = Marshal.SizeOf<T>();
            if (m_Position + n > m_Bytes.Length) throw new OverflowException("Reading past the end of the buffer");
            value = MemoryMarshal.Read<T>(new ReadOnlySpan<byte>(m_Bytes, m_Position, n));
            m_Position += n;
        }

        public void ReadBytesSafe(ref byte[] value, int size, int offset = 0)
        {
            if (m_Position + size > m_Bytes.Length) throw new OverflowException("Reading past the end of the buffer");
            if (value == null) value = new byte[size + offset];
            Array.Copy(m_Bytes, m_Position, value, offset, size);
            m_Position += size;
        }

        public void Dispose() { }
    }

    // Named messages between the NetworkManagers of this process (BEHAVIOUR.md, "Netcode"): a send
    // is queued at the receiver and handed to the handler registered on the receiver's current
    // CustomMessagingManager when the receiver's NetworkManager updates; a host's message to
    // itself reaches its own handler synchronously, before the others (CustomMessageManager.cs).
    public class CustomMessagingManager
    {
        public delegate void HandleNamedMessageDelegate(ulong senderClientId, FastBufferReader messagePayload);

        readonly NetworkManager m_Manager;
        readonly Dictionary<string, HandleNamedMessageDelegate> m_Handlers = new Dictionary<string, HandleNamedMessageDelegate>();

        internal CustomMessagingManager(NetworkManager manager) { m_Manager = manager; }

        public void RegisterNamedMessageHandler(string name, HandleNamedMessageDelegate callback) => m_Handlers[name] = callback;
        public void UnregisterNamedMessageHandler(string name) => m_Handlers.Remove(name);

        public void SendNamedMessageToAll(string messageName, FastBufferWriter messageStream, NetworkDelivery networkDelivery = NetworkDelivery.ReliableSequenced)
        {
            if (!m_Manager.IsServer) throw new NotServerException("Can only send named messages to all clients from the server");
            byte[] payload = messageStream.ToArray();
            if (m_Manager.IsClient) Dispatch(messageName, m_Manager.LocalClientId, payload); // a host hears itself at once
            foreach (NetworkManager client in NetworkManager.s_Listening)
                if (client.IsClient && client.m_Server == m_Manager) client.Enqueue(messageName, m_Manager.LocalClientId, payload);
        }

        public void SendNamedMessage(string messageName, ulong clientId, FastBufferWriter messageStream, NetworkDelivery networkDelivery = NetworkDelivery.ReliableSequenced)
        {
            byte[] payload = messageStream.ToArray();
            NetworkManager server = m_Manager.IsServer ? m_Manager : m_Manager.m_Server;
            if (m_Manager.IsHost && clientId == m_Manager.LocalClientId) { Dispatch(messageName, clientId, payload); return; }
            foreach (NetworkManager peer in NetworkManager.s_Listening)
            {
                bool isTarget = clientId == NetworkManager.ServerClientId ? peer == server : peer.m_Server == server && peer.IsClient && peer.LocalClientId == clientId;
                if (isTarget) peer.Enqueue(messageName, m_Manager.LocalClientId, payload);
            }
        }

        internal void Dispatch(string name, ulong sender, byte[] payload)
        {
            if (m_Handlers.TryGetValue(name, out var handler)) handler(sender, new FastBufferReader(payload));
        }
    }

    public class NotServerException : Exception
    {
        public NotServerException(string message) : base(message) { }
    }

    // Start*: a new CustomMessagingManager each time (NetworkManager.Initialize); a client joins the
    // listening server of this process. Shutdown stops listening at once (NGO finishes it later in
    // the frame) and keeps the old CustomMessagingManager, as NGO does until the next start.
    public class NetworkManager : MonoBehaviour
    {
        public const ulong ServerClientId = 0;
        internal static readonly List<NetworkManager> s_Listening = new List<NetworkManager>();
        static ulong s_NextClientId = 1;

        readonly Queue<(string Name, ulong Sender, byte[] Payload)> m_Inbox = new Queue<(string, ulong, byte[])>();
        internal NetworkManager m_Server;

        public static NetworkManager Singleton { get; private set; }
        public ulong LocalClientId { get; private set; }
        public bool IsListening { get; private set; }
        public bool IsServer { get; private set; }
        public bool IsClient { get; private set; }
        public bool IsHost => IsServer && IsClient;
        public CustomMessagingManager CustomMessagingManager { get; private set; }

        void OnEnable() => Singleton = this;

        public bool StartHost() => Start(true, true);
        public bool StartServer() => Start(true, false);
        public bool StartClient() => Start(false, true);

        bool Start(bool server, bool client)
        {
            if (IsListening) { Debug.LogWarning("Cannot start: the NetworkManager is already listening"); return false; }
            if (!server)
            {
                m_Server = s_Listening.Find(m => m.IsServer);
                if (m_Server == null) return false; // no server in this process: the connection never completes
            }
            else m_Server = null;
            CustomMessagingManager = new CustomMessagingManager(this);
            IsServer = server;
            IsClient = client;
            LocalClientId = server ? ServerClientId : s_NextClientId++;
            IsListening = true;
            m_Inbox.Clear();
            s_Listening.Add(this);
            return true;
        }

        public void Shutdown(bool discardMessageQueue = false)
        {
            if (!IsListening) return;
            IsListening = false;
            IsServer = IsClient = false;
            s_Listening.Remove(this);
            foreach (NetworkManager c in s_Listening.ToArray())
                if (c.m_Server == this) c.Shutdown(); // the clients of a stopped server are disconnected
            m_Inbox.Clear();
        }

        internal void Enqueue(string name, ulong sender, byte[] payload) => m_Inbox.Enqueue((name, sender, payload));

        // NGO handles received messages early in the frame (NetworkUpdateStage.EarlyUpdate).
        void Update()
        {
            while (IsListening && m_Inbox.Count > 0)
            {
                var m = m_Inbox.Dequeue();
                CustomMessagingManager.Dispatch(m.Name, m.Sender, m.Payload);
            }
        }

        void OnDestroy()
        {
            Shutdown();
            if (Singleton == this) Singleton = null;
        }
    }
}
