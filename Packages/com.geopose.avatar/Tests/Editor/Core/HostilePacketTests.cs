using System;
using System.Globalization;
using NUnit.Framework;

namespace GeoPose.Core.Tests
{
    // The hostile packet corpus, codec side: corrupted, zeroed and forged packets, generated here.
    // (The receiver's side, clock and jumps, is tested with the multiplayer sample's jitter buffer.)
    [Timeout(60000)]
    public class HostilePacketTests
    {
        [Test]
        public void Crc32_IsTheStandardOne()
        {
            var check = System.Text.Encoding.ASCII.GetBytes("123456789");
            Assert.That(TrackerPacket.Crc32(check), Is.EqualTo(0xCBF43926u), "the CRC-32/ISO-HDLC check value");
            Assert.That(TrackerPacket.Crc8(check), Is.EqualTo((byte)0xF4), "the CRC-8/SMBUS check value");
        }

        // Flips `bits` distinct random bits of the packet (distinct: two flips of one bit would undo
        // each other); `chosen` is scratch of at least length * 8, left all false.
        static void Flip(byte[] p, int length, int bits, Random rng, bool[] chosen, int[] picked)
        {
            for (int k = 0; k < bits; k++)
            {
                int bit;
                do bit = rng.Next(length * 8); while (chosen[bit]);
                chosen[bit] = true;
                picked[k] = bit;
                p[bit >> 3] ^= (byte)(1 << (bit & 7));
            }
            for (int k = 0; k < bits; k++) chosen[picked[k]] = false;
        }

        // The version-1 check on the same 36 bytes of payload: version byte 1, reserved bits 0, CRC-8 in byte 36.
        static bool Version1Accepts(byte[] p) =>
            p[0] == 1 && (p[1] & 0xF8) == 0 && TrackerPacket.Crc8(new ReadOnlySpan<byte>(p, 0, 36)) == p[36];

        [Test]
        public void RandomCorruption_OneTo16Bits_Crc8LetsSomeThrough_Crc32None()
        {
            var rng = new Random(1101);
            var v1 = new byte[37];
            var v2 = new byte[TrackerPacket.Size];
            const int packets = 100000;
            int undetected1 = 0, undetected2 = 0, moved1 = 0;
            var chosen = new bool[TrackerPacket.Size * 8];
            var picked = new int[16];
            for (int i = 0; i < packets; i++)
            {
                TrackerFrame f = TestMotion.At(1.0 + i / 72.0);
                TrackerPacket.Encode(f, v2);
                Array.Copy(v2, v1, 36);
                v1[0] = 1;
                v1[36] = TrackerPacket.Crc8(new ReadOnlySpan<byte>(v1, 0, 36));
                int bits = 1 + rng.Next(16);
                Flip(v1, 37, bits, rng, chosen, picked);
                Flip(v2, TrackerPacket.Size, bits, rng, chosen, picked);
                if (Version1Accepts(v1))
                {
                    undetected1++;
                    // What version 1 would have played: its fields are read like version 2's.
                    var asV2 = new byte[TrackerPacket.Size];
                    Array.Copy(v1, asV2, 36);
                    asV2[0] = TrackerPacket.Version;
                    uint crc = TrackerPacket.Crc32(new ReadOnlySpan<byte>(asV2, 0, 36));
                    asV2[36] = (byte)crc; asV2[37] = (byte)(crc >> 8); asV2[38] = (byte)(crc >> 16); asV2[39] = (byte)(crc >> 24);
                    if (TrackerPacket.Decode(asV2, out TrackerFrame g) == PacketStatus.Ok)
                        for (int s = 0; s < 3; s++)
                            if (g[s].Tracked && Vec3.Distance(g[s].Position, f[s].Position) > 0.1f) { moved1++; break; }
                }
                if (TrackerPacket.Decode(v2, out _) == PacketStatus.Ok) undetected2++;
            }
            TestContext.WriteLine(string.Format(CultureInfo.InvariantCulture,
                "1-16 random bit flips over {0} packets: version 1 (CRC-8) let {1} through ({2:F3} %; {3} moved a tracker > 10 cm), version 2 (CRC-32) {4}",
                packets, undetected1, 100.0 * undetected1 / packets, moved1, undetected2));
            Assert.That(undetected1, Is.GreaterThan(packets / 1000), "the old check's weakness is real in this measurement");
            Assert.That(undetected2, Is.EqualTo(0));
        }

        [Test]
        public void EveryBurstUpTo32Bits_IsDetected()
        {
            var good = new byte[TrackerPacket.Size];
            TrackerPacket.Encode(TestMotion.At(5.0), good);
            var p = new byte[TrackerPacket.Size];
            var rng = new Random(1102);
            int passed = 0, tried = 0;
            for (int start = 0; start < TrackerPacket.Size * 8; start++)
                for (int len = 1; len <= 32 && start + len <= TrackerPacket.Size * 8; len++)
                {
                    Array.Copy(good, p, p.Length);
                    // a burst: its first and last bit flipped, the ones between at random
                    for (int b = start; b < start + len; b++)
                        if (b == start || b == start + len - 1 || rng.Next(2) == 0) p[b >> 3] ^= (byte)(1 << (b & 7));
                    tried++;
                    if (TrackerPacket.Decode(p, out _) == PacketStatus.Ok) passed++;
                }
            Assert.That(tried, Is.GreaterThan(9000));
            Assert.That(passed, Is.EqualTo(0));
        }

        static byte[] WithCrc(byte[] p)
        {
            uint crc = TrackerPacket.Crc32(new ReadOnlySpan<byte>(p, 0, TrackerPacket.Size - 4));
            p[TrackerPacket.Size - 4] = (byte)crc; p[TrackerPacket.Size - 3] = (byte)(crc >> 8);
            p[TrackerPacket.Size - 2] = (byte)(crc >> 16); p[TrackerPacket.Size - 1] = (byte)(crc >> 24);
            return p;
        }

        [Test]
        public void AZeroedPayload_WithAGoodCrc_IsEmptyPayload_NotEveryoneAtTheOrigin()
        {
            var p = new byte[TrackerPacket.Size];
            p[0] = TrackerPacket.Version;
            Assert.That(TrackerPacket.Decode(WithCrc(p), out TrackerFrame f), Is.EqualTo(PacketStatus.EmptyPayload));
            p[1] = 0x07; // all three "tracked"
            Assert.That(TrackerPacket.Decode(WithCrc(p), out f), Is.EqualTo(PacketStatus.EmptyPayload));
            Assert.That(f.Head.Tracked, Is.False, "a refused packet gives the default frame");
            var zeros = new byte[TrackerPacket.Size];
            Assert.That(TrackerPacket.Decode(zeros, out f), Is.EqualTo(PacketStatus.WrongVersion));
        }

        [Test]
        public void AZeroedTrackedField_IsRefused_AnUntrackedOneIsNot()
        {
            var p = new byte[TrackerPacket.Size];
            TrackerFrame f = TestMotion.At(2.0);
            TrackerPacket.Encode(f, p);
            for (int i = 12; i < 18; i++) p[i] = 0;   // the left position's bytes zeroed, the CRC made good again
            uint crc = TrackerPacket.Crc32(new ReadOnlySpan<byte>(p, 0, TrackerPacket.Size - 4));
            for (int k = 0; k < 4; k++) p[TrackerPacket.Size - 4 + k] = (byte)(crc >> (8 * k));
            Assert.That(TrackerPacket.Decode(p, out _), Is.EqualTo(PacketStatus.TrackedAtOrigin));
            var l = f.Left; l.Tracked = false; f.Left = l;
            TrackerPacket.Encode(f, p);
            Assert.That(TrackerPacket.Decode(p, out TrackerFrame g), Is.EqualTo(PacketStatus.Ok));
            Assert.That(g.Left.Tracked, Is.False);
            Assert.That(g.Head.Tracked && g.Right.Tracked, Is.True);
        }

        [TestCase(0f, 0f, 0f), TestCase(0.0002f, -0.0002f, 0.0001f), TestCase(-0.00024f, 0f, 0.00024f)]
        public void ATrackedPoseNearTheOrigin_EncodesToAPacketItsDecodeTakes(float x, float y, float z)
        {
            var p = new byte[TrackerPacket.Size];
            TrackerFrame f = TestMotion.At(2.0);
            var h = f.Head; h.Position = new Vec3(x, y, z); f.Head = h;
            TrackerPacket.Encode(f, p);
            Assert.That(TrackerPacket.Decode(p, out TrackerFrame g), Is.EqualTo(PacketStatus.Ok), "the sender's own packet");
            Assert.That(g.Head.Tracked, Is.True, "the HMD is not lost");
            Assert.That(Vec3.Distance(g.Head.Position, h.Position), Is.LessThan(0.001f), "one quantisation step away at most");
        }

        [TestCase(16.5f), TestCase(-40f), TestCase(1e6f)]
        public void APoseOutsideTheRoom_GoesUntracked_NotClamped(float x)
        {
            var p = new byte[TrackerPacket.Size];
            TrackerFrame f = TestMotion.At(2.0);
            var l = f.Left; l.Position = new Vec3(x, 1f, 0f); f.Left = l;
            TrackerPacket.Encode(f, p);
            Assert.That(TrackerPacket.Decode(p, out TrackerFrame g), Is.EqualTo(PacketStatus.Ok));
            Assert.That(g.Left.Tracked, Is.False);
            Assert.That(g.Head.Tracked && g.Right.Tracked, Is.True);
        }

        [Test]
        public void TimeField_WrapsAt2To32Ticks()
        {
            var p = new byte[TrackerPacket.Size];
            TrackerFrame f = TestMotion.At(1.0);
            f.Time = TrackerPacket.TimeWrap + 1.25;
            TrackerPacket.Encode(f, p);
            Assert.That(TrackerPacket.Decode(p, out TrackerFrame g), Is.EqualTo(PacketStatus.Ok));
            Assert.That(g.Time, Is.EqualTo(1.25).Within(1e-4));
            Assert.That(TrackerPacket.TimeWrap, Is.EqualTo(429496.7296).Within(1e-9));
        }
    }
}
