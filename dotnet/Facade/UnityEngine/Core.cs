using System;
using UnityEngine.Internal.Facade;

namespace UnityEngine.Events
{
    public delegate void UnityAction();
}

namespace UnityEngine
{
    public class Object
    {
        public string name { get => throw F.X(); set => throw F.X(); }
        public static void Destroy(Object obj) => throw F.X();
        public static void DestroyImmediate(Object obj) => throw F.X();
        public static T FindAnyObjectByType<T>() where T : Object => throw F.X();
        public static bool operator ==(Object x, Object y) => throw F.X();
        public static bool operator !=(Object x, Object y) => throw F.X();
        public static implicit operator bool(Object exists) => throw F.X();
    }

    public class ScriptableObject : Object
    {
        public static T CreateInstance<T>() where T : ScriptableObject => throw F.X();
    }

    public class Component : Object
    {
        public Transform transform => throw F.X();
        public GameObject gameObject => throw F.X();
        public T GetComponent<T>() => throw F.X();
        public T GetComponentInChildren<T>() => throw F.X();
    }

    public class Behaviour : Component
    {
        public bool enabled { get => throw F.X(); set => throw F.X(); }
    }

    public class MonoBehaviour : Behaviour { }

    public sealed class GameObject : Object
    {
        public GameObject(string name) => throw F.X();
        public Transform transform => throw F.X();
        public bool activeInHierarchy => throw F.X();
        public void SetActive(bool value) => throw F.X();
        public T AddComponent<T>() where T : Component => throw F.X();
        public T GetComponent<T>() => throw F.X();
        public T GetComponentInChildren<T>() => throw F.X();
        public static GameObject CreatePrimitive(PrimitiveType type) => throw F.X();
    }

    public enum PrimitiveType
    {
        Sphere = 0, Capsule = 1, Cylinder = 2, Cube = 3, Plane = 4, Quad = 5,
    }

    public class Collider : Component { }

    public class Transform : Component
    {
        protected Transform() => throw F.X();
        public Vector3 position { get => throw F.X(); set => throw F.X(); }
        public Vector3 localPosition { get => throw F.X(); set => throw F.X(); }
        public Quaternion rotation { get => throw F.X(); set => throw F.X(); }
        public Quaternion localRotation { get => throw F.X(); set => throw F.X(); }
        public Vector3 localScale { get => throw F.X(); set => throw F.X(); }
        public Transform parent { get => throw F.X(); set => throw F.X(); }
        public Transform root => throw F.X();
        public int childCount => throw F.X();
        public void SetParent(Transform parent, bool worldPositionStays) => throw F.X();
        public Transform GetChild(int index) => throw F.X();
        public Vector3 InverseTransformPoint(Vector3 position) => throw F.X();
    }

    public struct Vector3
    {
        public float x;
        public float y;
        public float z;
        public Vector3(float x, float y, float z) => throw F.X();
        public static Vector3 zero => throw F.X();
        public static Vector3 one => throw F.X();
        public static Vector3 up => throw F.X();
        public static Vector3 left => throw F.X();
        public static Vector3 right => throw F.X();
        public float magnitude => throw F.X();
        public static Vector3 operator +(Vector3 a, Vector3 b) => throw F.X();
        public static Vector3 operator -(Vector3 a, Vector3 b) => throw F.X();
        public static Vector3 operator *(Vector3 a, float d) => throw F.X();
        public static float Distance(Vector3 a, Vector3 b) => throw F.X();
    }

    public struct Quaternion
    {
        public float x;
        public float y;
        public float z;
        public float w;
        public Quaternion(float x, float y, float z, float w) => throw F.X();
        public static Quaternion identity => throw F.X();
        public static float Angle(Quaternion a, Quaternion b) => throw F.X();
        public static Quaternion Euler(float x, float y, float z) => throw F.X();
        public static Quaternion Euler(Vector3 euler) => throw F.X();
        public static Quaternion LookRotation(Vector3 forward, Vector3 upwards) => throw F.X();
        public static Quaternion operator *(Quaternion lhs, Quaternion rhs) => throw F.X();
        public static Vector3 operator *(Quaternion rotation, Vector3 point) => throw F.X();
    }

    public sealed class Camera : Behaviour
    {
        public static Camera main => throw F.X();
    }

    public class TextAsset : Object
    {
        public string text => throw F.X();
        public byte[] bytes => throw F.X();
    }

    public static class Time
    {
        public static double timeAsDouble => throw F.X();
        public static float deltaTime => throw F.X();
    }

    public static class Debug
    {
        public static void Log(object message, Object context) => throw F.X();
        public static void LogWarning(object message) => throw F.X();
        public static void LogWarning(object message, Object context) => throw F.X();
        public static void LogError(object message, Object context) => throw F.X();
        public static void LogException(Exception exception, Object context) => throw F.X();
    }

    public class Application
    {
        public static event Events.UnityAction onBeforeRender;
        public static event Action quitting;
        public static string persistentDataPath => throw F.X();
        // avatar driver tests (Destroy in Play mode, DestroyImmediate in Edit mode)
        public static bool isPlaying => throw F.X();
    }

    public abstract class PropertyAttribute : Attribute { }

    [AttributeUsage(AttributeTargets.Field, Inherited = true, AllowMultiple = false)]
    public class TooltipAttribute : PropertyAttribute
    {
        public TooltipAttribute(string tooltip) => throw F.X();
    }

    [AttributeUsage(AttributeTargets.Field, Inherited = true, AllowMultiple = false)]
    public sealed class RangeAttribute : PropertyAttribute
    {
        public RangeAttribute(float min, float max) => throw F.X();
    }

    [AttributeUsage(AttributeTargets.Class, AllowMultiple = false)]
    public sealed class AddComponentMenu : Attribute
    {
        public AddComponentMenu(string menuName) => throw F.X();
    }

    [AttributeUsage(AttributeTargets.Class, Inherited = false)]
    public sealed class DisallowMultipleComponent : Attribute { }

    [AttributeUsage(AttributeTargets.Class)]
    public class DefaultExecutionOrder : Attribute
    {
        public DefaultExecutionOrder(int order) => throw F.X();
    }

    [AttributeUsage(AttributeTargets.Class, AllowMultiple = false)]
    public sealed class CreateAssetMenuAttribute : Attribute
    {
        public string menuName { get => throw F.X(); set => throw F.X(); }
        public string fileName { get => throw F.X(); set => throw F.X(); }
        public int order { get => throw F.X(); set => throw F.X(); }
    }
}

namespace UnityEngine
{
    public enum LogType
    {
        Error = 0, Assert = 1, Warning = 2, Log = 3, Exception = 4,
    }

    public sealed class GUILayoutOption { }

    public class GUILayout
    {
        public static bool Button(string text, params GUILayoutOption[] options) => throw Internal.Facade.F.X();
    }
}

namespace Unity.Collections
{
    public enum Allocator
    {
        Invalid = 0, None = 1, Temp = 2, TempJob = 3, Persistent = 4, AudioKernel = 5, Domain = 6, FirstUserIndex = 64,
    }
}
