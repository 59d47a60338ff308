using GeoPose.Core;
using UnityEngine;

namespace GeoPose.Avatar
{
    /// <summary>
    /// Unity types to Runtime/Core types and back. Both use Unity's space (left-handed, +Y up, +Z
    /// forward, metres) and (x, y, z, w) quaternions, so every conversion here is a plain copy: no
    /// handedness change happens anywhere in the Unity layer (conventions.md converts mocap once,
    /// in the Python loader).
    /// </summary>
    internal static class UnityConvert
    {
        /// <summary>Unity vector to Core vector (same axes).</summary>
        public static Vec3 ToCore(Vector3 v) => new Vec3(v.x, v.y, v.z);

        /// <summary>Core vector to Unity vector (same axes).</summary>
        public static Vector3 ToUnity(Vec3 v) => new Vector3(v.X, v.Y, v.Z);

        /// <summary>Unity quaternion to Core quaternion (same component order).</summary>
        public static Quat ToCore(Quaternion q) => new Quat(q.x, q.y, q.z, q.w);

        /// <summary>Core quaternion to Unity quaternion (same component order).</summary>
        public static Quaternion ToUnity(Quat q) => new Quaternion(q.X, q.Y, q.Z, q.W);

        /// <summary>A Core tracker sample from a Unity pose.</summary>
        public static TrackerSample ToSample(Vector3 position, Quaternion rotation, bool tracked) =>
            new TrackerSample(ToCore(position), ToCore(rotation), tracked);

        /// <summary>
        /// A world pose expressed in a tracking space transform (null: world). Uses the transform's
        /// position and rotation only: a scaled XR Origin scales the user, which height calibration
        /// handles, so lossy scale is deliberately ignored here.
        /// </summary>
        public static void WorldToTracking(Transform space, Vector3 worldPos, Quaternion worldRot, out Vec3 pos, out Quat rot)
        {
            if (space == null) { pos = ToCore(worldPos); rot = ToCore(worldRot); return; }
            Quat inv = ToCore(space.rotation).Conjugate;
            pos = inv * (ToCore(worldPos) - ToCore(space.position));
            rot = (inv * ToCore(worldRot)).Normalized;
        }

        /// <summary>The inverse of <see cref="WorldToTracking"/>.</summary>
        public static void TrackingToWorld(Transform space, Vec3 pos, Quat rot, out Vector3 worldPos, out Quaternion worldRot)
        {
            if (space == null) { worldPos = ToUnity(pos); worldRot = ToUnity(rot); return; }
            Quat r = ToCore(space.rotation);
            worldPos = ToUnity(r * pos + ToCore(space.position));
            worldRot = ToUnity((r * rot).Normalized);
        }
    }
}
