using System;

namespace GeoPose.Core
{
    /// <summary>
    /// The streaming model's recurrent state for a batch of avatars, in the ONNX layout
    /// [9, batch, 100], double-buffered: the model reads H/C and writes HOut/COut, then
    /// <see cref="Commit"/> copies back only the avatars that really stepped (the others were padding
    /// in a batched call and keep their state).
    /// </summary>
    internal sealed class StreamingState
    {
        /// <summary>Batch size.</summary>
        public int Batch { get; }
        /// <summary>Current hidden state [9, batch, 100].</summary>
        public float[] H { get; }
        /// <summary>Current cell state.</summary>
        public float[] C { get; }
        /// <summary>Hidden state written by the model.</summary>
        public float[] HOut { get; }
        /// <summary>Cell state written by the model.</summary>
        public float[] COut { get; }

        /// <summary>Creates zero state for a batch.</summary>
        public StreamingState(int batch)
        {
            if (batch < 1) throw new ArgumentOutOfRangeException(nameof(batch));
            Batch = batch;
            int n = ModelShape.StateSize(batch);
            H = new float[n]; C = new float[n]; HOut = new float[n]; COut = new float[n];
        }

        /// <summary>Zeroes one avatar's state (start, teleport, long gap): the model was trained from zero state.</summary>
        public void Reset(int avatar)
        {
            for (int l = 0; l < ModelShape.Layers; l++)
            {
                int o = (l * Batch + avatar) * ModelShape.Hidden;
                Array.Clear(H, o, ModelShape.Hidden);
                Array.Clear(C, o, ModelShape.Hidden);
            }
        }

        /// <summary>Keeps the model's new state for one avatar.</summary>
        public void Commit(int avatar)
        {
            for (int l = 0; l < ModelShape.Layers; l++)
            {
                int o = (l * Batch + avatar) * ModelShape.Hidden;
                Array.Copy(HOut, o, H, o, ModelShape.Hidden);
                Array.Copy(COut, o, C, o, ModelShape.Hidden);
            }
        }
    }
}
