using System.Collections.Generic;
using System.IO;
using GeoPose.Core;

namespace GeoPose.Avatar
{
    /// <summary>Tracker CSV files and texts, through Runtime/Core's reader (the format is documented there).</summary>
    internal static class TrackerCsvFile
    {
        /// <summary>
        /// All frames of a tracker CSV file: bad rows become lost-tracking frames (replay keeps the
        /// timeline), their errors (file, line, column) go to <paramref name="errors"/> when given.
        /// Throws TrackerCsvException for an unusable header and IOException for an unreadable file.
        /// </summary>
        public static TrackerFrame[] ReadFrames(string path, List<TrackerCsvError> errors = null)
        {
            using (var reader = new StreamReader(path))
                return TrackerCsvReader.ReadAll(reader, path, errors).ToArray();
        }

        /// <summary>All frames of a tracker CSV file and the controller convention it declares (null: none).</summary>
        public static TrackerFrame[] ReadFrames(string path, out ControllerConvention? controllers, List<TrackerCsvError> errors = null)
        {
            using (var reader = new StreamReader(path))
                return ReadAll(new TrackerCsvReader(reader, path), errors, out controllers);
        }

        /// <summary>All frames of a tracker CSV held in a string and the controller convention it declares (null: none).</summary>
        public static TrackerFrame[] ParseFrames(string text, string source, out ControllerConvention? controllers, List<TrackerCsvError> errors = null)
        {
            using (var reader = new StringReader(text ?? ""))
                return ReadAll(new TrackerCsvReader(reader, source), errors, out controllers);
        }

        static TrackerFrame[] ReadAll(TrackerCsvReader csv, List<TrackerCsvError> errors, out ControllerConvention? controllers)
        {
            controllers = csv.Controllers;
            var frames = new List<TrackerFrame>();
            while (true)
            {
                TrackerCsvRowStatus st = csv.ReadRow(out TrackerFrame f, out TrackerCsvError e);
                if (st == TrackerCsvRowStatus.End) return frames.ToArray();
                if (st == TrackerCsvRowStatus.BadRow) errors?.Add(e);
                frames.Add(f);
            }
        }

        /// <summary>All frames of a tracker CSV held in a string (a TextAsset's text).</summary>
        public static TrackerFrame[] ParseFrames(string text, string source, List<TrackerCsvError> errors = null)
        {
            using (var reader = new StringReader(text ?? ""))
                return TrackerCsvReader.ReadAll(reader, source, errors).ToArray();
        }
    }
}
