using System;
using System.Collections.Generic;
using System.IO;
using GeoPose.Core;
using Microsoft.ML.OnnxRuntime;

namespace GeoPose.OnnxRuntime
{
    /// <summary>
    /// ONNX Runtime backend of <see cref="IPoseModel"/> for both exported graphs (the harness's
    /// reference backend; Unity uses Sentis / Inference Engine). Built by <see cref="Load"/>, which
    /// checks the file, its inputs/outputs and its geopose.mode metadata. Every buffer ORT reads or
    /// writes is preallocated on the pinned object heap for the largest batch, and each batch size gets
    /// its own OrtValues and IOBinding over the front of those buffers on first use, so a call only
    /// copies the caller's spans in and out around one native run.
    /// </summary>
    public sealed class OrtPoseModel : IPoseModel
    {
        readonly InferenceSession _session;
        readonly RunOptions _runOptions;
        readonly OrtRunPath _runPath;
        readonly float[] _x, _h, _c, _y, _hOut, _cOut;
        readonly Bound[] _bound;   // index = batch
        readonly string[] _inputNames, _outputNames;
        bool _disposed;

        /// <summary>Which graph this is.</summary>
        public PoseModelKind Kind { get; }
        /// <summary>Largest batch a call may use.</summary>
        public int MaxBatch { get; }
        /// <summary>The model file.</summary>
        public string Path { get; }
        /// <summary>The constants the network was trained with, from the graph's metadata.</summary>
        public ModelConstants Constants { get; }
        /// <summary>The model's metadata_props (geopose.version, geopose.joints, ...).</summary>
        public IReadOnlyDictionary<string, string> Metadata { get; }

        sealed class Bound : IDisposable
        {
            public OrtValue[] Inputs, Outputs;
            public OrtIoBinding Binding;
            public void Dispose()
            {
                Binding?.Dispose();
                foreach (var v in Inputs) v.Dispose();
                foreach (var v in Outputs) v.Dispose();
            }
        }

        OrtPoseModel(string path, InferenceSession session, PoseModelKind kind, int maxBatch, OrtPoseModelOptions options,
            IReadOnlyDictionary<string, string> metadata, ModelConstants constants)
        {
            Path = path; _session = session; Kind = kind; MaxBatch = maxBatch; _runPath = options.RunPath;
            _runOptions = new RunOptions();
            Metadata = metadata;
            Constants = constants;
            int window = kind == PoseModelKind.Windowed ? ModelShape.Window : 1;
            _x = GC.AllocateArray<float>(maxBatch * window * Constants.FeatureSize, pinned: true);
            _y = GC.AllocateArray<float>(maxBatch * ModelShape.OutputSize, pinned: true);
            if (kind == PoseModelKind.Streaming)
            {
                int s = ModelShape.StateSize(maxBatch);
                _h = GC.AllocateArray<float>(s, pinned: true); _c = GC.AllocateArray<float>(s, pinned: true);
                _hOut = GC.AllocateArray<float>(s, pinned: true); _cOut = GC.AllocateArray<float>(s, pinned: true);
                _inputNames = new[] { ModelShape.InputX, ModelShape.InputH, ModelShape.InputC };
                _outputNames = new[] { ModelShape.OutputY, ModelShape.OutputH, ModelShape.OutputC };
            }
            else
            {
                _inputNames = new[] { ModelShape.InputX };
                _outputNames = new[] { ModelShape.OutputY };
            }
            _bound = new Bound[maxBatch + 1];
        }

        /// <summary>Whether the file matched its line in the folder's checksum file (<see cref="ModelChecksums.FileName"/>); false when the folder has none.</summary>
        public bool ChecksumVerified { get; private set; }

        /// <summary>
        /// Loads a GeoPose ONNX model (windowed or streaming, told apart by its inputs) for batches up
        /// to maxBatch. Throws FileNotFoundException when the file is missing and InvalidDataException,
        /// naming the file and the field, when it is not a loadable ONNX model or not a GeoPose graph,
        /// when it does not match the folder's checksum file (<see cref="ModelChecksums.Verify"/>), when
        /// its <c>geopose.*</c> constants are missing or not this runtime's (<see cref="ModelConstants"/>),
        /// or when an initializer holds a NaN, an infinity or a value beyond +-1e4
        /// (<see cref="ModelIntegrity.CheckInitializers"/>).
        /// </summary>
        public static OrtPoseModel Load(string path, int maxBatch = 1, OrtPoseModelOptions options = null)
        {
            if (path == null) throw new ArgumentNullException(nameof(path));
            if (maxBatch < 1) throw new ArgumentOutOfRangeException(nameof(maxBatch), "maxBatch must be at least 1");
            options = options ?? new OrtPoseModelOptions();
            string full = System.IO.Path.GetFullPath(path);
            if (!File.Exists(full))
                throw new FileNotFoundException("GeoPose model not found: " + full +
                    " (the shipped models are Packages/com.geopose.avatar/Runtime/Models/geopose-{windowed,streaming}.onnx)", full);
            // Before ONNX Runtime sees it: a damaged graph would load silently and pose plausibly.
            byte[] bytes = File.ReadAllBytes(full);
            bool verified = ModelChecksums.Verify(full, bytes);
            ModelIntegrity.CheckInitializers(full, bytes);

            var so = new SessionOptions
            {
                IntraOpNumThreads = options.IntraOpThreads,
                InterOpNumThreads = options.InterOpThreads,
                ExecutionMode = ExecutionMode.ORT_SEQUENTIAL,
                GraphOptimizationLevel = GraphOptimizationLevel.ORT_ENABLE_ALL,
            };
            so.AddSessionConfigEntry("session.intra_op.allow_spinning", options.AllowSpinning ? "1" : "0");
            if (options.DenormalAsZero) so.AddSessionConfigEntry("session.set_denormal_as_zero", "1");
            if (!string.IsNullOrEmpty(options.ProfilePrefix)) { so.EnableProfiling = true; so.ProfileOutputPathPrefix = options.ProfilePrefix; }
            InferenceSession session;
            try { session = new InferenceSession(full, so); }
            catch (OnnxRuntimeException e)
            {
                throw new InvalidDataException(full + ": not a loadable ONNX model (corrupt or truncated file?): " + e.Message, e);
            }
            finally { so.Dispose(); }

            try
            {
                PoseModelKind kind = session.InputMetadata.ContainsKey(ModelShape.InputH) ? PoseModelKind.Streaming : PoseModelKind.Windowed;
                var metadata = new Dictionary<string, string>(session.ModelMetadata.CustomMetadataMap);
                ModelConstants constants = ModelConstants.FromMetadata(metadata, full);
                Check(full, session, kind, constants.FeatureSize);
                return new OrtPoseModel(full, session, kind, maxBatch, options, metadata, constants) { ChecksumVerified = verified };
            }
            catch
            {
                session.Dispose();
                throw;
            }
        }

        // featureSize: the X width the graph's constants say (the tracker columns and the heading history's)
        static void Check(string file, InferenceSession s, PoseModelKind kind, int featureSize)
        {
            bool w = kind == PoseModelKind.Windowed;
            CheckNode(file, "input", s.InputMetadata, ModelShape.InputX, w ? new[] { -1, ModelShape.Window, featureSize } : new[] { -1, featureSize });
            CheckNode(file, "output", s.OutputMetadata, ModelShape.OutputY, new[] { -1, ModelShape.OutputSize });
            if (!w)
            {
                var st = new[] { ModelShape.Layers, -1, ModelShape.Hidden };
                CheckNode(file, "input", s.InputMetadata, ModelShape.InputC, st);
                CheckNode(file, "input", s.InputMetadata, ModelShape.InputH, st);
                CheckNode(file, "output", s.OutputMetadata, ModelShape.OutputH, st);
                CheckNode(file, "output", s.OutputMetadata, ModelShape.OutputC, st);
            }
            string mode;
            if (s.ModelMetadata.CustomMetadataMap.TryGetValue("geopose.mode", out mode) &&
                !string.Equals(mode, w ? "windowed" : "streaming", StringComparison.OrdinalIgnoreCase))
                throw new InvalidDataException(file + ": metadata geopose.mode = '" + mode + "' but the graph's inputs are those of a " + kind + " model");
        }

        static void CheckNode(string file, string what, IReadOnlyDictionary<string, NodeMetadata> nodes, string name, int[] dims)
        {
            NodeMetadata m;
            if (!nodes.TryGetValue(name, out m))
                throw new InvalidDataException(file + ": " + what + " '" + name + "' missing (has: " + string.Join(", ", nodes.Keys) + ")");
            if (m.ElementType != typeof(float))
                throw new InvalidDataException(file + ": " + what + " '" + name + "' is " + m.ElementType.Name + ", expected float32");
            int[] d = m.Dimensions;
            bool ok = d.Length == dims.Length;
            for (int i = 0; ok && i < d.Length; i++) ok = dims[i] < 0 || d[i] == dims[i];
            if (!ok)
                throw new InvalidDataException(file + ": " + what + " '" + name + "' has shape [" + string.Join(", ", d) +
                    "], expected [" + string.Join(", ", Array.ConvertAll(dims, x => x < 0 ? "B" : x.ToString())) + "]");
        }

        Bound For(int batch)
        {
            if (_disposed) throw new ObjectDisposedException(nameof(OrtPoseModel));
            if (batch < 1 || batch > MaxBatch)
                throw new ArgumentOutOfRangeException(nameof(batch), "batch " + batch + " outside 1.." + MaxBatch + " (" + Path + ")");
            Bound b = _bound[batch];
            if (b != null) return b;
            var info = OrtMemoryInfo.DefaultInstance;
            b = new Bound();
            if (Kind == PoseModelKind.Windowed)
            {
                b.Inputs = new[] { Value(info, _x, batch * ModelShape.Window * Constants.FeatureSize, new long[] { batch, ModelShape.Window, Constants.FeatureSize }) };
                b.Outputs = new[] { Value(info, _y, batch * ModelShape.OutputSize, new long[] { batch, ModelShape.OutputSize }) };
            }
            else
            {
                int s = ModelShape.StateSize(batch);
                long[] st = { ModelShape.Layers, batch, ModelShape.Hidden };
                b.Inputs = new[]
                {
                    Value(info, _x, batch * Constants.FeatureSize, new long[] { batch, Constants.FeatureSize }),
                    Value(info, _h, s, st), Value(info, _c, s, st),
                };
                b.Outputs = new[]
                {
                    Value(info, _y, batch * ModelShape.OutputSize, new long[] { batch, ModelShape.OutputSize }),
                    Value(info, _hOut, s, st), Value(info, _cOut, s, st),
                };
            }
            if (_runPath == OrtRunPath.IoBinding)
            {
                b.Binding = _session.CreateIoBinding();
                for (int i = 0; i < b.Inputs.Length; i++) b.Binding.BindInput(_inputNames[i], b.Inputs[i]);
                for (int i = 0; i < b.Outputs.Length; i++) b.Binding.BindOutput(_outputNames[i], b.Outputs[i]);
            }
            _bound[batch] = b;
            return b;
        }

        static OrtValue Value(OrtMemoryInfo info, float[] buffer, int length, long[] shape) =>
            OrtValue.CreateTensorValueFromMemory(info, new Memory<float>(buffer, 0, length), shape);

        void Run(Bound b)
        {
            if (_runPath == OrtRunPath.IoBinding) _session.RunWithBinding(_runOptions, b.Binding);
            else _session.Run(_runOptions, _inputNames, b.Inputs, _outputNames, b.Outputs);
        }

        /// <inheritdoc />
        public void RunWindowed(int batch, ReadOnlySpan<float> x, Span<float> y)
        {
            if (Kind != PoseModelKind.Windowed) throw new NotSupportedException(Path + " is a streaming model");
            Bound b = For(batch);
            int nx = batch * ModelShape.Window * Constants.FeatureSize, ny = batch * ModelShape.OutputSize;
            x.Slice(0, nx).CopyTo(_x);
            Run(b);
            new ReadOnlySpan<float>(_y, 0, ny).CopyTo(y);
        }

        /// <inheritdoc />
        public void RunStreaming(int batch, ReadOnlySpan<float> x, ReadOnlySpan<float> h, ReadOnlySpan<float> c,
            Span<float> y, Span<float> hOut, Span<float> cOut)
        {
            if (Kind != PoseModelKind.Streaming) throw new NotSupportedException(Path + " is a windowed model");
            Bound b = For(batch);
            int nx = batch * Constants.FeatureSize, ny = batch * ModelShape.OutputSize, ns = ModelShape.StateSize(batch);
            x.Slice(0, nx).CopyTo(_x);
            h.Slice(0, ns).CopyTo(_h);
            c.Slice(0, ns).CopyTo(_c);
            Run(b);
            new ReadOnlySpan<float>(_y, 0, ny).CopyTo(y);
            new ReadOnlySpan<float>(_hOut, 0, ns).CopyTo(hOut);
            new ReadOnlySpan<float>(_cOut, 0, ns).CopyTo(cOut);
        }

        /// <summary>Stops ORT's profiler (see <see cref="OrtPoseModelOptions.ProfilePrefix"/>) and returns the JSON file it wrote.</summary>
        public string EndProfiling() => _session.EndProfiling();

        /// <summary>Releases the session, the bindings and the tensors.</summary>
        public void Dispose()
        {
            if (_disposed) return;
            _disposed = true;
            foreach (var b in _bound) b?.Dispose();
            _runOptions.Dispose();
            _session.Dispose();
        }
    }
}
