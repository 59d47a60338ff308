using GeoPose.Core;
using UnityEngine;

namespace GeoPose.Avatar
{
    /// <summary>
    /// Where the three tracker poses come from. A source reports poses in its tracking space (the
    /// floor at y = 0); <see cref="TrackingSpace"/> is the transform that carries that space to the
    /// world (the XR Origin's Origin), or null for world space.
    /// </summary>
    public interface ITrackerSource
    {
        /// <summary>The transform whose local space the poses are in; null means world space.</summary>
        Transform TrackingSpace { get; }

        /// <summary>
        /// What the controller rotations are (Documentation~/controllers.md): a device pose convention
        /// (GeoPoseAvatar applies the device-to-tracker offsets, the HMD's too), or
        /// <see cref="ControllerConvention.Tracker"/> for poses that already are tracker poses (a
        /// recording); GeoPoseAvatar's controllers setting may override it.
        /// </summary>
        ControllerConvention Controllers { get; }

        /// <summary>
        /// Fills the current frame (time in seconds, poses, tracked flags). Must not allocate or
        /// throw; returns false when nothing is available this frame (the pipeline then holds).
        /// </summary>
        bool TryGetFrame(ref TrackerFrame frame);
    }

    /// <summary>Base class for tracker sources that are components (assignable in the inspector).</summary>
    public abstract class GeoPoseTrackerSource : MonoBehaviour, ITrackerSource
    {
        /// <inheritdoc/>
        public abstract Transform TrackingSpace { get; }

        /// <inheritdoc/>
        public virtual ControllerConvention Controllers => ControllerConvention.OpenXrGrip;

        /// <inheritdoc/>
        public abstract bool TryGetFrame(ref TrackerFrame frame);

        /// <summary>Human-readable problems (missing references); empty when ready. Used by the inspector.</summary>
        public virtual string Problem => null;
    }
}
