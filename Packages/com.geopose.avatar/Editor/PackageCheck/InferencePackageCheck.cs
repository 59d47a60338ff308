using UnityEditor;
using UnityEngine;

namespace GeoPose.Avatar.Editor
{
    /// <summary>
    /// Reports a broken inference-package setup in the Console after every script reload. Its own
    /// assembly, with no references and no define constraints, so it compiles and speaks whatever is
    /// installed: no supported package (a warning: Managed backend only) or both (an error: nothing imports).
    /// </summary>
    [InitializeOnLoad]
    public static class InferencePackageCheck
    {
        /// <summary>The problem with the installed packages, or null.</summary>
        public static string Problem => InferencePackages.Problem(HasInferenceEngine, HasSentis, InferenceEngineSupported, SentisSupported);

        static InferencePackageCheck()
        {
            string problem = Problem;
            if (problem == InferencePackages.BothInstalled) Debug.LogError(problem);
            else if (problem != null) Debug.LogWarning(problem);
        }

        // The asmdef's versionDefines, as values (static readonly rather than const: every branch
        // of Problem stays compiled and warning-free whichever packages are installed).
#if GEOPOSE_HAS_INFERENCE_ENGINE
        static readonly bool HasInferenceEngine = true;
#else
        static readonly bool HasInferenceEngine = false;
#endif
#if GEOPOSE_HAS_SENTIS
        static readonly bool HasSentis = true;
#else
        static readonly bool HasSentis = false;
#endif
#if GEOPOSE_INFERENCE_ENGINE
        static readonly bool InferenceEngineSupported = true;
#else
        static readonly bool InferenceEngineSupported = false;
#endif
#if GEOPOSE_SENTIS
        static readonly bool SentisSupported = true;
#else
        static readonly bool SentisSupported = false;
#endif
    }
}
