using System;
using System.Globalization;
using System.IO;
using System.Text;

namespace GeoPose.OnnxRuntime
{
    /// <summary>
    /// A check of a model file before ONNX Runtime sees it, because a damaged graph loads silently
    /// and gives plausible-looking poses: every float initializer's values (no NaN, no infinity, no
    /// magnitude over <see cref="MaxAbsWeight"/>), read straight from the ONNX protobuf. The
    /// checksum file is Runtime/Core's <see cref="GeoPose.Core.ModelChecksums"/>, shared with the
    /// managed backend.
    /// </summary>
    public static class ModelIntegrity
    {
        /// <summary>Largest magnitude an initializer value may have (the same bound as the managed weights file's).</summary>
        public const float MaxAbsWeight = GeoPose.Core.PoseWeights.MaxAbsWeight;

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
