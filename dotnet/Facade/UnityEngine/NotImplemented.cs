namespace UnityEngine.Internal.Facade
{
    /// The facade is compiled against, never run.
    internal static class F
    {
        internal static System.NotImplementedException X() => new System.NotImplementedException("compile-only Unity facade");
    }
}
