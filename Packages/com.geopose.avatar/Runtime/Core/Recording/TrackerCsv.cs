using System;

namespace GeoPose.Core
{
    /// <summary>
    /// The tracker CSV, the recording contract (Documentation~/tracker-formats.md describes it for
    /// users): optional comment lines starting with '#', one header line
    /// <c>t,head_px,head_py,head_pz,head_qx,head_qy,head_qz,head_qw,left_px,...,left_qw,right_px,...,right_qw</c>
    /// optionally followed by <c>head_tracked,left_tracked,right_tracked</c> (1/0 or true/false), then
    /// one row per frame. Unity axes, metres, seconds, tracking space with the floor at y = 0;
    /// time stamps need not be uniform. Numbers use '.' as decimal separator whatever the culture.
    /// </summary>
    public static class TrackerCsv
    {
        /// <summary>Columns without the tracked flags (22).</summary>
        public const int PoseColumnCount = 22;
        /// <summary>Columns with the tracked flags (25).</summary>
        public const int FullColumnCount = 25;

        /// <summary>All column names in order.</summary>
        public static readonly string[] Columns =
        {
            "t",
            "head_px", "head_py", "head_pz", "head_qx", "head_qy", "head_qz", "head_qw",
            "left_px", "left_py", "left_pz", "left_qx", "left_qy", "left_qz", "left_qw",
            "right_px", "right_py", "right_pz", "right_qx", "right_qy", "right_qz", "right_qw",
            "head_tracked", "left_tracked", "right_tracked",
        };

        /// <summary>The header line, with or without the tracked columns.</summary>
        public static string Header(bool withTracked) =>
            string.Join(",", Columns, 0, withTracked ? FullColumnCount : PoseColumnCount);
    }

    /// <summary>What is wrong with a line of a tracker CSV.</summary>
    public enum TrackerCsvErrorKind
    {
        /// <summary>The file ended before a header line.</summary>
        MissingHeader,
        /// <summary>A header column has the wrong name, or there are too few/many.</summary>
        BadHeader,
        /// <summary>A row has a different number of fields than the header.</summary>
        WrongFieldCount,
        /// <summary>A field is not a number.</summary>
        NotANumber,
        /// <summary>A field is NaN or infinite.</summary>
        NotFinite,
        /// <summary>A tracked flag is not 0, 1, true or false.</summary>
        BadTrackedFlag,
    }

    /// <summary>A named error in a tracker CSV: file, line and column (both 1-based), column name.</summary>
    public struct TrackerCsvError
    {
        /// <summary>The file (or stream) name given to the reader.</summary>
        public string Source;
        /// <summary>Line number, 1-based, counting comments and blank lines.</summary>
        public int Line;
        /// <summary>Field number, 1-based (0 when the whole line is at fault).</summary>
        public int Column;
        /// <summary>Name of that column, or null.</summary>
        public string ColumnName;
        /// <summary>What is wrong.</summary>
        public TrackerCsvErrorKind Kind;
        /// <summary>The offending text (trimmed to 40 characters).</summary>
        public string Text;

        /// <summary>"file:line:column: kind in 'name': 'text'".</summary>
        public override string ToString() =>
            Source + ":" + Line + ":" + Column + ": " + Kind + (ColumnName != null ? " in '" + ColumnName + "'" : "") +
            (Text != null ? ": '" + Text + "'" : "");
    }

    /// <summary>Thrown when a tracker CSV cannot be read at all (no or bad header); rows never throw.</summary>
    public sealed class TrackerCsvException : FormatException
    {
        /// <summary>Where and what.</summary>
        public TrackerCsvError Error { get; }

        /// <summary>Creates the exception from the error.</summary>
        public TrackerCsvException(TrackerCsvError error) : base(error.ToString()) { Error = error; }
    }
}
