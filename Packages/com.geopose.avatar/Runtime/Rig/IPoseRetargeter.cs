using GeoPose.Core;
using UnityEngine;

namespace GeoPose.Avatar
{
    /// <summary>
    /// Writes the driver's solved rig pose onto a rig (UniVRM-style small interface): swap it to
    /// drive a non-Humanoid rig. The driver solves on <see cref="Rig"/>; the retargeter only writes
    /// Transforms. The default is <see cref="HumanoidRetargeter"/>.
    /// </summary>
    public interface IPoseRetargeter
    {
        /// <summary>The rig the driver solves for (null when the rig cannot be driven).</summary>
        RigDescription Rig { get; }

        /// <summary>Why the rig cannot be driven (null when it can).</summary>
        string Problem { get; }

        /// <summary>
        /// Writes one frame: <paramref name="pose"/> is in the tracking space that
        /// <paramref name="trackingSpace"/> carries to the world (null = world). Must not allocate
        /// or throw on a finite pose.
        /// </summary>
        void Apply(RigPose pose, Transform trackingSpace);
    }
}
