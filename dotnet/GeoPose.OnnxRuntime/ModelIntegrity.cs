using System;
using System.Globalization;
using System.IO;
using System.Security.Cryptography;
using System.Text;

namespace GeoPose.OnnxRuntime
{
    /// <summary>
    /// Checks of a model file before ONNX Runtime sees it, because a damaged graph loads silently
    /// and gives plausible-looking poses: the SHA-256 against the checksum file that
    /// <c>python3 -m geopose export</c> writes next to the models (<see cref="ChecksumFileName"/>,
    /// <c>sha256sum</c> format), and every float initializer's values (no NaN, no infinity, no
    /// magnitude over <see cref="MaxAbsWeight"/>), read straight from the ONNX protobuf.
    /// </summary>
    public static class ModelIntegrity
    {
        /// <summary>The checksum file export writes into the model folder.</summary>
        public const string ChecksumFileName = "geopose-models.sha256";

        /// <summary>Largest magnitude an initializer value may have (the same bound as the managed weights file's).</summary>
        public const float MaxAbsWeight = GeoPose.Core.PoseWeights.MaxAbsWeight;

        /// <summary>
        /// Verifies <paramref name="bytes"/> (the content of <paramref name="path"/>) against the
        /// checksum file in the same folder. Returns false when there is no checksum file or it does
        /// not list the file's name (a model the user put there themselves); true when it matched.
        /// Throws <see cref="InvalidDataException"/> on a mismatch or a malformed checksum file.
        /// </summary>
        public static bool VerifyChecksum(string path, byte[] bytes)
        {
            string folder = Path.GetDirectoryName(Path.GetFullPath(path)) ?? ".";
            string sums = Path.Combine(folder, ChecksumFileName);
            if (!File.Exists(sums)) return false;
            string name = Path.GetFileName(path);
            string expected = null;
            string[] lines = File.ReadAllLines(sums);
            for (int i = 0; i < lines.Length; i++)
            {
                string line = lines[i].TrimEnd();
                if (line.Length == 0 || line[0] == '#') continue;
                // "<64 hex>  <name>" (text mode) or "<64 hex> *<name>" (binary mode), as sha256sum writes
                if (line.Length < 67 || line[64] != ' ' || (line[65] != ' ' && line[65] != '*') || !IsHex(line, 64))
                    throw new InvalidDataException(sums + ":" + (i + 1) + ": not '<sha256>  <file>': '" + GeoPose.Core.TrackerCsv.Printable(Clip(line)) + "'");
                if (string.Equals(line.Substring(66), name, StringComparison.Ordinal)) expected = line.Substring(0, 64).ToLowerInvariant();
            }
            if (expected == null) return false;
            string actual = Sha256Hex(bytes);
            if (actual != expected)
                throw new InvalidDataException(Path.GetFullPath(path) + ": checksum mismatch: its SHA-256 is " + actual.Substring(0, 16) + "..., " +
                    ChecksumFileName + " records " + expected.Substring(0, 16) + "...: the model file is damaged or was replaced; " +
                    "export it again with `python3 -m geopose export` (which rewrites both), or delete the line from " + ChecksumFileName + " if the new model is intended");
            return true;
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

        /// <summary>
        /// Reads the ONNX protobuf (ModelProto.graph.initializer) and throws
        /// <see cref="InvalidDataException"/> naming the file, the initializer and the index of the
        /// first float value that is NaN, infinite or beyond +-<see cref="MaxAbsWeight"/>. Returns
        /// the largest |value| seen and the number of float initializers. Initializers stored
        /// outside the file (external data) are not read. A file that is not a readable protobuf
        /// is left to ONNX Runtime's own error.
        /// </summary>
        public static (float maxAbs, int tensors) CheckInitializers(string path, byte[] bytes)
        {
            float maxAbs = 0f;
            int tensors = 0;
            var model = new Wire(bytes, 0, bytes.Length);
            while (model.Next(out int field, out int type))
            {
                if (field != 7 || type != 2) { if (!model.Skip(type)) break; continue; } // 7: graph
                if (!model.Sub(out Wire graph)) break;
                while (graph.Next(out int gf, out int gt))
                {
                    if (gf != 5 || gt != 2) { if (!graph.Skip(gt)) break; continue; }    // 5: initializer
                    if (!graph.Sub(out Wire tensor)) break;
                    CheckTensor(path, tensor, ref maxAbs, ref tensors);
                }
            }
            return (maxAbs, tensors);
        }

        static void CheckTensor(string path, Wire t, ref float maxAbs, ref int tensors)
        {
            int dataType = 0;
            string name = "?";
            int rawStart = -1, rawLength = 0, floatStart = -1, floatLength = 0;
            var scan = t;
            while (scan.Next(out int f, out int type))
            {
                if (f == 2 && type == 0) { if (!scan.Varint(out ulong v)) return; dataType = (int)v; }
                else if (f == 8 && type == 2) { if (!scan.Bytes(out int s, out int n)) return; name = Encoding.UTF8.GetString(scan.Data, s, Math.Min(n, 200)); }
                else if (f == 9 && type == 2) { if (!scan.Bytes(out rawStart, out rawLength)) return; }
                else if (f == 4 && type == 2) { if (!scan.Bytes(out floatStart, out floatLength)) return; }
                else if (!scan.Skip(type)) return;
            }
            if (dataType != 1) return; // FLOAT only: the graphs' weights; int64 shape constants are not weights
            tensors++;
            if (rawStart >= 0) CheckFloats(path, name, t.Data, rawStart, rawLength, ref maxAbs);
            if (floatStart >= 0) CheckFloats(path, name, t.Data, floatStart, floatLength, ref maxAbs);
        }

        static void CheckFloats(string path, string name, byte[] data, int start, int length, ref float maxAbs)
        {
            int n = length / 4;
            for (int i = 0; i < n; i++)
            {
                float v = BitConverter.ToSingle(data, start + 4 * i);
                if (float.IsNaN(v) || float.IsInfinity(v))
                    throw new InvalidDataException(Path.GetFullPath(path) + ": initializer '" + GeoPose.Core.TrackerCsv.Printable(name) + "'[" + i + "] is " +
                        v.ToString("R", CultureInfo.InvariantCulture) + ": a damaged model (export refuses non-finite weights)");
                float a = Math.Abs(v);
                if (a > MaxAbsWeight)
                    throw new InvalidDataException(Path.GetFullPath(path) + ": initializer '" + GeoPose.Core.TrackerCsv.Printable(name) + "'[" + i + "] is " +
                        v.ToString("R", CultureInfo.InvariantCulture) + ", beyond +-" + MaxAbsWeight.ToString("R", CultureInfo.InvariantCulture) +
                        ": not a trained weight (a damaged file or a diverged checkpoint)");
                if (a > maxAbs) maxAbs = a;
            }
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

        // A bounds-checked protobuf reader over a slice: every read returns false instead of
        // running past the slice, so a truncated or garbage file ends the scan quietly.
        struct Wire
        {
            public readonly byte[] Data;
            int _pos;
            readonly int _end;

            public Wire(byte[] data, int start, int end) { Data = data; _pos = start; _end = end; }

            public bool Next(out int field, out int type)
            {
                field = type = 0;
                if (_pos >= _end || !Varint(out ulong key)) return false;
                field = (int)(key >> 3);
                type = (int)(key & 7);
                return field > 0;
            }

            public bool Varint(out ulong value)
            {
                value = 0;
                for (int shift = 0; shift < 64; shift += 7)
                {
                    if (_pos >= _end) return false;
                    byte b = Data[_pos++];
                    value |= (ulong)(b & 0x7F) << shift;
                    if ((b & 0x80) == 0) return true;
                }
                return false;
            }

            public bool Bytes(out int start, out int length)
            {
                start = length = 0;
                if (!Varint(out ulong n) || n > (ulong)(_end - _pos)) return false;
                start = _pos;
                length = (int)n;
                _pos += length;
                return true;
            }

            public bool Sub(out Wire sub)
            {
                sub = default;
                if (!Bytes(out int s, out int n)) return false;
                sub = new Wire(Data, s, s + n);
                return true;
            }

            public bool Skip(int type)
            {
                switch (type)
                {
                    case 0: return Varint(out _);
                    case 1: if (_end - _pos < 8) return false; _pos += 8; return true;
                    case 2: return Bytes(out _, out _);
                    case 5: if (_end - _pos < 4) return false; _pos += 4; return true;
                    default: return false; // groups (3, 4) are not used by ONNX
                }
            }
        }
    }
}
