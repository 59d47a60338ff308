using System;

namespace GeoPose.Core.Tests
{
    /// <summary>The kinds of bad input the runtime must survive (DEVELOPERS.md, Standards), and a generator of them.</summary>
    enum Hostility
    {
        NaNPosition, InfRotation, ZeroQuaternion, NonUnitQuaternion, Untracked, Frozen, Teleport,
        TimeStandsStill, TimeBackwards, NaNTime, ZeroFrame, Garbage, Mixed,
    }

    sealed class HostileInput
    {
        readonly Random _rng;
        TrackerFrame _frozen;
        double _stillTime, _backTime;
        int _tracker;
        Hostility _kind;

        public HostileInput(int seed) { _rng = new Random(seed); }

        public const int KindCount = (int)Hostility.Mixed + 1;

        /// <summary>Starts a burst of the given kind; clean is the frame at the start of the burst.</summary>
        public void Begin(Hostility kind, in TrackerFrame clean)
        {
            _kind = kind;
            _frozen = clean;
            _stillTime = clean.Time;
            _backTime = clean.Time;
            _tracker = _rng.Next(3);
        }

        /// <summary>Corrupts one clean frame according to the burst's kind.</summary>
        public TrackerFrame Corrupt(TrackerFrame f)
        {
            Hostility k = _kind == Hostility.Mixed ? (Hostility)_rng.Next(KindCount - 1) : _kind;
            int s = k == _kind ? _tracker : _rng.Next(3);
            TrackerSample t = f[s];
            switch (k)
            {
                case Hostility.NaNPosition: t.Position = new Vec3(float.NaN, t.Position.Y, t.Position.Z); f[s] = t; break;
                case Hostility.InfRotation: t.Rotation = new Quat(t.Rotation.X, float.NegativeInfinity, t.Rotation.Z, t.Rotation.W); f[s] = t; break;
                case Hostility.ZeroQuaternion: t.Rotation = new Quat(0, 0, 0, 0); f[s] = t; break;
                case Hostility.NonUnitQuaternion:
                    float sc = (float)Math.Pow(10, _rng.NextDouble() * 6 - 3);
                    t.Rotation = new Quat(t.Rotation.X * sc, t.Rotation.Y * sc, t.Rotation.Z * sc, t.Rotation.W * sc); f[s] = t; break;
                case Hostility.Untracked: t.Tracked = false; f[s] = t; break;
                case Hostility.Frozen: t.Position = _frozen[s].Position; t.Rotation = _frozen[s].Rotation; f[s] = t; break;
                case Hostility.Teleport:
                    for (int i = 0; i < 3; i++) { TrackerSample u = f[i]; u.Position += new Vec3(3f, 0f, -2f); f[i] = u; }
                    break;
                case Hostility.TimeStandsStill: f.Time = _stillTime; break;
                case Hostility.TimeBackwards: _backTime -= 0.02; f.Time = _backTime; break;
                case Hostility.NaNTime: f.Time = double.NaN; break;
                case Hostility.ZeroFrame: f = default(TrackerFrame); break;
                case Hostility.Garbage:
                    f.Time = Wild();
                    for (int i = 0; i < 3; i++)
                        f[i] = new TrackerSample(new Vec3(Wild(), Wild(), Wild()), new Quat(Wild(), Wild(), Wild(), Wild()), _rng.Next(2) == 0);
                    break;
            }
            return f;
        }

        float Wild()
        {
            switch (_rng.Next(8))
            {
                case 0: return float.NaN;
                case 1: return _rng.Next(2) == 0 ? float.PositiveInfinity : float.NegativeInfinity;
                case 2: return 0f;
                case 3: return (float)((_rng.NextDouble() * 2 - 1) * 1e30);
                case 4: return float.Epsilon;
                default: return (float)((_rng.NextDouble() * 2 - 1) * 3);
            }
        }
    }
}
