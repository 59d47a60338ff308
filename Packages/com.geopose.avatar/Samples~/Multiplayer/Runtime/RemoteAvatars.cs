using System;
using GeoPose.Core;
using UnityEngine;

namespace GeoPose.Avatar.Samples.Multiplayer
{
    /// <summary>
    /// Every remote player's avatar, rebuilt locally: one jitter buffer and one rig per player, and
    /// ONE <see cref="PosePipeline"/> for all of them, so all remote avatars share one batched model
    /// call per frame (Runtime/Core's batch path) instead of one call each.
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
        readonly PosePipeline _pipeline;
        readonly float _trainingEyeHeight;

        /// <summary>Model calls made so far (one per frame with due ticks, whatever the number of avatars).</summary>
        public long ModelCalls { get; private set; }

        /// <summary>Remote players with a slot.</summary>
        public int Active { get; private set; }

        /// <summary>A player whose packets stop for this long has left: its slot is freed for the next new player. Seconds.</summary>
        public double LeaveSeconds = 5.0;

        /// <summary>
        /// Creates the crowd: <paramref name="rigs"/>[i] is driven in tracking space <paramref name="spaces"/>[i]
        /// (each remote player's room placed where the scene wants it).
        /// </summary>
        public RemoteAvatars(IPoseModel model, Animator[] rigs, Transform[] spaces, float trainingEyeHeight, PipelineSettings settings = null)
        {
            if (rigs == null || spaces == null || rigs.Length != spaces.Length || rigs.Length == 0)
                throw new ArgumentException("one tracking space per rig, at least one rig");
            _slots = new Slot[rigs.Length];
            for (int i = 0; i < rigs.Length; i++)
            {
                var rig = new HumanoidRetargeter(rigs[i], new RigOptions());
                rig.CaptureRestPose();
                if (!rig.IsReady) throw new ArgumentException("rig " + i + " ('" + rigs[i].name + "'): " + rig.Problem);
                _slots[i] = new Slot { Rig = rig, Space = spaces[i] };
            }
            _trainingEyeHeight = trainingEyeHeight;
            _pipeline = new PosePipeline(model, Skeleton.Canonical(), rigs.Length, settings, ownsModel: true);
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
            foreach (var s in _slots)
            {
                if (s.Used && s.Player == player) return s;
                if (!s.Used && free == null) free = s;
            }
            if (free != null) { free.Used = true; free.Player = player; free.Buffer.Reset(); Active++; }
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

        /// <summary>Plays every remote avatar out at local time <paramref name="now"/>: one batched model call, then the rigs.</summary>
        public void Step(double now, float deltaTime)
        {
            for (int i = 0; i < _slots.Length; i++)
            {
                Slot s = _slots[i];
                if (s.Used && s.Buffer.SilentFor(now, LeaveSeconds)) Free(s); // left without a goodbye
                if (!s.Used || !s.Buffer.TrySample(now, out s.Frame)) continue;
                _pipeline.Submit(i, in s.Frame);
            }
            ModelCalls += _pipeline.Update();
            for (int i = 0; i < _slots.Length; i++)
            {
                Slot s = _slots[i];
                if (!s.Used) continue;
                var input = new RetargetInput
                {
                    Pose = _pipeline.Pose(i),
                    Trackers = s.Frame,
                    TrackingSpace = s.Space,
                    UserScale = 1f, // senders send tracker poses at their own scale; no per-remote calibration in the sample
                    RigScale = s.Rig.RigEyeHeight / _trainingEyeHeight,
                    DeltaTime = deltaTime,
                };
                s.Rig.Apply(in input);
            }
        }

        /// <summary>Disposes the pipeline and the model it owns.</summary>
        public void Dispose() => _pipeline.Dispose();
    }
}
