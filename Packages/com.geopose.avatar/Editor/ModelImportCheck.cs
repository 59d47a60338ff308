using GeoPose.Core;
using UnityEditor;
using UnityEngine;

namespace GeoPose.Avatar.Editor
{
    /// <summary>
    /// Checks every imported model file (<c>.onnx</c>, <c>.bytes</c>) in a folder that holds
    /// <c>geopose-models.sha256</c> against it and logs a Console error naming the file when it is
    /// not listed or does not match: in a player the imported assets have no file to hash, so the
    /// Editor is where a damaged or swapped model is caught (Documentation~/conventions.md).
    /// </summary>
    sealed class ModelImportCheck : AssetPostprocessor
    {
        static void OnPostprocessAllAssets(string[] importedAssets, string[] deletedAssets, string[] movedAssets, string[] movedFromAssetPaths)
        {
            foreach (string path in importedAssets)
            {
                // Path.GetFullPath resolves an asset path under Packages/ to the package's folder
                string problem = ModelChecksums.ProblemOfFile(System.IO.Path.GetFullPath(path));
                if (problem != null) Debug.LogError("GeoPose: " + problem);
            }
        }
    }
}
