using GeoPose.Avatar;
using GeoPose.Core;
using UnityEngine;

namespace GeoPose.Tests.Unity
{
    /// <summary>A plain C# tracker source replaying a frame array one frame per Step (tests only).</summary>
    public sealed class PlaybackSource : ITrackerSource
    {
        readonly TrackerFrame[] _frames;
        int _next;

        public PlaybackSource(TrackerFrame[] frames, Transform space) { _frames = frames; TrackingSpace = space; }

        public Transform TrackingSpace { get; }
        public ControllerConvention Controllers => ControllerConvention.Tracker; // recordings hold tracker poses
        public int Index => _next - 1;
        public bool Done => _next >= _frames.Length;
        public TrackerFrame Current => _frames[Index];

        public bool TryGetFrame(ref TrackerFrame frame)
        {
            if (_next >= _frames.Length) return false;
            frame = _frames[_next++];
            return true;
        }
    }
}
