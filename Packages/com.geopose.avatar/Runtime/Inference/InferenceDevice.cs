namespace GeoPose.Avatar
{
    /// <summary>
    /// Where the model runs. GPUPixel is deliberately absent: it has no LSTM and throws with no
    /// fallback (Inference Engine's and Sentis' supported-operator tables). CPU is the default: the model is tiny, the readback is free, and
    /// it is the path that allocates nothing per frame.
    /// </summary>
    public enum InferenceDevice
    {
        /// <summary>Burst CPU backend (default; zero managed allocation per frame).</summary>
        CPU = 0,
        /// <summary>Compute-shader backend; pays a blocking GPU readback (and a small allocation) per call.</summary>
        GPUCompute = 1,
    }
}
