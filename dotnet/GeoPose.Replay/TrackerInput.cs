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

        /// <summary>The path as given (for messages use <see cref="Name"/>).</summary>
        public string Path { get; }
        /// <summary>The path, safe to print.</summary>
        public string Name => SafeText.Of(Path);
        /// <summary>Rows read so far (good and bad).</summary>
        public long Rows { get; private set; }
        /// <summary>The controller convention the file declares (<c># controllers:</c>), or null.</summary>
        public ControllerConvention? Controllers => _csv.Controllers;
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
            CappedLineReader lines = null;
            try
            {
                s = File.OpenRead(path);
                int b0 = s.ReadByte(), b1 = s.ReadByte();
                s.Position = 0;
                if (b0 == 0x1F && b1 == 0x8B) s = new GZipStream(s, CompressionMode.Decompress);
                lines = new CappedLineReader(new StreamReader(s, new UTF8Encoding(false), true, 1 << 16), maxLineChars);
                var csv = new TrackerCsvReader(lines, path);
                return new TrackerInput(path, lines, csv);
            }
            catch (TrackerCsvException e)
            {
                long line = e.Error.Line;
                bool over = lines != null && lines.WasOverlong(line);
                lines?.Dispose(); s?.Dispose();
                throw new ReplayException(SafeText.Of(path) + ":" + line + ": " +
                    (over ? "the header line is longer than " + lines.MaxLineChars + " characters: not a tracker CSV (binary or damaged?)"
                          : "not a tracker CSV: " + Describe(e.Error) + " (the header must be: " + TrackerCsv.Header(true) + ")"), ReplayException.InputError, e);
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
            Rows++;
            if (st == TrackerCsvRowStatus.BadRow)
                error = _lines.WasOverlong(e.Line)
                    ? Name + ":" + e.Line + ": line longer than " + _lines.MaxLineChars + " characters (skipped)"
                    : Describe(e);
            return true;
        }

        /// <summary>Why the reading stopped early (a line past <see cref="CappedLineReader.MaxSkipChars"/>), or null.</summary>
        public string StoppedEarly => _lines.StoppedAtLine > 0
            ? Name + ":" + _lines.StoppedAtLine + ": a line longer than " + (CappedLineReader.MaxSkipChars >> 20) + " Mi characters (binary or damaged?): reading stopped there; the rows before it are replayed"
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
}
