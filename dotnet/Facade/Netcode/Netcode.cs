using System;
using Unity.Collections;
using UnityEngine;

namespace Unity.Netcode
{
    internal static class F
    {
        internal static NotImplementedException X() => new NotImplementedException("compile-only Netcode facade");
    }

    public enum NetworkDelivery
    {
        Unreliable,
        UnreliableSequenced,
        Reliable,
        ReliableSequenced,
        ReliableFragmentedSequenced,
    }

    public struct FastBufferWriter : IDisposable
    {
        public struct ForPrimitives { }
        public FastBufferWriter(int size, Allocator allocator, int maxSize = -1) => throw F.X();
        public void WriteValueSafe<T>(in T value, ForPrimitives unused = default) where T : unmanaged, IComparable, IConvertible, IComparable<T>, IEquatable<T> => throw F.X();
        public void WriteBytesSafe(byte[] value, int size = -1, int offset = 0) => throw F.X();
        public void WriteBytesSafe(NativeArray<byte> value, int size = -1, int offset = 0) => throw F.X();
        // In Unity.Collections: any call to WriteBytesSafe needs that assembly referenced (CS0012).
        public void WriteBytesSafe(NativeList<byte> value, int size = -1, int offset = 0) => throw F.X();
        public void Dispose() => throw F.X();
    }

    public struct FastBufferReader : IDisposable
    {
        public int Position => throw F.X();
        public int Length => throw F.X();
        public void ReadValueSafe<T>(out T value, FastBufferWriter.ForPrimitives unused = default) where T : unmanaged, IComparable, IConvertible, IComparable<T>, IEquatable<T> => throw F.X();
        public void ReadBytesSafe(ref byte[] value, int size, int offset = 0) => throw F.X();
        public void Dispose() => throw F.X();
    }

    public class CustomMessagingManager
    {
        public delegate void HandleNamedMessageDelegate(ulong senderClientId, FastBufferReader messagePayload);
        public void RegisterNamedMessageHandler(string name, HandleNamedMessageDelegate callback) => throw F.X();
        public void UnregisterNamedMessageHandler(string name) => throw F.X();
        public void SendNamedMessageToAll(string messageName, FastBufferWriter messageStream, NetworkDelivery networkDelivery = NetworkDelivery.ReliableSequenced) => throw F.X();
        public void SendNamedMessage(string messageName, ulong clientId, FastBufferWriter messageStream, NetworkDelivery networkDelivery = NetworkDelivery.ReliableSequenced) => throw F.X();
    }

    public class NetworkManager : MonoBehaviour
    {
        public const ulong ServerClientId = 0;
        public static NetworkManager Singleton => throw F.X();
        public ulong LocalClientId => throw F.X();
        public bool IsListening => throw F.X();
        public bool IsServer => throw F.X();
        public CustomMessagingManager CustomMessagingManager => throw F.X();
    }
}
