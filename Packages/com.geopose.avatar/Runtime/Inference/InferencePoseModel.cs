#if GEOPOSE_INFERENCE_ENGINE || GEOPOSE_SENTIS
using System;
using GeoPose.Core;
#if GEOPOSE_INFERENCE_ENGINE
using Unity.InferenceEngine;
#elif GEOPOSE_SENTIS
using Unity.Sentis;
#endif

namespace GeoPose.Avatar
{
    /// <summary>
    /// Runtime/Core's <see cref="IPoseModel"/> on Unity Inference Engine (com.unity.ai.inference 2.2+)
    /// or Sentis 2.0-2.1 (com.unity.sentis): the same code, the namespace picked by the asmdef's
    /// versionDefines. Owns one Worker and, per batch size used, one set of input tensors and
    /// staging arrays, created on first use and reused, so steady state allocates nothing (CPU).
    /// Call <see cref="Dispose"/>: the worker and every tensor hold native memory.
    /// </summary>
    public sealed class InferencePoseModel : IPoseModel
    {
        sealed class BatchBuffers : IDisposable
        {
            public Tensor<float> X, H, C;
            public float[] XData, HData, CData;

            public void Dispose()
            {
                X?.Dispose(); H?.Dispose(); C?.Dispose();
                X = H = C = null;
            }
        }

        readonly Worker _worker;
        readonly BatchBuffers[] _buffers;
        readonly int _window, _featureSize;
        bool _disposed;

        /// <summary>Which graph this model runs.</summary>
        public PoseModelKind Kind { get; }

        /// <summary>The largest batch this instance accepts.</summary>
        public int MaxBatch { get; }

        /// <summary>The device it runs on.</summary>
        public InferenceDevice Device { get; }

        /// <summary>The constants the network was trained with.</summary>
        public ModelConstants Constants { get; }

        /// <summary>
        /// Loads <paramref name="asset"/> and creates a worker. <paramref name="constants"/> are the
        /// network's, from the weights file of the same export (<see cref="GeoPoseResourceSet.Constants"/>;
        /// an imported ModelAsset keeps no ONNX metadata a player could read). Throws ArgumentException
        /// naming the missing input/output when the asset is not a GeoPose model of <paramref name="kind"/>.
        /// </summary>
        public InferencePoseModel(ModelAsset asset, PoseModelKind kind, InferenceDevice device, ModelConstants constants, int maxBatch = 1)
        {
            if (asset == null) throw new ArgumentNullException(nameof(asset), "no ModelAsset assigned (GeoPoseResourceSet)");
            if (constants == null) throw new ArgumentNullException(nameof(constants), "no model constants (the resource set's geopose-weights.bytes)");
            if (maxBatch < 1) throw new ArgumentOutOfRangeException(nameof(maxBatch), maxBatch, "at least 1");
            Model model = ModelLoader.Load(asset);
            Require(model, asset.name, true, ModelShape.InputX);
            Require(model, asset.name, false, ModelShape.OutputY);
            if (kind == PoseModelKind.Streaming)
            {
                Require(model, asset.name, true, ModelShape.InputH);
                Require(model, asset.name, true, ModelShape.InputC);
                Require(model, asset.name, false, ModelShape.OutputH);
                Require(model, asset.name, false, ModelShape.OutputC);
            }
            Kind = kind;
            Device = device;
            MaxBatch = maxBatch;
            Constants = constants;
            _window = constants.Window;
            _featureSize = constants.FeatureSize;
            _buffers = new BatchBuffers[maxBatch + 1];
            _worker = new Worker(model, device == InferenceDevice.GPUCompute ? BackendType.GPUCompute : BackendType.CPU);
        }

        static void Require(Model model, string asset, bool input, string name)
        {
            if (input) { foreach (var i in model.inputs) if (i.name == name) return; }
            else { foreach (var o in model.outputs) if (o.name == name) return; }
            throw new ArgumentException("model '" + asset + "' has no " + (input ? "input" : "output") + " named '" + name +
                "' (conventions.md, ONNX models): is it the right GeoPose model for this mode?");
        }

        BatchBuffers Buffers(int batch)
        {
            if (_disposed) throw new ObjectDisposedException(nameof(InferencePoseModel));
            if (batch < 1 || batch > MaxBatch) throw new ArgumentOutOfRangeException(nameof(batch), batch, "1.." + MaxBatch);
            var b = _buffers[batch];
            if (b != null) return b;
            // First call with this batch size: the only allocation, outside the steady state.
            b = new BatchBuffers();
            if (Kind == PoseModelKind.Windowed)
            {
                b.XData = new float[batch * _window * _featureSize];
                b.X = new Tensor<float>(new TensorShape(batch, _window, _featureSize));
            }
            else
            {
                int s = ModelShape.StateSize(batch);
                b.XData = new float[batch * _featureSize];
                b.HData = new float[s];
                b.CData = new float[s];
                b.X = new Tensor<float>(new TensorShape(batch, _featureSize));
                b.H = new Tensor<float>(new TensorShape(ModelShape.Layers, batch, ModelShape.Hidden));
                b.C = new Tensor<float>(new TensorShape(ModelShape.Layers, batch, ModelShape.Hidden));
            }
            _buffers[batch] = b;
            return b;
        }

        /// <inheritdoc/>
        public void RunWindowed(int batch, ReadOnlySpan<float> x, Span<float> y)
        {
            if (Kind != PoseModelKind.Windowed) throw new NotSupportedException("this is a streaming model: call RunStreaming");
            var b = Buffers(batch);
            x.Slice(0, b.XData.Length).CopyTo(b.XData);
            b.X.Upload(b.XData);
            _worker.SetInput(ModelShape.InputX, b.X);
            _worker.Schedule();
            Read(ModelShape.OutputY, y.Slice(0, batch * ModelShape.OutputSize));
        }

        /// <inheritdoc/>
        public void RunStreaming(int batch, ReadOnlySpan<float> x, ReadOnlySpan<float> h, ReadOnlySpan<float> c,
            Span<float> y, Span<float> hOut, Span<float> cOut)
        {
            if (Kind != PoseModelKind.Streaming) throw new NotSupportedException("this is a windowed model: call RunWindowed");
            var b = Buffers(batch);
            int s = b.HData.Length;
            x.Slice(0, b.XData.Length).CopyTo(b.XData);
            h.Slice(0, s).CopyTo(b.HData);
            c.Slice(0, s).CopyTo(b.CData);
            b.X.Upload(b.XData);
            b.H.Upload(b.HData);
            b.C.Upload(b.CData);
            _worker.SetInput(ModelShape.InputX, b.X);
            _worker.SetInput(ModelShape.InputH, b.H);
            _worker.SetInput(ModelShape.InputC, b.C);
            _worker.Schedule();
            Read(ModelShape.OutputY, y.Slice(0, batch * ModelShape.OutputSize));
            Read(ModelShape.OutputH, hOut.Slice(0, s));
            Read(ModelShape.OutputC, cOut.Slice(0, s));
        }

        void Read(string name, Span<float> dst)
        {
            // PeekOutput belongs to the worker (valid until the next Schedule): never disposed here.
            var t = _worker.PeekOutput(name) as Tensor<float>;
            if (t == null) throw new InvalidOperationException("output '" + name + "' is not a float tensor");
            if (t.dataOnBackend != null && t.dataOnBackend.backendType == BackendType.CPU)
            {
                t.CompleteAllPendingOperations();
                t.AsReadOnlySpan().Slice(0, dst.Length).CopyTo(dst);
                return;
            }
            // GPUCompute: a blocking readback into a CPU clone, which we own and dispose.
            using (var cpu = t.ReadbackAndClone())
                cpu.AsReadOnlySpan().Slice(0, dst.Length).CopyTo(dst);
        }

        /// <summary>Disposes the worker and every tensor this instance created.</summary>
        public void Dispose()
        {
            if (_disposed) return;
            _disposed = true;
            for (int i = 0; i < _buffers.Length; i++) { _buffers[i]?.Dispose(); _buffers[i] = null; }
            _worker?.Dispose();
        }
    }
}
#endif
