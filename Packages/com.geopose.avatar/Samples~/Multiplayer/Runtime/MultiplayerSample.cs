#if GEOPOSE_INFERENCE_ENGINE || GEOPOSE_SENTIS
using System;
using GeoPose.Core;
using UnityEngine;

namespace GeoPose.Avatar.Samples.Multiplayer
{
    /// <summary>
    /// The multiplayer sample's scene, built at run time: procedural Humanoid avatars in a row, one
    /// per remote player, fed through a transport (the loopback by default: the bundled recordings
    /// replayed as remote players through the packet codec), a jitter buffer each, and one batched
    /// model call per frame for all of them. Assign a Netcode transport (the sample's Netcode
    /// folder, compiled when Netcode for GameObjects is installed) to go over a real network.
    /// </summary>
    [AddComponentMenu("GeoPose/Samples/Multiplayer Sample")]
    public sealed class MultiplayerSample : MonoBehaviour
    {
        /// <summary>Models and constants.</summary>
        public GeoPoseResourceSet resources;
        /// <summary>Tracker CSVs replayed by the loopback's simulated players (one player each).</summary>
        public TextAsset[] recordings;
        /// <summary>How many remote avatars (loopback players beyond the recordings replay synthetic motion).</summary>
        [Range(1, 32)] public int remotePlayers = 4;
        /// <summary>Distance between the avatars' rooms, metres.</summary>
        public float spacing = 2.5f;
        /// <summary>Streaming is the cheaper mode for crowds; windowed is as trained.</summary>
        public PoseModelKind mode = PoseModelKind.Streaming;
        /// <summary>A transport component (e.g. NetcodePoseTransport); empty = the loopback.</summary>
        public MonoBehaviour networkTransport;
        /// <summary>The local player's sender (optional).</summary>
        public LocalPoseSender localSender;

        IPoseTransport _transport;
        RemoteAvatars _remotes;
        readonly byte[] _packet = new byte[SamplePackets.MaxSize];
        long _received, _bad;

        /// <summary>Packets decoded and rejected so far.</summary>
        public long Received => _received;
        /// <summary>Packets the codec rejected (short, wrong version, garbage).</summary>
        public long Rejected => _bad;

        void Start()
        {
            if (resources == null || resources.ModelFor(mode) == null || resources.managedWeights == null)
            {
                Debug.LogError("GeoPose Multiplayer Sample: assign a GeoPoseResourceSet with the " + mode + " model and the weights file (which carries the model's constants).", this);
                enabled = false;
                return;
            }
            var rigs = new Animator[remotePlayers];
            var spaces = new Transform[remotePlayers];
            for (int i = 0; i < remotePlayers; i++)
            {
                var room = new GameObject("Remote Room " + (i + 1)).transform;
                room.SetParent(transform, false);
                room.localPosition = new Vector3((i - (remotePlayers - 1) * 0.5f) * spacing, 0f, 3f);
                spaces[i] = room;
                float height = 1.65f + 0.05f * (i % 4);
                rigs[i] = ProceduralHumanoid.Build("Remote Avatar " + (i + 1), height);
                AvatarBoxes.Add(rigs[i].transform, height / ProceduralHumanoid.ReferenceHeight);
                rigs[i].transform.SetParent(room, false);
            }
            try
            {
                var model = new InferencePoseModel(resources.ModelFor(mode), mode, InferenceDevice.CPU, resources.Constants(), remotePlayers);
                _remotes = new RemoteAvatars(model, rigs, spaces);
            }
            catch (Exception e)
            {
                Debug.LogException(e, this);
                enabled = false;
                return;
            }
            _transport = networkTransport as IPoseTransport;
            if (_transport == null)
            {
                var frames = new TrackerFrame[remotePlayers][];
                for (int i = 0; i < remotePlayers; i++)
                {
                    TrackerFrame[] rec = null;
                    if (recordings != null && recordings.Length > 0 && recordings[i % recordings.Length] != null)
                        rec = SampleRecordings.Parse(recordings[i % recordings.Length].text, recordings[i % recordings.Length].name);
                    frames[i] = rec != null && rec.Length > 1 ? rec : SyntheticMotion.Make(i);
                }
                _transport = new LoopbackTransport(frames);
            }
            if (localSender != null) localSender.Transport = _transport;
        }

        void Update()
        {
            if (_transport == null || _remotes == null) return;
            double now = Time.timeAsDouble;
            _transport.Tick(now);
            while (_transport.TryReceive(_packet, out int length, out ulong player))
            {
                if (SamplePackets.TryDecode(new ReadOnlySpan<byte>(_packet, 0, length), out TrackerFrame frame)) { _received++; _remotes.Receive(player, in frame, now); }
                else _bad++;
            }
            _remotes.Step(now, Time.deltaTime);
        }

        void OnDestroy()
        {
            _remotes?.Dispose();
            _remotes = null;
            if (!(_transport is MonoBehaviour)) _transport?.Dispose();
            _transport = null;
        }
    }
}
#endif
