using System.IO;
using System.Text.Json;

namespace GeoPose.Integration.Tests
{
    /// <summary>golden-model.json (PyTorch input/output pairs; its "schema" field), read at run time.</summary>
    sealed class GoldenModel
    {
        public string Schema;
        public float[][] WindowedX;   // case -> [35 * X] (X: the network's input width)
        public float[][] WindowedY;   // case -> [111]
        public int Batch, Frames;
        public float[][][] StreamX;   // [batch][frames][X]
        public float[][][] StreamY;   // [batch][frames][111]
        public float[] HFinal, CFinal; // [9 * batch * 100], ONNX layout

        public static GoldenModel Load(string path)
        {
            if (!File.Exists(path)) throw new FileNotFoundException("golden model pairs not found: " + path, path);
            using var doc = JsonDocument.Parse(File.ReadAllBytes(path));
            var r = doc.RootElement;
            var g = new GoldenModel { Schema = r.GetProperty("schema").GetString() };
            var w = r.GetProperty("windowed");
            int n = w.GetArrayLength();
            g.WindowedX = new float[n][]; g.WindowedY = new float[n][];
            for (int i = 0; i < n; i++) { g.WindowedX[i] = Flat(w[i].GetProperty("x")); g.WindowedY[i] = Flat(w[i].GetProperty("y")); }
            var s = r.GetProperty("streaming");
            g.Batch = s.GetProperty("batch").GetInt32();
            g.Frames = s.GetProperty("frames").GetInt32();
            g.StreamX = Nested(s.GetProperty("x"));
            g.StreamY = Nested(s.GetProperty("y"));
            g.HFinal = Flat(s.GetProperty("h_final"));
            g.CFinal = Flat(s.GetProperty("c_final"));
            return g;
        }

        static float[][][] Nested(JsonElement e)
        {
            var r = new float[e.GetArrayLength()][][];
            for (int b = 0; b < r.Length; b++)
            {
                r[b] = new float[e[b].GetArrayLength()][];
                for (int t = 0; t < r[b].Length; t++) r[b][t] = Flat(e[b][t]);
            }
            return r;
        }

        /// <summary>Row-major flattening of a nested numeric array.</summary>
        public static float[] Flat(JsonElement e)
        {
            var list = new System.Collections.Generic.List<float>();
            void Walk(JsonElement x)
            {
                if (x.ValueKind == JsonValueKind.Array) foreach (var c in x.EnumerateArray()) Walk(c);
                else list.Add(x.GetSingle());
            }
            Walk(e);
            return list.ToArray();
        }
    }
}
