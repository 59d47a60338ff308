// One source, two assemblies: Unity.InferenceEngine (com.unity.ai.inference 2.2+) and Unity.Sentis
// (com.unity.sentis 2.0-2.1) have the same API under two namespaces (../VERIFIED.md).
using System;
using System.Collections.Generic;
using UnityEngine;

#if FACADE_SENTIS
namespace Unity.Sentis
#else
namespace Unity.InferenceEngine
#endif
{
    internal static class F
    {
        internal static NotImplementedException X() => new NotImplementedException("compile-only inference facade");
    }

    public enum DeviceType
    {
        GPU = 1 << 8,
        CPU = 1 << 9,
    }

    public enum BackendType
    {
        GPUCompute = 0 | DeviceType.GPU,
        GPUPixel = 1 | DeviceType.GPU,
        CPU = 0 | DeviceType.CPU,
    }

    public class ModelAsset : ScriptableObject { }

    public class Model
    {
        public struct Input
        {
            public string name;
        }

        public struct Output
        {
            public string name;
        }

        public List<Input> inputs = new List<Input>();
        public List<Output> outputs = new List<Output>();
    }

    public static class ModelLoader
    {
        public static Model Load(ModelAsset modelAsset) => throw F.X();
    }

    public struct TensorShape
    {
        public TensorShape(int d0, int d1) => throw F.X();
        public TensorShape(int d0, int d1, int d2) => throw F.X();
    }

    public interface ITensorData : IDisposable
    {
        BackendType backendType { get; }
    }

    public abstract class Tensor : IDisposable
    {
        public ITensorData dataOnBackend => throw F.X();
        public void CompleteAllPendingOperations() => throw F.X();
        public Tensor ReadbackAndClone() => throw F.X();
        public void Dispose() => throw F.X();
    }

    public class Tensor<T> : Tensor where T : unmanaged
    {
        public Tensor(TensorShape shape, bool clearOnInit = true) => throw F.X();
        public void Upload(T[] srcData) => throw F.X();
        public new Tensor<T> ReadbackAndClone() => throw F.X();
        public ReadOnlySpan<T> AsReadOnlySpan() => throw F.X();
    }

    public class Worker : IDisposable
    {
        public Worker(Model model, BackendType backendType) => throw F.X();
        public void SetInput(string name, Tensor input) => throw F.X();
        public void Schedule() => throw F.X();
        public Tensor PeekOutput(string name) => throw F.X();
        public void Dispose() => throw F.X();
    }
}
