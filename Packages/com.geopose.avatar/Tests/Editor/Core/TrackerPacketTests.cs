using System;
using System.Globalization;
using NUnit.Framework;

namespace GeoPose.Core.Tests
{
    public class TrackerPacketTests
    {
        [Test]
        public void PacketIs40Bytes_VersusAFullSkeleton()
        {
            var buf = new byte[64];
            Assert.That(TrackerPacket.Encode(TestMotion.At(3.0), buf), Is.EqualTo(40));
            Assert.That(TrackerPacket.Size, Is.EqualTo(40));
            // A skeleton quantised the same way: 22 positions (6 bytes) + 18 rotations (4 bytes) + time + version.
            int skeleton = 22 * 6 + 18 * 4 + 4 + 1;
            TestContext.WriteLine("tracker packet " + TrackerPacket.Size + " bytes (" + TrackerPacket.Size * 60 + " B/s at 60 Hz) vs " + skeleton + " bytes for a quantised 22-point skeleton");
        }

        [Test]
        public void RoundTrip_ErrorsMeasured_Below0_25mm_And0_25deg()
        {
            var rng = new Random(71);
            var buf = new byte[TrackerPacket.Size];
            float worstMm = 0f, worstDeg = 0f; double sumDeg = 0; int n = 0;
            double worstTime = 0;
            int failures = 0;   // counted, not asserted per packet: 300,000 asserts would dominate the run
            for (int i = 0; i < 100000; i++)
            {
                var f = new TrackerFrame(rng.NextDouble() * 4000.0,
                    new TrackerSample(TestMath.RandomVec(rng, 15.9f), TestMath.RandomRotation(rng)),
                    new TrackerSample(TestMath.RandomVec(rng, 15.9f), TestMath.RandomRotation(rng), rng.Next(4) != 0),
                    new TrackerSample(TestMath.RandomVec(rng, 15.9f), TestMath.RandomRotation(rng)));
                TrackerPacket.Encode(f, buf);
                TrackerFrame g;
                if (TrackerPacket.Decode(buf, out g) != PacketStatus.Ok) failures++;
                worstTime = Math.Max(worstTime, Math.Abs(g.Time - f.Time));
                for (int s = 0; s < 3; s++)
                {
                    if (g[s].Tracked != f[s].Tracked) failures++;
                    if (!f[s].Tracked) continue;
                    worstMm = Math.Max(worstMm, TestMath.MaxAbsDiff(g[s].Position, f[s].Position) * 1000f);
                    float deg = Quat.AngleDeg(g[s].Rotation, f[s].Rotation);
                    worstDeg = Math.Max(worstDeg, deg); sumDeg += deg; n++;
                }
            }
            TestContext.WriteLine(string.Format(CultureInfo.InvariantCulture,
                "packet round trip over 100000 frames: position max {0:F3} mm per axis, rotation max {1:F4} deg, mean {2:F4} deg, time max {3:F6} s",
                worstMm, worstDeg, sumDeg / n, worstTime));
            Assert.That(failures, Is.EqualTo(0));
            Assert.That(worstMm, Is.LessThan(0.25f));
            Assert.That(worstDeg, Is.LessThan(0.25f));
            Assert.That(worstTime, Is.LessThanOrEqualTo(0.5e-4 + 1e-9));
        }

        [Test]
        public void NonFiniteOrOutOfRoomPoses_AreSentSafely()
        {
            var f = TestMotion.At(1.0);
            var h = f.Head; h.Position = new Vec3(float.NaN, 0, 0); f.Head = h;
            var l = f.Left; l.Rotation = new Quat(0, 0, 0, 0); f.Left = l;
            var r = f.Right; r.Position = new Vec3(100f, -100f, 0f); f.Right = r;
            f.Time = double.NaN;
            var buf = new byte[TrackerPacket.Size];
            TrackerPacket.Encode(f, buf);
            TrackerFrame g;
            Assert.That(TrackerPacket.Decode(buf, out g), Is.EqualTo(PacketStatus.Ok));
            Assert.That(g.Head.Tracked, Is.False);
            Assert.That(g.Left.Tracked, Is.False);
            Assert.That(g.Right.Tracked, Is.False, "a pose outside the codec's room goes untracked, not clamped to a wrong place");
            Assert.That(g.Time, Is.EqualTo(0.0));
        }

        [Test]
        public void HostilePackets_RejectedWithAStatus_NeverThrow()
        {
            var good = new byte[TrackerPacket.Size];
            TrackerPacket.Encode(TestMotion.At(2.0), good);
            TrackerFrame f;
            Assert.That(TrackerPacket.Decode(ReadOnlySpan<byte>.Empty, out f), Is.EqualTo(PacketStatus.TooShort));
            Assert.That(TrackerPacket.Decode(new ReadOnlySpan<byte>(good, 0, 20), out f), Is.EqualTo(PacketStatus.TooShort));
            var longer = new byte[TrackerPacket.Size + 1]; Array.Copy(good, longer, good.Length);
            Assert.That(TrackerPacket.Decode(longer, out f), Is.EqualTo(PacketStatus.TooLong));
            var v3 = (byte[])good.Clone(); v3[0] = 3;
            Assert.That(TrackerPacket.Decode(v3, out f), Is.EqualTo(PacketStatus.WrongVersion));
            var v1 = new byte[37]; Array.Copy(good, v1, 36); v1[0] = 1; v1[36] = TrackerPacket.Crc8(new ReadOnlySpan<byte>(v1, 0, 36));
            Assert.That(TrackerPacket.Decode(v1, out f), Is.EqualTo(PacketStatus.WrongVersion), "a version-1 sender is told apart, not misread");
            var reserved = (byte[])good.Clone(); reserved[1] |= 0x40;
            Assert.That(TrackerPacket.Decode(reserved, out f), Is.EqualTo(PacketStatus.ReservedBitsSet));
            var flipped = (byte[])good.Clone(); flipped[10] ^= 0x01;
            Assert.That(TrackerPacket.Decode(flipped, out f), Is.EqualTo(PacketStatus.BadChecksum));

            // Garbage: any length, any bytes. What passes must decode to a finite pose.
            var rng = new Random(72);
            var buf = new byte[64];
            int accepted = 0, insane = 0, total = 200000;
            var counts = new int[8];
            for (int i = 0; i < total; i++)
            {
                int len = rng.Next(0, 64);
                rng.NextBytes(buf);
                if (i % 2 == 0) buf[0] = TrackerPacket.Version;
                if (i % 4 == 0) len = TrackerPacket.Size;
                PacketStatus st = TrackerPacket.Decode(new ReadOnlySpan<byte>(buf, 0, len), out f);
                counts[(int)st]++;
                if (st != PacketStatus.Ok) continue;
                accepted++;
                for (int s = 0; s < 3; s++)
                    if (!f[s].Position.IsFinite || !(Math.Abs(f[s].Rotation.NormSquared - 1f) < 1e-4f)) insane++;
            }
            TestContext.WriteLine("garbage packets: " + total + " tried, accepted " + accepted + " (ok " + counts[0] + ", too short " + counts[1] + ", too long " + counts[2] +
                ", wrong version " + counts[3] + ", reserved bits " + counts[4] + ", bad checksum " + counts[5] + ")");
            Assert.That(insane, Is.EqualTo(0));
            Assert.That(accepted, Is.LessThan(total / 1000));
        }

        [Test]
        public void EncodeAndDecode_AllocateNothing()
        {
            var buf = new byte[TrackerPacket.Size];
            TrackerFrame f = TestMotion.At(1.0);
            RoundTrips(buf, ref f, 5000);   // warm-up: the JIT's tiering happens here, not in the measured loop
            // Best of three windows: the runtime can put a few bytes on this thread once (JIT tiering);
            // an allocation of encode/decode would show in every window.
            long bytes = long.MaxValue;
            for (int attempt = 0; attempt < 3 && bytes != 0; attempt++)
            {
                var before = Allocations.Start();
                RoundTrips(buf, ref f, 10000);
                bytes = Math.Min(bytes, before.Stop());
            }
            TestContext.WriteLine("packet encode+decode: " + bytes + " bytes over 10000 round trips");
            Assert.That(bytes, Is.EqualTo(0));
        }

        static void RoundTrips(byte[] buf, ref TrackerFrame f, int n)
        {
            for (int i = 0; i < n; i++) { TrackerPacket.Encode(f, buf); TrackerPacket.Decode(buf, out f); }
        }
    }
}
