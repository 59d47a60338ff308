namespace GeoPose.OnnxRuntime
{
    /// <summary>How an <see cref="OrtPoseModel"/> calls ONNX Runtime.</summary>
    public enum OrtRunPath
    {
        /// <summary>
        /// IOBinding over preallocated pinned buffers, one binding per batch size, run with
        /// InferenceSession.RunWithBinding: the managed side passes only handles (the default).
        /// </summary>
        IoBinding,
        /// <summary>
        /// InferenceSession.Run(runOptions, inputNames, inputValues, outputNames, outputValues) with the
        /// same preallocated OrtValues: kept to measure what the collection-based API allocates.
        /// </summary>
        PreallocatedRun,
    }

    /// <summary>Session settings of an <see cref="OrtPoseModel"/>. The defaults are what the benchmark measures.</summary>
    public sealed class OrtPoseModelOptions
    {
        /// <summary>Threads inside one operator (1: the benchmark's one-thread budget).</summary>
        public int IntraOpThreads = 1;
        /// <summary>Threads across operators (1; execution is sequential anyway).</summary>
        public int InterOpThreads = 1;
        /// <summary>Let ORT's intra-op threads spin while waiting (off: they would burn a core for nothing at 1 thread).</summary>
        public bool AllowSpinning = false;
        /// <summary>ORT's session.set_denormal_as_zero (off: measured to change no timing here).</summary>
        public bool DenormalAsZero = false;
        /// <summary>How each call reaches ORT.</summary>
        public OrtRunPath RunPath = OrtRunPath.IoBinding;
        /// <summary>
        /// When set, ORT's profiler records every run to a JSON file starting with this prefix
        /// (<see cref="OrtPoseModel.EndProfiling"/> returns it): per-node kernel times for the benchmark's
        /// breakdown. Off by default; it costs time and allocates.
        /// </summary>
        public string ProfilePrefix;
    }
}
