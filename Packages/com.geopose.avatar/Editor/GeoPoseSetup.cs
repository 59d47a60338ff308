#if GEOPOSE_INFERENCE_ENGINE || GEOPOSE_SENTIS
using UnityEditor;
using UnityEngine;
#if GEOPOSE_INFERENCE_ENGINE
using Unity.InferenceEngine;
#elif GEOPOSE_SENTIS
using Unity.Sentis;
#endif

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

        /// <summary>Where the package's models are imported (as ModelAssets, by the inference package's ONNX importer).</summary>
        public const string ModelsFolder = "Packages/com.geopose.avatar/Runtime/Models/";

        /// <summary>Where <see cref="FindResourceSet"/> creates a resource set when the project has none.</summary>
        public const string DefaultResourceSetPath = "Assets/GeoPose Resources.asset";

        /// <summary>
        /// The first GeoPoseResourceSet in the project; when there is none, creates one at
        /// <see cref="DefaultResourceSetPath"/> pointing at the package's two models and its managed weights (an installed
        /// package is read-only, so the asset lives in the project). Null when the models are missing.
        /// </summary>
        public static GeoPoseResourceSet FindResourceSet()
        {
            foreach (string guid in AssetDatabase.FindAssets("t:GeoPoseResourceSet"))
            {
                var found = AssetDatabase.LoadAssetAtPath<GeoPoseResourceSet>(AssetDatabase.GUIDToAssetPath(guid));
                if (found != null) return found;
            }
            var windowed = AssetDatabase.LoadAssetAtPath<ModelAsset>(ModelsFolder + "geopose-windowed.onnx");
            var streaming = AssetDatabase.LoadAssetAtPath<ModelAsset>(ModelsFolder + "geopose-streaming.onnx");
            var weights = AssetDatabase.LoadAssetAtPath<TextAsset>(ModelsFolder + "geopose-weights.bytes");
            if (windowed == null && streaming == null && weights == null) return null;
            var set = ScriptableObject.CreateInstance<GeoPoseResourceSet>();
            set.windowedModel = windowed;
            set.streamingModel = streaming;
            set.managedWeights = weights;
            set.controllerPrior = AssetDatabase.LoadAssetAtPath<TextAsset>(ModelsFolder + GeoPose.Core.ControllerPrior.FileName);
            AssetDatabase.CreateAsset(set, DefaultResourceSetPath);
            AssetDatabase.SaveAssets();
            Debug.Log("GeoPose: created " + DefaultResourceSetPath + " with the package's models.", set);
            return set;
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
