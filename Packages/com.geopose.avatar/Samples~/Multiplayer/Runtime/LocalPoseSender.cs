#if GEOPOSE_INFERENCE_ENGINE || GEOPOSE_SENTIS
using UnityEngine;

namespace GeoPose.Avatar.Samples.Multiplayer
{
    /// <summary>
    /// Sends the local user's three tracker poses (as GeoPoseAvatar saw them: tracking space, device
    /// offsets applied) through the sample's transport, at most <see cref="sendRateHz"/> times a second.
    /// </summary>
    [AddComponentMenu("GeoPose/Samples/Local Pose Sender")]
    public sealed class LocalPoseSender : MonoBehaviour
    {
        /// <summary>The local avatar whose trackers are sent.</summary>
        public GeoPoseAvatar local;
        /// <summary>Packets per second (the model runs at 60 Hz; the jitter buffer interpolates between packets).</summary>
        public float sendRateHz = 60f;

        readonly byte[] _packet = new byte[SamplePackets.MaxSize];
        double _next;

        /// <summary>The transport (set by <see cref="MultiplayerSample"/>).</summary>
        public IPoseTransport Transport { get; set; }

        void LateUpdate()
        {
            if (local == null || Transport == null || !Transport.IsConnected || !local.IsRunning) return;
            double now = Time.timeAsDouble;
            if (now < _next) return;
            _next = now + 1.0 / System.Math.Max(1f, sendRateHz);
            var frame = local.LastTrackers;
            int n = SamplePackets.Encode(in frame, _packet);
            if (n > 0) Transport.Send(new System.ReadOnlySpan<byte>(_packet, 0, n));
        }
    }
}
#endif
