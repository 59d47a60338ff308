using System;
using GeoPose.Core;

namespace GeoPose.Replay
{
    /// <summary>
    /// The avatar's feet against the ground truth's while the truth's feet are planted (a recording
    /// made from mocap): the mean horizontal distance of each rig ankle from the truth's, and the
    /// rig ankle's mean horizontal speed, over the frames where the truth's ankle moves slower than
    /// <see cref="PlantedSpeed"/>. A still player's feet should stay where the player's are and not
    /// move. Canonical-layout rigs only (the ankles are joints 16 and 17 of both). The replay adds
    /// the frames after the height calibration (all of them when the height is not calibrated automatically).
    /// </summary>
    public sealed class PlantedFeet
    {
        /// <summary>A truth ankle moving slower than this (horizontally) is planted, m/s.</summary>
        public const double PlantedSpeed = 0.1;
        const int LeftAnkle = 16, RightAnkle = 17;

        readonly Vec3[] _truthPrev = new Vec3[2], _rigPrev = new Vec3[2];
        readonly bool[] _planted = new bool[2];
        double _truthTime, _rigTime, _errorSum, _speedSum;
        bool _have;
        long _errorN, _speedN;

        /// <summary>Adds one output frame: the truth's positions at motion time <paramref name="truthTime"/>, the rig's at replay time <paramref name="rigTime"/>.</summary>
        public void Add(Vec3[] truth, double truthTime, Vec3[] rig, double rigTime)
        {
            for (int k = 0; k < 2; k++)
            {
                int j = k == 0 ? LeftAnkle : RightAnkle;
                if (_have && truthTime > _truthTime) _planted[k] = Horizontal(truth[j] - _truthPrev[k]) / (truthTime - _truthTime) < PlantedSpeed;
                if (_have && _planted[k])
                {
                    _errorSum += Horizontal(rig[j] - truth[j]); _errorN++;
                    if (rigTime > _rigTime) { _speedSum += Horizontal(rig[j] - _rigPrev[k]) / (rigTime - _rigTime); _speedN++; }
                }
            }
            if (!_have || truthTime > _truthTime)
            {
                _truthPrev[0] = truth[LeftAnkle]; _truthPrev[1] = truth[RightAnkle]; _truthTime = truthTime;
            }
            _rigPrev[0] = rig[LeftAnkle]; _rigPrev[1] = rig[RightAnkle]; _rigTime = rigTime;
            _have = true;
        }

        /// <summary>Mean horizontal distance of the rig's ankles from the truth's planted ones, metres (NaN without such frames).</summary>
        public double Error => _errorN > 0 ? _errorSum / _errorN : double.NaN;
        /// <summary>Mean horizontal speed of the rig's ankles while the truth's are planted, m/s (NaN without such frames).</summary>
        public double Speed => _speedN > 0 ? _speedSum / _speedN : double.NaN;

        static double Horizontal(Vec3 d) => Math.Sqrt((double)d.X * d.X + (double)d.Z * d.Z);
    }
}
