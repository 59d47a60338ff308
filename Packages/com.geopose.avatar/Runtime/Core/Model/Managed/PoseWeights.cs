using System;
using System.Collections.Generic;
using System.Globalization;
using System.IO;
using System.Security.Cryptography;
using System.Text;

namespace GeoPose.Core
{
    /// <summary>One named float32 tensor of a weights file, row-major.</summary>
    internal sealed class WeightTensor
    {
        /// <summary>PyTorch's parameter name, e.g. "units.3.lstm.weight_ih_l0".</summary>
        public string Name { get; }
        /// <summary>Dimensions, outermost first.</summary>
        public int[] Shape { get; }
        /// <summary>The values, row-major.</summary>
        public float[] Data { get; }

        internal WeightTensor(string name, int[] shape, float[] data)
        {
            Name = name;
            Shape = shape;
            Data = data;
        }
    }

    /// <summary>
    /// geopose-weights.bytes parsed: the network's sizes, its cue topology, the model's constants
    /// (<see cref="ModelConstants"/>) and every tensor by name (format: Documentation~/conventions.md,
    /// "Managed weights file"; written by Training~'s <c>geopose/weights.py</c> from the same
    /// checkpoint as the ONNX graphs). Reading checks the magic, version, the SHA-256 of the whole
    /// file, every length, that nothing is left over, and every value: a NaN, an infinity or a magnitude over
    /// <see cref="MaxAbsWeight"/> (a flipped exponent bit, a tensor scaled by 1e30) is refused. A
    /// bad file throws <see cref="InvalidDataException"/> naming the file and the field or tensor.
    /// </summary>
    public sealed class PoseWeights
    {
        /// <summary>The format version read and written (model constants, SHA-256 trailer); older files are refused.</summary>
        public const int FormatVersion = 3;
        /// <summary>Bytes of the SHA-256 trailer.</summary>
        public const int ChecksumLength = 32;
        /// <summary>
        /// Largest magnitude a weight may have. A trained GeoPose network's weights and
        /// normalisation constants stay far below (the tests measure the shipped maximum); one
        /// beyond is a damaged file, never a trained value.
        /// </summary>
        public const float MaxAbsWeight = 1e4f;

        /// <summary>Features per frame (27).</summary>
        public int XDim { get; private set; }
        /// <summary>Outputs per frame (111).</summary>
        public int YDim { get; private set; }
        /// <summary>LSTM hidden size of every unit (100).</summary>
        public int Hidden { get; private set; }
        /// <summary>Hidden width of each unit's regressor (150).</summary>
        public int UnitFc { get; private set; }
        /// <summary>Hidden width of the final regressor (256).</summary>
        public int FinalFc { get; private set; }
        /// <summary>Output size of each unit, in unit order.</summary>
        public int[] UnitOutputs { get; private set; }
        /// <summary>For each unit, the earlier units whose outputs form its pose cue, in concatenation order.</summary>
        public int[][] UnitCues { get; private set; }
        /// <summary>Where the weights came from (file name), for messages.</summary>
        public string Source { get; private set; }
        /// <summary>The file's format version (<see cref="FormatVersion"/>).</summary>
        public int Version { get; private set; }
        /// <summary>Lower-case hex SHA-256 the file records and that was verified.</summary>
        public string Checksum { get; private set; }
        /// <summary>The constants the network was trained with.</summary>
        public ModelConstants Constants { get; private set; }
        /// <summary>The largest |value| over all tensors.</summary>
        public float MaxAbs { get; private set; }

        readonly Dictionary<string, WeightTensor> _tensors = new Dictionary<string, WeightTensor>(StringComparer.Ordinal);

        /// <summary>Number of units in the chain.</summary>
        public int Units => UnitOutputs.Length;

        /// <summary>
        /// Reads a weights file from disk; when its folder has a checksum file
        /// (<see cref="ModelChecksums"/>), the file must be listed there and match it.
        /// </summary>
        public static PoseWeights Read(string path)
        {
            if (!File.Exists(path)) throw new FileNotFoundException($"{path}: GeoPose weights file not found", path);
            byte[] bytes = File.ReadAllBytes(path);
            bool verified = ModelChecksums.Verify(path, bytes);
            var w = Parse(bytes, path);
            w.ChecksumFileVerified = verified;
            return w;
        }

        /// <summary>Whether <see cref="Read"/> matched the file against its folder's checksum file (false: the folder has none, or the bytes were parsed directly).</summary>
        public bool ChecksumFileVerified { get; private set; }

        /// <summary>Parses the bytes of a weights file (a Unity TextAsset's bytes, for example).</summary>
        public static PoseWeights Parse(byte[] bytes, string source)
        {
            if (bytes == null) throw new ArgumentNullException(nameof(bytes));
            var r = new Reader(bytes, source ?? "weights");
            if (!BitConverter.IsLittleEndian) throw r.Error("big-endian machines are not supported (the file is little-endian)");
            if (bytes.Length < 4 || bytes[0] != (byte)'G' || bytes[1] != (byte)'P' || bytes[2] != (byte)'W' || bytes[3] != (byte)'1')
                throw r.Error("not a GeoPose weights file (no GPW1 magic); export one with `python3 -m geopose export`");
            r.Pos = 4;
            int version = r.Int("version");
            if (version != FormatVersion)
                throw r.Error($"format version {version}, this runtime reads {FormatVersion}" +
                    (version >= 1 && version < FormatVersion ? " (older files carry no model constants): export the checkpoint again with `python3 -m geopose export`" : ""));
            var w = new PoseWeights { Source = r.Source, Version = version };
            int body = bytes.Length - ChecksumLength;
            if (body < r.Pos) throw r.Error("file ends inside the header (truncated)");
            byte[] recorded = new byte[ChecksumLength];
            Array.Copy(bytes, body, recorded, 0, ChecksumLength);
            byte[] actual;
            using (var sha = SHA256.Create()) actual = sha.ComputeHash(bytes, 0, body);
            if (!Same(actual, recorded))
                throw new InvalidDataException($"{r.Source}: checksum mismatch: the SHA-256 of bytes 0-{body - 1} is {Hex(actual)}, " +
                    $"the file records {Hex(recorded)}: the file is damaged (truncated or altered); export it again with `python3 -m geopose export`");
            w.Checksum = Hex(recorded);
            r.End = body;
            w.XDim = r.Positive("x_dim");
            w.YDim = r.Positive("y_dim");
            w.Hidden = r.Positive("lstm_hidden");
            w.UnitFc = r.Positive("unit_fc");
            w.FinalFc = r.Positive("final_fc");
            int units = r.Positive("n_units");
            w.UnitOutputs = new int[units];
            w.UnitCues = new int[units][];
            int total = 0;
            for (int k = 0; k < units; k++)
            {
                w.UnitOutputs[k] = r.Positive($"unit {k} out_dim");
                total += w.UnitOutputs[k];
                int n = r.Int($"unit {k} n_cues");
                if (n < 0 || n > k) throw r.Error($"unit {k} has {n} cues; a unit's cue comes from earlier units only");
                w.UnitCues[k] = new int[n];
                for (int i = 0; i < n; i++)
                {
                    int j = r.Int($"unit {k} cue {i}");
                    if (j < 0 || j >= k) throw r.Error($"unit {k} cue {i} names unit {j}, which is not an earlier unit");
                    w.UnitCues[k][i] = j;
                }
            }
            if (total != w.YDim) throw r.Error($"unit outputs sum to {total}, y_dim is {w.YDim}");
            int constants = r.Int("n_constants");
            if (constants < 0 || constants > 256) throw r.Error($"n_constants {constants} is not plausible");
            var values = new Dictionary<string, float[]>(StringComparer.Ordinal);
            for (int i = 0; i < constants; i++)
            {
                string name = r.String($"constant {i} name");
                int count = r.Int($"{name} count");
                if (count < 0 || count > (r.End - r.Pos) / 4) throw r.Error($"constant {name}: {count} values run past the end of the file");
                if (values.ContainsKey(name)) throw r.Error($"constant {name} appears twice");
                var v = new float[count];
                Buffer.BlockCopy(bytes, r.Pos, v, 0, count * 4);
                r.Pos += count * 4;
                values[name] = v;
            }
            w.Constants = new ModelConstants(values, r.Source);
            int tensors = r.Int("n_tensors");
            if (tensors < 0 || tensors > 10000) throw r.Error($"n_tensors {tensors} is not plausible");
            for (int i = 0; i < tensors; i++)
            {
                string name = r.String($"tensor {i} name");
                int rank = r.Int($"{name} rank");
                if (rank < 0 || rank > 4) throw r.Error($"{name}: rank {rank}");
                var shape = new int[rank];
                long count = 1, room = (r.End - r.Pos) / 4;
                for (int d = 0; d < rank; d++)
                {
                    shape[d] = r.Positive($"{name} dim {d}");
                    count *= shape[d];
                    if (count > room) throw r.Error($"{name}: [{string.Join(", ", new ArraySegment<int>(shape, 0, d + 1))}...] runs past the end of the file");
                }
                if (w._tensors.ContainsKey(name)) throw r.Error($"tensor {name} appears twice");
                var data = new float[count];
                int start = r.Pos;
                Buffer.BlockCopy(bytes, start, data, 0, (int)count * 4);
                r.Pos += (int)count * 4;
                float maxAbs = w.MaxAbs;
                for (int j = 0; j < data.Length; j++)
                {
                    float v = data[j];
                    if (float.IsNaN(v) || float.IsInfinity(v)) throw r.ErrorAt(start + 4 * j, $"{name}[{j}] is {Text(v)}");
                    float a = Math.Abs(v);
                    if (a > MaxAbsWeight)
                        throw r.ErrorAt(start + 4 * j, $"{name}[{j}] is {Text(v)}, beyond +-{Text(MaxAbsWeight)}: not a trained weight (a damaged file or a diverged checkpoint)");
                    if (a > maxAbs) maxAbs = a;
                }
                w.MaxAbs = maxAbs;
                w._tensors[name] = new WeightTensor(name, shape, data);
            }
            if (r.Pos != r.End) throw r.Error($"{r.End - r.Pos} bytes left after the last tensor");
            return w;
        }

        static string Text(float v) => v.ToString("R", CultureInfo.InvariantCulture);

        static bool Same(byte[] a, byte[] b)
        {
            if (a.Length != b.Length) return false;
            for (int i = 0; i < a.Length; i++) if (a[i] != b[i]) return false;
            return true;
        }

        /// <summary>Lower-case hex of bytes (checksums in messages and sidecar files).</summary>
        internal static string Hex(byte[] bytes)
        {
            var sb = new StringBuilder(bytes.Length * 2);
            foreach (byte b in bytes) sb.Append(b.ToString("x2", CultureInfo.InvariantCulture));
            return sb.ToString();
        }

        /// <summary>The tensor called <paramref name="name"/>, checked against the expected shape.</summary>
        public float[] Get(string name, params int[] shape)
        {
            if (!_tensors.TryGetValue(name, out var t))
                throw new InvalidDataException($"{Source}: tensor {name} is missing");
            bool ok = t.Shape.Length == shape.Length;
            for (int i = 0; ok && i < shape.Length; i++) ok = t.Shape[i] == shape[i];
            if (!ok)
                throw new InvalidDataException($"{Source}: tensor {name} is [{string.Join(", ", t.Shape)}], expected [{string.Join(", ", shape)}]");
            return t.Data;
        }

        /// <summary>Input size of unit k's LSTM: X plus its pose cue.</summary>
        public int UnitInput(int k)
        {
            int n = XDim;
            foreach (int j in UnitCues[k]) n += UnitOutputs[j];
            return n;
        }

        sealed class Reader
        {
            readonly byte[] _b;
            public readonly string Source;
            public int Pos;
            public int End;   // end of the fields: the file's length, or where the checksum starts

            public Reader(byte[] b, string source)
            {
                _b = b;
                Source = source;
                End = b.Length;
            }

            public InvalidDataException Error(string what) => ErrorAt(Pos, what);

            public InvalidDataException ErrorAt(int pos, string what) => new InvalidDataException($"{Source}: byte {pos}: {what}");

            public int Int(string field)
            {
                if (Pos + 4 > End) throw Error($"file ends inside {field}");
                int v = BitConverter.ToInt32(_b, Pos);
                Pos += 4;
                return v;
            }

            public int Positive(string field)
            {
                int v = Int(field);
                if (v <= 0 || v > 1 << 20) throw Error($"{field} is {v}");
                return v;
            }

            public string String(string field)
            {
                int n = Int(field + " length");
                if (n <= 0 || n > 256 || Pos + n > End) throw Error($"{field}: length {n}");
                string s = Encoding.UTF8.GetString(_b, Pos, n);
                Pos += n;
                return s;
            }
        }
    }
}
