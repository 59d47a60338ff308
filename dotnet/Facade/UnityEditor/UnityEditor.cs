using System;
using UnityEngine;
using Object = UnityEngine.Object;

namespace UnityEditor
{
    internal static class F
    {
        internal static NotImplementedException X() => new NotImplementedException("compile-only UnityEditor facade");
    }

    [AttributeUsage(AttributeTargets.Class, AllowMultiple = true, Inherited = false)]
    public sealed class CustomEditor : Attribute
    {
        public CustomEditor(Type inspectedType) => throw F.X();
    }

    [AttributeUsage(AttributeTargets.Method, AllowMultiple = true)]
    public sealed class MenuItem : Attribute
    {
        public MenuItem(string itemName) => throw F.X();
        public MenuItem(string itemName, bool isValidateFunction) => throw F.X();
        public MenuItem(string itemName, bool isValidateFunction, int priority) => throw F.X();
    }

    public class Editor : UnityEngine.ScriptableObject
    {
        public Object target { get => throw F.X(); set => throw F.X(); }
        public virtual void OnInspectorGUI() => throw F.X();
        public bool DrawDefaultInspector() => throw F.X();
    }

    public enum MessageType
    {
        None = 0, Info = 1, Warning = 2, Error = 3,
    }

    public class EditorGUILayout
    {
        public static void HelpBox(string message, MessageType type) => throw F.X();
        public static void LabelField(string label, string label2, params GUILayoutOption[] options) => throw F.X();
    }

    public sealed class Selection
    {
        public static GameObject activeGameObject { get => throw F.X(); set => throw F.X(); }
    }

    public class Undo
    {
        public static void RecordObject(Object objectToUndo, string name) => throw F.X();
        public static T AddComponent<T>(GameObject gameObject) where T : Component => throw F.X();
        public static void RegisterCreatedObjectUndo(Object objectToUndo, string name) => throw F.X();
    }

    public sealed class EditorUtility
    {
        public static void SetDirty(Object target) => throw F.X();
    }

    /// <summary>UnityEditor.AssetPostprocessor: subclasses receive the static OnPostprocessAllAssets message (compile check only).</summary>
    public class AssetPostprocessor { }

    public sealed class AssetDatabase
    {
        public static string[] FindAssets(string filter) => throw F.X();
        public static string GUIDToAssetPath(string guid) => throw F.X();
        // Paths are relative to the project folder, the Editor's working directory; one instance
        // per asset and type, as Unity returns the same object each time; null when there is no file.
        public static T LoadAssetAtPath<T>(string assetPath) where T : Object
        {
            string full = System.IO.Path.GetFullPath(assetPath);
            if (!System.IO.File.Exists(full)) return null;
            if (s_Loaded.TryGetValue((full, typeof(T)), out Object o) && o != null) return (T)o;
            string name = System.IO.Path.GetFileNameWithoutExtension(full);
            Object asset;
            if (typeof(T).IsAssignableFrom(typeof(TextAsset))) asset = TextAsset.FromBytes(System.IO.File.ReadAllBytes(full), name);
            else if (typeof(ScriptableObject).IsAssignableFrom(typeof(T)) && !typeof(T).IsAbstract) asset = (Object)Activator.CreateInstance(typeof(T), true);
            else return null;
            asset.name = name;
            asset.m_AssetPath = full;
            s_Loaded[(full, typeof(T))] = asset;
            return (T)asset;
        }

        static readonly System.Collections.Generic.Dictionary<(string, Type), Object> s_Loaded = new System.Collections.Generic.Dictionary<(string, Type), Object>();
        public static void CreateAsset(Object asset, string path) => throw F.X();
        public static void SaveAssets() => throw F.X();
    }

    [AttributeUsage(AttributeTargets.Class)]
    public class InitializeOnLoadAttribute : Attribute { }

    public sealed class EditorApplication
    {
        public static bool isPlaying { get => Application.isPlaying; set => throw F.X(); }
    }
}
