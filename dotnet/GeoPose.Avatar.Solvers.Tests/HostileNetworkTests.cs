using System;
using System.Globalization;
using GeoPose.Avatar.Samples.Multiplayer;
using GeoPose.Core;
using NUnit.Framework;

namespace GeoPose.Tests.Sample
{
    // The hostile packet corpus, receiver side: streams generated here go through the real codec
    // into the sample's jitter buffer, with future stamps, sender restarts, the 2^32-tick wrap,
    // impossible jumps, CRC-passing corruption and forged packets. Each case compares what is
    // played against the same stream without the attack, and is time-bound.
    [Timeout(120000)]
    public class HostileNetworkTests
    {
        const double SendHz = 60, ReceiveHz = 90, Latency = 0.05;

        // The sender's motion at its own time t (a smooth, known path; the head walks at 0.25 m/s).
        static TrackerFrame Motion(double t)
        {
            var head = new TrackerSample(new Vec3((float)(0.25 * Math.Sin(t)), 1.6f, (float)(0.25 * Math.Cos(t))), Quat.AngleAxis((float)(20 * Math.Sin(t)), Vec3.UnitY));
            var left = new TrackerSample(head.Position + new Vec3(-0.3f, -0.5f, (float)(0.2 * Math.Sin(3 * t))), Quat.Identity);
            var right = new TrackerSample(head.Position + new Vec3(0.3f, -0.5f, (float)(0.2 * Math.Cos(3 * t))), Quat.Identity);
            return new TrackerFrame(t, head, left, right);
        }

        /// <summary>What a stream does to packet i (sent at local time i / SendHz): the frame to send, or null for none.</summary>
        delegate bool Tamper(int i, ref TrackerFrame frame, ref double arrival);

        sealed class Run
        {
            public TrackerFrame[] Played;
            public bool[] Has;
            public JitterBuffer Buffer;
        }

        // Sends `packets` frames at SendHz from sender clock `clock0`, through encode/decode, to a
        // jitter buffer sampled at ReceiveHz for `seconds` of local time.
        static Run Play(int packets, double seconds, double clock0, Tamper tamper, JitterBuffer jb = null)
        {
            jb = jb ?? new JitterBuffer();
            var rng = new Random(5);
            var packet = new byte[TrackerPacket.Size];
            int steps = (int)(seconds * ReceiveHz);
            var run = new Run { Played = new TrackerFrame[steps], Has = new bool[steps], Buffer = jb };
            var arrivals = new double[packets];
            var frames = new TrackerFrame[packets];
            var send = new bool[packets];
            for (int i = 0; i < packets; i++)
            {
                double local = i / SendHz;
                TrackerFrame f = Motion(clock0 + local);
                double arrival = local + Latency + (rng.NextDouble() - 0.5) * 0.01;
                send[i] = tamper == null || tamper(i, ref f, ref arrival);
                frames[i] = f;
                arrivals[i] = arrival;
            }
            int next = 0;
            for (int k = 0; k < steps; k++)
            {
                double now = k / ReceiveHz;
                while (next < packets && arrivals[next] <= now)
                {
                    if (send[next])
                    {
                        TrackerPacket.Encode(frames[next], packet);
                        if (TrackerPacket.Decode(packet, out TrackerFrame got) == PacketStatus.Ok) jb.Add(got, arrivals[next]);
                    }
                    next++;
                }
                run.Has[k] = jb.TrySample(now, out run.Played[k]);
            }
            return run;
        }

        // Largest distance between two runs' played tracked positions, over steps from `from`.
        static float MaxDeviation(Run a, Run b, int from = 0, int to = int.MaxValue)
        {
            float worst = 0f;
            for (int k = from; k < Math.Min(to, a.Played.Length); k++)
            {
                if (a.Has[k] != b.Has[k]) return float.PositiveInfinity;
                if (!a.Has[k]) continue;
                for (int s = 0; s < 3; s++)
                {
                    if (a.Played[k][s].Tracked != b.Played[k][s].Tracked) return float.PositiveInfinity;
                    if (a.Played[k][s].Tracked) worst = Math.Max(worst, Vec3.Distance(a.Played[k][s].Position, b.Played[k][s].Position));
                }
            }
            return worst;
        }

        // Largest distance between what was played and the sender's true motion at the playout time.
        static float MaxTrackingError(Run r, double clockOfPlayout0, int from, int to)
        {
            float worst = 0f;
            for (int k = from; k < to; k++)
            {
                if (!r.Has[k] || !r.Played[k].Head.Tracked) return float.PositiveInfinity;
                double senderTime = r.Played[k].Time;
                worst = Math.Max(worst, Vec3.Distance(r.Played[k].Head.Position, Motion(senderTime + clockOfPlayout0).Head.Position));
            }
            return worst;
        }

        [Test]
        public void OneFutureStampedPacket_60sOr3600s_DoesNotMovePlayout_AndASilentSenderIsReportedLost()
        {
            // the reference: the same stream with those two packets lost
            Run lost = Play(600, 12, 1000, (int i, ref TrackerFrame f, ref double at) => i != 180 && i != 300);
            Run attacked = Play(600, 12, 1000, (int i, ref TrackerFrame f, ref double at) =>
            {
                if (i == 180) f.Time += 60;
                if (i == 300) f.Time += 3600;
                return true;
            });
            Assert.That(attacked.Buffer.ClockOutliers, Is.EqualTo(2));
            Assert.That(attacked.Buffer.Resyncs, Is.EqualTo(0));
            Assert.That(MaxDeviation(lost, attacked), Is.EqualTo(0f), "played exactly as if the two packets were lost");
            // the sender stops after 10 s (last stamp 1000 + 599/60): held, then lost, then silent
            int lastArrivalStep = (int)Math.Ceiling((599 / SendHz + Latency + 0.005) * ReceiveHz);
            int lostStep = (int)Math.Ceiling((599 / SendHz + Latency + 0.005 + 0.1 + 0.5 + 0.05) * ReceiveHz);
            Assert.That(attacked.Played[lastArrivalStep].Head.Tracked, Is.True);
            Assert.That(attacked.Played[lostStep].Head.Tracked || attacked.Played[lostStep].Left.Tracked, Is.False, "reported lost after the hold");
            double now = 599 / SendHz + Latency;
            Assert.That(attacked.Buffer.SilentFor(now + 4.9, 5.0), Is.False);
            Assert.That(attacked.Buffer.SilentFor(now + 5.1, 5.0), Is.True);
        }

        [Test]
        public void AFutureStampedFirstPacket_IsOutvotedByTheNextEight()
        {
            Run attacked = Play(600, 10, 1000, (int i, ref TrackerFrame f, ref double at) => { if (i == 0) f.Time += 3600; return true; });
            Assert.That(attacked.Buffer.Resyncs, Is.EqualTo(1));
            Assert.That(MaxTrackingError(attacked, 0, (int)(0.5 * ReceiveHz), attacked.Played.Length - 1), Is.LessThan(0.01f));
        }

        [Test]
        public void ASenderRestart_ResynchronisesWithinAFewPackets_NoPermanentFreeze()
        {
            // At packet 240 (4 s) the sender restarts: its clock starts again at 0.5 s; the user keeps moving.
            Run r = Play(600, 10, 1000, (int i, ref TrackerFrame f, ref double at) =>
            {
                if (i >= 240) { double t = 0.5 + (i - 240) / SendHz; f = Motion(1000 + i / SendHz); f.Time = t; }
                return true;
            });
            Assert.That(r.Buffer.Resyncs, Is.EqualTo(1));
            // after resync, playout follows the new clock: half a second after the restart it tracks the motion again
            int from = (int)((4.0 + 0.5) * ReceiveHz), to = (int)(10.0 * ReceiveHz) - 1;
            float worst = 0f;
            for (int k = from; k < to; k++)
            {
                Assert.That(r.Has[k] && r.Played[k].Head.Tracked, Is.True, "step " + k);
                double local = r.Played[k].Time - 0.5 + 4.0; // sender time 0.5 is local send time 4.0
                worst = Math.Max(worst, Vec3.Distance(r.Played[k].Head.Position, Motion(1000 + local).Head.Position));
            }
            Assert.That(worst, Is.LessThan(0.01f));
            Assert.That(r.Played[to].Time, Is.GreaterThan(5.5), "the played clock moves on (no freeze)");
        }

        [Test]
        public void The2To32TickWrap_IsSeamless()
        {
            double clock0 = TrackerPacket.TimeWrap - 3.0; // wraps 3 s into the stream
            Run clean = Play(600, 10, 1000, null);
            Run wrapped = Play(600, 10, clock0, null);
            Assert.That(wrapped.Buffer.Resyncs, Is.EqualTo(0));
            Assert.That(wrapped.Buffer.ClockOutliers, Is.EqualTo(0));
            Assert.That(wrapped.Buffer.Late, Is.EqualTo(clean.Buffer.Late));
            // positions: the same motion shifted in time; compare the played head with the true motion
            Assert.That(MaxTrackingError(wrapped, 0, (int)(0.3 * ReceiveHz), (int)(10.0 * ReceiveHz) - 1), Is.LessThan(0.01f));
            Assert.That(wrapped.Played[(int)(9.0 * ReceiveHz)].Time, Is.GreaterThan(TrackerPacket.TimeWrap), "played on the unwrapped clock");
        }

        [Test]
        public void AnImpossibleJump_IsDropped_ARecentreIsFollowedFromItsSecondPacket()
        {
            Run clean = Play(600, 10, 1000, null);
            Run spike = Play(600, 10, 1000, (int i, ref TrackerFrame f, ref double at) =>
            {
                if (i == 200) { var h = f.Head; h.Position += new Vec3(5f, 0f, 0f); f.Head = h; }
                return true;
            });
            Run lost = Play(600, 10, 1000, (int i, ref TrackerFrame f, ref double at) => i != 200);
            Assert.That(spike.Buffer.Implausible, Is.EqualTo(1));
            Assert.That(MaxDeviation(lost, spike), Is.EqualTo(0f), "played exactly as if the packet were lost");

            var shift = new Vec3(2f, 0f, -1f);
            Run recentre = Play(600, 10, 1000, (int i, ref TrackerFrame f, ref double at) =>
            {
                if (i >= 300) for (int s = 0; s < 3; s++) { var t = f[s]; t.Position += shift; f[s] = t; }
                return true;
            });
            Assert.That(recentre.Buffer.Implausible, Is.EqualTo(1), "only the first packet of the new place");
            int after = (int)((300 / SendHz + Latency + 0.1 + 0.1) * ReceiveHz);
            for (int k = after; k < recentre.Played.Length; k++)
                Assert.That(Vec3.Distance(recentre.Played[k].Head.Position, clean.Played[k].Head.Position + shift), Is.LessThan(1e-3f), "step " + k);
        }

        [Test]
        public void CrcPassingCorruption_ThroughTheBuffer_JumpCheckMeasured()
        {
            // Version 1's CRC-8 let 1-16-bit corruptions through; feed such packets (every 20th,
            // 1000 in all) to the buffer and count how many moved the played pose by > 10 cm, with
            // the jump check and without it (MaxSpeed = 0). What CRC-32 would do: drop them all.
            var rng = new Random(77);
            const int packets = 20000;
            var corrupt = new TrackerFrame?[packets];
            var v1 = new byte[37];
            var v2 = new byte[TrackerPacket.Size];
            int made = 0;
            for (int i = 10; i < packets; i += 20)
            {
                TrackerFrame f = Motion(1000 + i / SendHz);
                while (true)
                {
                    TrackerPacket.Encode(f, v2);
                    Array.Copy(v2, v1, 36); v1[0] = 1; v1[36] = TrackerPacket.Crc8(new ReadOnlySpan<byte>(v1, 0, 36));
                    int bits = 1 + rng.Next(16);
                    var chosen = new bool[37 * 8];
                    for (int b = 0; b < bits; b++) { int bit; do bit = rng.Next(37 * 8); while (chosen[bit]); chosen[bit] = true; v1[bit >> 3] ^= (byte)(1 << (bit & 7)); }
                    if (v1[0] != 1 || (v1[1] & 0xF8) != 0 || TrackerPacket.Crc8(new ReadOnlySpan<byte>(v1, 0, 36)) != v1[36]) continue;
                    Array.Copy(v1, v2, 36); v2[0] = TrackerPacket.Version;
                    uint crc = TrackerPacket.Crc32(new ReadOnlySpan<byte>(v2, 0, 36));
                    v2[36] = (byte)crc; v2[37] = (byte)(crc >> 8); v2[38] = (byte)(crc >> 16); v2[39] = (byte)(crc >> 24);
                    if (TrackerPacket.Decode(v2, out TrackerFrame g) != PacketStatus.Ok) continue; // zeroed fields: refused anyway
                    corrupt[i] = g; made++;
                    break;
                }
            }
            Tamper inject = (int i, ref TrackerFrame f, ref double at) => { if (corrupt[i].HasValue) f = corrupt[i].Value; return true; };
            double seconds = packets / SendHz + 1;
            Run clean = Play(packets, seconds, 1000, null);
            Run withCheck = Play(packets, seconds, 1000, inject);
            Run without = Play(packets, seconds, 1000, inject, new JitterBuffer { MaxSpeed = 0f });
            int Bad(Run r)
            {
                int n = 0;
                for (int k = 0; k < r.Played.Length; k++)
                {
                    if (!r.Has[k] || !clean.Has[k]) continue;
                    for (int s = 0; s < 3; s++)
                        if (r.Played[k][s].Tracked && clean.Played[k][s].Tracked && Vec3.Distance(r.Played[k][s].Position, clean.Played[k][s].Position) > 0.1f) { n++; break; }
                }
                return n;
            }
            int badWith = Bad(withCheck), badWithout = Bad(without);
            TestContext.WriteLine(string.Format(CultureInfo.InvariantCulture,
                "{0} CRC-8-passing corruptions in {1} packets: played frames > 10 cm off: {2} without the jump check, {3} with it " +
                "(clock outliers {4}, implausible {5}); CRC-32 refuses all of them",
                made, packets, badWithout, badWith, withCheck.Buffer.ClockOutliers, withCheck.Buffer.Implausible));
            Assert.That(made, Is.EqualTo(packets / 20));
            Assert.That(badWithout, Is.GreaterThan(100), "the corruption is harmful without the check");
            Assert.That(badWith, Is.LessThan(badWithout / 10));
        }

        [Test]
        public void ForgedPackets_RandomTimesAndPoses_NeverNaN_RarelyMovePlayout()
        {
            var rng = new Random(9);
            Run clean = Play(3000, 50, 1000, null);
            Run forged = Play(3000, 50, 1000, (int i, ref TrackerFrame f, ref double at) =>
            {
                if (i % 5 != 2) return true;
                double t = rng.Next(3) == 0 ? f.Time + (rng.NextDouble() - 0.5) * 0.2 : rng.NextDouble() * 1e6;
                f = new TrackerFrame(t,
                    new TrackerSample(new Vec3((float)rng.NextDouble() * 30 - 15, (float)rng.NextDouble() * 30 - 15, (float)rng.NextDouble() * 30 - 15), Quat.Identity),
                    new TrackerSample(new Vec3((float)rng.NextDouble() * 30 - 15, 1f, 0f), Quat.Identity, rng.Next(2) == 0),
                    new TrackerSample(new Vec3(0f, (float)rng.NextDouble() * 30 - 15, 1f), Quat.Identity));
                return true;
            });
            int off = 0;
            for (int k = 0; k < forged.Played.Length; k++)
            {
                if (!forged.Has[k]) continue;
                for (int s = 0; s < 3; s++) Assert.That(forged.Played[k][s].Position.IsFinite && forged.Played[k][s].Rotation.IsFinite, Is.True);
                if (clean.Has[k] && Vec3.Distance(forged.Played[k].Head.Position, clean.Played[k].Head.Position) > 0.1f) off++;
            }
            TestContext.WriteLine("forged packets (1 in 5): " + off + " of " + forged.Played.Length + " played frames > 10 cm off; clock outliers " +
                forged.Buffer.ClockOutliers + ", implausible " + forged.Buffer.Implausible + ", resyncs " + forged.Buffer.Resyncs);
            Assert.That(forged.Buffer.Resyncs, Is.EqualTo(0), "a minority of forged stamps never moves the clock");
            Assert.That(off, Is.LessThan(forged.Played.Length / 100));
        }

        [TestCase(0.3), TestCase(0.08), TestCase(0.0)]
        public void LateDuplicates_DoNotMoveTheClock(double copyLate)
        {
            // every packet arrives twice, the copy copyLate seconds after the original
            var jb = new JitterBuffer();
            var rng = new Random(3);
            const int packets = 1200;
            var events = new System.Collections.Generic.List<(double at, int i, bool copy)>();
            for (int i = 0; i < packets; i++)
            {
                double arrival = i / SendHz + Latency + (rng.NextDouble() - 0.5) * 0.01;
                events.Add((arrival, i, false));
                events.Add((arrival + copyLate + 1e-6, i, true));
            }
            events.Sort((a, b) => a.at.CompareTo(b.at));
            int next = 0, backwards = 0, played = 0, copies = 0, steps = (int)(packets / SendHz * ReceiveHz);
            double last = double.NegativeInfinity, worstDelay = 0;
            for (int k = 0; k < steps; k++)
            {
                double now = k / ReceiveHz;
                while (next < events.Count && events[next].at <= now)
                {
                    jb.Add(Motion(1000 + events[next].i / SendHz), events[next].at);
                    if (events[next].copy) copies++;
                    next++;
                }
                if (!jb.TrySample(now, out TrackerFrame f)) continue;
                if (f.Time < last) backwards++;
                last = f.Time;
                if (now > 1) worstDelay = Math.Max(worstDelay, now - (f.Time - 1000));
                played++;
            }
            TestContext.WriteLine("copies " + copyLate * 1000 + " ms late: worst delay " + (worstDelay * 1000).ToString("F0") + " ms, time backwards " + backwards + " of " + played + ", late " + jb.Late);
            Assert.That(backwards, Is.EqualTo(0), "playout time never goes backwards");
            Assert.That(worstDelay, Is.LessThan(Latency + jb.Delay + 0.02), "the delay stays the latency plus the playout delay");
            Assert.That(jb.Late, Is.EqualTo(copies), "exactly the copies are dropped");
        }

        [Test]
        public void APlayerIdReusedByANewSender_ResetsTheAvatar()
        {
            var resets = new System.Collections.Generic.List<int>();
            var slots = new PlayerSlots(2, resets.Add);
            for (int i = 0; i < 120; i++) slots.Receive(7, Motion(1000 + i / SendHz), i / SendHz + Latency);
            Assert.That(resets, Is.EqualTo(new[] { 0 }), "the first player's join resets slot 0 once");
            slots.Receive(8, Motion(20), 1.0);
            Assert.That(resets, Is.EqualTo(new[] { 0, 1 }));
            // 3 s later (within LeaveSeconds), a new sender with player id 7 and its own clock
            for (int i = 0; i < 60; i++) slots.Receive(7, Motion(50 + i / SendHz), 5 + i / SendHz + Latency);
            Assert.That(slots.Buffer(0).Resyncs, Is.EqualTo(1));
            Assert.That(resets, Is.EqualTo(new[] { 0, 1, 0 }), "the resync to a new sender clock resets the avatar: a child does not keep an adult's calibration");
            // silence frees the slot; the next join resets again
            slots.Expire(20);
            Assert.That(slots.Active, Is.EqualTo(0));
            slots.Receive(7, Motion(3), 21);
            Assert.That(resets, Is.EqualTo(new[] { 0, 1, 0, 0 }));
        }

        [Test]
        public void LeaveAndJoin_AResetBufferTakesANewPlayersClockAtOnce()
        {
            var jb = new JitterBuffer();
            for (int i = 0; i < 30; i++) jb.Add(Motion(1000 + i / SendHz), i / SendHz + Latency);
            Assert.That(jb.TrySample(0.4, out _), Is.True);
            Assert.That(jb.SilentFor(0.5, 5.0), Is.False);
            jb.Reset();
            Assert.That(jb.Count, Is.EqualTo(0));
            Assert.That(jb.TrySample(0.5, out _), Is.False);
            Assert.That(jb.SilentFor(0.5, 5.0), Is.True, "a reset buffer has heard nothing");
            // the next player's clock is 50,000 s away: no outlier, no resync, played at once
            for (int i = 0; i < 30; i++) jb.Add(Motion(51000 + i / SendHz), 1 + i / SendHz + Latency);
            Assert.That(jb.ClockOutliers + jb.Resyncs + jb.Late + jb.Implausible, Is.EqualTo(0));
            Assert.That(jb.TrySample(1.4, out TrackerFrame f), Is.True);
            Assert.That(f.Time, Is.EqualTo(51000 + 1.4 - 1 - Latency - 0.1).Within(1e-6));
        }

        [Test]
        public void OneHourAt90Hz_AcrossTheWrap_BoundedBuffer_NoClockDrift_NoAllocation()
        {
            // A sender at 90 Hz for an hour whose clock wraps half way, 30 ms +-10 ms latency, 1 % loss;
            // the receiver samples at 90 Hz. The buffer stays small, the offset stays on the true
            // latency, playout stays Delay behind, and nothing is allocated.
            var jb = new JitterBuffer();
            var rng = new Random(12);
            var packet = new byte[TrackerPacket.Size];
            const double rate = 90.0;
            double clock0 = TrackerPacket.TimeWrap - 1800.0;
            int packets = (int)(3600 * rate);
            double worstLag = 0, minOffset = double.MaxValue, maxOffset = double.MinValue;
            int maxCount = 0, notTracked = 0;
            var flightAt = new double[16];
            var flight = new TrackerFrame[16];
            int head = 0, inFlight = 0;
            long before = 0;
            for (int i = 0; i < packets; i++)
            {
                if (i == 900) before = GC.GetAllocatedBytesForCurrentThread(); // after 10 s of warm-up
                double local = i / rate;
                if (rng.NextDouble() >= 0.01)
                {
                    flight[(head + inFlight) % 16] = Motion(clock0 + local);
                    flightAt[(head + inFlight) % 16] = local + 0.03 + (rng.NextDouble() - 0.5) * 0.02;
                    inFlight++;
                }
                // deliver, in send order, what has arrived (a link that keeps order)
                while (inFlight > 0 && flightAt[head] <= local)
                {
                    TrackerPacket.Encode(flight[head], packet);
                    if (TrackerPacket.Decode(packet, out TrackerFrame got) == PacketStatus.Ok) jb.Add(got, flightAt[head]);
                    head = (head + 1) % 16;
                    inFlight--;
                }
                if (jb.TrySample(local, out TrackerFrame played) && i > 900)
                {
                    if (!played.Head.Tracked) notTracked++;
                    double senderNow = clock0 + local;               // unwrapped sender clock now
                    worstLag = Math.Max(worstLag, Math.Abs(senderNow - played.Time - (0.03 + jb.Delay)));
                    minOffset = Math.Min(minOffset, jb.ClockOffset + clock0);
                    maxOffset = Math.Max(maxOffset, jb.ClockOffset + clock0);
                }
                maxCount = Math.Max(maxCount, jb.Count);
            }
            long allocated = GC.GetAllocatedBytesForCurrentThread() - before;
            TestContext.WriteLine(string.Format(CultureInfo.InvariantCulture,
                "1 h at 90 Hz across the wrap: buffer at most {0} frames, offset {1:F4}..{2:F4} s (true latency 0.03 +-0.01), playout lag error at most {3:F4} s, " +
                "late {4}, outliers {5}, resyncs {6}, untracked frames {7}, {8} bytes allocated",
                maxCount, minOffset, maxOffset, worstLag, jb.Late, jb.ClockOutliers, jb.Resyncs, notTracked, allocated));
            Assert.That(allocated, Is.EqualTo(0));
            // bounded: only the frames between playout and the newest, (Delay + latency) x 90 Hz = 12.6, plus the one kept before playout
            Assert.That(maxCount, Is.LessThanOrEqualTo(15), "bounded: only the frames between playout and the newest");
            Assert.That(jb.Resyncs + jb.ClockOutliers + jb.Implausible, Is.EqualTo(0));
            Assert.That(minOffset, Is.GreaterThan(0.02)); Assert.That(maxOffset, Is.LessThan(0.04));
            Assert.That(worstLag, Is.LessThan(0.02), "playout stays Delay behind the sender for the whole hour");
            Assert.That(notTracked, Is.EqualTo(0));
        }

        [Test]
        public void HostileStreams_AllocateNothing()
        {
            var jb = new JitterBuffer();
            var packet = new byte[TrackerPacket.Size];
            int i = 0;
            Action frame = () =>
            {
                for (int n = 0; n < 90; n++, i++)
                {
                    TrackerFrame f = Motion(1000 + i / SendHz);
                    if (i % 17 == 3) f.Time += 3600;                                   // future stamp
                    if (i % 29 == 5) { var h = f.Head; h.Position += new Vec3(9f, 0f, 0f); f.Head = h; } // impossible jump
                    if (i % 2000 == 1999) f.Time -= 500;                               // a stamp from the past
                    TrackerPacket.Encode(f, packet);
                    if (TrackerPacket.Decode(packet, out TrackerFrame g) == PacketStatus.Ok) jb.Add(g, i / SendHz + Latency);
                    jb.TrySample(i / SendHz + Latency, out _);
                }
            };
            for (int w = 0; w < 10; w++) frame();
            long best = long.MaxValue;
            for (int attempt = 0; attempt < 3 && best != 0; attempt++)
            {
                long before = GC.GetAllocatedBytesForCurrentThread();
                for (int k = 0; k < 40; k++) frame();
                best = Math.Min(best, GC.GetAllocatedBytesForCurrentThread() - before);
            }
            Assert.That(best, Is.EqualTo(0), "bytes over 3600 hostile packets");
            Assert.That(jb.ClockOutliers, Is.GreaterThan(100));
            Assert.That(jb.Implausible, Is.GreaterThan(50));
        }
    }
}
