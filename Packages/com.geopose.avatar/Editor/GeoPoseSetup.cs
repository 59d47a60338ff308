#if GEOPOSE_INFERENCE_ENGINE || GEOPOSE_SENTIS
using UnityEditor;
using UnityEngine;

namespace GeoPose.Avatar.Editor
{
    /// <summary>Menu items and helpers that add GeoPose to a rig and wire it.</summary>
    public static class GeoPoseSetup
    {
        const string AddMenu = "GameObject/GeoPose/Add GeoPose Avatar to Selected Rig";

        /// <summary>Adds GeoPoseAvatar (and a Transform tracker source) to the selected Humanoid and wires what it can find.</summary>
        [MenuItem(AddMenu, false, 20)]
        public static void AddToSelectedRig()
        {
            GameObject go = Selection.activeGameObject;
            if (go == null) return;
            var animator = go.GetComponentInChildren<Animator>();
            var avatar = go.GetComponent<GeoPoseAvatar>();
            if (avatar == null) avatar = Undo.AddComponent<GeoPoseAvatar>(go);
            Undo.RecordObject(avatar, "Wire GeoPose Avatar");
            if (avatar.animator == null) avatar.animator = animator;
            if (avatar.resources == null) avatar.resources = FindResourceSet();
            if (avatar.trackerSource == null) AddTransformSource(avatar);
            EditorUtility.SetDirty(avatar);
            if (animator == null || animator.avatar == null || !animator.avatar.isHuman)
                Debug.LogWarning("GeoPose: '" + go.name + "' has no Humanoid Animator; GeoPoseAvatar needs one.", go);
        }

        /// <summary>Enabled only when a GameObject is selected.</summary>
        [MenuItem(AddMenu, true)]
        public static bool CanAddToSelectedRig() => Selection.activeGameObject != null;

        /// <summary>The first GeoPoseResourceSet in the project or packages (null if none).</summary>
        public static GeoPoseResourceSet FindResourceSet()
        {
            foreach (string guid in AssetDatabase.FindAssets("t:GeoPoseResourceSet"))
            {
                var set = AssetDatabase.LoadAssetAtPath<GeoPoseResourceSet>(AssetDatabase.GUIDToAssetPath(guid));
                if (set != null) return set;
            }
            return null;
        }

        /// <summary>Adds a TransformTrackerSource beside the avatar, auto-finds the XR trackers and assigns it.</summary>
        public static TransformTrackerSource AddTransformSource(GeoPoseAvatar avatar)
        {
            var source = avatar.GetComponent<TransformTrackerSource>();
            if (source == null) source = Undo.AddComponent<TransformTrackerSource>(avatar.gameObject);
            Undo.RecordObject(source, "Find GeoPose trackers");
            if (!source.AutoFind()) Debug.LogWarning("GeoPose: trackers not all found (" + source.Problem + "); assign them on the Transform Tracker Source.", source);
            Undo.RecordObject(avatar, "Assign GeoPose tracker source");
            avatar.trackerSource = source;
            EditorUtility.SetDirty(source);
            EditorUtility.SetDirty(avatar);
            return source;
        }
    }
}
#endif
