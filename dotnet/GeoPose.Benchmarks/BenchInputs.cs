using System;
using System.IO;
using GeoPose.Core;
using GeoPose.OnnxRuntime;
using GeoPose.Replay;

namespace GeoPose.Benchmarks
{
    /// <summary>Shared inputs: a 60 Hz stream (one model tick per frame) whose clock keeps advancing however long a benchmark loops.</summary>
    sealed class FrameSource
    {
        readonly TrackerFrame[] _frames;
        int _i;
        long _k;
        const double Period = 1.0 / ModelShape.RateHz;

        public FrameSource(float phase = 0f, int count = 1200)
        {
            _frames = SyntheticMotion.Stream(count, ModelShape.RateHz, phase: phase);
        }

        /// <summary>The next frame, stamped k / 60 s.</summary>
        public TrackerFrame Next()
        {
            TrackerFrame f = _frames[_i];
            f.Time = _k * Period;
            _k++;
            if (++_i == _frames.Length) _i = 0;
            return f;
        }

        public TrackerFrame this[int i] => _frames[i % _frames.Length];
    }

    /// <summary>Which inference backend a benchmark runs.</summary>
    public enum Backend
    {
        /// <summary>ONNX Runtime CPU on the shipped .onnx graphs (OrtPoseModel).</summary>
        OnnxRuntime,
        /// <summary>The package's managed C# backend on geopose-weights.bytes (ManagedPoseModel; sliding windows on).</summary>
        Managed,
    }

    static class Models
    {
        static PoseWeights _weights;

        public static PoseWeights Weights => _weights ??= PoseWeights.Read(RepoPaths.Weights);

        public static OrtPoseModel Load(PoseModelKind kind, int batch) => OrtPoseModel.Load(RepoPaths.ModelFor(kind), batch);

        public static IPoseModel Load(PoseModelKind kind, int batch, Backend backend) =>
            backend == Backend.Managed ? new ManagedPoseModel(Weights, kind, batch) : Load(kind, batch);

        /// <summary>The trivial graph of the same I/O (TrivialGraphs/make_trivial_graphs.py), loaded through the same backend.</summary>
        public static OrtPoseModel LoadTrivial(PoseModelKind kind, int batch, bool nodes = false)
        {
            string name = (kind == PoseModelKind.Windowed ? "trivial-windowed" : "trivial-streaming") + (nodes ? "-nodes" : "") + ".onnx";
            string path = Path.Combine(AppContext.BaseDirectory, "TrivialGraphs", name);
            return OrtPoseModel.Load(path, batch);
        }
    }
}

namespace GeoPose.Benchmarks
{
    /// <summary>Model inputs cut from the synthetic motion the way the pipeline cuts them.</summary>
    static class Windows
    {
        /// <summary>
        /// `count` consecutive inputs of [avatars, frames, F] (F: the shipped network's X width):
        /// avatar b's features (its own motion phase) over the last `frames` model ticks, one tick
        /// later in each input. The motion
        /// repeats every `count` ticks, so cycling through the inputs never jumps: the last input
        /// slides into the first like any other step.
        /// </summary>
        public static float[][] Sliding(int avatars, int frames, int count = 240)
        {
            ModelConstants constants = Models.Weights.Constants;
            int fs = constants.FeatureSize;
            var result = new float[count][];
            var histories = new WindowedHistory[avatars];
            var inputs = new ModelInput[avatars];
            var sources = new FrameSource[avatars];
            var f = new float[fs];
            for (int b = 0; b < avatars; b++)
            {
                histories[b] = new WindowedHistory(frames, fs);
                inputs[b] = new ModelInput(constants);
                sources[b] = new FrameSource(phase: 0.37f * b, count: count);
            }
            for (int i = -frames; i < count; i++)
            {
                var x = i >= 0 ? result[i] = new float[avatars * frames * fs] : null;
                for (int b = 0; b < avatars; b++)
                {
                    TrackerFrame t = sources[b].Next();
                    inputs[b].Write(t, AvatarFrame.Solve(t, Vec3.UnitZ), f);
                    histories[b].Push(f);
                    if (x != null) histories[b].CopyTo(new Span<float>(x, b * frames * fs, frames * fs));
                }
            }
            return result;
        }
    }
}
