using System;
using System.Buffers.Binary;
using System.Collections.Generic;
using System.IO;
using System.Text;
using System.Text.Json;
using GeoPose.Core;

namespace GeoPose.Replay
{
    /// <summary>
    /// What one mode's page needs beyond its BVH, gathered during the replay in compact arrays: per
    /// BVH sample the trackers as the driver saw them, the eye and wrist targets and the ground truth;
    /// per input frame the measures of the timeline (doubles, so the page sums them as summary.json does). Positions are right-handed like the BVH (z
    /// negated from Unity's) and quantized to <see cref="ReplayViewer.PositionStep"/>.
    /// </summary>
    public sealed class ViewerTrack
    {
        /// <summary>Int16 values per sample: HMD, left and right controller (position and quaternion each), then the three targets.</summary>
        public const int TrackerValues = 3 * 7 + 3 * 3;

        internal readonly List<double> Time = new List<double>(), LeftSole = new List<double>(), RightSole = new List<double>(),
            EyeError = new List<double>(), LeftHandError = new List<double>(), RightHandError = new List<double>();
        internal readonly List<byte> Standing = new List<byte>();
        internal readonly List<short> Trackers = new List<short>(), Truth = new List<short>();
        internal long Samples;
        internal readonly bool HasTruth;

        /// <summary>
        /// The longest replay a page is written for, seconds: about 270 bytes a frame are kept for it
        /// (a 10-minute 90 Hz page is about 40 MiB), so a longer one stops collecting and gets no page.
        /// </summary>
        public const double MaxSeconds = 1200;
        /// <summary>Whether the replay ran past <see cref="MaxSeconds"/> (nothing kept, no page).</summary>
        public bool TooLong { get; private set; }

        /// <summary>A track for a replay with or without a ground truth.</summary>
        public ViewerTrack(bool hasTruth) { HasTruth = hasTruth; }

        /// <summary>
        /// After an input frame: its measures (the timeline) and, for every BVH sample it produced
        /// (until <paramref name="bvhFrames"/> samples), the trackers, targets and truth (null: none now).
        /// </summary>
        public void Add(long bvhFrames, double time, in TrackerFrame trackers, in AvatarMetrics.FrameValues m, Vec3[] truth)
        {
            if (TooLong) return;
            if (time > MaxSeconds)
            {
                TooLong = true;
                foreach (var l in new[] { Time, LeftSole, RightSole, EyeError, LeftHandError, RightHandError }) { l.Clear(); l.TrimExcess(); }
                Standing.Clear(); Standing.TrimExcess(); Trackers.Clear(); Trackers.TrimExcess(); Truth.Clear(); Truth.TrimExcess();
                return;
            }
            Time.Add(time);
            LeftSole.Add(m.LeftSole); RightSole.Add(m.RightSole);
            EyeError.Add(m.EyeError); LeftHandError.Add(m.LeftHandError); RightHandError.Add(m.RightHandError);
            Standing.Add(m.Standing ? (byte)1 : (byte)0);
            for (; Samples < bvhFrames; Samples++)
            {
                Pose(trackers.Head); Pose(trackers.Left); Pose(trackers.Right);
                Point(m.EyeTarget); Point(m.LeftWristTarget); Point(m.RightWristTarget);
                for (int j = 0; HasTruth && j < CanonicalSkeleton.PointCount; j++)
                {
                    Vec3 p = truth != null ? truth[j] : new Vec3(float.NaN, 0f, 0f);
                    Truth.Add(ReplayViewer.Quantize(p.X)); Truth.Add(ReplayViewer.Quantize(p.Y)); Truth.Add(ReplayViewer.Quantize(-p.Z));
                }
            }
        }

        void Pose(in TrackerSample s)
        {
            Quat q = Quat.Identity;
            bool ok = s.Tracked && s.Position.IsFinite && Quat.TryNormalize(s.Rotation, out q);
            if (!ok) q = Quat.Identity;
            Point(ok ? s.Position : new Vec3(float.NaN, 0f, 0f));
            // Unity's left-handed rotation in the right-handed space: S q S with S = diag(1, 1, -1)
            Trackers.Add(Unit(-q.X)); Trackers.Add(Unit(-q.Y)); Trackers.Add(Unit(q.Z)); Trackers.Add(Unit(q.W));
        }

        void Point(Vec3 p)
        {
            Trackers.Add(ReplayViewer.Quantize(p.X)); Trackers.Add(ReplayViewer.Quantize(p.Y)); Trackers.Add(ReplayViewer.Quantize(-p.Z));
        }

        static short Unit(float v) => (short)Math.Round(Math.Clamp(v, -1f, 1f) / ReplayViewer.RotationStep);
    }

    /// <summary>
    /// Writes viewer.html: one page that plays the replay in three.js with no server and no network.
    /// The page is dotnet/GeoPose.Viewer's template with three.js (from that folder's npm install),
    /// the page script and the data (each mode's BVH read back, so the avatar is the file's, and its
    /// <see cref="ViewerTrack"/>) written into it.
    /// </summary>
    public static class ReplayViewer
    {
        /// <summary>The page's file name.</summary>
        public const string FileName = "viewer.html";
        /// <summary>Metres per int16 step of every position on the page (range +/- 16.4 m).</summary>
        public const double PositionStep = 0.0005;
        /// <summary>Quaternion component per int16 step.</summary>
        public const double RotationStep = 1.0 / short.MaxValue;
        /// <summary>The int16 value that stands for "no value" (untracked, no truth).</summary>
        public const short Missing = short.MinValue;

        /// <summary>dotnet/GeoPose.Viewer.</summary>
        public static string SourceDir => Path.Combine(RepoPaths.Root, "dotnet", "GeoPose.Viewer");

        static readonly string[] ThreeFiles = { "three.core.js", "three.module.js" };

        /// <summary>
        /// Writes the page into outDir from the viewer's folder (<see cref="SourceDir"/>); returns its
        /// path, or null with the reason in <paramref name="missing"/> when three.js is not installed there.
        /// </summary>
        public static string Write(string src, string outDir, string recording, string backend, float floor, IReadOnlyList<(string name, ModeResult r)> modes, out string missing)
        {
            missing = null;
            string three = Path.Combine(src, "node_modules", "three", "build");
            foreach (string f in ThreeFiles)
                if (!File.Exists(Path.Combine(three, f)))
                {
                    missing = "three.js is not installed (" + Path.Combine(three, f) + " is missing): run `npm ci` in " + src + " (make setup does)";
                    return null;
                }
            foreach (var (_, r) in modes)
                if (r.Viewer.TooLong)
                {
                    missing = "the replay is longer than " + ViewerTrack.MaxSeconds / 60 + " minutes, the most a page holds";
                    return null;
                }
            string template = File.ReadAllText(Path.Combine(src, "viewer-template.html"));
            string path = Path.Combine(outDir, FileName);
            // the page goes to the file piece by piece: the data alone is tens of MiB for a long replay
            using (var file = new FileStream(path, FileMode.Create, FileAccess.Write))
            {
                int at = 0;
                foreach (string key in new[] { "THREE_CORE", "THREE_MODULE", "VIEWER", "DATA" })
                {
                    string mark = "{{" + key + "}}";
                    int next = template.IndexOf(mark, at, StringComparison.Ordinal);
                    if (next < 0) throw new InvalidDataException("viewer-template.html has no " + mark + " after offset " + at);
                    Text(file, template.Substring(at, next - at));
                    switch (key)
                    {
                        case "THREE_CORE": Text(file, Script(Path.Combine(three, ThreeFiles[0]))); break;
                        case "THREE_MODULE": Text(file, Script(Path.Combine(three, ThreeFiles[1]))); break;
                        case "VIEWER": Text(file, Script(Path.Combine(src, "viewer.js"))); break;
                        default: Data(file, recording, backend, floor, modes); break;
                    }
                    at = next + mark.Length;
                }
                Text(file, template.Substring(at));
            }
            return path;
        }

        static void Text(Stream s, string text)
        {
            byte[] b = Encoding.UTF8.GetBytes(text);
            s.Write(b, 0, b.Length);
        }

        /// <summary>A position in metres as the page stores it.</summary>
        public static short Quantize(double metres)
        {
            if (double.IsNaN(metres) || double.IsInfinity(metres)) return Missing;
            return (short)Math.Clamp(Math.Round(metres / PositionStep), short.MinValue + 1, short.MaxValue);
        }

        // a script's text inside <script type="text/plain">: nothing in it may end or re-open the element
        static string Script(string path)
        {
            string s = File.ReadAllText(path);
            if (s.IndexOf("</script", StringComparison.OrdinalIgnoreCase) >= 0 || s.IndexOf("<!--", StringComparison.Ordinal) >= 0)
                throw new InvalidDataException(path + " holds '</script' or '<!--' and cannot be inlined into " + FileName);
            return s;
        }

        static void Data(Stream stream, string recording, string backend, float floor, IReadOnlyList<(string name, ModeResult r)> modes)
        {
            using (var j = new Utf8JsonWriter(stream))
            {
                j.WriteStartObject();
                j.WriteString("file", Path.GetFileName(recording));
                j.WriteString("backend", backend);
                j.WriteNumber("floor", floor);
                j.WriteNumber("positionStep", PositionStep);
                j.WriteNumber("rotationStep", RotationStep);
                j.WriteNumber("trackerValues", ViewerTrack.TrackerValues);
                j.WriteNumber("missing", Missing);
                j.WriteNumber("contactDistance", AvatarMetrics.ContactDistance);
                j.WriteStartArray("truthParents");
                var sk = Skeleton.Canonical();
                for (int i = 0; i < CanonicalSkeleton.PointCount; i++) j.WriteNumberValue(i == 0 ? -1 : sk.Parent(i));
                j.WriteEndArray();
                j.WriteStartObject("modes");
                foreach (var (name, r) in modes)
                {
                    ViewerTrack v = r.Viewer;
                    var bones = new List<short>();
                    long frames = 0;
                    var bvh = BvhFile.Parse(r.BvhPath, (file, row) =>
                    {
                        foreach (double[] p in file.PositionsOf(row)) { bones.Add(Quantize(p[0])); bones.Add(Quantize(p[1])); bones.Add(Quantize(p[2])); }
                        frames++;
                    });
                    if (frames != v.Samples)
                        throw new InvalidOperationException(r.BvhPath + " has " + frames + " frames, the viewer sampled " + v.Samples);
                    j.WriteStartObject(name);
                    j.WriteNumber("rate", r.BvhRate);
                    j.WriteNumber("frames", frames);
                    j.WriteStartArray("nodes");
                    foreach (var node in bvh.Nodes)
                    {
                        j.WriteStartObject();
                        j.WriteString("name", node.Name);
                        j.WriteNumber("parent", node.Parent);
                        j.WriteEndObject();
                    }
                    j.WriteEndArray();
                    j.WriteBase64String("bones", Bytes(bones));
                    j.WriteBase64String("trackers", Bytes(v.Trackers));
                    if (v.HasTruth) j.WriteBase64String("truth", Bytes(v.Truth));
                    j.WriteStartObject("series");
                    j.WriteBase64String("t", Bytes(v.Time));
                    j.WriteBase64String("leftSole", Bytes(v.LeftSole));
                    j.WriteBase64String("rightSole", Bytes(v.RightSole));
                    j.WriteBase64String("eyeError", Bytes(v.EyeError));
                    j.WriteBase64String("leftHandError", Bytes(v.LeftHandError));
                    j.WriteBase64String("rightHandError", Bytes(v.RightHandError));
                    j.WriteBase64String("standing", v.Standing.ToArray());
                    j.WriteEndObject();
                    j.WriteEndObject();
                    j.Flush();
                }
                j.WriteEndObject();
                j.WriteEndObject();
            }
        }

        static byte[] Bytes(List<short> v)
        {
            var b = new byte[v.Count * 2];
            for (int i = 0; i < v.Count; i++) BinaryPrimitives.WriteInt16LittleEndian(b.AsSpan(2 * i), v[i]);
            return b;
        }

        static byte[] Bytes(List<double> v)
        {
            var b = new byte[v.Count * 8];
            for (int i = 0; i < v.Count; i++) BinaryPrimitives.WriteDoubleLittleEndian(b.AsSpan(8 * i), v[i]);
            return b;
        }
    }
}
