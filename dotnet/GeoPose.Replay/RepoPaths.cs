using System;
using System.IO;

namespace GeoPose.Replay
{
    /// <summary>Where the package's models and test data live, found from the working directory or the binary.</summary>
    public static class RepoPaths
    {
        const string PackageRelative = "Packages/com.geopose.avatar";

        /// <summary>The repository root (the folder holding Packages/com.geopose.avatar/package.json).</summary>
        public static string Root
        {
            get
            {
                foreach (string start in new[] { Directory.GetCurrentDirectory(), AppContext.BaseDirectory })
                {
                    for (var d = new DirectoryInfo(start); d != null; d = d.Parent)
                        if (File.Exists(Path.Combine(d.FullName, PackageRelative, "package.json"))) return d.FullName;
                }
                throw new DirectoryNotFoundException("cannot find the repository root (a folder with " + PackageRelative +
                    "/package.json) above " + Directory.GetCurrentDirectory() + " or " + AppContext.BaseDirectory);
            }
        }

        /// <summary>Packages/com.geopose.avatar.</summary>
        public static string Package => Path.Combine(Root, PackageRelative);
        /// <summary>Runtime/Models.</summary>
        public static string Models => Path.Combine(Package, "Runtime", "Models");
        /// <summary>The shipped windowed model.</summary>
        public static string WindowedModel => Path.Combine(Models, ModelFileName(GeoPose.Core.PoseModelKind.Windowed));
        /// <summary>The shipped streaming model.</summary>
        public static string StreamingModel => Path.Combine(Models, ModelFileName(GeoPose.Core.PoseModelKind.Streaming));
        /// <summary>The shipped weights for the managed C# backend (same network as the ONNX graphs).</summary>
        public static string Weights => Path.Combine(Models, WeightsFileName);
        /// <summary>File name of the managed backend's weights in a models folder.</summary>
        public const string WeightsFileName = "geopose-weights.bytes";
        /// <summary>File name of a kind's ONNX graph in a models folder.</summary>
        public static string ModelFileName(GeoPose.Core.PoseModelKind kind) =>
            kind == GeoPose.Core.PoseModelKind.Windowed ? "geopose-windowed.onnx" : "geopose-streaming.onnx";
        /// <summary>Tests/Data~.</summary>
        public static string TestData => Path.Combine(Package, "Tests", "Data~");
        /// <summary>golden-model.json (PyTorch input/output pairs).</summary>
        public static string GoldenModel => Path.Combine(TestData, "golden-model.json");

        /// <summary>
        /// Folder of replay.csv and replay-truth.json: Tests/Data~, unless GEOPOSE_REPLAY_DIR points
        /// elsewhere (development against a recording made by `python3 -m geopose recording`).
        /// </summary>
        public static string ReplayDir
        {
            get
            {
                string env = Environment.GetEnvironmentVariable("GEOPOSE_REPLAY_DIR");
                return string.IsNullOrEmpty(env) ? TestData : Path.GetFullPath(env);
            }
        }
        /// <summary>The bundled tracker recording.</summary>
        public static string ReplayCsv => Path.Combine(ReplayDir, "replay.csv");
        /// <summary>Its ground truth and Python's metrics.</summary>
        public static string ReplayTruth => Path.Combine(ReplayDir, "replay-truth.json");

        /// <summary>The model file of a kind.</summary>
        public static string ModelFor(GeoPose.Core.PoseModelKind kind) =>
            kind == GeoPose.Core.PoseModelKind.Windowed ? WindowedModel : StreamingModel;
    }
}
