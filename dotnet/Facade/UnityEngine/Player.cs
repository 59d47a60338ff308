using System;
using System.Collections.Generic;
using System.Reflection;

namespace UnityEngine.Internal.Facade
{
    /// <summary>
    /// The facade's scene and player loop (BEHAVIOUR.md, "Frame loop"): never part of Unity's API,
    /// used only by the harness that runs the package's tests. A frame is <see cref="BeginFrame"/>
    /// (time, Start, Update), the coroutine step a [UnityTest] makes there, then <see cref="EndFrame"/>
    /// (LateUpdate, Application.onBeforeRender, the Destroy calls of the frame).
    /// </summary>
    public static class Player
    {
        static readonly List<GameObject> s_Roots = new List<GameObject>();
        static readonly List<MonoBehaviour> s_Behaviours = new List<MonoBehaviour>();
        static readonly List<Object> s_PendingDestroy = new List<Object>();
        static readonly List<(LogType Type, string Message)> s_Log = new List<(LogType, string)>();
        static int s_Serial;

        /// <summary>Seconds per frame (Time.captureDeltaTime's role): a fixed step keeps runs reproducible.</summary>
        public static float FrameStep = 1f / 90f;

        /// <summary>Messages logged since <see cref="ClearLog"/>.</summary>
        public static IReadOnlyList<(LogType Type, string Message)> Logged => s_Log;

        /// <summary>Forgets the logged messages.</summary>
        public static void ClearLog() => s_Log.Clear();

        /// <summary>Application.isPlaying from now on (PlayMode); the clock starts at 0.</summary>
        public static void EnterPlayMode()
        {
            Application.s_IsPlaying = true;
            Time.s_Time = 0; Time.s_DeltaTime = 0f; Time.s_FrameCount = 0;
        }

        /// <summary>Leaves Play mode: every object in the scene is destroyed, as Unity unloads the play scene.</summary>
        public static void ExitPlayMode()
        {
            Application.InvokeQuitting();
            foreach (GameObject go in s_Roots.ToArray()) Object.DestroyImmediate(go);
            s_PendingDestroy.Clear();
            Application.s_IsPlaying = false;
        }

        /// <summary>Advances the clock, then Start (for behaviours that have not started) and Update, in execution order.</summary>
        public static void BeginFrame()
        {
            Time.s_DeltaTime = FrameStep;
            Time.s_Time += FrameStep;
            Time.s_FrameCount++;
            if (!Application.isPlaying) return;
            foreach (MonoBehaviour mb in Ordered())
            {
                if (mb.m_Started || !mb.isActiveAndEnabled) continue;
                mb.m_Started = true;
                Messages.Send(mb, Messages.Start);
            }
            foreach (MonoBehaviour mb in Ordered())
                if (mb.m_Started && mb.isActiveAndEnabled) Messages.Send(mb, Messages.Update);
        }

        /// <summary>LateUpdate in execution order, Application.onBeforeRender, then the objects Destroy scheduled this frame.</summary>
        public static void EndFrame()
        {
            if (Application.isPlaying)
                foreach (MonoBehaviour mb in Ordered())
                    if (mb.m_Started && mb.isActiveAndEnabled) Messages.Send(mb, Messages.LateUpdate);
            Application.InvokeOnBeforeRender();
            FlushDestroy();
        }

        /// <summary>One whole frame.</summary>
        public static void Frame()
        {
            BeginFrame();
            EndFrame();
        }

        /// <summary>Destroys what Object.Destroy scheduled (the end of the frame in Unity).</summary>
        public static void FlushDestroy()
        {
            while (s_PendingDestroy.Count > 0)
            {
                Object o = s_PendingDestroy[0];
                s_PendingDestroy.RemoveAt(0);
                o.m_DestroyScheduled = false;
                Object.DestroyImmediate(o);
            }
        }

        internal static void ScheduleDestroy(Object o)
        {
            if (o.m_DestroyScheduled) return;
            o.m_DestroyScheduled = true;
            s_PendingDestroy.Add(o);
        }

        // DefaultExecutionOrder first, then the order the components were added.
        static MonoBehaviour[] Ordered()
        {
            var list = s_Behaviours.ToArray();
            Array.Sort(list, (a, b) =>
            {
                int c = OrderOf(a.GetType()).CompareTo(OrderOf(b.GetType()));
                return c != 0 ? c : a.m_Serial.CompareTo(b.m_Serial);
            });
            return list;
        }

        static int OrderOf(Type t)
        {
            var a = (DefaultExecutionOrder)Attribute.GetCustomAttribute(t, typeof(DefaultExecutionOrder), true);
            return a != null ? a.Order : 0;
        }

        internal static IEnumerable<GameObject> Roots() => s_Roots.ToArray();
        internal static void AddRoot(GameObject go) { if (!s_Roots.Contains(go)) s_Roots.Add(go); }
        internal static void RemoveRoot(GameObject go) => s_Roots.Remove(go);
        internal static void Register(MonoBehaviour mb) => s_Behaviours.Add(mb);
        internal static void Forget(Component c) { if (c is MonoBehaviour mb) s_Behaviours.Remove(mb); }
        internal static int NextSerial() => ++s_Serial;

        internal static void Log(LogType type, string message)
        {
            s_Log.Add((type, message));
            if (type != LogType.Log) Console.WriteLine("[" + type + "] " + message);
        }
    }

    /// <summary>Unity's messages, found by name on the script's type (any access), as the engine does.</summary>
    internal static class Messages
    {
        internal const string Awake = "Awake", OnEnable = "OnEnable", Start = "Start", Update = "Update",
            LateUpdate = "LateUpdate", OnDisable = "OnDisable", OnDestroy = "OnDestroy";

        static readonly Dictionary<(Type, string), MethodInfo> s_Methods = new Dictionary<(Type, string), MethodInfo>();

        internal static void Send(Object target, string message)
        {
            MethodInfo m = Find(target.GetType(), message);
            if (m == null) return;
            try { m.Invoke(target, null); }
            catch (TargetInvocationException e) { Debug.LogException(e.InnerException, target); } // logged, the loop goes on
        }

        static MethodInfo Find(Type type, string message)
        {
            if (s_Methods.TryGetValue((type, message), out MethodInfo m)) return m;
            for (Type t = type; t != null && m == null && t != typeof(MonoBehaviour) && t != typeof(ScriptableObject); t = t.BaseType)
                m = t.GetMethod(message, BindingFlags.Instance | BindingFlags.Public | BindingFlags.NonPublic | BindingFlags.DeclaredOnly, null, Type.EmptyTypes, null);
            s_Methods[(type, message)] = m;
            return m;
        }
    }
}
