using System;
using System.Collections.Generic;
using System.Globalization;
using System.IO;
using System.Security.Cryptography;
using System.Text;

namespace GeoPose.Core
{
    /// <summary>
    /// The checksum file <c>python3 -m geopose export</c> writes beside the model files
    /// (<see cref="FileName"/>, <c>sha256sum</c> format: "&lt;64 hex&gt;  &lt;name&gt;" a line), checked by
    /// every loader, because a damaged or swapped model loads silently and gives plausible poses.
    /// A folder with a checksum file trusts only what it lists: a model file it does not list, or
    /// a line that is not a plain file name, is refused by name. A folder without one holds the
    /// user's own models and is not checked (<see cref="Verify"/> says so).
    /// </summary>
    internal static class ModelChecksums
    {
        /// <summary>The checksum file's name, in the model folder.</summary>
        public const string FileName = "geopose-models.sha256";

        /// <summary>
        /// The entries of a checksum file (file name to lower-case hex SHA-256). Throws
        /// InvalidDataException naming <paramref name="source"/> and the line for a malformed line, a
        /// name that is not a plain file name (a path, "./name") or a name listed twice.
        /// </summary>
        public static Dictionary<string, string> Parse(string text, string source)
        {
            if (text == null) throw new ArgumentNullException(nameof(text));
            var entries = new Dictionary<string, string>(StringComparer.Ordinal);
            string[] lines = text.Split('\n');
            for (int i = 0; i < lines.Length; i++)
            {
                string line = lines[i].TrimEnd('\r', ' ', '\t');
                if (line.Length == 0 || line[0] == '#') continue;
                string where = source + ":" + (i + 1) + ": ";
                // "<64 hex>  <name>" (text mode) or "<64 hex> *<name>" (binary mode), as sha256sum writes
                if (line.Length < 67 || line[64] != ' ' || (line[65] != ' ' && line[65] != '*') || !IsHex(line, 64))
                    throw new InvalidDataException(where + "not '<sha256>  <file>': '" + TrackerCsv.Printable(Clip(line)) + "'");
                string name = line.Substring(66);
                if (name.IndexOfAny(new[] { '/', '\\' }) >= 0 || name == "." || name == "..")
                    throw new InvalidDataException(where + "'" + TrackerCsv.Printable(Clip(name)) + "' is not a plain file name (the checksum file lists the files of its own folder)");
                if (entries.ContainsKey(name)) throw new InvalidDataException(where + name + " is listed twice");
                entries[name] = line.Substring(0, 64).ToLowerInvariant();
            }
            return entries;
        }

        /// <summary>
        /// Checks one model file's bytes against parsed entries; throws InvalidDataException naming
        /// the file when it is not listed or its SHA-256 differs (both digests in full).
        /// </summary>
        public static void Check(IReadOnlyDictionary<string, string> entries, string checksumSource, string fileName, byte[] bytes, string fileSource)
        {
            if (!entries.TryGetValue(fileName, out string expected))
                throw new InvalidDataException(fileSource + ": not listed in " + checksumSource + ", which lists the models of this folder: " +
                    "export the model with `python3 -m geopose export` (which writes both), or keep your own models in a folder without " + FileName);
            string actual = Sha256Hex(bytes);
            if (actual != expected)
                throw new InvalidDataException(fileSource + ": checksum mismatch: its SHA-256 is " + actual + ", " + checksumSource + " records " + expected +
                    ": the model file is damaged or was replaced; export it again with `python3 -m geopose export`");
        }

        /// <summary>
        /// Verifies the file at <paramref name="path"/> (whose content is <paramref name="bytes"/>)
        /// against the checksum file of its folder. Returns true when it matched, false when the
        /// folder has no checksum file; throws InvalidDataException otherwise (see <see cref="Check"/>).
        /// </summary>
        public static bool Verify(string path, byte[] bytes)
        {
            string full = Path.GetFullPath(path);
            string sums = Path.Combine(Path.GetDirectoryName(full) ?? ".", FileName);
            if (!File.Exists(sums)) return false;
            Check(Parse(File.ReadAllText(sums), sums), sums, Path.GetFileName(full), bytes, full);
            return true;
        }

        /// <summary>
        /// For the Editor's import check: null when <paramref name="path"/> is not a model file
        /// (<c>.onnx</c>, <c>.bytes</c>), its folder has no checksum file, or it matches; otherwise
        /// the problem, naming the file (see <see cref="Verify"/>).
        /// </summary>
        public static string ProblemOfFile(string path)
        {
            string ext = Path.GetExtension(path ?? "");
            if (!string.Equals(ext, ".onnx", StringComparison.OrdinalIgnoreCase) && !string.Equals(ext, ".bytes", StringComparison.OrdinalIgnoreCase)) return null;
            try
            {
                Verify(path, File.ReadAllBytes(path));
                return null;
            }
            catch (Exception e) when (e is InvalidDataException || e is IOException || e is UnauthorizedAccessException)
            {
                return e.Message;
            }
        }

        /// <summary>Lower-case hex SHA-256 of bytes.</summary>
        public static string Sha256Hex(byte[] bytes)
        {
            byte[] h;
            using (var sha = SHA256.Create()) h = sha.ComputeHash(bytes);
            var sb = new StringBuilder(64);
            foreach (byte b in h) sb.Append(b.ToString("x2", CultureInfo.InvariantCulture));
            return sb.ToString();
        }

        static bool IsHex(string s, int n)
        {
            for (int i = 0; i < n; i++)
            {
                char c = s[i];
                if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F'))) return false;
            }
            return true;
        }

        static string Clip(string s) => s.Length > 80 ? s.Substring(0, 80) + "..." : s;
    }
}
