using System;
using GeoPose.Core;
using UnityEngine;

namespace GeoPose.Avatar
{
    /// <summary>
    /// Plays a tracker CSV (Runtime/Core's format, e.g. from <see cref="GeoPoseRecorder"/>) into
    /// GeoPoseAvatar in place of live XR input: to reproduce a problem, or to test without a
    /// headset. Frames are in the convention the file declares (<c># controllers:</c>), tracker poses
    /// when it declares none (<see cref="Controllers"/>). In
    /// real time (default) each call returns the newest recorded frame due at the current play
    /// time (the pipeline resamples to 60 Hz); in step mode each call returns the next frame.
    /// Bad rows arrive as lost tracking, as Runtime/Core's reader marks them.
    /// </summary>
    [AddComponentMenu("GeoPose/CSV Tracker Source")]
    public sealed class CsvTrackerSource : GeoPoseTrackerSource
    {
        /// <summary>The recording (a .csv imported as TextAsset).</summary>
        public TextAsset recording;
        /// <summary>Or a file path (used when no TextAsset is set).</summary>
        public string filePath;
        /// <summary>Where the recording's tracking space sits in the world (null = world).</summary>
        public Transform trackingSpace;
        /// <summary>Start again at the end.</summary>
        public bool loop = true;
        /// <summary>One recorded frame per call instead of real time (tests, frame-exact reproduction).</summary>
        public bool stepMode;

        TrackerFrame[] _frames;
        ControllerConvention _controllers = ControllerConvention.Tracker;
        int _next;
        double _playStart = double.NaN, _lapOffset;

        /// <inheritdoc/>
        public override Transform TrackingSpace => trackingSpace;

        /// <inheritdoc/>
        public override ControllerConvention Controllers => _controllers;

        /// <inheritdoc/>
        public override string Problem => recording == null && string.IsNullOrEmpty(filePath) ? "no recording assigned" : null;

        /// <summary>Frames loaded (0 before the first use).</summary>
        public int FrameCount => _frames?.Length ?? 0;

        /// <summary>True when a non-looping playback has delivered its last frame.</summary>
        public bool Finished => _frames != null && !loop && _next >= _frames.Length;

        /// <summary>Uses these frames instead of the asset (tests, procedurally made motion).</summary>
        public void SetFrames(TrackerFrame[] frames)
        {
            _frames = frames;
            Restart();
        }

        /// <summary>Plays from the start.</summary>
        public void Restart()
        {
            _next = 0;
            _playStart = double.NaN;
            _lapOffset = 0;
        }

        bool EnsureLoaded()
        {
            if (_frames != null) return _frames.Length > 0;
            try
            {
                ControllerConvention? declared = null;
                _frames = recording != null
                    ? TrackerCsvFile.ParseFrames(recording.text, recording.name, out declared)
                    : !string.IsNullOrEmpty(filePath) ? TrackerCsvFile.ReadFrames(filePath, out declared) : Array.Empty<TrackerFrame>();
                _controllers = declared ?? ControllerConvention.Tracker;
            }
            catch (Exception e)
            {
                Debug.LogError("CsvTrackerSource: " + e.Message, this);
                _frames = Array.Empty<TrackerFrame>();
            }
            return _frames.Length > 0;
        }

        /// <inheritdoc/>
        public override bool TryGetFrame(ref TrackerFrame frame)
        {
            if (!EnsureLoaded()) return false;
            if (_next >= _frames.Length)
            {
                if (!loop) return false;
                double span = _frames[_frames.Length - 1].Time - _frames[0].Time;
                _lapOffset += (double.IsNaN(span) || span < 0 ? 0 : span) + 1.0 / 60.0;
                _next = 0;
            }
            if (stepMode)
            {
                frame = _frames[_next++];
                frame.Time += _lapOffset;
                return true;
            }
            double now = Time.timeAsDouble;
            if (double.IsNaN(_playStart)) _playStart = now - _frames[0].Time;
            double playTime = now - _playStart - _lapOffset;
            int pick = -1;
            while (_next < _frames.Length && !(_frames[_next].Time > playTime)) pick = _next++; // NaN times pass through
            if (pick < 0) return false;
            frame = _frames[pick];
            frame.Time += _lapOffset;
            return true;
        }
    }
}
