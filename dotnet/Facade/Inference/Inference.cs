// One source, two assemblies: Unity.InferenceEngine (com.unity.ai.inference 2.2+) and Unity.Sentis
// (com.unity.sentis 2.0-2.1) have the same API under two namespaces (../VERIFIED.md).
using System;
using System.Collections.Generic;
using System.IO;
using GeoPose.Core;
using UnityEngine;

#if FACADE_SENTIS
namespace Unity.Sentis
#else
namespace Unity.InferenceEngine
#endif
{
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

    // An imported .onnx: the facade keeps its file (BEHAVIOUR.md, "Inference").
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
        internal string m_Path;
    }

    // The graph's input and output names read from the ONNX protobuf (ModelProto.graph = 7,
    // GraphProto.input = 11 / output = 12, ValueInfoProto.name = 1).
    public static class ModelLoader
    {
        public static Model Load(ModelAsset modelAsset)
        {
            if (modelAsset == null) throw new ArgumentNullException(nameof(modelAsset));
            string path = modelAsset.m_AssetPath;
            if (path == null || !File.Exists(path)) throw new FileNotFoundException("ModelAsset '" + modelAsset.name + "' has no file", path);
            byte[] b = File.ReadAllBytes(path);
            var model = new Model { m_Path = path };
            foreach (var (field, start, length) in Fields(b, 0, b.Length))
            {
                if (field != 7) continue;
                foreach (var (f, s, l) in Fields(b, start, start + length))
                {
                    if (f != 11 && f != 12) continue;
                    string name = null;
                    foreach (var (nf, ns, nl) in Fields(b, s, s + l)) if (nf == 1) name = System.Text.Encoding.UTF8.GetString(b, ns, nl);
                    if (f == 11) model.inputs.Add(new Model.Input { name = name });
                    else model.outputs.Add(new Model.Output { name = name });
                }
            }
            return model;
        }

        // The length-delimited fields of a protobuf message (field number, offset, length); others skipped.
        static IEnumerable<(int, int, int)> Fields(byte[] b, int at, int end)
        {
            while (at < end)
            {
                ulong key = Varint(b, ref at);
                int wire = (int)(key & 7);
                int field = (int)(key >> 3);
                switch (wire)
                {
                    case 0: Varint(b, ref at); break;
                    case 1: at += 8; break;
                    case 5: at += 4; break;
                    case 2:
                        int len = (int)Varint(b, ref at);
                        if (len < 0 || at + len > end) throw new InvalidDataException("not an ONNX model: field " + field + " overruns the message");
                        yield return (field, at, len);
                        at += len;
                        break;
                    default: throw new InvalidDataException("not an ONNX model: wire type " + wire);
                }
            }
        }

        static ulong Varint(byte[] b, ref int at)
        {
            ulong v = 0;
            for (int shift = 0; shift < 64; shift += 7)
            {
                if (at >= b.Length) throw new InvalidDataException("not an ONNX model: truncated");
                byte x = b[at++];
                v |= (ulong)(x & 0x7f) << shift;
                if ((x & 0x80) == 0) return v;
            }
            throw new InvalidDataException("not an ONNX model: bad varint");
        }
    }

    public struct TensorShape
    {
        internal readonly int m_D0, m_D1, m_D2, m_Rank;
        public TensorShape(int d0, int d1) { m_D0 = d0; m_D1 = d1; m_D2 = 1; m_Rank = 2; }
        public TensorShape(int d0, int d1, int d2) { m_D0 = d0; m_D1 = d1; m_D2 = d2; m_Rank = 3; }
        internal int length => m_D0 * m_D1 * m_D2;
    }

    public interface ITensorData : IDisposable
    {
        BackendType backendType { get; }
    }

    internal sealed class ArrayTensorData : ITensorData
    {
        public ArrayTensorData(BackendType backend) { backendType = backend; }
        public BackendType backendType { get; }
        public void Dispose() { }
    }

    public abstract class Tensor : IDisposable
    {
        internal ITensorData m_Data = new ArrayTensorData(BackendType.CPU);
        internal bool m_Disposed;
        public ITensorData dataOnBackend => m_Disposed ? null : m_Data;
        public void CompleteAllPendingOperations() { }
        public Tensor ReadbackAndClone() => CloneToCpu();
        internal abstract Tensor CloneToCpu();
        public void Dispose() { m_Disposed = true; }
    }

    public class Tensor<T> : Tensor where T : unmanaged
    {
        internal readonly T[] m_Values;
        internal readonly TensorShape m_Shape;

        public Tensor(TensorShape shape, bool clearOnInit = true) { m_Shape = shape; m_Values = new T[shape.length]; }

        // Upload(T[]) copies srcData.Length elements (TensorGeneric.cs).
        public void Upload(T[] srcData)
        {
            if (srcData.Length > m_Values.Length) throw new ArgumentException("the data is larger than the tensor");
            Array.Copy(srcData, m_Values, srcData.Length);
        }

        public new Tensor<T> ReadbackAndClone() => (Tensor<T>)CloneToCpu();
        internal override Tensor CloneToCpu()
        {
            var t = new Tensor<T>(m_Shape);
            Array.Copy(m_Values, t.m_Values, m_Values.Length);
            return t;
        }

        // Unity throws unless the data is on the CPU with its jobs complete (Tensor.cs).
        public ReadOnlySpan<T> AsReadOnlySpan()
        {
            if (m_Disposed || m_Data.backendType != BackendType.CPU) throw new InvalidOperationException("Tensor data is not on the CPU: call ReadbackAndClone");
            return m_Values;
        }
    }

    // Runs the graph on Runtime/Core's ManagedPoseModel with the geopose-weights.bytes beside the
    // .onnx (the same network: ManagedVsOrtTests), one backend per batch size, created on first use.
    public class Worker : IDisposable
    {
        readonly Model m_Model;
        readonly BackendType m_Backend;
        readonly bool m_Streaming;
        readonly ManagedPoseModel[] m_Models = new ManagedPoseModel[65];
        readonly Tensor<float>[][] m_Outputs = new Tensor<float>[65][];
        PoseWeights m_Weights;
        Tensor<float> m_X, m_H, m_C;
        int m_Batch;

        public Worker(Model model, BackendType backendType)
        {
            m_Model = model ?? throw new ArgumentNullException(nameof(model));
            m_Backend = backendType;
            foreach (var i in model.inputs) if (i.name == ModelShape.InputH) m_Streaming = true;
        }

        public void SetInput(string name, Tensor input)
        {
            var t = input as Tensor<float> ?? throw new ArgumentException("the GeoPose graphs take float tensors", nameof(input));
            if (name == ModelShape.InputX) m_X = t;
            else if (name == ModelShape.InputH) m_H = t;
            else if (name == ModelShape.InputC) m_C = t;
            else throw new ArgumentException("the model has no input '" + name + "'");
        }

        public void Schedule()
        {
            if (m_X == null) throw new InvalidOperationException("input '" + ModelShape.InputX + "' not set");
            int batch = m_X.m_Shape.m_D0;
            if (batch < 1 || batch >= m_Models.Length) throw new ArgumentOutOfRangeException(nameof(batch));
            ManagedPoseModel model = m_Models[batch];
            if (model == null)
            {
                if (m_Weights == null) m_Weights = PoseWeights.Read(Path.Combine(Path.GetDirectoryName(m_Model.m_Path), "geopose-weights.bytes"));
                m_Models[batch] = model = new ManagedPoseModel(m_Weights, m_Streaming ? PoseModelKind.Streaming : PoseModelKind.Windowed, batch);
                m_Outputs[batch] = new[]
                {
                    Output(new TensorShape(batch, ModelShape.OutputSize)),
                    Output(new TensorShape(ModelShape.Layers, batch, ModelShape.Hidden)),
                    Output(new TensorShape(ModelShape.Layers, batch, ModelShape.Hidden)),
                };
            }
            Tensor<float>[] o = m_Outputs[batch];
            if (m_Streaming)
            {
                if (m_H == null || m_C == null) throw new InvalidOperationException("inputs h and c not set");
                model.RunStreaming(batch, m_X.m_Values, m_H.m_Values, m_C.m_Values, o[0].m_Values, o[1].m_Values, o[2].m_Values);
            }
            else model.RunWindowed(batch, m_X.m_Values, o[0].m_Values);
            m_Batch = batch;
        }

        Tensor<float> Output(TensorShape shape)
        {
            var t = new Tensor<float>(shape);
            t.m_Data = new ArrayTensorData(m_Backend == BackendType.CPU ? BackendType.CPU : m_Backend);
            return t;
        }

        public Tensor PeekOutput(string name)
        {
            Tensor<float>[] o = m_Batch > 0 ? m_Outputs[m_Batch] : null;
            if (o == null) return null;
            if (name == ModelShape.OutputY) return o[0];
            if (m_Streaming && name == ModelShape.OutputH) return o[1];
            if (m_Streaming && name == ModelShape.OutputC) return o[2];
            throw new ArgumentException("the model has no output '" + name + "'");
        }

        public void Dispose()
        {
            foreach (var m in m_Models) m?.Dispose();
        }
    }
}
