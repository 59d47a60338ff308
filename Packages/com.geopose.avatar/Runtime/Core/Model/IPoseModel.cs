using System;

namespace GeoPose.Core
{
    /// <summary>Which of the two exported graphs a model runs (conventions.md, ONNX models).</summary>
    public enum PoseModelKind
    {
        /// <summary>geopose-windowed.onnx: x [B, 35, F] (oldest first) -> y [B, 111], zero initial state; F = <see cref="ModelConstants.FeatureSize"/>.</summary>
        Windowed,
        /// <summary>geopose-streaming.onnx: x [B, F], h/c [9, B, 100] -> y [B, 111], h_out/c_out [9, B, 100].</summary>
        Streaming,
    }

    /// <summary>
    /// Tensor sizes shared by both models and the pipeline. Features per frame (X) are the model's:
    /// <see cref="ModelConstants.FeatureSize"/>.
    /// </summary>
    public static class ModelShape
    {
        /// <summary>Outputs per frame (Y).</summary>
        public const int OutputSize = PoseDecoder.OutputSize;
        /// <summary>Frames in a windowed model's input.</summary>
        public const int Window = 35;
        /// <summary>The model's clock, Hz.</summary>
        public const int RateHz = 60;
        /// <summary>LSTM units in the chain (first dimension of h and c).</summary>
        public const int Layers = 9;
        /// <summary>Hidden size of every unit.</summary>
        public const int Hidden = 100;
        /// <summary>ONNX input/output names.</summary>
        public const string InputX = "x", InputH = "h", InputC = "c", OutputY = "y", OutputH = "h_out", OutputC = "c_out";

        /// <summary>Floats of a state tensor for a batch: 9 * batch * 100.</summary>
        public static int StateSize(int batch) => Layers * batch * Hidden;
    }

    /// <summary>
    /// One inference backend (ONNX Runtime in dotnet/, Sentis / Inference Engine in Unity, fakes in
    /// tests). Flat row-major float spans in the ONNX layouts, batch-first except the state tensors
    /// ([9, B, 100]: layer-major, so avatar b of layer l starts at (l * B + b) * 100). State is passed
    /// explicitly, (y, h, c) = f(x, h, c): the backend keeps none between calls. Implementations must
    /// not allocate per call in steady state and must accept any batch up to the one they were built
    /// for; the caller owns every buffer.
    /// </summary>
    public interface IPoseModel : IDisposable
    {
        /// <summary>Which graph this backend runs.</summary>
        PoseModelKind Kind { get; }

        /// <summary>The constants the network was trained with, read from its model file.</summary>
        ModelConstants Constants { get; }

        /// <summary>Windowed: x [batch, 35, F] -> y [batch, 111] (F = Constants.FeatureSize). Throws NotSupportedException on a streaming model.</summary>
        void RunWindowed(int batch, ReadOnlySpan<float> x, Span<float> y);

        /// <summary>
        /// Streaming: x [batch, F], h and c [9, batch, 100] -> y [batch, 111], hOut and cOut
        /// [9, batch, 100]. hOut/cOut never alias h/c. Throws NotSupportedException on a windowed model.
        /// </summary>
        void RunStreaming(int batch, ReadOnlySpan<float> x, ReadOnlySpan<float> h, ReadOnlySpan<float> c,
            Span<float> y, Span<float> hOut, Span<float> cOut);
    }
}
