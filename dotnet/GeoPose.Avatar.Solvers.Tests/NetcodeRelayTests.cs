using GeoPose.Avatar.Samples.Multiplayer.Netcode;
using NUnit.Framework;

namespace GeoPose.Tests.Sample
{
    // The Netcode transport's routing (Samples~/Multiplayer/Netcode/PoseRelayRules.cs), run here:
    // the transport itself needs Netcode for GameObjects and a running NetworkManager. Each case
    // is one message as Netcode delivers it; the expected route is written down per case.
    public class NetcodeRelayTests
    {
        const ulong Server = 0; // NetworkManager.ServerClientId, also a host's own client id

        [Test]
        public void HostIgnoresItsOwnRelayComingBack()
        {
            // A host sends to all, Netcode invokes the host's handler synchronously with sender 0:
            // relaying again would recurse without end.
            Assert.That(PoseRelayRules.Route(true, Server, Server, PoseRelayRules.FromServer, Server, out _), Is.EqualTo(PoseRoute.Ignore));
            Assert.That(PoseRelayRules.Route(true, Server, Server, PoseRelayRules.FromServer, 7, out _), Is.EqualTo(PoseRoute.Ignore));
            Assert.That(PoseRelayRules.Route(true, Server, Server, PoseRelayRules.ToServer, 0, out _), Is.EqualTo(PoseRoute.Ignore));
        }

        [Test]
        public void ServerRelaysAClientPoseOnceAsTheSendersWhateverItClaims()
        {
            Assert.That(PoseRelayRules.Route(true, Server, 3, PoseRelayRules.ToServer, 99, out ulong player), Is.EqualTo(PoseRoute.RelayAndDeliver));
            Assert.That(player, Is.EqualTo(3UL));
        }

        [Test]
        public void ClientDeliversOthersAndDropsItsOwn()
        {
            Assert.That(PoseRelayRules.Route(false, 3, Server, PoseRelayRules.FromServer, 5, out ulong player), Is.EqualTo(PoseRoute.Deliver));
            Assert.That(player, Is.EqualTo(5UL));
            Assert.That(PoseRelayRules.Route(false, 3, Server, PoseRelayRules.FromServer, 3, out _), Is.EqualTo(PoseRoute.Ignore));
            // the host's own pose reaches clients with origin 0 and is delivered as player 0
            Assert.That(PoseRelayRules.Route(false, 3, Server, PoseRelayRules.FromServer, Server, out player), Is.EqualTo(PoseRoute.Deliver));
            Assert.That(player, Is.EqualTo(Server));
        }

        [Test]
        public void WrongRoleAndUnknownKindsAreIgnored()
        {
            Assert.That(PoseRelayRules.Route(false, 3, Server, PoseRelayRules.ToServer, 0, out _), Is.EqualTo(PoseRoute.Ignore));
            Assert.That(PoseRelayRules.Route(true, Server, 4, PoseRelayRules.FromServer, 4, out _), Is.EqualTo(PoseRoute.Ignore));
            Assert.That(PoseRelayRules.Route(true, Server, 4, 0, 0, out _), Is.EqualTo(PoseRoute.Ignore));
            Assert.That(PoseRelayRules.Route(false, 3, Server, 255, 5, out _), Is.EqualTo(PoseRoute.Ignore));
        }

        [Test]
        public void LengthsAreCheckedBeforeReading()
        {
            Assert.That(PoseRelayRules.HeaderBytes, Is.EqualTo(11)); // byte + ulong + ushort
            Assert.That(PoseRelayRules.HeaderFits(0), Is.False);
            Assert.That(PoseRelayRules.HeaderFits(10), Is.False);
            Assert.That(PoseRelayRules.HeaderFits(11), Is.True);
            Assert.That(PoseRelayRules.PacketFits(10, 10, 256), Is.True);
            Assert.That(PoseRelayRules.PacketFits(11, 10, 256), Is.False); // claims more than arrived
            Assert.That(PoseRelayRules.PacketFits(257, 300, 256), Is.False); // over the transport's limit
            Assert.That(PoseRelayRules.PacketFits(0, 10, 256), Is.False);
        }
    }
}
