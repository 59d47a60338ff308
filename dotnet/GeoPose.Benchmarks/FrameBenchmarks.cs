using System;
using BenchmarkDotNet.Attributes;
using GeoPose.Core;
using GeoPose.OnnxRuntime;
using GeoPose.Replay;

namespace GeoPose.Benchmarks
{
    /// <summary>
    /// One avatar, one frame = one 60 Hz model tick, one thread. EndToEnd is the shipped per-frame path
    /// (PosePipeline.Submit + Update with default settings: guard, resampler, avatar frame, features,
    /// ONNX Runtime, decode, smoothing, FK). The other methods are its parts, measured alone:
    /// FrameMath (avatar frame + features), Inference (the ORT call through OrtPoseModel, copies
    /// included), OrtFloor (the same call on a graph of the same I/O that does no math: ONNX Runtime's
    /// own per-call overhead), OrtNodeFloor (the same with as many near-empty kernels as the real graph
    /// runs: ORT's per-node dispatch floor), DecodeFk (Y -> pelvis, 6D decode of 18 rotations, FK of 22 points).
    /// </summary>
    [MemoryDiagnoser]
    public class FrameBenchmarks
    {
        [Params(PoseModelKind.Streaming, PoseModelKind.Windowed)]
        public PoseModelKind Kind;

        OrtPoseModel _model, _trivial, _trivialNodes;
        PosePipeline _pipeline;
        FrameSource _source;
        TrackerFrame _frame;
        AvatarFrame _avatarFrame;
        Skeleton _skeleton;
        float[] _x, _features, _y;
        StreamingState _state;
        Mat3[] _locals, _globals;
        Vec3[] _positions;

        [GlobalSetup]
        public void Setup()
        {
            _skeleton = Skeleton.Canonical();
            _model = Models.Load(Kind, 1);
            _trivial = Models.LoadTrivial(Kind, 1);
            _trivialNodes = Models.LoadTrivial(Kind, 1, nodes: true);
            _pipeline = new PosePipeline(_model, _skeleton, 1, new PipelineSettings());
            _source = new FrameSource();
            for (int i = 0; i < 120; i++) { _pipeline.Submit(0, _source.Next()); _pipeline.Update(); }

            _frame = _source[200];
            _avatarFrame = AvatarFrame.Solve(_frame, Vec3.UnitZ);
            int fs = _model.Constants.FeatureSize;
            _features = new float[fs];
            Features.Compute(_frame, _avatarFrame, _features);
            bool w = Kind == PoseModelKind.Windowed;
            _x = new float[(w ? ModelShape.Window : 1) * fs];
            var history = new WindowedHistory(ModelShape.Window, fs);
            var input = new ModelInput(_model.Constants);
            for (int i = 0; i < (w ? ModelShape.Window : 1); i++)
            {
                TrackerFrame f = _source[200 - ModelShape.Window + 1 + i];
                input.Write(f, AvatarFrame.Solve(f, Vec3.UnitZ), _features);
                history.Push(_features);
            }
            if (w) history.CopyTo(_x); else Array.Copy(_features, _x, fs);
            _y = new float[ModelShape.OutputSize];
            _state = new StreamingState(1);
            if (w) _model.RunWindowed(1, _x, _y);
            else for (int i = 0; i < 30; i++) { _model.RunStreaming(1, _x, _state.H, _state.C, _y, _state.HOut, _state.COut); _state.Commit(0); }
            _locals = new Mat3[_skeleton.RotationJointCount];
            _globals = new Mat3[_skeleton.RotationJointCount];
            _positions = new Vec3[_skeleton.PointCount];
        }

        [GlobalCleanup]
        public void Cleanup() { _pipeline.Dispose(); _model.Dispose(); _trivial.Dispose(); _trivialNodes.Dispose(); }

        [Benchmark(Description = "EndToEnd")]
        public long EndToEnd()
        {
            _pipeline.Submit(0, _source.Next());
            _pipeline.Update();
            return _pipeline.Pose(0).Steps;
        }

        [Benchmark(Description = "FrameMath")]
        public float FrameMath()
        {
            AvatarFrame f = AvatarFrame.Solve(_frame, Vec3.UnitZ);
            Features.Compute(_frame, f, _features);
            return _features[0];
        }

        [Benchmark(Description = "Inference")]
        public float Inference()
        {
            return RunOnce(_model);
        }

        [Benchmark(Description = "OrtFloor")]
        public float OrtFloor()
        {
            return RunOnce(_trivial);
        }

        [Benchmark(Description = "OrtNodeFloor")]
        public float OrtNodeFloor()
        {
            return RunOnce(_trivialNodes);
        }

        /// <summary>One batch-1 call of a model of either kind with the prepared inputs.</summary>
        float RunOnce(OrtPoseModel model)
        {
            if (Kind == PoseModelKind.Windowed) model.RunWindowed(1, _x, _y);
            else model.RunStreaming(1, _x, _state.H, _state.C, _y, _state.HOut, _state.COut);
            return _y[0];
        }

        [Benchmark(Description = "DecodeFk")]
        public float DecodeFk()
        {
            PoseDecoder.DecodeRoot(_y, _avatarFrame, out Vec3 p, out Mat3 r);
            PoseDecoder.DecodeLocals(_y, _skeleton.RotationJointCount, _locals);
            ForwardKinematics.Solve(_skeleton, p, r, _locals, _globals, _positions);
            return _positions[21].Y;
        }
    }

    /// <summary>
    /// N avatars in one model call per frame (the multiplayer path): EndToEnd submits every avatar's
    /// frame and runs one Update (one batched ORT call + N decodes); Inference is the batched call alone.
    /// Per-avatar time = per-frame time / N (the summary divides).
    /// </summary>
    [MemoryDiagnoser]
    public class BatchBenchmarks
    {
        [Params(1, 8, 32)]
        public int Avatars;

        [Params(PoseModelKind.Streaming, PoseModelKind.Windowed)]
        public PoseModelKind Kind;

        [Params(Backend.OnnxRuntime, Backend.Managed)]
        public Backend Backend;

        IPoseModel _model;
        PosePipeline _pipeline;
        FrameSource[] _sources;
        float[][] _windows;
        int _w;
        float[] _y;
        StreamingState _state;

        [GlobalSetup]
        public void Setup()
        {
            _model = Models.Load(Kind, Avatars, Backend);
            _pipeline = new PosePipeline(_model, Skeleton.Canonical(), Avatars, new PipelineSettings());
            _sources = new FrameSource[Avatars];
            for (int b = 0; b < Avatars; b++) _sources[b] = new FrameSource(phase: 0.37f * b);
            for (int i = 0; i < 60; i++) EndToEnd();
            bool w = Kind == PoseModelKind.Windowed;
            _y = new float[Avatars * ModelShape.OutputSize];
            _state = new StreamingState(Avatars);
            _windows = Windows.Sliding(Avatars, w ? ModelShape.Window : 1);
        }

        [GlobalCleanup]
        public void Cleanup() { _pipeline.Dispose(); _model.Dispose(); }

        [Benchmark(Description = "BatchEndToEnd")]
        public int EndToEnd()
        {
            for (int b = 0; b < _sources.Length; b++) _pipeline.Submit(b, _sources[b].Next());
            return _pipeline.Update();
        }

        /// <summary>
        /// The batched call alone. Windowed inputs slide by one frame per call, as the pipeline's
        /// do, so a backend that reuses overlapping windows (the managed one) is measured doing so.
        /// </summary>
        [Benchmark(Description = "BatchInference")]
        public float Inference()
        {
            float[] x = _windows[_w];
            if (++_w == _windows.Length) _w = 0;
            if (Kind == PoseModelKind.Windowed) _model.RunWindowed(Avatars, x, _y);
            else _model.RunStreaming(Avatars, x, _state.H, _state.C, _y, _state.HOut, _state.COut);
            return _y[0];
        }
    }
}
