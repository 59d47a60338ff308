using GeoPose.Core;
using UnityEngine;
#if GEOPOSE_XR_CORE_UTILS
using Unity.XR.CoreUtils;
#endif

namespace GeoPose.Avatar
{
    /// <summary>
    /// Three Transforms as trackers: the HMD camera and two controller objects (moved by the XR
    /// Interaction Toolkit's / Input System's TrackedPoseDriver, or by anything else). Poses are read
    /// in <see cref="trackingSpace"/>: with an XR Origin that is <c>XROrigin.Origin</c>, the rig
    /// root on the floor, so the floor is y = 0 in Floor and Device tracking modes alike (in Device
    /// mode the Camera Offset's y lifts the camera above the Origin). Moving or teleporting the rig
    /// moves the Origin, not the tracking-space poses, so the model is not disturbed.
    /// </summary>
    [AddComponentMenu("GeoPose/Transform Tracker Source")]
    public sealed class TransformTrackerSource : GeoPoseTrackerSource
    {
        /// <summary>The HMD (the XR camera).</summary>
        public Transform head;
        /// <summary>The left controller.</summary>
        public Transform leftHand;
        /// <summary>The right controller.</summary>
        public Transform rightHand;
        /// <summary>Tracking space; null = world. Auto-set to XROrigin.Origin by <see cref="AutoFind"/>.</summary>
        public Transform trackingSpace;
        /// <summary>What the controller Transforms' rotations are (Documentation~/controllers.md).</summary>
        [Tooltip("What the controller Transforms' rotations are: a TrackedPoseDriver on devicePosition/deviceRotation gives the OpenXR grip pose, on pointerPosition/pointerRotation the aim pose; Auto estimates unknown ones.")]
        public ControllerConvention controllers = ControllerConvention.OpenXrGrip;

        /// <inheritdoc/>
        public override Transform TrackingSpace => trackingSpace;

        /// <inheritdoc/>
        public override ControllerConvention Controllers => controllers;

        /// <inheritdoc/>
        public override string Problem =>
            head == null ? "no head (HMD camera) Transform" :
            leftHand == null ? "no left controller Transform" :
            rightHand == null ? "no right controller Transform" : null;

        void Reset() => AutoFind();

        /// <summary>
        /// Finds the trackers: from an XR Origin in the scene (its Camera, and children named like
        /// "Left Controller" / "Right Controller"), else from Camera.main and objects named so.
        /// Returns true when all three were found.
        /// </summary>
        public bool AutoFind()
        {
#if GEOPOSE_XR_CORE_UTILS
            var origin = FindAnyObjectByType<XROrigin>();
            if (origin != null)
            {
                if (origin.Camera != null && head == null) head = origin.Camera.transform;
                if (trackingSpace == null) trackingSpace = origin.Origin != null ? origin.Origin.transform : origin.transform;
                Transform root = origin.transform;
                if (leftHand == null) leftHand = FindByName(root, "left", "controller") ?? FindByName(root, "left", "hand");
                if (rightHand == null) rightHand = FindByName(root, "right", "controller") ?? FindByName(root, "right", "hand");
            }
#endif
            if (head == null && Camera.main != null) head = Camera.main.transform;
            if (trackingSpace == null && head != null && head.parent != null) trackingSpace = head.parent.parent != null ? head.parent.parent : head.parent;
            Transform top = head != null ? head.root : null;
            if (top != null)
            {
                if (leftHand == null) leftHand = FindByName(top, "left", "controller");
                if (rightHand == null) rightHand = FindByName(top, "right", "controller");
            }
            return head != null && leftHand != null && rightHand != null;
        }

        /// <summary>Depth-first search for a descendant whose name contains both words (case-insensitive).</summary>
        public static Transform FindByName(Transform root, string a, string b)
        {
            if (root == null) return null;
            string n = root.name.ToLowerInvariant();
            if (n.Contains(a) && n.Contains(b)) return root;
            for (int i = 0; i < root.childCount; i++)
            {
                var found = FindByName(root.GetChild(i), a, b);
                if (found != null) return found;
            }
            return null;
        }

        /// <inheritdoc/>
        public override bool TryGetFrame(ref TrackerFrame frame)
        {
            if (head == null || leftHand == null || rightHand == null) return false;
            frame.Time = Time.timeAsDouble;
            frame.Head = Sample(head);
            frame.Left = Sample(leftHand);
            frame.Right = Sample(rightHand);
            return true;
        }

        TrackerSample Sample(Transform t)
        {
            UnityConvert.WorldToTracking(trackingSpace, t.position, t.rotation, out var p, out var r);
            // An inactive object is not being driven by tracking.
            return new TrackerSample(p, r, t.gameObject.activeInHierarchy);
        }
    }
}
