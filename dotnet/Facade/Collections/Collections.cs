namespace Unity.Collections
{
    /// <summary>
    /// Stand-in for com.unity.collections' NativeList: only its identity matters here. NGO's
    /// FastBufferWriter.WriteBytesSafe has an overload taking it, so every caller of
    /// WriteBytesSafe must reference this assembly (CS0012 otherwise), as in Unity.
    /// </summary>
    public struct NativeList<T> where T : unmanaged { }
}
