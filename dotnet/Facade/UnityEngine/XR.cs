using System;
using UnityEngine.Internal.Facade;

namespace UnityEngine.XR
{
    public enum XRNode
    {
        LeftEye = 0, RightEye = 1, CenterEye = 2, Head = 3, LeftHand = 4, RightHand = 5,
        GameController = 6, TrackingReference = 7, HardwareTracker = 8,
    }

    public struct InputFeatureUsage<T> : IEquatable<InputFeatureUsage<T>>
    {
        public InputFeatureUsage(string usageName) => throw F.X();
        public string name { get => throw F.X(); set => throw F.X(); }
        public bool Equals(InputFeatureUsage<T> other) => throw F.X();
    }

    public static class CommonUsages
    {
        public static InputFeatureUsage<bool> isTracked;
        public static InputFeatureUsage<Vector3> devicePosition;
        public static InputFeatureUsage<Quaternion> deviceRotation;
        public static InputFeatureUsage<Vector3> centerEyePosition;
        public static InputFeatureUsage<Quaternion> centerEyeRotation;
    }

    public struct InputDevice : IEquatable<InputDevice>
    {
        public bool isValid => throw F.X();
        public bool TryGetFeatureValue(InputFeatureUsage<bool> usage, out bool value) => throw F.X();
        public bool TryGetFeatureValue(InputFeatureUsage<Vector3> usage, out Vector3 value) => throw F.X();
        public bool TryGetFeatureValue(InputFeatureUsage<Quaternion> usage, out Quaternion value) => throw F.X();
        public bool Equals(InputDevice other) => throw F.X();
    }

    public class InputDevices
    {
        public static InputDevice GetDeviceAtXRNode(XRNode node) => throw F.X();
    }
}
