using System;
using GeoPose.Avatar;
using GeoPose.Avatar.Samples.Multiplayer;
using GeoPose.Core;
using NUnit.Framework;

namespace GeoPose.Tests.Sample
{
    // The multiplayer sample's engine-free parts (Samples~ is not in the package's test assemblies:
    // a user imports it into Assets), run here. Expected values are built by hand per case.
    public class JitterBufferTests
    {
        static TrackerFrame Frame(double t, float x)
        {
            var s = new TrackerSample(new Vec3(x, 1.6f, 0f), Quat.Identity, true);
            return new TrackerFrame(t, s, s, s);
        }

        [Test]
        public void PlaysOutDelayedAndInterpolates()
        {
            var jb = new JitterBuffer { Delay = 0.1 };
            // sender clock 0..; received with 50 ms latency: offset = 0.05
            for (int i = 0; i <= 10; i++) jb.Add(Frame(i * 0.02, i * 0.02f), 0.05 + i * 0.02);
            Assert.That(jb.TrySample(0.05 + 0.2 + 0.01, out var f), Is.True);
            // playout time = now - offset - delay = 0.26 - 0.05 - 0.1 = 0.11: halfway between 0.10 and 0.12
            Assert.That(f.Time, Is.EqualTo(0.11).Within(1e-9));
            Assert.That(f.Head.Position.X, Is.EqualTo(0.11f).Within(1e-5f));
        }

        [Test]
        public void LateDuplicateAndNonFiniteFramesAreDroppedAndNothingIsNaN()
        {
            var jb = new JitterBuffer { Delay = 0.05 };
            jb.Add(Frame(0.0, 0f), 0.0);
            jb.Add(Frame(0.1, 1f), 0.1);
            jb.Add(Frame(0.1, 1f), 0.1);                 // duplicate
            jb.Add(Frame(double.NaN, 9f), 0.1);          // garbage time
            Assert.That(jb.Late, Is.EqualTo(2));
            Assert.That(jb.TrySample(0.2, out var f), Is.True); // t = 0.15: past the newest, held
            Assert.That(f.Head.Position.X, Is.EqualTo(1f));
            jb.Add(Frame(0.05, 1.2f), 0.2);                // older than what was played: too late
            Assert.That(jb.Late, Is.EqualTo(3));
            Assert.That(jb.TrySample(2.0, out f), Is.True); // long silence: trackers reported lost
            Assert.That(f.Head.Tracked || f.Left.Tracked || f.Right.Tracked, Is.False);
            Assert.That(f.Head.Position.IsFinite && f.Head.Rotation.IsFinite, Is.True);
        }

        [Test]
        public void OutOfOrderArrivalIsReordered()
        {
            var jb = new JitterBuffer { Delay = 0.0 };
            jb.Add(Frame(0.00, 0f), 0.00);
            jb.Add(Frame(0.04, 0.4f), 0.04);
            jb.Add(Frame(0.02, 0.2f), 0.045); // late but still ahead of playout
            Assert.That(jb.Count, Is.EqualTo(3));
            // The clock offset is the median of the arrivals' offsets (0, 0, 0.025): 0, so t = 0.03,
            // halfway between 0.02 and 0.04: x = 0.3.
            Assert.That(jb.TrySample(0.03, out var f), Is.True);
            Assert.That(f.Head.Position.X, Is.EqualTo(0.3f).Within(1e-5f));
        }

        [Test]
        public void NeverBlendsWithALostTracker()
        {
            var jb = new JitterBuffer { Delay = 0.0 };
            var a = Frame(0.0, 0f);
            var b = Frame(0.1, 1f);
            b.Left.Tracked = false;
            b.Left.Position = new Vec3(100f, 100f, 100f);
            jb.Add(a, 0.0); jb.Add(b, 0.1); // clock offset 0
            Assert.That(jb.TrySample(0.03, out var f), Is.True); // w = 0.3
            Assert.That(f.Left.Position.X, Is.EqualTo(0f)); // w = 0.3 < 0.5: the tracked pose, unblended
            Assert.That(f.Head.Position.X, Is.EqualTo(0.3f).Within(1e-5f));
        }
    }

    public class LoopbackAndQueueTests
    {
        [Test]
        public void PacketQueueDropsTheOldestWhenFullAndRejectsOversizedPackets()
        {
            var q = new PacketQueue(2, 4);
            q.Enqueue(new byte[] { 1 }, 1);
            q.Enqueue(new byte[] { 2 }, 2);
            q.Enqueue(new byte[] { 3 }, 3);
            q.Enqueue(new byte[] { 1, 2, 3, 4, 5 }, 4);
            Assert.That(q.Dropped, Is.EqualTo(2));
            var buf = new byte[4];
            Assert.That(q.TryDequeue(buf, out int n, out ulong p), Is.True);
            Assert.That(p, Is.EqualTo(2UL)); Assert.That(buf[0], Is.EqualTo(2)); Assert.That(n, Is.EqualTo(1));
        }

        [Test]
        public void LoopbackDeliversDecodablePacketsFromEveryPlayerThroughTheCodec()
        {
            var recs = new[] { SyntheticMotion.Make(0, 2), SyntheticMotion.Make(1, 2), SyntheticMotion.Make(2, 2) };
            var lb = new LoopbackTransport(recs) { Loss = 0.1 };
            var buf = new byte[SamplePackets.MaxSize];
            var seen = new bool[4];
            int ok = 0, bad = 0;
            for (int i = 0; i < 120; i++)
            {
                lb.Tick(i / 60.0);
                while (lb.TryReceive(buf, out int n, out ulong player))
                {
                    if (SamplePackets.TryDecode(new ReadOnlySpan<byte>(buf, 0, n), out var f) && f.Head.Position.IsFinite) { ok++; seen[player] = true; }
                    else bad++;
                }
            }
            Assert.That(bad, Is.EqualTo(0));
            Assert.That(seen[1] && seen[2] && seen[3], Is.True);
            // 3 players x 72 Hz x ~2 s sent, 10 % lost, the last ~0.09 s still in flight
            Assert.That(ok, Is.GreaterThan(300).And.LessThan((int)lb.PacketsSent));
            Assert.That(lb.BytesSent, Is.EqualTo(lb.PacketsSent * TrackerPacket.Size));
        }

        [Test]
        public void GarbagePacketsAreRejectedWithoutException()
        {
            var rnd = new Random(3);
            var buf = new byte[SamplePackets.MaxSize];
            int accepted = 0;
            for (int i = 0; i < 10000; i++)
            {
                rnd.NextBytes(buf);
                int n = rnd.Next(0, buf.Length + 1);
                if (SamplePackets.TryDecode(new ReadOnlySpan<byte>(buf, 0, n), out var f))
                {
                    accepted++; // a random packet passes the CRC-32 by chance 1 in 2^32 with the right version; it must still be finite
                    Assert.That(f.Head.Position.IsFinite && f.Head.Rotation.IsFinite, Is.True);
                }
            }
            Assert.That(accepted, Is.EqualTo(0));
        }
    }

    public class TrackerCsvFileTests
    {
        [Test]
        public void WrittenFramesParseBackAndBadRowsBecomeLostTracking()
        {
            var sw = new System.IO.StringWriter();
            using (var w = new TrackerCsvWriter(sw))
            {
                var s = new TrackerSample(new Vec3(0.1f, 1.6f, -0.2f), new Quat(0f, 0.7071068f, 0f, 0.7071068f), true);
                w.WriteFrame(new TrackerFrame(0.0, s, s, s));
                w.WriteFrame(new TrackerFrame(1.0 / 72.0, s, s, s));
                w.Flush();
            }
            string text = sw.ToString() + "0.05,not-a-number\n";
            var errors = new System.Collections.Generic.List<TrackerCsvError>();
            TrackerFrame[] frames = TrackerCsvFile.ParseFrames(text, "mem.csv", errors);
            Assert.That(frames.Length, Is.EqualTo(3));
            Assert.That(frames[1].Time, Is.EqualTo(1.0 / 72.0).Within(1e-12));
            Assert.That(frames[0].Head.Position.Y, Is.EqualTo(1.6f));
            Assert.That(frames[2].Head.Tracked || frames[2].Left.Tracked || frames[2].Right.Tracked, Is.False);
            Assert.That(errors.Count, Is.EqualTo(1));
            Assert.That(errors[0].Source, Is.EqualTo("mem.csv"));
        }
    }
}
