using System;

namespace GeoPose.Core
{
    /// <summary>One tracker's pose in tracking space (Unity axes, metres) and whether it is tracked.</summary>
    [Serializable]
    public struct TrackerSample
    {
        /// <summary>Position in tracking space, metres, floor at y = 0.</summary>
        public Vec3 Position;
        /// <summary>Rotation (x, y, z, w) of the tracker (device pose times the device-to-tracker offset).</summary>
        public Quat Rotation;
        /// <summary>False when the device reports no tracking; the pose is then not to be trusted.</summary>
        public bool Tracked;

        /// <summary>Creates a sample.</summary>
        public TrackerSample(Vec3 position, Quat rotation, bool tracked = true)
        {
            Position = position; Rotation = rotation; Tracked = tracked;
        }
    }

    /// <summary>Indices of the three trackers (conventions.md): 0 head (HMD), 1 left, 2 right controller.</summary>
    internal static class TrackerIndex
    {
        /// <summary>The HMD.</summary>
        public const int Head = 0;
        /// <summary>The left controller.</summary>
        public const int Left = 1;
        /// <summary>The right controller.</summary>
        public const int Right = 2;
        /// <summary>Number of trackers.</summary>
        public const int Count = 3;
    }

    /// <summary>The three tracker samples of one input frame and its time stamp in seconds.</summary>
    [Serializable]
    public struct TrackerFrame
    {
        /// <summary>Time stamp, seconds; need not be uniform (72-120 Hz headsets, dropped frames).</summary>
        public double Time;
        /// <summary>HMD sample.</summary>
        public TrackerSample Head;
        /// <summary>Left controller sample.</summary>
        public TrackerSample Left;
        /// <summary>Right controller sample.</summary>
        public TrackerSample Right;

        /// <summary>Creates a frame.</summary>
        public TrackerFrame(double time, TrackerSample head, TrackerSample left, TrackerSample right)
        {
            Time = time; Head = head; Left = left; Right = right;
        }

        /// <summary>Sample by <see cref="TrackerIndex"/>.</summary>
        public TrackerSample this[int s]
        {
            get { return s == 0 ? Head : s == 1 ? Left : s == 2 ? Right : throw new ArgumentOutOfRangeException(nameof(s)); }
            set { if (s == 0) Head = value; else if (s == 1) Left = value; else if (s == 2) Right = value; else throw new ArgumentOutOfRangeException(nameof(s)); }
        }
    }
}
