using System;

namespace GeoPose.Core
{
    /// <summary>
    /// X of one avatar's stream as its network reads it (the Python twin is Training~'s
    /// inference.network_x): the tracker columns (<see cref="Features"/>), then, for a network that
    /// reads one, the heading history (<see cref="HeadingHistory"/>), whose state runs from the
    /// stream's start. Allocation-free after construction.
    /// </summary>
    internal sealed class ModelInput
    {
        readonly HeadingHistory _heading;

        /// <summary>The input of the network these constants belong to.</summary>
        public ModelInput(ModelConstants constants)
        {
            if (constants == null) throw new ArgumentNullException(nameof(constants));
            Size = constants.FeatureSize;
            _heading = constants.NewHeadingHistory();
        }

        /// <summary>Floats per frame (<see cref="ModelConstants.FeatureSize"/>).</summary>
        public int Size { get; }

        /// <summary>A new stream starts at the next frame (the model's own history restarts).</summary>
        public void Reset() => _heading?.Reset();

        /// <summary>Writes one frame's X, with the tick's avatar frame, into dst[0..Size).</summary>
        public void Write(in TrackerFrame tick, in AvatarFrame frame, Span<float> dst)
        {
            if (dst.Length < Size) throw new ArgumentException("X needs " + Size + " floats", nameof(dst));
            Features.Compute(tick, frame, dst);
            _heading?.Write(frame, dst.Slice(Features.Size));
        }
    }
}
