using System;
using System.Globalization;
using System.IO;

namespace GeoPose.Core
{
    /// <summary>
    /// Writes the tracker CSV. Rows are formatted into a reusable char buffer (shortest round-trip
    /// "R" format, invariant culture) and handed to the TextWriter in one call, so writing a row
    /// allocates nothing itself — a recorder can run every frame; what the TextWriter does with its
    /// buffer (a StreamWriter flushes in blocks) is its own business. Flush on stop and on quit.
    /// </summary>
    public sealed class TrackerCsvWriter : IDisposable
    {
        readonly TextWriter _writer;
        readonly bool _ownsWriter, _withTracked;
        readonly char[] _buffer = new char[1024];
        bool _headerWritten;

        /// <summary>Creates a writer; withTracked adds the three tracked columns.</summary>
        public TrackerCsvWriter(TextWriter writer, bool withTracked = true, bool ownsWriter = false)
        {
            _writer = writer ?? throw new ArgumentNullException(nameof(writer));
            _withTracked = withTracked;
            _ownsWriter = ownsWriter;
        }

        /// <summary>Creates a file (overwriting).</summary>
        public static TrackerCsvWriter Create(string path, bool withTracked = true) =>
            new TrackerCsvWriter(new StreamWriter(path, false), withTracked, ownsWriter: true);

        /// <summary>Writes a '#' comment line (before the header, or between rows). Newlines in text are replaced by spaces.</summary>
        public void WriteComment(string text)
        {
            _writer.Write("# ");
            _writer.Write((text ?? "").Replace('\n', ' ').Replace('\r', ' '));
            _writer.Write('\n');
        }

        /// <summary>Declares the controller convention of the rotations to come (<c># controllers: NAME</c>); call it before the header.</summary>
        public void WriteControllers(ControllerConvention c)
        {
            if (_headerWritten) throw new InvalidOperationException("the controller convention must be written before the header");
            WriteComment(TrackerCsvReader.ControllersComment + " " + ControllerConventions.Name(c));
        }

        /// <summary>Writes the header if it was not written yet (WriteFrame does it on the first row).</summary>
        public void WriteHeader()
        {
            if (_headerWritten) return;
            _headerWritten = true;
            _writer.Write(TrackerCsv.Header(_withTracked));
            _writer.Write('\n');
        }

        /// <summary>Writes one row. Allocation-free after the header.</summary>
        public void WriteFrame(in TrackerFrame frame)
        {
            if (!_headerWritten) WriteHeader();
            int n = 0;
            n += Format(frame.Time, n);
            for (int s = 0; s < 3; s++)
            {
                TrackerSample t = frame[s];
                n += Comma(n); n += Format(t.Position.X, n);
                n += Comma(n); n += Format(t.Position.Y, n);
                n += Comma(n); n += Format(t.Position.Z, n);
                n += Comma(n); n += Format(t.Rotation.X, n);
                n += Comma(n); n += Format(t.Rotation.Y, n);
                n += Comma(n); n += Format(t.Rotation.Z, n);
                n += Comma(n); n += Format(t.Rotation.W, n);
            }
            if (_withTracked)
                for (int s = 0; s < 3; s++) { n += Comma(n); _buffer[n++] = frame[s].Tracked ? '1' : '0'; }
            _buffer[n++] = '\n';
            _writer.Write(_buffer, 0, n);
        }

        int Comma(int at) { _buffer[at] = ','; return 1; }

        int Format(float v, int at)
        {
            int written;
            if (!v.TryFormat(new Span<char>(_buffer, at, _buffer.Length - at), out written, "R", CultureInfo.InvariantCulture))
                throw new InvalidOperationException("row buffer too small");
            return written;
        }

        int Format(double v, int at)
        {
            int written;
            if (!v.TryFormat(new Span<char>(_buffer, at, _buffer.Length - at), out written, "R", CultureInfo.InvariantCulture))
                throw new InvalidOperationException("row buffer too small");
            return written;
        }

        /// <summary>Flushes the underlying writer.</summary>
        public void Flush() => _writer.Flush();

        /// <summary>Flushes, and closes the underlying writer if owned.</summary>
        public void Dispose()
        {
            _writer.Flush();
            if (_ownsWriter) _writer.Dispose();
        }
    }
}
