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

    static class Models
    {
        public static OrtPoseModel Load(PoseModelKind kind, int batch) => OrtPoseModel.Load(RepoPaths.ModelFor(kind), batch);

        /// <summary>The trivial graph of the same I/O (TrivialGraphs/make_trivial_graphs.py), loaded through the same backend.</summary>
        public static OrtPoseModel LoadTrivial(PoseModelKind kind, int batch, bool nodes = false)
        {
            string name = (kind == PoseModelKind.Windowed ? "trivial-windowed" : "trivial-streaming") + (nodes ? "-nodes" : "") + ".onnx";
            string path = Path.Combine(AppContext.BaseDirectory, "TrivialGraphs", name);
            return OrtPoseModel.Load(path, batch);
        }
    }
}
