using System;
using System.Collections.Generic;

namespace UnityEngine.XR
{
    public enum XRNode
    {
        LeftEye = 0, RightEye = 1, CenterEye = 2, Head = 3, LeftHand = 4, RightHand = 5,
        GameController = 6, TrackingReference = 7, HardwareTracker = 8,
    }

    [Flags]
    public enum TrackingOriginModeFlags
    {
        Unknown = 0, Device = 1, Floor = 2, TrackingReference = 4, Unbounded = 8,
    }

    public struct InputFeatureUsage<T> : IEquatable<InputFeatureUsage<T>>
    {
        string m_Name;
        public InputFeatureUsage(string usageName) { m_Name = usageName; }
        public string name { get => m_Name; set => m_Name = value; }
        public bool Equals(InputFeatureUsage<T> other) => m_Name == other.m_Name;
    }

    // Usage names as CommonUsages.cs declares them.
    public static class CommonUsages
    {
        public static InputFeatureUsage<bool> isTracked = new InputFeatureUsage<bool>("IsTracked");
        public static InputFeatureUsage<Vector3> devicePosition = new InputFeatureUsage<Vector3>("DevicePosition");
        public static InputFeatureUsage<Quaternion> deviceRotation = new InputFeatureUsage<Quaternion>("DeviceRotation");
        public static InputFeatureUsage<Vector3> centerEyePosition = new InputFeatureUsage<Vector3>("CenterEyePosition");
        public static InputFeatureUsage<Quaternion> centerEyeRotation = new InputFeatureUsage<Quaternion>("CenterEyeRotation");
    }

    // A device the harness connected (Internal.Facade.XRDevices); its features are what it set.
    public struct InputDevice : IEquatable<InputDevice>
    {
        readonly int m_Id;
        internal InputDevice(int id) { m_Id = id; }

        public bool isValid => m_Id != 0 && Internal.Facade.XRDevices.Connected(m_Id);

        public bool TryGetFeatureValue(InputFeatureUsage<bool> usage, out bool value) => Internal.Facade.XRDevices.Get(m_Id, usage.name, out value);
        public bool TryGetFeatureValue(InputFeatureUsage<Vector3> usage, out Vector3 value) => Internal.Facade.XRDevices.Get(m_Id, usage.name, out value);
        public bool TryGetFeatureValue(InputFeatureUsage<Quaternion> usage, out Quaternion value) => Internal.Facade.XRDevices.Get(m_Id, usage.name, out value);
        public bool Equals(InputDevice other) => m_Id == other.m_Id;
    }

    public class InputDevices
    {
        public static InputDevice GetDeviceAtXRNode(XRNode node) => new InputDevice(Internal.Facade.XRDevices.IdOf(node));
    }
}

namespace UnityEngine.Internal.Facade
{
    using UnityEngine.XR;

    /// <summary>The XR devices the harness connects: poses in the device's tracking space, set per frame.</summary>
    public static class XRDevices
    {
        static readonly Dictionary<int, Dictionary<string, object>> s_Features = new Dictionary<int, Dictionary<string, object>>();

        internal static int IdOf(XRNode node) => s_Features.ContainsKey((int)node + 1) ? (int)node + 1 : 0;
        internal static bool Connected(int id) => s_Features.ContainsKey(id);

        internal static bool Get<T>(int id, string usage, out T value)
        {
            value = default;
            if (!s_Features.TryGetValue(id, out var f) || !f.TryGetValue(usage, out object v)) return false;
            value = (T)v;
            return true;
        }

        /// <summary>Connects (or updates) the device at a node with a pose (DevicePosition/Rotation; the HMD also as CenterEye) and IsTracked.</summary>
        public static void Set(XRNode node, Vector3 position, Quaternion rotation, bool tracked = true)
        {
            int id = (int)node + 1;
            if (!s_Features.TryGetValue(id, out var f)) s_Features[id] = f = new Dictionary<string, object>();
            f[CommonUsages.devicePosition.name] = position;
            f[CommonUsages.deviceRotation.name] = rotation;
            if (node == XRNode.Head)
            {
                f[CommonUsages.centerEyePosition.name] = position;
                f[CommonUsages.centerEyeRotation.name] = rotation;
            }
            f[CommonUsages.isTracked.name] = tracked;
        }

        /// <summary>Disconnects every device.</summary>
        public static void Clear() => s_Features.Clear();
    }
}
