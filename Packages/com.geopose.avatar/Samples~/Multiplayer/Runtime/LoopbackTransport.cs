using System;
using GeoPose.Core;

namespace GeoPose.Avatar.Samples.Multiplayer
{
    /// <summary>
    /// The sample's network with no network package: several simulated remote players replay
    /// recordings at their headset's rate, each frame encoded by Runtime/Core's packet codec and
    /// delivered after a random latency, with some packets lost and some reordered, exactly as
    /// remote players would arrive. What this client sends is dropped (nobody listens).
    /// </summary>
    public sealed class LoopbackTransport : IPoseTransport
    {
        sealed class Player
        {
            public TrackerFrame[] Frames;
            public int Next;
            public double Start;
            public ulong Id;
        }

        struct InFlight
        {
            public double Due;
            public ulong Player;
            public int Length;
        }

        readonly Player[] _players;
        readonly InFlight[] _flight;
        readonly byte[][] _flightData;
        readonly PacketQueue _queue;
        readonly Random _random;
        readonly byte[] _scratch = new byte[SamplePackets.MaxSize];
        int _flightCount;

        /// <summary>Mean one-way latency, seconds.</summary>
        public double Latency = 0.06;
        /// <summary>Latency jitter (uniform +-), seconds.</summary>
        public double Jitter = 0.03;
        /// <summary>Fraction of packets lost.</summary>
        public double Loss = 0.02;

        /// <summary>Packets sent by the simulated players, and bytes.</summary>
        public long PacketsSent { get; private set; }
        /// <summary>Bytes sent by the simulated players.</summary>
        public long BytesSent { get; private set; }

        /// <summary>One simulated player per recording (the same recording may be given several times), ids 1.., looping.</summary>
        public LoopbackTransport(TrackerFrame[][] recordings, int seed = 1)
        {
            if (recordings == null || recordings.Length == 0) throw new ArgumentException("at least one recording");
            _players = new Player[recordings.Length];
            for (int i = 0; i < recordings.Length; i++)
            {
                if (recordings[i] == null || recordings[i].Length < 2) throw new ArgumentException("recording " + i + " has fewer than 2 frames");
                // Staggered starts: players replaying the same recording do not move in lockstep.
                int stagger = (int)((long)i * recordings[i].Length / recordings.Length);
                _players[i] = new Player { Frames = recordings[i], Id = (ulong)(i + 1), Start = double.NaN, Next = stagger };
            }
            _flight = new InFlight[1024];
            _flightData = new byte[_flight.Length][];
            for (int i = 0; i < _flightData.Length; i++) _flightData[i] = new byte[SamplePackets.MaxSize];
            _queue = new PacketQueue(1024, SamplePackets.MaxSize);
            _random = new Random(seed);
        }

        /// <inheritdoc/>
        public bool IsConnected => true;

        /// <inheritdoc/>
        public void Send(ReadOnlySpan<byte> packet) { }

        /// <inheritdoc/>
        public void Tick(double now)
        {
            foreach (var p in _players)
            {
                if (double.IsNaN(p.Start)) p.Start = now - p.Frames[p.Next].Time;
                double span = p.Frames[p.Frames.Length - 1].Time - p.Frames[0].Time;
                // send every frame whose time has come (the recordings loop; time keeps increasing)
                for (int burst = 0; burst < 64; burst++) // bounded: a long hitch does not flood the queue
                {
                    int lap = p.Next / p.Frames.Length;
                    TrackerFrame f = p.Frames[p.Next % p.Frames.Length];
                    double sendTime = p.Start + f.Time + lap * (span + 1.0 / 60.0);
                    if (sendTime > now) break;
                    f.Time = sendTime; // the sender's clock
                    int n = SamplePackets.Encode(in f, _scratch);
                    p.Next++;
                    if (n <= 0) continue;
                    PacketsSent++;
                    BytesSent += n;
                    if (_random.NextDouble() < Loss || _flightCount == _flight.Length) continue;
                    double due = sendTime + Latency + (_random.NextDouble() * 2 - 1) * Jitter;
                    Array.Copy(_scratch, _flightData[_flightCount], n);
                    _flight[_flightCount] = new InFlight { Due = due, Player = p.Id, Length = n };
                    _flightCount++;
                }
            }
            // deliver what has arrived, in arrival order (jitter reorders packets)
            for (int i = 0; i < _flightCount;)
            {
                if (_flight[i].Due > now) { i++; continue; }
                _queue.Enqueue(new ReadOnlySpan<byte>(_flightData[i], 0, _flight[i].Length), _flight[i].Player);
                _flightCount--;
                _flight[i] = _flight[_flightCount];
                var tmp = _flightData[i]; _flightData[i] = _flightData[_flightCount]; _flightData[_flightCount] = tmp;
            }
        }

        /// <inheritdoc/>
        public bool TryReceive(byte[] buffer, out int length, out ulong playerId) => _queue.TryDequeue(buffer, out length, out playerId);

        /// <inheritdoc/>
        public void Dispose() { }
    }
}
