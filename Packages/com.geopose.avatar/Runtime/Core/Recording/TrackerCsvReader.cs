using System;
using System.Collections.Generic;
using System.Globalization;
using System.IO;

namespace GeoPose.Core
{
    /// <summary>What <see cref="TrackerCsvReader.ReadRow"/> found.</summary>
    public enum TrackerCsvRowStatus
    {
        /// <summary>A good row.</summary>
        Frame,
        /// <summary>A bad row: the error says where; the frame marks the affected trackers (all, for a wrong field count) as lost.</summary>
        BadRow,
        /// <summary>End of input.</summary>
        End,
    }

    /// <summary>
    /// Reads a tracker CSV row by row. A missing or bad header throws <see cref="TrackerCsvException"/>
    /// at construction (nothing can be read then); a bad row never throws: it is reported with line
    /// and column, and for replay comes back as a frame whose affected trackers are marked lost
    /// (the pipeline then holds them), keeping the row's time when that parsed. Lines are read
    /// through a fixed buffer of <see cref="MaxLineLength"/> characters: a longer line (a binary
    /// file, a file without line breaks) is skipped without being held in memory and reported as
    /// <see cref="TrackerCsvErrorKind.LineTooLong"/>, unless it is a comment (comments may have any length). Whole-file findings (times in milliseconds,
    /// times going backwards, no good row) accumulate in <see cref="Warnings"/>.
    /// </summary>
    public sealed class TrackerCsvReader : IDisposable
    {
        /// <summary>Longest line read, in characters (a 25-column row in round-trip format is under 500).</summary>
        public const int MaxLineLength = 4096;
        /// <summary>
        /// Rows <see cref="ReadAll(TextReader, string, List{TrackerCsvError})"/> keeps by default: 2^22,
        /// 12.9 h at 90 Hz, about 0.4 GB of frames. Stream longer files with <see cref="ReadRow"/>.
        /// </summary>
        public const int DefaultMaxRows = 1 << 22;

        readonly TextReader _reader;
        readonly bool _ownsReader;
        readonly string _source;
        readonly int _fieldCount;
        readonly char[] _block = new char[4096];
        readonly char[] _lineBuffer = new char[MaxLineLength];
        int _blockPos, _blockLength, _lineLength;
        bool _skipLineFeed, _atEnd;
        int _line;
        double _lastTime = double.NaN;
        long _rows, _badRows, _steps, _millisecondSteps, _nonIncreasing;

        /// <summary>Starts reading; reads up to and including the header line.</summary>
        public TrackerCsvReader(TextReader reader, string source = "<tracker csv>", bool ownsReader = false)
        {
            _reader = reader ?? throw new ArgumentNullException(nameof(reader));
            _source = source;
            _ownsReader = ownsReader;
            bool tooLong;
            while (true)
            {
                if (!NextLine(out tooLong)) throw new TrackerCsvException(Error(0, TrackerCsvErrorKind.MissingHeader, null));
                if (IsComment(LineSpan()))
                {
                    if (!tooLong) ReadControllersComment();     // comments of any length; a declaration is short
                    continue;
                }
                if (tooLong) throw new TrackerCsvException(Error(0, TrackerCsvErrorKind.LineTooLong, LineText()));
                if (!IsSkippable(LineSpan())) break;
            }
            ReadOnlySpan<char> header = LineSpan();
            if (header.Length > 0 && header[0] == '\uFEFF') header = header.Slice(1); // a byte-order mark read as text
            int count = 1;
            foreach (char c in header) if (c == ',') count++;
            if (count != TrackerCsv.PoseColumnCount && count != TrackerCsv.FullColumnCount)
                throw new TrackerCsvException(Error(0, TrackerCsvErrorKind.BadHeader, header.ToString()));
            int field = 0, start = 0;
            for (int i = 0; i <= header.Length; i++)
            {
                if (i < header.Length && header[i] != ',') continue;
                ReadOnlySpan<char> name = header.Slice(start, i - start).Trim();
                if (!name.SequenceEqual(TrackerCsv.Columns[field].AsSpan()))
                    throw new TrackerCsvException(Error(field + 1, TrackerCsvErrorKind.BadHeader, name.ToString()));
                start = i + 1;
                field++;
            }
            _fieldCount = count;
        }

        /// <summary>Prefix of the comment line, before the header, that names the file's controller convention.</summary>
        public const string ControllersComment = "controllers:";

        // "# controllers: NAME" before the header: the convention the controller rotations are in.
        void ReadControllersComment()
        {
            ReadOnlySpan<char> line = LineSpan().Trim();
            if (line.Length == 0 || line[0] != '#') return;
            line = line.Slice(1).Trim();
            if (!line.StartsWith(ControllersComment.AsSpan(), StringComparison.OrdinalIgnoreCase)) return;
            string name = line.Slice(ControllersComment.Length).Trim().ToString();
            if (!ControllerConventions.TryParse(name, out ControllerConvention c))
                throw new TrackerCsvException(Error(0, TrackerCsvErrorKind.BadControllers, name));
            Controllers = c;
        }

        /// <summary>
        /// The controller convention the file declares (a <c># controllers: NAME</c> line before the
        /// header, NAME one of <see cref="ControllerConventions.Names"/>), or null when it declares none.
        /// </summary>
        public ControllerConvention? Controllers { get; private set; }

        /// <summary>Opens a file.</summary>
        public static TrackerCsvReader Open(string path) => new TrackerCsvReader(new StreamReader(path), path, ownsReader: true);

        /// <summary>Whether the file has the three tracked columns.</summary>
        public bool HasTrackedColumns => _fieldCount == TrackerCsv.FullColumnCount;
        /// <summary>The source name used in errors.</summary>
        public string Source => _source;
        /// <summary>Number of the last line read.</summary>
        public int Line => _line;
        /// <summary>Rows read so far (good and bad; comments and blank lines not counted).</summary>
        public long RowCount => _rows;
        /// <summary>Bad rows read so far.</summary>
        public long BadRowCount => _badRows;

        /// <summary>Whole-file findings over the rows read so far (read them after the last row).</summary>
        public TrackerCsvWarnings Warnings
        {
            get
            {
                var w = TrackerCsvWarnings.None;
                if (_steps >= 2 && _millisecondSteps * 2 > _steps) w |= TrackerCsvWarnings.TimesLookLikeMilliseconds;
                if (_nonIncreasing > 0) w |= TrackerCsvWarnings.TimesNotIncreasing;
                if (_rows > 0 && _badRows == _rows) w |= TrackerCsvWarnings.NoGoodRows;
                return w;
            }
        }

        /// <summary>Reads the next row (skipping comments and blank lines).</summary>
        public TrackerCsvRowStatus ReadRow(out TrackerFrame frame, out TrackerCsvError error)
        {
            frame = default(TrackerFrame);
            error = default(TrackerCsvError);
            bool tooLong;
            do
            {
                if (!NextLine(out tooLong)) return TrackerCsvRowStatus.End;
            } while (tooLong ? IsComment(LineSpan()) : IsSkippable(LineSpan()));
            _rows++;
            if (tooLong)
            {
                _badRows++;
                error = Error(0, TrackerCsvErrorKind.LineTooLong, LineText());
                frame.Time = _lastTime;
                for (int s = 0; s < 3; s++) frame[s] = new TrackerSample(Vec3.Zero, Quat.Identity, false);
                return TrackerCsvRowStatus.BadRow;
            }
            ReadOnlySpan<char> line = LineSpan();

            bool bad = false;
            int lostMask = 0;
            int untrackedMask = 0;   // trackers whose flag column says 0/false
            int field = 0, start = 0;
            float[] v = _values;
            double t = double.NaN;
            for (int i = 0; i <= line.Length; i++)
            {
                if (i < line.Length && line[i] != ',') continue;
                ReadOnlySpan<char> text = line.Slice(start, i - start).Trim();
                start = i + 1;
                if (field < _fieldCount)
                {
                    if (field < TrackerCsv.PoseColumnCount)
                    {
                        double d;
                        if (!double.TryParse(text, NumberStyles.Float, CultureInfo.InvariantCulture, out d))
                        {
                            if (!bad) error = Error(field + 1, TrackerCsvErrorKind.NotANumber, text.ToString());
                            bad = true; lostMask |= MaskOf(field);
                        }
                        else if (!MathUtil.IsFinite(d) || (field > 0 && !MathUtil.IsFinite((float)d)))
                        {
                            if (!bad) error = Error(field + 1, TrackerCsvErrorKind.NotFinite, text.ToString());
                            bad = true; lostMask |= MaskOf(field);
                        }
                        else if (field == 0) t = d;
                        else v[field - 1] = (float)d;
                    }
                    else
                    {
                        int s = field - TrackerCsv.PoseColumnCount;
                        bool flag;
                        if (!TryParseFlag(text, out flag))
                        {
                            if (!bad) error = Error(field + 1, TrackerCsvErrorKind.BadTrackedFlag, text.ToString());
                            bad = true; lostMask |= 1 << s;
                        }
                        else if (!flag) untrackedMask |= 1 << s;
                    }
                }
                field++;
            }
            if (field != _fieldCount)
            {
                error = Error(0, TrackerCsvErrorKind.WrongFieldCount, field + " fields, header has " + _fieldCount);
                bad = true; lostMask = 7;
            }
            // A time that does not parse keeps the last good one: the pipeline drops it as a repeat.
            frame.Time = MathUtil.IsFinite(t) ? t : _lastTime;
            if (MathUtil.IsFinite(t))
            {
                if (MathUtil.IsFinite(_lastTime))
                {
                    double dt = t - _lastTime;
                    if (dt <= 0) _nonIncreasing++;
                    else { _steps++; if (dt >= 2.0 && dt <= 200.0) _millisecondSteps++; }
                }
                _lastTime = t;
            }
            if (bad) _badRows++;
            for (int s = 0; s < 3; s++)
            {
                int o = s * 7;
                var sample = new TrackerSample(new Vec3(v[o], v[o + 1], v[o + 2]), new Quat(v[o + 3], v[o + 4], v[o + 5], v[o + 6]),
                    ((untrackedMask | lostMask) & (1 << s)) == 0);
                if ((lostMask & (1 << s)) != 0) sample = new TrackerSample(Vec3.Zero, Quat.Identity, false);
                frame[s] = sample;
            }
            return bad ? TrackerCsvRowStatus.BadRow : TrackerCsvRowStatus.Frame;
        }

        readonly float[] _values = new float[21];

        /// <summary>
        /// Reads a whole file: every row becomes a frame (bad rows marked lost, for replay), and
        /// every bad row's error is added to errors when given. At most <see cref="DefaultMaxRows"/> rows.
        /// </summary>
        public static List<TrackerFrame> ReadAll(TextReader reader, string source, List<TrackerCsvError> errors = null) =>
            ReadAll(reader, source, errors, out _, DefaultMaxRows);

        /// <summary>
        /// <see cref="ReadAll(TextReader, string, List{TrackerCsvError})"/>, also giving the whole-file
        /// <paramref name="warnings"/>; a file with more than <paramref name="maxRows"/> rows throws
        /// <see cref="TrackerCsvException"/> (<see cref="TrackerCsvErrorKind.TooManyRows"/>, at the first row over).
        /// </summary>
        public static List<TrackerFrame> ReadAll(TextReader reader, string source, List<TrackerCsvError> errors,
            out TrackerCsvWarnings warnings, int maxRows = DefaultMaxRows)
        {
            if (maxRows < 0) throw new ArgumentOutOfRangeException(nameof(maxRows));
            var frames = new List<TrackerFrame>();
            using (var r = new TrackerCsvReader(reader, source))
            {
                TrackerFrame f; TrackerCsvError e; TrackerCsvRowStatus st;
                while ((st = r.ReadRow(out f, out e)) != TrackerCsvRowStatus.End)
                {
                    if (frames.Count >= maxRows)
                        throw new TrackerCsvException(r.Error(0, TrackerCsvErrorKind.TooManyRows, "more than " + maxRows + " rows"));
                    frames.Add(f);
                    if (st == TrackerCsvRowStatus.BadRow && errors != null) errors.Add(e);
                }
                warnings = r.Warnings;
            }
            return frames;
        }

        // Fills _lineBuffer with the next line (without its '\n', '\r' or "\r\n"); false at the end of
        // input. A line longer than the buffer is consumed to its end, only its start kept (tooLong).
        bool NextLine(out bool tooLong)
        {
            tooLong = false;
            _lineLength = 0;
            if (_atEnd) return false;
            bool any = false;
            while (true)
            {
                if (_blockPos == _blockLength)
                {
                    _blockLength = _reader.Read(_block, 0, _block.Length);
                    _blockPos = 0;
                    if (_blockLength <= 0)
                    {
                        _blockLength = 0;
                        _atEnd = true;
                        if (!any) return false;
                        _line++;
                        return true;
                    }
                }
                char c = _block[_blockPos++];
                if (_skipLineFeed) { _skipLineFeed = false; if (c == '\n') continue; }
                any = true;
                if (c == '\n' || c == '\r')
                {
                    _skipLineFeed = c == '\r';
                    _line++;
                    return true;
                }
                if (_lineLength < _lineBuffer.Length) _lineBuffer[_lineLength++] = c;
                else tooLong = true;
            }
        }

        ReadOnlySpan<char> LineSpan() => new ReadOnlySpan<char>(_lineBuffer, 0, _lineLength);

        string LineText() => new string(_lineBuffer, 0, Math.Min(_lineLength, 41));

        static int MaskOf(int field) => field == 0 ? 0 : 1 << ((field - 1) / 7);

        static bool IsSkippable(ReadOnlySpan<char> line)
        {
            for (int i = 0; i < line.Length; i++)
            {
                char c = line[i];
                if (c == '#') return true;
                if (!char.IsWhiteSpace(c)) return false;
            }
            return true;
        }

        // a comment of any length: its kept start begins with '#' (only that start is ever held)
        static bool IsComment(ReadOnlySpan<char> line)
        {
            ReadOnlySpan<char> t = line.TrimStart();
            return t.Length > 0 && t[0] == '#';
        }

        static bool TryParseFlag(ReadOnlySpan<char> s, out bool flag)
        {
            if (s.Length == 1 && (s[0] == '1' || s[0] == '0')) { flag = s[0] == '1'; return true; }
            if (s.Equals("true".AsSpan(), StringComparison.OrdinalIgnoreCase)) { flag = true; return true; }
            if (s.Equals("false".AsSpan(), StringComparison.OrdinalIgnoreCase)) { flag = false; return true; }
            flag = false;
            return false;
        }

        TrackerCsvError Error(int column, TrackerCsvErrorKind kind, string text)
        {
            if (text != null && text.Length > 40) text = text.Substring(0, 40) + "...";
            return new TrackerCsvError
            {
                Source = _source, Line = _line, Column = column, Kind = kind, Text = text,
                ColumnName = column >= 1 && column <= TrackerCsv.Columns.Length ? TrackerCsv.Columns[column - 1] : null,
            };
        }

        /// <summary>Closes the underlying reader if this reader owns it.</summary>
        public void Dispose() { if (_ownsReader) _reader.Dispose(); }
    }
}
