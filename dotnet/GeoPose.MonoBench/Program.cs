using System;
using System.Collections.Generic;
using System.Diagnostics;
using System.Globalization;
using System.IO;
using GeoPose.Core;

namespace GeoPose.MonoBench
{
    // The avatar driver's frame (Submit + Update: guard, resample, the managed network, decode, FK,
    // smoothing, the rig solve) over a recording, timed in whatever runtime runs this file: the same
    // source and the same netstandard2.1 build of Runtime/Core (the IL Unity compiles) under .NET and
    // under Mono, which Unity's Editor and Mono players use. Kept to C# 6, which Mono's mcs compiles.
    // Usage: GeoPose.MonoBench <geopose-weights.bytes> <recording.csv> <streaming|windowed> <seconds>
    public static class Program
    {
        public static int Main(string[] args)
        {
            if (args.Length != 4)
            {
                Console.Error.WriteLine("usage: GeoPose.MonoBench <weights> <recording.csv> <streaming|windowed> <seconds>");
                return 2;
            }
            PoseModelKind kind = args[2] == "windowed" ? PoseModelKind.Windowed : PoseModelKind.Streaming;
            double seconds = double.Parse(args[3], CultureInfo.InvariantCulture);
            List<TrackerFrame> frames;
            using (var r = new StreamReader(args[1])) frames = TrackerCsvReader.ReadAll(r, args[1]);
            var settings = new AvatarDriverSettings { ApplyDeviceOffsets = false };
            var model = new ManagedPoseModel(PoseWeights.Read(args[0]), kind, 1);
            string failure = Probe(model);
            if (failure != null)
            {
                Console.Error.WriteLine("GeoPose.MonoBench: the model fails in this runtime: " + failure);
                return 1;
            }
            using (var driver = new AvatarDriver(model, RigDescription.Canonical(), settings, 1, true))
            {
                int next = 0;
                double offset = 0.0, span = frames[frames.Count - 1].Time - frames[0].Time + 1.0 / 60.0;
                Func<int, long> run = n =>
                {
                    var sw = Stopwatch.StartNew();
                    for (int i = 0; i < n; i++)
                    {
                        TrackerFrame f = frames[next];
                        f.Time += offset;                      // the recording again, later: a clock that keeps advancing
#if __MonoCS__
                        driver.Submit(0, ref f);               // mcs reads an `in` parameter as `ref`
#else
                        driver.Submit(0, f);
#endif
                        driver.Update();
                        if (++next == frames.Count) { next = 0; offset += span; }
                    }
                    return sw.ElapsedTicks;
                };
                run(Math.Min(frames.Count, 240));               // warm-up: JIT, caches, calibration
                int batch = 1;
                while (run(batch) < Stopwatch.Frequency / 20) batch *= 2;   // batches of about 50 ms
                var ms = new List<double>();
                var total = Stopwatch.StartNew();
                while (total.Elapsed.TotalSeconds < seconds || ms.Count < 5)
                    ms.Add(run(batch) * 1000.0 / Stopwatch.Frequency / batch);
                ms.Sort();
                // What the frames computed, so that a runtime which fails inside the model (the
                // pipeline then holds the last pose, cheaply) cannot pass for a fast one: the model
                // calls and errors, and the pose of the recording's last frame from a fresh driver.
                PipelineStats stats = driver.Stats;
                string runtime = Type.GetType("Mono.Runtime") != null ? "mono" : "dotnet";
                Console.WriteLine(string.Format(CultureInfo.InvariantCulture,
                    "{{\"runtime\": \"{0}\", \"version\": \"{1}\", \"mode\": \"{2}\", \"ms_per_frame_median\": {3:R}, \"ms_per_frame_min\": {4:R}, \"batches\": {5}, \"frames_per_batch\": {6}, \"model_calls\": {7}, \"model_errors\": {8}, \"last_eye_point\": {9}}}",
                    runtime, Version(), args[2], ms[ms.Count / 2], ms[0], ms.Count, batch, stats.ModelCalls, stats.ModelErrors, Once(frames, kind, args[0])));
            }
            return 0;
        }

        // One model call outside the pipeline, which would catch the exception and hold the pose.
        static string Probe(ManagedPoseModel model)
        {
            var x = new float[model.Constants.FeatureSize * ModelShape.Window];
            var y = new float[ModelShape.OutputSize];
            var h = new float[ModelShape.StateSize(1)];
            try
            {
                if (model.Kind == PoseModelKind.Windowed) model.RunWindowed(1, x, y);
                else model.RunStreaming(1, new float[model.Constants.FeatureSize], h, h, y, new float[h.Length], new float[h.Length]);
                return null;
            }
            catch (Exception e) { return e.ToString(); }
        }

        static string Once(List<TrackerFrame> frames, PoseModelKind kind, string weights)
        {
            var model = new ManagedPoseModel(PoseWeights.Read(weights), kind, 1);
            using (var driver = new AvatarDriver(model, RigDescription.Canonical(), new AvatarDriverSettings { ApplyDeviceOffsets = false }, 1, true))
            {
                for (int i = 0; i < frames.Count; i++)
                {
                    TrackerFrame f = frames[i];
#if __MonoCS__
                    driver.Submit(0, ref f);
#else
                    driver.Submit(0, f);
#endif
                    driver.Update();
                }
                Vec3 e = driver.Output(0).EyePoint;
                return string.Format(CultureInfo.InvariantCulture, "[{0:R}, {1:R}, {2:R}]", e.X, e.Y, e.Z);
            }
        }

        static string Version()
        {
            Type mono = Type.GetType("Mono.Runtime");
            if (mono != null)
            {
                var display = mono.GetMethod("GetDisplayName", System.Reflection.BindingFlags.NonPublic | System.Reflection.BindingFlags.Static);
                if (display != null) return ((string)display.Invoke(null, null)).Split(' ')[0];
            }
            return Environment.Version.ToString();
        }
    }
}
