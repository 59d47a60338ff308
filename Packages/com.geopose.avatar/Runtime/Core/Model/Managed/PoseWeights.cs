using System;
using System.Collections.Generic;
using System.IO;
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
    /// geopose-weights.bytes parsed: the network's sizes, its cue topology and every tensor by name
    /// (format: Documentation~/conventions.md, "Managed weights file"; written by Training~'s
    /// <c>geopose/weights.py</c> from the same checkpoint as the ONNX graphs). Reading checks the
    /// magic, version, every length, and that nothing is left over; a bad file throws
    /// <see cref="InvalidDataException"/> naming the file and the field or tensor.
    /// </summary>
    public sealed class PoseWeights
    {
        /// <summary>The format version this reader understands.</summary>
        public const int FormatVersion = 1;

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

        readonly Dictionary<string, WeightTensor> _tensors = new Dictionary<string, WeightTensor>(StringComparer.Ordinal);

        /// <summary>Number of units in the chain.</summary>
        public int Units => UnitOutputs.Length;

        /// <summary>Reads a weights file from disk.</summary>
        public static PoseWeights Read(string path)
        {
            if (!File.Exists(path)) throw new FileNotFoundException($"{path}: GeoPose weights file not found", path);
            return Parse(File.ReadAllBytes(path), path);
        }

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
            if (version != FormatVersion) throw r.Error($"format version {version}, this runtime reads {FormatVersion}");
            var w = new PoseWeights { Source = r.Source };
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
            int tensors = r.Int("n_tensors");
            if (tensors < 0 || tensors > 10000) throw r.Error($"n_tensors {tensors} is not plausible");
            for (int i = 0; i < tensors; i++)
            {
                string name = r.String($"tensor {i} name");
                int rank = r.Int($"{name} rank");
                if (rank < 0 || rank > 4) throw r.Error($"{name}: rank {rank}");
                var shape = new int[rank];
                long count = 1, room = (bytes.Length - r.Pos) / 4;
                for (int d = 0; d < rank; d++)
                {
                    shape[d] = r.Positive($"{name} dim {d}");
                    count *= shape[d];
                    if (count > room) throw r.Error($"{name}: [{string.Join(", ", new ArraySegment<int>(shape, 0, d + 1))}...] runs past the end of the file");
                }
                if (w._tensors.ContainsKey(name)) throw r.Error($"tensor {name} appears twice");
                var data = new float[count];
                Buffer.BlockCopy(bytes, r.Pos, data, 0, (int)count * 4);
                r.Pos += (int)count * 4;
                for (int j = 0; j < data.Length; j++)
                    if (float.IsNaN(data[j]) || float.IsInfinity(data[j])) throw r.Error($"{name}[{j}] is {data[j]}");
                w._tensors[name] = new WeightTensor(name, shape, data);
            }
            if (r.Pos != bytes.Length) throw r.Error($"{bytes.Length - r.Pos} bytes left after the last tensor");
            return w;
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

            public Reader(byte[] b, string source)
            {
                _b = b;
                Source = source;
            }

            public InvalidDataException Error(string what) => new InvalidDataException($"{Source}: byte {Pos}: {what}");

            public int Int(string field)
            {
                if (Pos + 4 > _b.Length) throw Error($"file ends inside {field}");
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
                if (n <= 0 || n > 256 || Pos + n > _b.Length) throw Error($"{field}: length {n}");
                string s = Encoding.UTF8.GetString(_b, Pos, n);
                Pos += n;
                return s;
            }
        }
    }
}
