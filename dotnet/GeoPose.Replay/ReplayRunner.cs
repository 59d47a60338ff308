using System;
using System.Collections.Generic;
using System.Diagnostics;
using System.IO;
using GeoPose.Core;
using GeoPose.OnnxRuntime;

namespace GeoPose.Replay
{
    /// <summary>The generated motion of one replay: per input frame, the pose and the time it took.</summary>
    public sealed class ReplayResult
    {
        /// <summary>Which graph produced it.</summary>
        public PoseModelKind Kind;
        /// <summary>The skeleton the poses are built on.</summary>
        public Skeleton Skeleton;
        /// <summary>Positions per frame [frames][22], Unity tracking space.</summary>
        public Vec3[][] Positions;
        /// <summary>Global rotations per frame [frames][18].</summary>
        public Mat3[][] Rotations;
        /// <summary>Seconds spent in Submit + Update per frame (frame math + inference + decode + FK).</summary>
        public double[] FrameSeconds;
        /// <summary>Frames whose pose was held (model output unusable or nothing tracked yet).</summary>
        public int HeldFrames;
        /// <summary>Frames whose positions contained a NaN or infinity (must be 0).</summary>
        public int NonFiniteFrames;
        /// <summary>Pipeline counters at the end.</summary>
        public PipelineStats Stats;

        /// <summary>Frames replayed.</summary>
        public int Frames => Positions.Length;
    }

    /// <summary>Backend names for the command line.</summary>
    public static class Backends
    {
        /// <summary>ManagedPoseModel (Runtime/Core, plain C#).</summary>
        public const string Managed = "managed";
        /// <summary>OrtPoseModel (ONNX Runtime CPU).</summary>
        public const string OnnxRuntime = "onnxruntime";
    }

    /// <summary>Replays tracker frames through Core's <see cref="PosePipeline"/> on either backend.</summary>
    public static class ReplayRunner
    {
        /// <summary>
        /// Pipeline settings that pass the model's output straight through (no smoothing filter), as the
        /// Python metrics assume.
        /// </summary>
        public static PipelineSettings PassThrough() => new PipelineSettings { Smoothing = false, InputSmoothing = false };

        /// <summary>Reads a tracker CSV; bad rows become lost-tracking frames and are listed in errors.</summary>
        public static List<TrackerFrame> ReadCsv(string path, List<TrackerCsvError> errors = null)
        {
            if (!File.Exists(path)) throw new FileNotFoundException("tracker recording not found: " + path, path);
            using var reader = new StreamReader(path);
            return TrackerCsvReader.ReadAll(reader, path, errors);
        }

        /// <summary>Replays frames through a pipeline on the given model (one Push per frame, timed).</summary>
        public static ReplayResult Run(IPoseModel model, Skeleton skeleton, IReadOnlyList<TrackerFrame> frames, PipelineSettings settings = null)
        {
            int n = frames.Count;
            var r = new ReplayResult
            {
                Kind = model.Kind, Skeleton = skeleton,
                Positions = new Vec3[n][], Rotations = new Mat3[n][], FrameSeconds = new double[n],
            };
            using var pipeline = new PosePipeline(model, skeleton, 1, settings ?? PassThrough());
            for (int i = 0; i < n; i++)
            {
                TrackerFrame f = frames[i];
                long t0 = Stopwatch.GetTimestamp();
                AvatarPose pose = pipeline.Push(f);
                long t1 = Stopwatch.GetTimestamp();
                r.FrameSeconds[i] = (t1 - t0) / (double)Stopwatch.Frequency;
                r.Positions[i] = (Vec3[])pose.Positions.Clone();
                r.Rotations[i] = (Mat3[])pose.GlobalMatrices.Clone();
                if (pose.Held) r.HeldFrames++;
                foreach (Vec3 p in pose.Positions) if (!p.IsFinite) { r.NonFiniteFrames++; break; }
            }
            r.Stats = pipeline.Stats;
            return r;
        }

        /// <summary>Loads the ONNX model of a kind (the shipped Runtime/Models one by default) into ONNX Runtime and replays.</summary>
        public static ReplayResult Run(PoseModelKind kind, Skeleton skeleton, IReadOnlyList<TrackerFrame> frames, string modelPath = null, PipelineSettings settings = null)
        {
            using var model = OrtPoseModel.Load(modelPath ?? RepoPaths.ModelFor(kind));
            if (model.Kind != kind) throw new InvalidDataException(model.Path + " is a " + model.Kind + " model, expected " + kind);
            return Run(model, skeleton, frames, settings);
        }

        /// <summary>
        /// Opens a backend by name: "managed" (ManagedPoseModel on geopose-weights.bytes in
        /// <paramref name="modelDir"/>) or "onnxruntime" (OrtPoseModel on the kind's .onnx there).
        /// </summary>
        public static IPoseModel Open(string backend, PoseModelKind kind, string modelDir = null, int maxBatch = 1)
        {
            modelDir = modelDir ?? RepoPaths.Models;
            switch (backend)
            {
                case Backends.Managed:
                    return ManagedPoseModel.Load(Path.Combine(modelDir, RepoPaths.WeightsFileName), kind, maxBatch);
                case Backends.OnnxRuntime:
                    var m = OrtPoseModel.Load(Path.Combine(modelDir, RepoPaths.ModelFileName(kind)), maxBatch);
                    if (m.Kind != kind) { m.Dispose(); throw new InvalidDataException(m.Path + " is a " + m.Kind + " model, expected " + kind); }
                    return m;
                default:
                    throw new ArgumentException("unknown backend '" + backend + "': use " + Backends.Managed + " or " + Backends.OnnxRuntime);
            }
        }

        /// <summary>Percentile (0..100) of a series, nearest rank.</summary>
        public static double Percentile(double[] values, double p)
        {
            var s = (double[])values.Clone();
            Array.Sort(s);
            int k = (int)Math.Ceiling(p / 100.0 * s.Length) - 1;
            return s[Math.Clamp(k, 0, s.Length - 1)];
        }
    }
}
