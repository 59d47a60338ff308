using BenchmarkDotNet.Attributes;
using GeoPose.Core;

namespace GeoPose.Benchmarks
{
    /// <summary>
    /// The whole avatar driver (Runtime/Core's AvatarDriver with the component's defaults: height
    /// calibration, input scaling, guard, resampler, model, decode, smoothing, FK and the retarget
    /// solve with head shift, arm IK, ground contact, foot lock, floor clamp) on the managed backend,
    /// one thread, streaming. One frame = one 60 Hz tick. DriverModelAlone / CrowdModelAlone are the
    /// model calls alone on the same backend, for the ratios; DriverSolveAlone is the retarget solve alone.
    /// </summary>
    [MemoryDiagnoser]
    public class DriverBenchmarks
    {
        /// <summary>The crowd size (the multiplayer case: one batched model call + one solve per avatar).</summary>
        public const int Crowd = 32;

        AvatarDriver _one, _crowd;
        ManagedPoseModel _call, _crowdCall;
        FrameSource _source;
        FrameSource[] _sources;
        RigSolver _solver;
        RigPose _solved;
        RigSolveInput _solveInput;
        float[] _x, _y, _xc, _yc;
        StreamingState _state, _crowdState;

        [GlobalSetup]
        public void Setup()
        {
            var settings = new AvatarDriverSettings { ApplyDeviceOffsets = false };
            RigDescription rig = RigDescription.Canonical();
            _one = new AvatarDriver(new ManagedPoseModel(Models.Weights, PoseModelKind.Streaming, 1), rig, settings, 1, ownsModel: true);
            _crowd = new AvatarDriver(new ManagedPoseModel(Models.Weights, PoseModelKind.Streaming, Crowd), rig, new AvatarDriverSettings { ApplyDeviceOffsets = false }, Crowd, ownsModel: true);
            _source = new FrameSource();
            _sources = new FrameSource[Crowd];
            for (int b = 0; b < Crowd; b++) _sources[b] = new FrameSource(phase: 0.37f * b);
            for (int i = 0; i < 120; i++) { DriverStreaming(); CrowdStreaming(); }

            _call = new ManagedPoseModel(Models.Weights, PoseModelKind.Streaming, 1);
            _crowdCall = new ManagedPoseModel(Models.Weights, PoseModelKind.Streaming, Crowd);
            _x = Windows.Sliding(1, 1)[10];
            _xc = Windows.Sliding(Crowd, 1)[10];
            _y = new float[ModelShape.OutputSize];
            _yc = new float[Crowd * ModelShape.OutputSize];
            _state = new StreamingState(1);
            _crowdState = new StreamingState(Crowd);

            _solver = new RigSolver(rig, new RigSettings());
            _solved = new RigPose(rig);
            _solveInput = new RigSolveInput
            {
                Pose = _one.CanonicalPose(0), Trackers = _one.Trackers(0), InputScale = _one.Height(0).InputScale,
                UserEyeHeight = _one.Height(0).UserEyeHeight, TrainingEyeHeight = _one.Height(0).TrainingEyeHeight, DeltaTime = 1f / 60f,
            };
        }

        [GlobalCleanup]
        public void Cleanup() { _one.Dispose(); _crowd.Dispose(); _call.Dispose(); _crowdCall.Dispose(); }

        [Benchmark(Description = "DriverStreaming")]
        public long DriverStreaming() => _one.Step(_source.Next()).Frames;

        [Benchmark(Description = "DriverModelAlone")]
        public float ModelAlone()
        {
            _call.RunStreaming(1, _x, _state.H, _state.C, _y, _state.HOut, _state.COut);
            return _y[0];
        }

        [Benchmark(Description = "DriverSolveAlone")]
        public long SolveAlone()
        {
            _solver.Solve(in _solveInput, _solved);
            return _solved.Frames;
        }

        [Benchmark(Description = "DriverCrowd32")]
        public long CrowdStreaming()
        {
            for (int b = 0; b < Crowd; b++) _crowd.Submit(b, _sources[b].Next());
            _crowd.Update();
            return _crowd.Output(0).Frames;
        }

        [Benchmark(Description = "DriverCrowd32ModelAlone")]
        public float CrowdModelAlone()
        {
            _crowdCall.RunStreaming(Crowd, _xc, _crowdState.H, _crowdState.C, _yc, _crowdState.HOut, _crowdState.COut);
            return _yc[0];
        }
    }
}
