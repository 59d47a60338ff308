using System;
using System.IO;
using System.IO.Compression;
using System.Text;
using GeoPose.Core;

namespace GeoPose.Replay
{
    /// <summary>
    /// Opens a tracker CSV for the replay, one row at a time: plain or gzip (recognised by its first
    /// bytes), every line capped (<see cref="CappedLineReader"/>), every failure a
    /// <see cref="ReplayException"/> that names the file. Nothing is kept per row, so a recording of
    /// any length replays in constant memory.
    /// </summary>
    public sealed class TrackerInput : IDisposable
    {
        readonly CappedLineReader _lines;
        readonly TrackerCsvReader _csv;
        CountingStream _gzip;
        long _trailerSize = -1;

        /// <summary>The path as given (for messages use <see cref="Name"/>).</summary>
        public string Path { get; }
        /// <summary>The path, safe to print.</summary>
        public string Name => SafeText.Of(Path);
        /// <summary>Rows read so far (good and bad).</summary>
        public long Rows { get; private set; }
        /// <summary>The controller convention the file declares (<c># controllers:</c>), or null.</summary>
        public ControllerConvention? Controllers => _csv.Controllers;
        /// <summary>The 1-based column of the last bad row's first error (1: the time stamp; 0: the whole row).</summary>
        public int LastErrorColumn { get; private set; }
        /// <summary>
        /// Seconds per row when a row clock times the replay instead of the stamps (0: the stamps do;
        /// see <see cref="RecordingScan.RowClockSeconds"/>): row k is at k times this.
        /// </summary>
        public double RowClockSeconds { get; set; }
        /// <summary>Whether the file has the *_tracked columns.</summary>
        public bool HasTrackedColumns => _csv.HasTrackedColumns;

        TrackerInput(string path, CappedLineReader lines, TrackerCsvReader csv)
        {
            Path = path; _lines = lines; _csv = csv;
        }

        /// <summary>
        /// Checks that a path names a readable regular file (not a directory, not missing), so the
        /// command can refuse before computing; what names the role in the message ("recording").
        /// </summary>
        public static void CheckReadableFile(string path, string what)
        {
            string name = SafeText.Of(path);
            if (string.IsNullOrEmpty(path)) throw new ReplayException(what + ": no path given");
            if (Directory.Exists(path)) throw new ReplayException(what + " " + name + " is a directory, not a file");
            if (!File.Exists(path)) throw new ReplayException(what + " not found: " + name);
            try { using (File.OpenRead(path)) { } }
            catch (Exception e) when (e is IOException || e is UnauthorizedAccessException)
            {
                throw new ReplayException("cannot read " + what + " " + name + ": " + SafeText.Of(e.Message), ReplayException.InputError, e);
            }
        }

        /// <summary>Opens a recording and reads its header; a missing or bad header is a ReplayException naming line and column.</summary>
        public static TrackerInput Open(string path, int maxLineChars = CappedLineReader.DefaultMaxLineChars)
        {
            CheckReadableFile(path, "recording");
            Stream s = null;
            CountingStream counted = null;
            CappedLineReader lines = null;
            try
            {
                s = File.OpenRead(path);
                int b0 = s.ReadByte(), b1 = s.ReadByte();
                s.Position = 0;
                long trailerSize = -1;
                if (b0 == 0x1F && b1 == 0x8B)
                {
                    // a gzip's last four bytes are its (last member's) decompressed size mod 2^32:
                    // .NET ends a cut-off stream silently, so the count is compared at the end
                    if (s.Length >= 18)
                    {
                        s.Position = s.Length - 4;
                        var t = new byte[4];
                        if (s.Read(t, 0, 4) == 4) trailerSize = BitConverter.ToUInt32(t, 0);
                        s.Position = 0;
                    }
                    counted = new CountingStream(new GZipStream(s, CompressionMode.Decompress));
                    s = counted;
                }
                lines = new CappedLineReader(new StreamReader(s, new UTF8Encoding(false), true, 1 << 16), maxLineChars);
                var csv = new TrackerCsvReader(lines, path);
                return new TrackerInput(path, lines, csv) { _gzip = counted, _trailerSize = trailerSize };
            }
            catch (TrackerCsvException e)
            {
                long line = e.Error.Line;
                bool over = lines != null && lines.WasOverlong(line);
                lines?.Dispose(); s?.Dispose();
                throw new ReplayException(SafeText.Of(path) + ":" + line + ": " +
                    (over ? "the header line is longer than " + lines.MaxLineChars + " characters: not a tracker CSV (binary or damaged?)"
                          : "not a tracker CSV: " + Describe(e.Error) + (e.Error.Text != null && e.Error.Text.IndexOf('\0') >= 0
                              ? " (every other character is NUL: UTF-16 without a byte-order mark? Save it as UTF-8)" : "") +
                            " (the header must be: " + TrackerCsv.Header(true) + ")"), ReplayException.InputError, e);
            }
            catch (Exception e) when (e is IOException || e is UnauthorizedAccessException || e is InvalidDataException)
            {
                lines?.Dispose(); s?.Dispose();
                throw new ReplayException("cannot read recording " + SafeText.Of(path) + ": " + SafeText.Of(e.Message), ReplayException.InputError, e);
            }
        }

        /// <summary>Next row: true with a frame (bad rows come back with their trackers lost and error set), false at the end.</summary>
        public bool Next(out TrackerFrame frame, out string error)
        {
            TrackerCsvError e;
            TrackerCsvRowStatus st;
            try { st = _csv.ReadRow(out frame, out e); }
            catch (Exception ex) when (ex is IOException || ex is InvalidDataException)
            {
                // a truncated gzip stream or a disk error mid-file: the rows so far stand, the rest is lost
                throw new ReplayException("cannot read recording " + Name + " after line " + _lines.LinesRead + ": " + SafeText.Of(ex.Message), ReplayException.InputError, ex);
            }
            error = null;
            if (st == TrackerCsvRowStatus.End) return false;
            if (RowClockSeconds > 0) frame.Time = Rows * RowClockSeconds;
            Rows++;
            LastErrorColumn = 0;
            if (st == TrackerCsvRowStatus.BadRow)
            {
                LastErrorColumn = e.Column;
                string what = e.Column == 1 ? (RowClockSeconds > 0 ? "the row clock times the row" : "the row keeps the previous time stamp")
                    : e.Column > 1 && e.Kind != TrackerCsvErrorKind.WrongFieldCount ? "that tracker replayed as lost tracking"
                    : "row replayed as lost tracking";
                error = (_lines.WasOverlong(e.Line)
                    ? Name + ":" + e.Line + ": line longer than " + _lines.MaxLineChars + " characters (skipped)"
                    : Describe(e)) + " (" + what + ")";
            }
            return true;
        }

        /// <summary>Why the reading stopped early (a line past <see cref="CappedLineReader.MaxSkipChars"/>), or null.</summary>
        public string StoppedEarly => _lines.StoppedAtLine > 0
            ? Name + ":" + _lines.StoppedAtLine + ": a line longer than " + (CappedLineReader.MaxSkipChars >> 20) + " Mi characters (binary or damaged?): reading stopped there; the rows before it are replayed"
            : null;

        /// <summary>
        /// After the last row: why a gzip recording looks cut off (its decompressed size differs from
        /// the size its trailer records), or null. A file of several gzip members records only the
        /// last one's size, so the message says that it may be one of those.
        /// </summary>
        public string Truncated => _gzip != null && _trailerSize >= 0 && _lines.StoppedAtLine == 0 && (_gzip.Count & 0xFFFFFFFFL) != _trailerSize
            ? Name + ": looks truncated: " + _gzip.Count + " bytes decompressed, its gzip trailer records " + _trailerSize +
              " (only the rows before the cut are replayed; a file of several gzip members records only the last one's size)"
            : null;

        /// <summary>A row error as "file:line:column: kind in 'column': 'text'", safe to print.</summary>
        public static string Describe(TrackerCsvError e) => SafeText.Of(e.ToString());

        /// <summary>Closes the file.</summary>
        public void Dispose()
        {
            _csv.Dispose();
            _lines.Dispose();
        }
    }

    // counts the bytes read through it (a gzip stream's decompressed size)
    sealed class CountingStream : Stream
    {
        readonly Stream _inner;
        public CountingStream(Stream inner) { _inner = inner; }
        public long Count { get; private set; }
        public override int Read(byte[] buffer, int offset, int count) { int n = _inner.Read(buffer, offset, count); Count += n; return n; }
        public override int Read(Span<byte> buffer) { int n = _inner.Read(buffer); Count += n; return n; }
        public override bool CanRead => true;
        public override bool CanSeek => false;
        public override bool CanWrite => false;
        public override long Length => throw new NotSupportedException();
        public override long Position { get => Count; set => throw new NotSupportedException(); }
        public override void Flush() { }
        public override long Seek(long offset, SeekOrigin origin) => throw new NotSupportedException();
        public override void SetLength(long value) => throw new NotSupportedException();
        public override void Write(byte[] buffer, int offset, int count) => throw new NotSupportedException();
        protected override void Dispose(bool disposing) { if (disposing) _inner.Dispose(); base.Dispose(disposing); }
    }
}
