using System;
using System.Collections.Generic;
using System.IO;
using System.Text;

namespace GeoPose.Replay
{
    /// <summary>
    /// A <see cref="TextReader"/> whose <see cref="ReadLine"/> never holds more than
    /// <see cref="MaxLineChars"/> characters: a longer line (a damaged file, a binary file without
    /// newlines, a hostile 1 GB line) is skipped to its end in fixed-size chunks and comes back as
    /// <see cref="OverlongMarker"/>, which the tracker CSV reader rejects as a bad row; the line's number is
    /// kept (<see cref="WasOverlong"/>) so the message can say what really happened. Memory stays at
    /// one chunk plus one capped line whatever the input. A line that goes on past
    /// <see cref="MaxSkipChars"/> ends the reading there (<see cref="StoppedAtLine"/>): skipping a
    /// gigabyte of garbage to find one more row is not worth the minutes it takes.
    /// </summary>
    public sealed class CappedLineReader : TextReader
    {
        /// <summary>Default cap: a tracker CSV row is about 250 characters; comments may be longer.</summary>
        public const int DefaultMaxLineChars = 1 << 16;

        /// <summary>What <see cref="ReadLine"/> returns for a line over the cap (one field: a bad row to the CSV reader).</summary>
        public const string OverlongMarker = "<line over the length cap>";

        /// <summary>Characters of one overlong line skipped before the reading stops.</summary>
        public const int MaxSkipChars = 16 << 20;

        /// <summary>Most overlong line numbers remembered (the count goes on).</summary>
        public const int MaxRemembered = 100;

        readonly TextReader _inner;
        readonly char[] _buf = new char[1 << 15];
        readonly StringBuilder _line = new StringBuilder();
        readonly HashSet<long> _overlong = new HashSet<long>();
        int _pos, _len;
        bool _eof;

        /// <summary>Wraps a reader (owned: disposed with this one).</summary>
        public CappedLineReader(TextReader inner, int maxLineChars = DefaultMaxLineChars)
        {
            _inner = inner ?? throw new ArgumentNullException(nameof(inner));
            if (maxLineChars < 16) throw new ArgumentOutOfRangeException(nameof(maxLineChars));
            MaxLineChars = maxLineChars;
        }

        /// <summary>The cap, characters (the line break not counted).</summary>
        public int MaxLineChars { get; }
        /// <summary>Lines returned so far (1-based number of the last one).</summary>
        public long LinesRead { get; private set; }
        /// <summary>How many lines were over the cap.</summary>
        public long OverlongCount { get; private set; }
        /// <summary>The line at which reading stopped because it went on past <see cref="MaxSkipChars"/> (0: it did not).</summary>
        public long StoppedAtLine { get; private set; }
        /// <summary>Whether a line (1-based) was over the cap (the first <see cref="MaxRemembered"/> are remembered).</summary>
        public bool WasOverlong(long line) => _overlong.Contains(line);

        bool Fill()
        {
            if (_eof) return false;
            _len = _inner.Read(_buf, 0, _buf.Length);
            _pos = 0;
            if (_len <= 0) { _eof = true; _len = 0; return false; }
            return true;
        }

        /// <inheritdoc/>
        public override string ReadLine()
        {
            _line.Clear();
            if (StoppedAtLine > 0) return null;
            bool any = false, over = false;
            long skipped = 0;
            while (true)
            {
                if (_pos >= _len && !Fill())
                {
                    if (!any) return null;
                    break;
                }
                any = true;
                int start = _pos;
                while (_pos < _len && _buf[_pos] != '\n' && _buf[_pos] != '\r') _pos++;
                int n = _pos - start;
                if (!over)
                {
                    if (_line.Length + n > MaxLineChars) { over = true; skipped = _line.Length; _line.Clear(); }
                    else _line.Append(_buf, start, n);
                }
                if (over)
                {
                    skipped += n;
                    if (skipped > MaxSkipChars) { StoppedAtLine = LinesRead + 1; _eof = true; return null; }
                }
                if (_pos < _len)
                {
                    char c = _buf[_pos++];
                    if (c == '\r')
                    {
                        if (_pos >= _len) Fill();
                        if (_pos < _len && _buf[_pos] == '\n') _pos++;
                    }
                    break;
                }
            }
            LinesRead++;
            if (over)
            {
                OverlongCount++;
                if (_overlong.Count < MaxRemembered) _overlong.Add(LinesRead);
                return OverlongMarker;
            }
            return _line.ToString();
        }

        /// <inheritdoc/>
        public override int Peek()
        {
            if (_pos >= _len && !Fill()) return -1;
            return _buf[_pos];
        }

        /// <inheritdoc/>
        public override int Read()
        {
            if (_pos >= _len && !Fill()) return -1;
            return _buf[_pos++];
        }

        /// <inheritdoc/>
        protected override void Dispose(bool disposing)
        {
            if (disposing) _inner.Dispose();
            base.Dispose(disposing);
        }
    }
}
