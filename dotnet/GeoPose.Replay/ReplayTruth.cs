using System;
using System.Collections.Generic;
using System.IO;
using System.Text.Json;
using GeoPose.Core;

namespace GeoPose.Replay
{
    /// <summary>Python's metrics for one mode of the replay clip (replay-truth.json, expected.&lt;mode&gt;).</summary>
    public struct ExpectedMetrics
    {
        /// <summary>Root-aligned MPJPE over 22 points, all frames, cm.</summary>
        public double MpjpeCm;
        /// <summary>Pelvis position error, cm.</summary>
        public double RootPeCm;
        /// <summary>Mean joint rotation error, degrees (NaN when absent).</summary>
        public double MpjreDeg;
    }

    /// <summary>
    /// replay-truth.json as written by `python3 -m geopose recording` (its "schema" field): the clip's
    /// offsets [22][3], ground-truth world positions [frames][22][3] at the ticks t = i / rate_hz of
    /// motion time (optional), how the session was made under "recording" (optional), and Python's
    /// metrics with the shipped model under "expected" (optional). Every error names the file and field.
    /// </summary>
    public sealed class ReplayTruth
    {
        /// <summary>The schema text.</summary>
        public string Schema;
        /// <summary>Source clip name.</summary>
        public string Source;
        /// <summary>Bone offsets of the clip (22, canonical order).</summary>
        public Vec3[] Offsets;
        /// <summary>True positions per frame, [frames][22].</summary>
        public Vec3[][] Positions;
        /// <summary>Python's metrics per mode ("windowed", "streaming"); empty when the file has none.</summary>
        public readonly Dictionary<string, ExpectedMetrics> Expected = new Dictionary<string, ExpectedMetrics>();

        /// <summary>Frames of ground truth (0 when the file has the recording's facts only).</summary>
        public int Frames => Positions?.Length ?? 0;
        /// <summary>Rate of the positions, Hz (they sit at t = i / rate of motion time).</summary>
        public double RateHz = 60.0;
        /// <summary>The player's standing eye height above the tracking floor (recording.tracking_eye_height_m), NaN when absent.</summary>
        public double TrackingEyeHeight = double.NaN;
        /// <summary>Largest truth file read, bytes.</summary>
        public const long MaxBytes = 256L << 20;

        /// <summary>
        /// The true positions at motion time t (seconds), linear between the ticks; false outside
        /// the truth's range or without positions.
        /// </summary>
        public bool At(double t, Vec3[] into)
        {
            if (Positions == null || Positions.Length == 0 || !(t >= 0)) return false;
            double u = t * RateHz;
            int i0 = (int)Math.Floor(u);
            if (i0 >= Positions.Length - 1)
            {
                if (u > Positions.Length - 1 + 1e-6) return false;
                Array.Copy(Positions[Positions.Length - 1], into, into.Length);
                return true;
            }
            float a = (float)(u - i0);
            Vec3[] p0 = Positions[i0], p1 = Positions[i0 + 1];
            for (int j = 0; j < into.Length; j++) into[j] = p0[j] + (p1[j] - p0[j]) * a;
            return true;
        }

        /// <summary>Python's metrics for a kind, if present.</summary>
        public bool TryExpected(PoseModelKind kind, out ExpectedMetrics m) =>
            Expected.TryGetValue(kind == PoseModelKind.Windowed ? "windowed" : "streaming", out m);

        /// <summary>Reads the file; errors name the file and the field.</summary>
        public static ReplayTruth Load(string path)
        {
            if (Directory.Exists(path)) throw new InvalidDataException("replay ground truth " + path + " is a directory, not a file");
            if (!File.Exists(path)) throw new FileNotFoundException("replay ground truth not found: " + path, path);
            long size = new FileInfo(path).Length;
            if (size > MaxBytes) throw new InvalidDataException(path + ": " + size + " bytes, more than a truth file may hold (" + MaxBytes + ")");
            JsonDocument doc;
            try { doc = JsonDocument.Parse(File.ReadAllBytes(path)); }
            catch (JsonException e)
            {
                throw new InvalidDataException(path + ": not valid JSON at line " + ((e.LineNumber ?? 0) + 1) + ", byte " + ((e.BytePositionInLine ?? 0) + 1) +
                    " of that line (truncated or damaged?)", e);
            }
            using var owned = doc;
            JsonElement root = doc.RootElement;
            if (root.ValueKind != JsonValueKind.Object) throw new InvalidDataException(path + ": the top level is not a JSON object");
            var t = new ReplayTruth();
            t.Schema = Str(root, "schema");
            t.Source = Str(root, "source");
            t.Offsets = Points(path, Field(path, root, "offsets"), "offsets");
            if (t.Offsets.Length != CanonicalSkeleton.PointCount)
                throw new InvalidDataException(path + ": offsets has " + t.Offsets.Length + " rows, expected " + CanonicalSkeleton.PointCount);
            if (root.TryGetProperty("rate_hz", out var rate) && rate.ValueKind == JsonValueKind.Number && rate.GetDouble() > 0 && rate.GetDouble() <= 1000)
                t.RateHz = rate.GetDouble();
            if (root.TryGetProperty("recording", out var rec) && rec.ValueKind == JsonValueKind.Object &&
                rec.TryGetProperty("tracking_eye_height_m", out var eye) && eye.ValueKind == JsonValueKind.Number)
                t.TrackingEyeHeight = eye.GetDouble();
            if (root.TryGetProperty("positions", out _))
            {
                JsonElement pos = Field(path, root, "positions");
                t.Positions = new Vec3[pos.GetArrayLength()][];
                int i = 0;
                foreach (JsonElement f in pos.EnumerateArray())
                {
                    if (f.ValueKind != JsonValueKind.Array) throw new InvalidDataException(path + ": positions[" + i + "] is not an array");
                    t.Positions[i] = Points(path, f, "positions[" + i + "]");
                    if (t.Positions[i].Length != CanonicalSkeleton.PointCount)
                        throw new InvalidDataException(path + ": positions[" + i + "] has " + t.Positions[i].Length + " points, expected 22");
                    i++;
                }
            }
            JsonElement exp;
            if (root.TryGetProperty("expected", out exp) && exp.ValueKind == JsonValueKind.Object)
            {
                foreach (JsonProperty mode in exp.EnumerateObject())
                {
                    var m = new ExpectedMetrics
                    {
                        MpjpeCm = Num(path, mode.Value, "mpjpe_cm", "expected." + mode.Name),
                        RootPeCm = Num(path, mode.Value, "root_pe_cm", "expected." + mode.Name),
                        MpjreDeg = mode.Value.TryGetProperty("mpjre_deg", out var r) && r.ValueKind == JsonValueKind.Number ? r.GetDouble() : double.NaN,
                    };
                    t.Expected[mode.Name] = m;
                }
            }
            return t;
        }

        static string Str(JsonElement e, string name) =>
            e.TryGetProperty(name, out var v) && v.ValueKind == JsonValueKind.String ? v.GetString() : null;

        static JsonElement Field(string path, JsonElement e, string name)
        {
            if (!e.TryGetProperty(name, out var v) || v.ValueKind != JsonValueKind.Array)
                throw new InvalidDataException(path + ": field '" + name + "' missing or not an array");
            return v;
        }

        static double Num(string path, JsonElement e, string name, string where)
        {
            if (!e.TryGetProperty(name, out var v) || v.ValueKind != JsonValueKind.Number)
                throw new InvalidDataException(path + ": field '" + where + "." + name + "' missing or not a number");
            return v.GetDouble();
        }

        static Vec3[] Points(string path, JsonElement a, string where)
        {
            var r = new Vec3[a.GetArrayLength()];
            int i = 0;
            foreach (JsonElement p in a.EnumerateArray())
            {
                if (p.ValueKind != JsonValueKind.Array || p.GetArrayLength() != 3 || p[0].ValueKind != JsonValueKind.Number ||
                    p[1].ValueKind != JsonValueKind.Number || p[2].ValueKind != JsonValueKind.Number)
                    throw new InvalidDataException(path + ": " + where + "[" + i + "] is not [x, y, z]");
                var v = new Vec3((float)p[0].GetDouble(), (float)p[1].GetDouble(), (float)p[2].GetDouble());
                if (!v.IsFinite) throw new InvalidDataException(path + ": " + where + "[" + i + "] is not finite");
                r[i++] = v;
            }
            return r;
        }
    }
}
