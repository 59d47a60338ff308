using System.Runtime.CompilerServices;

// As in Unity, the engine's internals are shared with its own modules and packages' facades.
[assembly: InternalsVisibleTo("UnityEditor")]
[assembly: InternalsVisibleTo("Unity.InferenceEngine")]
[assembly: InternalsVisibleTo("Unity.Sentis")]
[assembly: InternalsVisibleTo("UnityEngine.TestRunner")]
[assembly: InternalsVisibleTo("UnityEngine.PhysicsModule")]
