using System;
using GeoPose.Core;
using UnityEngine;

namespace GeoPose.Avatar.Samples.Multiplayer
{
    /// <summary>
    /// Every remote player's avatar, rebuilt locally: one jitter buffer and one rig per player, and
    /// ONE <see cref="AvatarDriver"/> for all of them, so all remote avatars share one batched model
    /// call per frame (Runtime/Core's batch path) instead of one call each. Each remote player gets
    /// the same per-frame product as the local avatar: its own height calibration (from its HMD
    /// stream), input scaling, smoothing and the retarget solve.
    /// </summary>
    public sealed class RemoteAvatars : IDisposable
    {
        readonly PlayerSlots _players;
        readonly IPoseRetargeter[] _rigs;
        readonly Transform[] _spaces;
        readonly TrackerFrame[] _frames;
        readonly AvatarDriver _driver;

        /// <summary>Model calls made so far (one per frame with due ticks, whatever the number of avatars).</summary>
        public long ModelCalls => _driver.Stats.ModelCalls;

        /// <summary>Remote players with a slot.</summary>
        public int Active => _players.Active;

        /// <summary>A player whose packets stop for this long has left: its slot is freed for the next new player. Seconds.</summary>
        public double LeaveSeconds { get => _players.LeaveSeconds; set => _players.LeaveSeconds = value; }

        /// <summary>The driver of all remote avatars (avatar i is rig i).</summary>
        public AvatarDriver Driver => _driver;

        /// <summary>
        /// Creates the crowd: <paramref name="rigs"/>[i] is driven in tracking space <paramref name="spaces"/>[i]
        /// (each remote player's room placed where the scene wants it). Senders send tracker poses
        /// (device offsets applied), so the driver applies none.
        /// </summary>
        public RemoteAvatars(IPoseModel model, Animator[] rigs, Transform[] spaces, AvatarDriverSettings settings = null)
        {
            if (rigs == null || spaces == null || rigs.Length != spaces.Length || rigs.Length == 0)
                throw new ArgumentException("one tracking space per rig, at least one rig");
            _rigs = new IPoseRetargeter[rigs.Length];
            _spaces = spaces;
            _frames = new TrackerFrame[rigs.Length];
            var descriptions = new RigDescription[rigs.Length];
            for (int i = 0; i < rigs.Length; i++)
            {
                var rig = new HumanoidRetargeter(rigs[i]);
                if (rig.Rig == null) throw new ArgumentException("rig " + i + " ('" + (rigs[i] != null ? rigs[i].name : "null") + "'): " + rig.Problem);
                descriptions[i] = rig.Rig;
                _rigs[i] = rig;
            }
            settings = settings ?? new AvatarDriverSettings();
            settings.ApplyDeviceOffsets = false;
            _driver = new AvatarDriver(model, descriptions, settings, ownsModel: true);
            _players = new PlayerSlots(rigs.Length, _driver.ResetAvatar);
        }

        /// <summary>Queues a decoded frame of a remote player (a new player takes a free slot; none free: ignored).</summary>
        public void Receive(ulong player, in TrackerFrame frame, double now) => _players.Receive(player, frame, now);

        /// <summary>Frees the slot of a player who left (a transport's disconnect event); false when the player has none.</summary>
        public bool Leave(ulong player) => _players.Leave(player);

        /// <summary>Plays every remote avatar out at local time <paramref name="now"/>: one batched model call, the solves, then the rigs.</summary>
        public void Step(double now, float deltaTime)
        {
            _players.Expire(now);
            for (int i = 0; i < _players.Count; i++)
            {
                if (!_players.Used(i) || !_players.Buffer(i).TrySample(now, out _frames[i])) continue;
                _driver.Submit(i, in _frames[i]);
            }
            _driver.Update();
            for (int i = 0; i < _players.Count; i++)
                if (_players.Used(i)) _rigs[i].Apply(_driver.Output(i), _spaces[i]);
        }

        /// <summary>Disposes the driver and the model it owns.</summary>
        public void Dispose() => _driver.Dispose();
    }
}
