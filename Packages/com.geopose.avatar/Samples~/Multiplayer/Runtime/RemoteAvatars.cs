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
        sealed class Slot
        {
            public ulong Player;
            public bool Used;
            public JitterBuffer Buffer = new JitterBuffer();
            public IPoseRetargeter Rig;
            public Transform Space;
            public TrackerFrame Frame;
        }

        readonly Slot[] _slots;
        readonly AvatarDriver _driver;

        /// <summary>Model calls made so far (one per frame with due ticks, whatever the number of avatars).</summary>
        public long ModelCalls => _driver.Stats.ModelCalls;

        /// <summary>Remote players with a slot.</summary>
        public int Active { get; private set; }

        /// <summary>A player whose packets stop for this long has left: its slot is freed for the next new player. Seconds.</summary>
        public double LeaveSeconds = 5.0;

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
            _slots = new Slot[rigs.Length];
            var descriptions = new RigDescription[rigs.Length];
            for (int i = 0; i < rigs.Length; i++)
            {
                var rig = new HumanoidRetargeter(rigs[i]);
                if (rig.Rig == null) throw new ArgumentException("rig " + i + " ('" + (rigs[i] != null ? rigs[i].name : "null") + "'): " + rig.Problem);
                descriptions[i] = rig.Rig;
                _slots[i] = new Slot { Rig = rig, Space = spaces[i] };
            }
            settings = settings ?? new AvatarDriverSettings();
            settings.ApplyDeviceOffsets = false;
            _driver = new AvatarDriver(model, descriptions, settings, ownsModel: true);
        }

        /// <summary>Queues a decoded frame of a remote player (a new player takes a free slot; none free: ignored).</summary>
        public void Receive(ulong player, in TrackerFrame frame, double now)
        {
            Slot s = Find(player);
            if (s == null) return;
            s.Buffer.Add(frame, now);
        }

        Slot Find(ulong player)
        {
            Slot free = null;
            int freeIndex = -1;
            for (int i = 0; i < _slots.Length; i++)
            {
                Slot s = _slots[i];
                if (s.Used && s.Player == player) return s;
                if (!s.Used && free == null) { free = s; freeIndex = i; }
            }
            if (free != null)
            {
                free.Used = true; free.Player = player; free.Buffer.Reset(); Active++;
                _driver.ResetAvatar(freeIndex); // a new player: its own calibration and history
            }
            return free;
        }

        /// <summary>Frees the slot of a player who left (a transport's disconnect event); false when the player has none.</summary>
        public bool Leave(ulong player)
        {
            foreach (var s in _slots)
                if (s.Used && s.Player == player) { Free(s); return true; }
            return false;
        }

        void Free(Slot s)
        {
            s.Used = false;
            s.Buffer.Reset();
            Active--;
        }

        /// <summary>Plays every remote avatar out at local time <paramref name="now"/>: one batched model call, the solves, then the rigs.</summary>
        public void Step(double now, float deltaTime)
        {
            for (int i = 0; i < _slots.Length; i++)
            {
                Slot s = _slots[i];
                if (s.Used && s.Buffer.SilentFor(now, LeaveSeconds)) Free(s); // left without a goodbye
                if (!s.Used || !s.Buffer.TrySample(now, out s.Frame)) continue;
                _driver.Submit(i, in s.Frame);
            }
            _driver.Update();
            for (int i = 0; i < _slots.Length; i++)
            {
                Slot s = _slots[i];
                if (!s.Used) continue;
                s.Rig.Apply(_driver.Output(i), s.Space);
            }
        }

        /// <summary>Disposes the driver and the model it owns.</summary>
        public void Dispose() => _driver.Dispose();
    }
}
