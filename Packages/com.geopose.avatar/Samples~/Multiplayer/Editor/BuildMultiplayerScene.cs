#if GEOPOSE_INFERENCE_ENGINE || GEOPOSE_SENTIS
using UnityEditor;
using UnityEngine;

namespace GeoPose.Avatar.Samples.Multiplayer.Editor
{
    /// <summary>
    /// Builds the sample's scene content in the open scene: a "GeoPose Multiplayer Sample" object
    /// wired to the package's resource set and the sample's bundled recordings. The avatars
    /// themselves are procedural and created when Play starts, so the sample ships no scene YAML.
    /// </summary>
    public static class BuildMultiplayerScene
    {
        /// <summary>GeoPose > Samples > Build Multiplayer Scene.</summary>
        [MenuItem("GeoPose/Samples/Build Multiplayer Scene")]
        public static void Build()
        {
            var go = new GameObject("GeoPose Multiplayer Sample");
            Undo.RegisterCreatedObjectUndo(go, "Build GeoPose Multiplayer Scene");
            var sample = go.AddComponent<MultiplayerSample>();
            sample.resources = GeoPose.Avatar.Editor.GeoPoseSetup.FindResourceSet();
            var found = new System.Collections.Generic.List<TextAsset>();
            foreach (string guid in AssetDatabase.FindAssets("t:TextAsset"))
            {
                string path = AssetDatabase.GUIDToAssetPath(guid);
                if (!path.Replace('\\', '/').Contains("/Multiplayer/Recordings/") || !path.EndsWith(".csv")) continue;
                var asset = AssetDatabase.LoadAssetAtPath<TextAsset>(path);
                if (asset != null) found.Add(asset);
            }
            sample.recordings = found.ToArray();
            EditorUtility.SetDirty(sample);
            Selection.activeGameObject = go;
            if (sample.resources == null)
                Debug.LogWarning("GeoPose: no GeoPoseResourceSet found; assign one on the Multiplayer Sample.", sample);
            if (found.Count == 0)
                Debug.Log("GeoPose: no recordings found under .../Multiplayer/Recordings/; the loopback players will replay synthetic motion.", sample);
        }
    }
}
#endif
