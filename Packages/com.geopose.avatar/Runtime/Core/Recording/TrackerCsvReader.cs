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
    /// (the pipeline then holds them), keeping the row's time when that parsed.
    /// </summary>
    public sealed class TrackerCsvReader : IDisposable
    {
        readonly TextReader _reader;
        readonly bool _ownsReader;
        readonly string _source;
        readonly int _fieldCount;
        int _line;
        double _lastTime = double.NaN;

        /// <summary>Starts reading; reads up to and including the header line.</summary>
        public TrackerCsvReader(TextReader reader, string source = "<tracker csv>", bool ownsReader = false)
        {
            _reader = reader ?? throw new ArgumentNullException(nameof(reader));
            _source = source;
            _ownsReader = ownsReader;
            string header;
            while (true)
            {
                header = _reader.ReadLine();
                _line++;
                if (header == null) throw new TrackerCsvException(Error(0, TrackerCsvErrorKind.MissingHeader, null));
                if (!IsSkippable(header)) break;
            }
            string[] names = header.Split(',');
            if (names.Length != TrackerCsv.PoseColumnCount && names.Length != TrackerCsv.FullColumnCount)
                throw new TrackerCsvException(Error(0, TrackerCsvErrorKind.BadHeader, header));
            for (int i = 0; i < names.Length; i++)
                if (names[i].Trim() != TrackerCsv.Columns[i])
                    throw new TrackerCsvException(Error(i + 1, TrackerCsvErrorKind.BadHeader, names[i]));
            _fieldCount = names.Length;
        }

        /// <summary>Opens a file.</summary>
        public static TrackerCsvReader Open(string path) => new TrackerCsvReader(new StreamReader(path), path, ownsReader: true);

        /// <summary>Whether the file has the three tracked columns.</summary>
        public bool HasTrackedColumns => _fieldCount == TrackerCsv.FullColumnCount;
        /// <summary>The source name used in errors.</summary>
        public string Source => _source;
        /// <summary>Number of the last line read.</summary>
        public int Line => _line;

        /// <summary>Reads the next row (skipping comments and blank lines).</summary>
        public TrackerCsvRowStatus ReadRow(out TrackerFrame frame, out TrackerCsvError error)
        {
            frame = default(TrackerFrame);
            error = default(TrackerCsvError);
            string line;
            do
            {
                line = _reader.ReadLine();
                if (line == null) return TrackerCsvRowStatus.End;
                _line++;
            } while (IsSkippable(line));

            bool bad = false;
            int lostMask = 0;
            int untrackedMask = 0;   // trackers whose flag column says 0/false
            int field = 0, start = 0;
            float[] v = _values;
            double t = double.NaN;
            for (int i = 0; i <= line.Length; i++)
            {
                if (i < line.Length && line[i] != ',') continue;
                ReadOnlySpan<char> text = line.AsSpan(start, i - start).Trim();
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
            if (MathUtil.IsFinite(t)) _lastTime = t;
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
        /// every bad row's error is added to errors when given.
        /// </summary>
        public static List<TrackerFrame> ReadAll(TextReader reader, string source, List<TrackerCsvError> errors = null)
        {
            var frames = new List<TrackerFrame>();
            using (var r = new TrackerCsvReader(reader, source))
            {
                TrackerFrame f; TrackerCsvError e; TrackerCsvRowStatus st;
                while ((st = r.ReadRow(out f, out e)) != TrackerCsvRowStatus.End)
                {
                    frames.Add(f);
                    if (st == TrackerCsvRowStatus.BadRow && errors != null) errors.Add(e);
                }
            }
            return frames;
        }

        static int MaskOf(int field) => field == 0 ? 0 : 1 << ((field - 1) / 7);

        static bool IsSkippable(string line)
        {
            for (int i = 0; i < line.Length; i++)
            {
                char c = line[i];
                if (c == '#') return true;
                if (!char.IsWhiteSpace(c)) return false;
            }
            return true;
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
