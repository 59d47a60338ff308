using System;
using System.IO;
using GeoPose.Core;
using UnityEngine;

namespace GeoPose.Avatar
{
    /// <summary>
    /// Records the three tracker poses (tracking space, device offsets applied: exactly what the
    /// model sees before height scaling) to Runtime/Core's tracker CSV, one row per processed frame,
    /// the way users capture a problem to replay it (<see cref="CsvTrackerSource"/>). Rows are
    /// formatted into a reused buffer (no allocation per frame); the file is flushed every
    /// <see cref="flushSeconds"/>, when the app pauses, and closed on disable and on quit, so a
    /// crash loses at most that interval.
    /// </summary>
    [AddComponentMenu("GeoPose/GeoPose Recorder")]
    [DefaultExecutionOrder(200)] // after GeoPoseAvatar (100): records the frame it just processed
    public sealed class GeoPoseRecorder : MonoBehaviour
    {
        /// <summary>The avatar whose trackers are recorded.</summary>
        public GeoPoseAvatar avatar;
        /// <summary>Output file; empty = persistentDataPath/geopose-yyyyMMdd-HHmmss.csv.</summary>
        public string path;
        /// <summary>Seconds between flushes to disk.</summary>
        public float flushSeconds = 1f;

        TrackerCsvWriter _writer;
        double _lastTime = double.NaN, _startTime = double.NaN, _nextFlush;
        bool _quitHooked;

        /// <summary>The file being written (null when not recording).</summary>
        public string CurrentPath { get; private set; }

        /// <summary>Rows written to the current file.</summary>
        public long Rows { get; private set; }

        void OnEnable()
        {
            if (avatar == null) avatar = GetComponent<GeoPoseAvatar>();
            CurrentPath = string.IsNullOrEmpty(path)
                ? Path.Combine(Application.persistentDataPath, "geopose-" + DateTime.Now.ToString("yyyyMMdd-HHmmss") + ".csv")
                : path;
            try
            {
                string dir = Path.GetDirectoryName(CurrentPath);
                if (!string.IsNullOrEmpty(dir)) Directory.CreateDirectory(dir);
                _writer = TrackerCsvWriter.Create(CurrentPath);
                _writer.WriteComment("GeoPose tracker recording: tracking space (floor y = 0), Unity axes, metres, seconds; device offsets applied");
                _writer.WriteHeader();
            }
            catch (Exception e)
            {
                Debug.LogError("GeoPoseRecorder: cannot write '" + CurrentPath + "': " + e.Message, this);
                _writer = null;
                CurrentPath = null;
                enabled = false;
                return;
            }
            Rows = 0;
            _lastTime = _startTime = double.NaN;
            if (!_quitHooked) { Application.quitting += Close; _quitHooked = true; }
        }

        void LateUpdate()
        {
            if (_writer == null || avatar == null || !avatar.IsRunning) return;
            TrackerFrame f = avatar.LastTrackers;
            if (f.Time == _lastTime) return; // nothing new this frame
            _lastTime = f.Time;
            if (double.IsNaN(_startTime)) _startTime = f.Time;
            f.Time -= _startTime; // files start at t = 0
            try
            {
                _writer.WriteFrame(in f);
                Rows++;
                double now = Time.timeAsDouble;
                if (now >= _nextFlush) { _writer.Flush(); _nextFlush = now + flushSeconds; }
            }
            catch (Exception e)
            {
                // A full disk or a removed card must not throw every frame: stop recording once.
                Debug.LogException(e, this);
                Close();
                enabled = false;
            }
        }

        void OnApplicationPause(bool paused)
        {
            if (paused) _writer?.Flush(); // mobile players may be killed without a quit event
        }

        void OnDisable() => Close();

        void OnDestroy()
        {
            Close();
            if (_quitHooked) { Application.quitting -= Close; _quitHooked = false; }
        }

        /// <summary>Flushes and closes the file (safe to call twice).</summary>
        public void Close()
        {
            if (_writer == null) return;
            try { _writer.Dispose(); }
            catch (Exception e) { Debug.LogError("GeoPoseRecorder: closing '" + CurrentPath + "' failed: " + e.Message, this); }
            _writer = null;
        }
    }
}
