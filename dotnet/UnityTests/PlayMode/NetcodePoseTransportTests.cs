using GeoPose.Avatar.Samples.Multiplayer.Netcode;
using NUnit.Framework;
using Unity.Netcode;
using UnityEngine;
using UnityEngine.Internal.Facade;

namespace GeoPose.Tests.Harness
{
    /// <summary>
    /// The sample's Netcode transport across a restart: host and client, shut down, start again,
    /// and the poses still arrive both ways (Netcode makes a new CustomMessagingManager on every
    /// start, so a handler registered once is deaf after the first session).
    /// </summary>
    public class NetcodePoseTransportTests
    {
        GameObject _host, _client;

        [TearDown]
        public void TearDown()
        {
            if (_client != null) Object.DestroyImmediate(_client);
            if (_host != null) Object.DestroyImmediate(_host);
        }

        static (NetworkManager, NetcodePoseTransport) Peer(string name, out GameObject go)
        {
            go = new GameObject(name);
            var manager = go.AddComponent<NetworkManager>(); // Singleton when the transport is enabled
            return (manager, go.AddComponent<NetcodePoseTransport>());
        }

        // Both send for a few frames; returns (packets the host got from the client, and the reverse).
        static (int, int) Exchange(NetcodePoseTransport host, NetcodePoseTransport client)
        {
            var hostPacket = new byte[] { 1, 2, 3 };
            var clientPacket = new byte[] { 7, 8, 9, 10 };
            var buffer = new byte[256];
            int atHost = 0, atClient = 0;
            for (int frame = 0; frame < 5; frame++)
            {
                host.Tick(Time.timeAsDouble);
                client.Tick(Time.timeAsDouble);
                host.Send(hostPacket);
                client.Send(clientPacket);
                Player.Frame(); // the NetworkManagers deliver in their Update
                Player.Frame(); // relayed packets: the client's, through the host, to the other clients
                while (host.TryReceive(buffer, out int n, out ulong _)) if (n == clientPacket.Length && buffer[0] == 7) atHost++;
                while (client.TryReceive(buffer, out int n, out ulong _)) if (n == hostPacket.Length && buffer[0] == 1) atClient++;
            }
            return (atHost, atClient);
        }

        [Test]
        public void PosesArriveAfterTheSessionIsRestarted()
        {
            var (hostManager, host) = Peer("Host", out _host);
            var (clientManager, client) = Peer("Client", out _client);
            for (int session = 1; session <= 2; session++)
            {
                Assert.That(hostManager.StartHost(), Is.True);
                Assert.That(clientManager.StartClient(), Is.True);
                var (atHost, atClient) = Exchange(host, client);
                Assert.That(atHost, Is.GreaterThan(0), "session " + session + ": the host got no pose from the client");
                Assert.That(atClient, Is.GreaterThan(0), "session " + session + ": the client got no pose from the host");
                clientManager.Shutdown();
                hostManager.Shutdown();
                Player.Frame();
            }
        }
    }
}
