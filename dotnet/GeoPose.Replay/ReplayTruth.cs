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
    /// offsets [22][3], ground-truth world positions [frames][22][3] at the 60 Hz ticks, and optionally
    /// Python's metrics with the shipped model under "expected".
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

        /// <summary>Frames of ground truth.</summary>
        public int Frames => Positions.Length;

        /// <summary>Python's metrics for a kind, if present.</summary>
        public bool TryExpected(PoseModelKind kind, out ExpectedMetrics m) =>
            Expected.TryGetValue(kind == PoseModelKind.Windowed ? "windowed" : "streaming", out m);

        /// <summary>Reads the file; errors name the file and the field.</summary>
        public static ReplayTruth Load(string path)
        {
            if (!File.Exists(path)) throw new FileNotFoundException("replay ground truth not found: " + path, path);
            using var doc = JsonDocument.Parse(File.ReadAllBytes(path));
            JsonElement root = doc.RootElement;
            var t = new ReplayTruth();
            t.Schema = Str(root, "schema");
            t.Source = Str(root, "source");
            t.Offsets = Points(path, Field(path, root, "offsets"), "offsets");
            if (t.Offsets.Length != CanonicalSkeleton.PointCount)
                throw new InvalidDataException(path + ": offsets has " + t.Offsets.Length + " rows, expected " + CanonicalSkeleton.PointCount);
            JsonElement pos = Field(path, root, "positions");
            t.Positions = new Vec3[pos.GetArrayLength()][];
            int i = 0;
            foreach (JsonElement f in pos.EnumerateArray())
            {
                t.Positions[i] = Points(path, f, "positions[" + i + "]");
                if (t.Positions[i].Length != CanonicalSkeleton.PointCount)
                    throw new InvalidDataException(path + ": positions[" + i + "] has " + t.Positions[i].Length + " points, expected 22");
                i++;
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
                if (p.ValueKind != JsonValueKind.Array || p.GetArrayLength() != 3)
                    throw new InvalidDataException(path + ": " + where + "[" + i + "] is not [x, y, z]");
                r[i++] = new Vec3(p[0].GetSingle(), p[1].GetSingle(), p[2].GetSingle());
            }
            return r;
        }
    }
}
