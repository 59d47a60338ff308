using BenchmarkDotNet.Attributes;
using GeoPose.Core;

namespace GeoPose.Benchmarks
{
    /// <summary>
    /// One avatar with the managed C# backend (ManagedPoseModel): EndToEnd is the same
    /// PosePipeline path as FrameBenchmarks.EndToEnd with only the backend swapped; Inference is the
    /// model call alone on inputs that slide by one tick per call (as the pipeline's do).
    /// </summary>
    [MemoryDiagnoser]
    public class ManagedFrameBenchmarks
    {
        [Params(PoseModelKind.Streaming, PoseModelKind.Windowed)]
        public PoseModelKind Kind;

        ManagedPoseModel _model, _call;
        PosePipeline _pipeline;
        FrameSource _source;
        float[][] _windows;
        float[] _y;
        StreamingState _state;
        int _w;

        [GlobalSetup]
        public void Setup()
        {
            _model = new ManagedPoseModel(Models.Weights, Kind, 1);
            _call = new ManagedPoseModel(Models.Weights, Kind, 1);
            _pipeline = new PosePipeline(_model, Skeleton.Canonical(), 1, new PipelineSettings());
            _source = new FrameSource();
            for (int i = 0; i < 120; i++) EndToEnd();
            _windows = Windows.Sliding(1, Kind == PoseModelKind.Windowed ? ModelShape.Window : 1);
            _y = new float[ModelShape.OutputSize];
            _state = new StreamingState(1);
            for (int i = 0; i < 60; i++) Inference();
        }

        [GlobalCleanup]
        public void Cleanup() { _pipeline.Dispose(); _model.Dispose(); _call.Dispose(); }

        [Benchmark(Description = "ManagedEndToEnd")]
        public long EndToEnd()
        {
            _pipeline.Submit(0, _source.Next());
            _pipeline.Update();
            return _pipeline.Pose(0).Steps;
        }

        [Benchmark(Description = "ManagedInference")]
        public float Inference()
        {
            float[] x = _windows[_w];
            if (++_w == _windows.Length) _w = 0;
            if (Kind == PoseModelKind.Windowed) _call.RunWindowed(1, x, _y);
            else _call.RunStreaming(1, x, _state.H, _state.C, _y, _state.HOut, _state.COut);
            return _y[0];
        }
    }
}
