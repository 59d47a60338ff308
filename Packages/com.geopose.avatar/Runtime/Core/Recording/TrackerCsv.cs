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

        /// <summary>
        /// Text safe to print on a terminal: control characters (C0, DEL, C1) and lone surrogates are
        /// escaped as \n, \t, \r or \xNN / \uNNNN, so bytes from a binary file never reach the
        /// terminal as escape sequences.
        /// </summary>
        public static string Printable(string text)
        {
            if (text == null) return null;
            int i = 0;
            while (i < text.Length && !NeedsEscape(text, i)) i++;
            if (i == text.Length) return text;
            var sb = new System.Text.StringBuilder(text.Length + 16);
            sb.Append(text, 0, i);
            for (; i < text.Length; i++)
            {
                char c = text[i];
                if (!NeedsEscape(text, i)) { sb.Append(c); continue; }
                switch (c)
                {
                    case '\n': sb.Append("\\n"); break;
                    case '\r': sb.Append("\\r"); break;
                    case '\t': sb.Append("\\t"); break;
                    default: sb.Append(c <= 0xFF ? "\\x" + ((int)c).ToString("X2") : "\\u" + ((int)c).ToString("X4")); break;
                }
            }
            return sb.ToString();
        }

        static bool NeedsEscape(string s, int i)
        {
            char c = s[i];
            if (c < 0x20 || c == 0x7F || (c >= 0x80 && c <= 0x9F)) return true;
            if (char.IsHighSurrogate(c)) return i + 1 >= s.Length || !char.IsLowSurrogate(s[i + 1]);
            if (char.IsLowSurrogate(c)) return i == 0 || !char.IsHighSurrogate(s[i - 1]);
            return false;
        }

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
        /// <summary>A line is longer than <see cref="TrackerCsvReader.MaxLineLength"/> characters (binary data, or not a tracker CSV); it is skipped unread.</summary>
        LineTooLong,
        /// <summary>A file has more rows than the reader's row limit (<see cref="TrackerCsvReader.DefaultMaxRows"/> unless given).</summary>
        TooManyRows,
        /// <summary>A <c># controllers:</c> line names no known convention (<see cref="ControllerConventions.Names"/>).</summary>
        BadControllers,
    }

    /// <summary>Whole-file findings of <see cref="TrackerCsvReader"/>: rows that parse but whose times look wrong.</summary>
    [Flags]
    public enum TrackerCsvWarnings
    {
        /// <summary>Nothing found.</summary>
        None = 0,
        /// <summary>
        /// Most steps between rows lie between 2 and 200 time units: at 5-500 Hz, times in milliseconds
        /// (the format wants seconds; divide column t by 1000).
        /// </summary>
        TimesLookLikeMilliseconds = 1,
        /// <summary>Some row's time is not after the previous row's (the pipeline drops such rows as repeats).</summary>
        TimesNotIncreasing = 2,
        /// <summary>The file has rows but not one good row.</summary>
        NoGoodRows = 4,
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

        /// <summary>"file:line:column: kind in 'name': 'text'"; control characters in source and text are escaped (\n, \x1B).</summary>
        public override string ToString() =>
            TrackerCsv.Printable(Source) + ":" + Line + ":" + Column + ": " + Kind + (ColumnName != null ? " in '" + ColumnName + "'" : "") +
            (Text != null ? ": '" + TrackerCsv.Printable(Text) + "'" : "") +
            (Kind == TrackerCsvErrorKind.LineTooLong ? " (longer than " + TrackerCsvReader.MaxLineLength + " characters: not a tracker CSV row)" : "");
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
