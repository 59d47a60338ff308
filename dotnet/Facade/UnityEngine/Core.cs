using System;
using System.Collections.Generic;
using UnityEngine.Internal.Facade;

namespace UnityEngine.Events
{
    public delegate void UnityAction();
}

namespace UnityEngine
{
    // Object lifetime and Unity's null (UnityEngineObject.bindings.cs): a destroyed object
    // compares equal to null through these operators, while the C# reference stays non-null.
    public class Object
    {
        string m_Name = "";
        internal bool m_Destroyed;
        internal bool m_DestroyScheduled;
        internal string m_AssetPath; // the file an asset was loaded from (AssetDatabase)

        // A component's name is its GameObject's (UnityEngineObject.bindings.cs: one native name).
        public string name
        {
            get => this is Component c ? c.gameObject.name : Alive().m_Name;
            set { if (this is Component c) c.gameObject.name = value; else Alive().m_Name = value ?? ""; }
        }

        // A destroyed object's members throw MissingReferenceException in Unity; here its base type.
        internal Object Alive()
        {
            if (m_Destroyed) throw new NullReferenceException("The object of type '" + GetType().Name + "' has been destroyed but you are still trying to access it.");
            return this;
        }

        public static void Destroy(Object obj)
        {
            if (obj == null) return;
            if (!Application.isPlaying)
            {
                Debug.LogError("Destroy may not be called from edit mode! Use DestroyImmediate instead.\nDestroying an object in edit mode destroys it permanently.");
                return;
            }
            Player.ScheduleDestroy(obj);
        }

        public static void DestroyImmediate(Object obj)
        {
            if (obj == null) return;
            obj.DestroyNow();
        }

        internal virtual void DestroyNow() { m_Destroyed = true; }

        public static T FindAnyObjectByType<T>() where T : Object
        {
            foreach (GameObject go in Player.Roots())
            {
                T found = go.GetComponentInChildren<T>();
                if (found != null) return found;
            }
            return null;
        }

        public static bool operator ==(Object x, Object y) => CompareBaseObjects(x, y);
        public static bool operator !=(Object x, Object y) => !CompareBaseObjects(x, y);
        public static implicit operator bool(Object exists) => !CompareBaseObjects(exists, null);

        static bool CompareBaseObjects(Object lhs, Object rhs)
        {
            bool lhsNull = (object)lhs == null || lhs.m_Destroyed;
            bool rhsNull = (object)rhs == null || rhs.m_Destroyed;
            if (lhsNull && rhsNull) return true;
            if (lhsNull || rhsNull) return false;
            return ReferenceEquals(lhs, rhs);
        }

        public override bool Equals(object other) => other is Object o ? CompareBaseObjects(this, o) : other == null && m_Destroyed;
        public override int GetHashCode() => System.Runtime.CompilerServices.RuntimeHelpers.GetHashCode(this);
        public override string ToString() => m_Destroyed ? "null" : m_Name + " (" + GetType().FullName + ")";
    }

    public class ScriptableObject : Object
    {
        // CreateInstance runs Awake then OnEnable (ScriptableObject.bindings.cs, manual: ScriptableObject).
        public static T CreateInstance<T>() where T : ScriptableObject
        {
            var so = (T)Activator.CreateInstance(typeof(T), true);
            Messages.Send(so, Messages.Awake);
            Messages.Send(so, Messages.OnEnable);
            return so;
        }

        internal override void DestroyNow()
        {
            if (m_Destroyed) return;
            Messages.Send(this, Messages.OnDisable);
            Messages.Send(this, Messages.OnDestroy);
            base.DestroyNow();
        }
    }

    public class Component : Object
    {
        internal GameObject m_GameObject;

        public Transform transform => gameObject.transform;
        public GameObject gameObject => ((Component)Alive()).m_GameObject;
        public T GetComponent<T>() => gameObject.GetComponent<T>();
        public T GetComponentInChildren<T>() => gameObject.GetComponentInChildren<T>();

        internal override void DestroyNow()
        {
            if (m_Destroyed) return;
            if (this is Transform) { Debug.LogError("Destroying the transform component is not permitted. Destroy the GameObject instead."); return; }
            if (this is Behaviour b) b.Deactivate();
            if (this is MonoBehaviour mb && mb.m_Awoken) Messages.Send(mb, Messages.OnDestroy);
            m_GameObject.m_Components.Remove(this);
            Player.Forget(this);
            base.DestroyNow();
        }
    }

    public class Behaviour : Component
    {
        bool m_Enabled = true;
        internal bool m_OnEnableCalled;

        public bool enabled
        {
            get => ((Behaviour)Alive()).m_Enabled;
            set
            {
                Alive();
                if (m_Enabled == value) return;
                m_Enabled = value;
                if (!m_GameObject.activeInHierarchy) return;
                if (value) Activate(); else Deactivate();
            }
        }

        internal bool isActiveAndEnabled => m_Enabled && m_GameObject.activeInHierarchy && !m_Destroyed;

        // The GameObject became active in the hierarchy, or the behaviour was enabled.
        internal void Activate()
        {
            if (this is MonoBehaviour mb && !mb.m_Awoken) { mb.m_Awoken = true; Messages.Send(mb, Messages.Awake); }
            if (m_Destroyed || !m_Enabled || m_OnEnableCalled || !m_GameObject.activeInHierarchy) return;
            m_OnEnableCalled = true;
            if (this is MonoBehaviour) Messages.Send(this, Messages.OnEnable);
        }

        internal void Deactivate()
        {
            if (!m_OnEnableCalled) return;
            m_OnEnableCalled = false;
            if (this is MonoBehaviour) Messages.Send(this, Messages.OnDisable);
        }
    }

    public class MonoBehaviour : Behaviour
    {
        internal bool m_Awoken, m_Started;
        internal readonly int m_Serial = Player.NextSerial();
    }

    public sealed class GameObject : Object
    {
        internal readonly List<Component> m_Components = new List<Component>();
        readonly Transform m_Transform;
        bool m_ActiveSelf = true;

        public GameObject(string name)
        {
            this.name = name;
            m_Transform = Transform.Create(this);
            m_Components.Add(m_Transform);
            Player.AddRoot(this);
        }

        public Transform transform => ((GameObject)Alive()).m_Transform;

        public bool activeInHierarchy
        {
            get
            {
                if (m_Destroyed || !m_ActiveSelf) return false;
                Transform p = m_Transform.m_Parent;
                return p == null || p.m_GameObject.activeInHierarchy;
            }
        }

        internal bool activeSelf => m_ActiveSelf;

        // Activation reaches every behaviour below whose activeInHierarchy changed (Awake and
        // OnEnable, or OnDisable), parents before children, components in the order they were added.
        public void SetActive(bool value)
        {
            Alive();
            if (m_ActiveSelf == value) return;
            bool before = activeInHierarchy;
            m_ActiveSelf = value;
            if (before != activeInHierarchy) HierarchyActivityChanged(!before);
        }

        internal void HierarchyActivityChanged(bool nowActive)
        {
            foreach (Component c in m_Components.ToArray())
            {
                if (c.m_Destroyed || !(c is Behaviour b)) continue;
                if (nowActive) b.Activate(); else b.Deactivate();
            }
            foreach (Transform child in m_Transform.m_Children.ToArray())
                if (child.m_GameObject.m_ActiveSelf) child.m_GameObject.HierarchyActivityChanged(nowActive);
        }

        // AddComponent on an active GameObject runs Awake and OnEnable before it returns; on an
        // inactive one they wait for SetActive(true). [DisallowMultipleComponent] refuses a second.
        public T AddComponent<T>() where T : Component
        {
            Alive();
            if (Attribute.IsDefined(typeof(T), typeof(DisallowMultipleComponent), true) && GetComponent<T>() != null)
            {
                Debug.LogError("Can't add component '" + typeof(T).Name + "' to " + name + " because such a component is already added to the game object!");
                return null;
            }
            var c = (T)Activator.CreateInstance(typeof(T), true);
            c.m_GameObject = this;
            m_Components.Add(c);
            if (c is MonoBehaviour mb) Player.Register(mb);
            if (c is Behaviour b && activeInHierarchy) b.Activate();
            return c;
        }

        public T GetComponent<T>()
        {
            foreach (Component c in m_Components) if (!c.m_Destroyed && c is T t) return t;
            return default;
        }

        // Only active GameObjects are searched (includeInactive = false), this one first, depth first.
        public T GetComponentInChildren<T>()
        {
            if (!activeInHierarchy) return default;
            T own = GetComponent<T>();
            if (own != null) return own;
            foreach (Transform child in m_Transform.m_Children)
            {
                T found = child.m_GameObject.GetComponentInChildren<T>();
                if (found != null) return found;
            }
            return default;
        }

        // A cube: in Unity a MeshFilter, a MeshRenderer and a BoxCollider; here the Collider of the
        // Physics module when that assembly is loaded, and no rendering.
        public static GameObject CreatePrimitive(PrimitiveType type)
        {
            var go = new GameObject(type.ToString());
            Type collider = Type.GetType("UnityEngine.Collider, UnityEngine.PhysicsModule");
            if (collider != null)
            {
                var c = (Component)Activator.CreateInstance(collider, true);
                c.m_GameObject = go;
                go.m_Components.Add(c);
            }
            return go;
        }

        // Children first, then each component (OnDisable, then OnDestroy), then the hierarchy link.
        internal override void DestroyNow()
        {
            if (m_Destroyed) return;
            foreach (Transform child in m_Transform.m_Children.ToArray()) child.m_GameObject.DestroyNow();
            if (activeInHierarchy)
                foreach (Component c in m_Components.ToArray()) if (c is Behaviour b) b.Deactivate();
            foreach (Component c in m_Components.ToArray())
            {
                if (c is MonoBehaviour mb && mb.m_Awoken) Messages.Send(mb, Messages.OnDestroy);
                if (c is MonoBehaviour m) Player.Forget(m);
                c.m_Destroyed = true;
            }
            m_Transform.Detach();
            Player.RemoveRoot(this);
            base.DestroyNow();
        }

        public override string ToString() => m_Destroyed ? "null" : name + " (UnityEngine.GameObject)";
    }

    public enum PrimitiveType
    {
        Sphere = 0, Capsule = 1, Cylinder = 2, Cube = 3, Plane = 4, Quad = 5,
    }

    // Transform composition (Transform.bindings.cs, native TransformHierarchy): world = parent's
    // TRS applied to the local TRS, scale applied before rotation at every level.
    public class Transform : Component
    {
        internal Transform m_Parent;
        internal readonly List<Transform> m_Children = new List<Transform>();
        Vector3 m_LocalPosition;
        Quaternion m_LocalRotation = Quaternion.identity;
        Vector3 m_LocalScale = Vector3.one;

        protected Transform() { }

        internal static Transform Create(GameObject go)
        {
            var t = new Transform();
            t.m_GameObject = go;
            return t;
        }

        public Vector3 localPosition { get => ((Transform)Alive()).m_LocalPosition; set => ((Transform)Alive()).m_LocalPosition = value; }
        public Quaternion localRotation { get => ((Transform)Alive()).m_LocalRotation; set => ((Transform)Alive()).m_LocalRotation = NormalizeFinite(value); }
        public Vector3 localScale { get => ((Transform)Alive()).m_LocalScale; set => ((Transform)Alive()).m_LocalScale = value; }

        public Vector3 position
        {
            get { Alive(); return TransformPointInternal(m_LocalPosition, m_Parent); }
            set { Alive(); m_LocalPosition = m_Parent == null ? value : m_Parent.InverseTransformPoint(value); }
        }

        public Quaternion rotation
        {
            get { Alive(); return m_Parent == null ? m_LocalRotation : m_Parent.rotation * m_LocalRotation; }
            set { Alive(); m_LocalRotation = NormalizeFinite(m_Parent == null ? value : Quaternion.Inverse(m_Parent.rotation) * value); }
        }

        public Transform parent { get => ((Transform)Alive()).m_Parent; set => SetParent(value, true); }

        public Transform root
        {
            get
            {
                Transform t = (Transform)Alive();
                while (t.m_Parent != null) t = t.m_Parent;
                return t;
            }
        }

        public int childCount => ((Transform)Alive()).m_Children.Count;

        public Transform GetChild(int index)
        {
            Alive();
            if (index < 0 || index >= m_Children.Count) throw new UnityException("Transform child out of bounds");
            return m_Children[index];
        }

        // worldPositionStays keeps the world position, rotation and (as far as a TRS can) scale.
        public void SetParent(Transform parent, bool worldPositionStays)
        {
            Alive();
            if (parent == m_Parent) return;
            for (Transform a = parent; a != null; a = a.m_Parent)
                if (a == this) { Debug.LogError("Cannot set the parent of '" + name + "' to one of its children"); return; }
            Vector3 wp = position; Quaternion wr = rotation; Vector3 ws = LossyScale();
            bool wasActive = m_GameObject.activeInHierarchy;
            if (m_Parent == null) Player.RemoveRoot(m_GameObject); else m_Parent.m_Children.Remove(this);
            m_Parent = parent;
            if (parent == null) Player.AddRoot(m_GameObject); else parent.m_Children.Add(this);
            if (worldPositionStays)
            {
                position = wp;
                rotation = wr;
                Vector3 ps = parent == null ? Vector3.one : parent.LossyScale();
                m_LocalScale = new Vector3(Div(ws.x, ps.x), Div(ws.y, ps.y), Div(ws.z, ps.z));
            }
            if (wasActive != m_GameObject.activeInHierarchy) m_GameObject.HierarchyActivityChanged(!wasActive);
        }

        public Vector3 InverseTransformPoint(Vector3 position)
        {
            Alive();
            Vector3 p = m_Parent == null ? position : m_Parent.InverseTransformPoint(position);
            p = Quaternion.Inverse(m_LocalRotation) * (p - m_LocalPosition);
            return new Vector3(Div(p.x, m_LocalScale.x), Div(p.y, m_LocalScale.y), Div(p.z, m_LocalScale.z));
        }

        internal void Detach()
        {
            if (m_Parent != null) m_Parent.m_Children.Remove(this);
            m_Parent = null;
        }

        // Local point of `parent`'s space to world: T R S of each ancestor, nearest first.
        static Vector3 TransformPointInternal(Vector3 p, Transform parent)
        {
            for (Transform a = parent; a != null; a = a.m_Parent)
                p = a.m_LocalRotation * Vector3.Scale(a.m_LocalScale, p) + a.m_LocalPosition;
            return p;
        }

        Vector3 LossyScale()
        {
            Vector3 s = m_LocalScale;
            for (Transform a = m_Parent; a != null; a = a.m_Parent) s = Vector3.Scale(a.m_LocalScale, s);
            return s;
        }

        static float Div(float a, float b) => b == 0f ? 0f : a / b;

        // Unity keeps transform rotations unit length; a NaN stays NaN (nothing here hides one).
        static Quaternion NormalizeFinite(Quaternion q)
        {
            float n = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
            return float.IsNaN(n) || float.IsInfinity(n) ? q : Quaternion.Normalize(q);
        }
    }

    public class UnityException : Exception
    {
        public UnityException(string message) : base(message) { }
    }

    public sealed class Camera : Behaviour
    {
        // The first enabled Camera tagged MainCamera; the facade has no tags: the first enabled Camera.
        public static Camera main
        {
            get
            {
                foreach (GameObject go in Player.Roots())
                {
                    Camera c = go.GetComponentInChildren<Camera>();
                    if (c != null && c.enabled) return c;
                }
                return null;
            }
        }
    }

    public class TextAsset : Object
    {
        byte[] m_Bytes = Array.Empty<byte>();

        public TextAsset() { }
        public TextAsset(string text) { m_Bytes = System.Text.Encoding.UTF8.GetBytes(text ?? ""); }
        internal static TextAsset FromBytes(byte[] bytes, string name) => new TextAsset { m_Bytes = bytes, name = name };

        public string text => System.Text.Encoding.UTF8.GetString(((TextAsset)Alive()).m_Bytes);
        public byte[] bytes => (byte[])((TextAsset)Alive()).m_Bytes.Clone();
    }

    public static class Time
    {
        internal static double s_Time;
        internal static float s_DeltaTime;
        internal static int s_FrameCount;

        public static double timeAsDouble => s_Time;
        public static float deltaTime => s_DeltaTime;
    }

    public static class Debug
    {
        public static void Log(object message, Object context) => Player.Log(LogType.Log, message?.ToString());
        public static void LogWarning(object message) => Player.Log(LogType.Warning, message?.ToString());
        public static void LogWarning(object message, Object context) => Player.Log(LogType.Warning, message?.ToString());
        public static void LogError(object message) => Player.Log(LogType.Error, message?.ToString());
        public static void LogError(object message, Object context) => Player.Log(LogType.Error, message?.ToString());
        public static void LogException(Exception exception, Object context) => Player.Log(LogType.Exception, exception?.ToString());
    }

    public class Application
    {
        public static event Events.UnityAction onBeforeRender;
        public static event Action quitting;
        internal static bool s_IsPlaying;
        public static string persistentDataPath => System.IO.Path.Combine(System.IO.Path.GetTempPath(), "geopose-facade-persistent");
        public static bool isPlaying => s_IsPlaying;

        internal static void InvokeOnBeforeRender() => onBeforeRender?.Invoke();
        internal static void InvokeQuitting() => quitting?.Invoke();
    }

    public abstract class PropertyAttribute : Attribute { }

    [AttributeUsage(AttributeTargets.Field, Inherited = true, AllowMultiple = false)]
    public class TooltipAttribute : PropertyAttribute
    {
        public TooltipAttribute(string tooltip) { }
    }

    [AttributeUsage(AttributeTargets.Field, Inherited = true, AllowMultiple = false)]
    public sealed class RangeAttribute : PropertyAttribute
    {
        public RangeAttribute(float min, float max) { }
    }

    [AttributeUsage(AttributeTargets.Class, AllowMultiple = false)]
    public sealed class AddComponentMenu : Attribute
    {
        public AddComponentMenu(string menuName) { }
    }

    [AttributeUsage(AttributeTargets.Class, Inherited = false)]
    public sealed class DisallowMultipleComponent : Attribute { }

    [AttributeUsage(AttributeTargets.Class)]
    public class DefaultExecutionOrder : Attribute
    {
        public DefaultExecutionOrder(int order) { m_Order = order; }
        readonly int m_Order;
        internal int Order => m_Order;
    }

    [AttributeUsage(AttributeTargets.Class, AllowMultiple = false)]
    public sealed class CreateAssetMenuAttribute : Attribute
    {
        public string menuName { get; set; }
        public string fileName { get; set; }
        public int order { get; set; }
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
    // NativeArray lives in UnityEngine.CoreModule (unlike NativeList): only in NGO overloads here.
    public struct NativeArray<T> : System.IDisposable where T : struct
    {
        public int Length => throw new System.NotImplementedException("compile-only facade");
        public void Dispose() => throw new System.NotImplementedException("compile-only facade");
    }

    public enum Allocator
    {
        Invalid = 0, None = 1, Temp = 2, TempJob = 3, Persistent = 4, AudioKernel = 5, Domain = 6, FirstUserIndex = 64,
    }
}
