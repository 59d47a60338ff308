using System;
using System.Collections.Generic;
using System.Globalization;
using System.IO;
using System.Text;
using GeoPose.Core;

namespace GeoPose.Replay
{
    /// <summary>
    /// Writes generated motion as BVH (opens in Blender: File > Import > Motion Capture (.bvh), Y up).
    /// <para>
    /// Hierarchy: the skeleton's rotation joints as ROOT/JOINTs with the skeleton's offsets (metres;
    /// the rest pose is the canonical T-pose facing +Z), each end point (wrists, toes) as the End Site
    /// of its parent, and a 10 cm End Site up the head (BVH needs one at every leaf). The root has 6
    /// channels <c>Xposition Yposition Zposition Zrotation Xrotation Yrotation</c>, every other joint 3
    /// <c>Zrotation Xrotation Yrotation</c>: local rotation R = Rz Rx Ry (intrinsic Z, then X, then Y),
    /// degrees, right-handed.
    /// </para>
    /// <para>
    /// Handedness, converted here and only here: GeoPose is in Unity's left-handed space; BVH (and
    /// the mocap it came from) is right-handed with +Y up. With S = diag(1, 1, -1): offsets and the root
    /// position are written as S p (z negated) and every rotation, root and local, as S R S before the
    /// Euler decomposition (<see cref="ToRightHanded(Mat3)"/>; conventions.md "Space and units").
    /// </para>
    /// </summary>
    public static class BvhWriter
    {
        /// <summary>Height of the End Site written above the head (metres).</summary>
        public const float HeadEndSite = 0.10f;

        /// <summary>Writes a BVH file of globals (global rotations, [frames][rotation joints]) and root positions (positions[t][0]).</summary>
        public static void Write(string path, Skeleton skeleton, Vec3[][] positions, Mat3[][] globals, double frameSeconds = 1.0 / 60.0)
        {
            using var w = new StreamWriter(path, false, new UTF8Encoding(false));
            w.NewLine = "\n";
            Write(w, skeleton, positions, globals, frameSeconds);
        }

        /// <summary>Writes BVH text to a writer.</summary>
        public static void Write(TextWriter w, Skeleton skeleton, Vec3[][] positions, Mat3[][] globals, double frameSeconds = 1.0 / 60.0)
        {
            var order = new List<int>();
            w.WriteLine("HIERARCHY");
            WriteJoint(w, skeleton, 0, 0, order);
            w.WriteLine("MOTION");
            w.WriteLine("Frames: " + positions.Length);
            w.WriteLine("Frame Time: " + F(frameSeconds));
            var line = new StringBuilder();
            for (int t = 0; t < positions.Length; t++)
            {
                line.Clear();
                Vec3 root = ToRightHanded(positions[t][0]);
                line.Append(F(root.X)).Append(' ').Append(F(root.Y)).Append(' ').Append(F(root.Z));
                foreach (int j in order)
                {
                    int p = skeleton.Parent(j);
                    Mat3 local = p < 0 ? globals[t][j] : globals[t][p].TransposeMultiply(globals[t][j]);
                    Vec3 zxy = EulerZxyDeg(ToRightHanded(local));
                    line.Append(' ').Append(F(zxy.Z)).Append(' ').Append(F(zxy.X)).Append(' ').Append(F(zxy.Y));
                }
                w.WriteLine(line.ToString());
            }
        }

        static void WriteJoint(TextWriter w, Skeleton s, int j, int depth, List<int> order)
        {
            string ind = new string('\t', depth);
            Vec3 off = j == 0 ? Vec3.Zero : ToRightHanded(s.Offset(j));
            w.WriteLine(ind + (j == 0 ? "ROOT " : "JOINT ") + s.Name(j));
            w.WriteLine(ind + "{");
            w.WriteLine(ind + "\tOFFSET " + F(off.X) + " " + F(off.Y) + " " + F(off.Z));
            w.WriteLine(ind + "\t" + (j == 0 ? "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation" : "CHANNELS 3 Zrotation Xrotation Yrotation"));
            order.Add(j);
            bool leaf = true;
            for (int c = 1; c < s.PointCount; c++)
            {
                if (s.Parent(c) != j) continue;
                leaf = false;
                if (c < s.RotationJointCount) WriteJoint(w, s, c, depth + 1, order);
                else
                {
                    Vec3 e = ToRightHanded(s.Offset(c));
                    w.WriteLine(ind + "\tEnd Site");
                    w.WriteLine(ind + "\t{");
                    w.WriteLine(ind + "\t\tOFFSET " + F(e.X) + " " + F(e.Y) + " " + F(e.Z));
                    w.WriteLine(ind + "\t}");
                }
            }
            if (leaf)
            {
                w.WriteLine(ind + "\tEnd Site");
                w.WriteLine(ind + "\t{");
                w.WriteLine(ind + "\t\tOFFSET 0 " + F(HeadEndSite) + " 0");
                w.WriteLine(ind + "\t}");
            }
            w.WriteLine(ind + "}");
        }

        /// <summary>Unity (left-handed) point to right-handed BVH: S p, S = diag(1, 1, -1).</summary>
        public static Vec3 ToRightHanded(Vec3 p) => new Vec3(p.X, p.Y, -p.Z);

        /// <summary>Unity rotation to right-handed BVH: S R S (negates the entries that mix z with x or y).</summary>
        public static Mat3 ToRightHanded(Mat3 r) => new Mat3(
            r.M00, r.M01, -r.M02,
            r.M10, r.M11, -r.M12,
            -r.M20, -r.M21, r.M22);

        /// <summary>
        /// Euler angles (degrees, as (x, y, z)) with R = Rz(z) Rx(x) Ry(y). R21 = sin x; at the
        /// gimbal lock (|x| = 90 degrees) y is set to 0 and z absorbs the rest.
        /// </summary>
        public static Vec3 EulerZxyDeg(Mat3 r)
        {
            double sx = Math.Clamp((double)r.M21, -1.0, 1.0);
            double x = Math.Asin(sx), y, z;
            if (Math.Abs(sx) < 0.9999995)
            {
                y = Math.Atan2(-r.M20, r.M22);
                z = Math.Atan2(-r.M01, r.M11);
            }
            else
            {
                y = 0;
                z = Math.Atan2(r.M10, r.M00);
            }
            const double d = 180.0 / Math.PI;
            return new Vec3((float)(x * d), (float)(y * d), (float)(z * d));
        }

        // values below the printed precision are written as 0, never "-0"
        static string F(double v) => (Math.Abs(v) < 5e-7 ? 0.0 : v).ToString("0.######", CultureInfo.InvariantCulture);
    }

    /// <summary>
    /// A small independent BVH reader with its own forward kinematics (any channel order, degrees):
    /// used to check the writer's files by re-parsing them, and to give viewer.html the bones as the file has them.
    /// </summary>
    public sealed class BvhFile
    {
        /// <summary>One node: a joint or an End Site (named "&lt;parent&gt;/End").</summary>
        public sealed class Node
        {
            /// <summary>Name.</summary>
            public string Name;
            /// <summary>Parent node index, -1 for the root.</summary>
            public int Parent;
            /// <summary>Offset in the parent's frame.</summary>
            public double[] Offset = new double[3];
            /// <summary>Channel names in file order.</summary>
            public string[] Channels = new string[0];
            /// <summary>Index of the first channel in a motion row.</summary>
            public int FirstChannel;
        }

        /// <summary>Nodes in file order.</summary>
        public readonly List<Node> Nodes = new List<Node>();
        /// <summary>Motion rows.</summary>
        public readonly List<double[]> Motion = new List<double[]>();
        /// <summary>Seconds per frame.</summary>
        public double FrameTime;
        int _channels;

        /// <summary>Parses a BVH file; errors name the file and the token.</summary>
        public static BvhFile Parse(string path) => Parse(path, null);

        /// <summary>
        /// Parses a BVH file, handing each motion row to <paramref name="onRow"/> (with the file, for
        /// <see cref="PositionsOf"/>) instead of keeping it in <see cref="Motion"/> when given, so a long
        /// file is read in constant memory; the row's array is reused.
        /// </summary>
        public static BvhFile Parse(string path, Action<BvhFile, double[]> onRow)
        {
            var b = new BvhFile();
            using var reader = new StreamReader(path);
            using IEnumerator<string> tok = Tokens(reader).GetEnumerator();
            long i = 0;
            string Next() { if (!tok.MoveNext()) throw new InvalidDataException(path + ": unexpected end of file"); i++; return tok.Current; }
            void Expect(string s) { string t = Next(); if (t != s) throw new InvalidDataException(path + ": expected '" + s + "' at token " + (i - 1) + ", found '" + t + "'"); }
            double Num() { string t = Next(); if (!double.TryParse(t, NumberStyles.Float, CultureInfo.InvariantCulture, out double v)) throw new InvalidDataException(path + ": '" + t + "' at token " + (i - 1) + " is not a number"); return v; }

            Expect("HIERARCHY");
            var stack = new Stack<int>();
            string kw = Next();
            if (kw != "ROOT") throw new InvalidDataException(path + ": expected ROOT, found '" + kw + "'");
            while (true)
            {
                // kw is ROOT, JOINT or End
                var n = new Node { Parent = stack.Count > 0 ? stack.Peek() : -1 };
                if (kw == "End") { Expect("Site"); n.Name = b.Nodes[n.Parent].Name + "/End"; }
                else n.Name = Next();
                Expect("{");
                Expect("OFFSET");
                for (int k = 0; k < 3; k++) n.Offset[k] = Num();
                if (kw != "End")
                {
                    Expect("CHANNELS");
                    int c = (int)Num();
                    n.Channels = new string[c];
                    for (int k = 0; k < c; k++) n.Channels[k] = Next();
                }
                n.FirstChannel = b._channels;
                b._channels += n.Channels.Length;
                b.Nodes.Add(n);
                stack.Push(b.Nodes.Count - 1);
                kw = Next();
                while (kw == "}")
                {
                    stack.Pop();
                    kw = Next();
                    if (stack.Count == 0) break;
                }
                if (stack.Count == 0) break;
            }
            if (kw != "MOTION") throw new InvalidDataException(path + ": expected MOTION, found '" + kw + "'");
            Expect("Frames:");
            int frames = (int)Num();
            Expect("Frame"); Expect("Time:");
            b.FrameTime = Num();
            double[] shared = onRow != null ? new double[b._channels] : null;
            for (int f = 0; f < frames; f++)
            {
                var row = shared ?? new double[b._channels];
                for (int k = 0; k < row.Length; k++) row[k] = Num();
                if (onRow != null) onRow(b, row); else b.Motion.Add(row);
            }
            long extra = 0;
            while (tok.MoveNext()) extra++;
            if (extra > 0) throw new InvalidDataException(path + ": " + extra + " tokens after the last frame");
            return b;
        }

        // whitespace-separated tokens, read as they come
        static IEnumerable<string> Tokens(TextReader r)
        {
            var t = new StringBuilder();
            int c;
            while ((c = r.Read()) >= 0)
            {
                if (!char.IsWhiteSpace((char)c)) { t.Append((char)c); continue; }
                if (t.Length == 0) continue;
                yield return t.ToString();
                t.Clear();
            }
            if (t.Length > 0) yield return t.ToString();
        }

        /// <summary>World positions of every node at a frame (the file's right-handed space).</summary>
        public double[][] PositionsAt(int frame) => PositionsOf(Motion[frame]);

        /// <summary>World positions of every node for a motion row (the file's right-handed space).</summary>
        public double[][] PositionsOf(double[] row)
        {
            var pos = new double[Nodes.Count][];
            var rot = new double[Nodes.Count][];
            for (int n = 0; n < Nodes.Count; n++)
            {
                Node node = Nodes[n];
                double[] local = Identity();
                double[] t = (double[])node.Offset.Clone();
                for (int k = 0; k < node.Channels.Length; k++)
                {
                    double v = row[node.FirstChannel + k];
                    switch (node.Channels[k])
                    {
                        case "Xposition": t[0] = v; break;
                        case "Yposition": t[1] = v; break;
                        case "Zposition": t[2] = v; break;
                        case "Xrotation": local = Mul(local, Axis(0, v)); break;
                        case "Yrotation": local = Mul(local, Axis(1, v)); break;
                        case "Zrotation": local = Mul(local, Axis(2, v)); break;
                        default: throw new InvalidDataException("unknown channel " + node.Channels[k]);
                    }
                }
                if (node.Parent < 0) { pos[n] = t; rot[n] = local; }
                else
                {
                    double[] pr = rot[node.Parent], pp = pos[node.Parent];
                    pos[n] = new[]
                    {
                        pp[0] + pr[0] * t[0] + pr[1] * t[1] + pr[2] * t[2],
                        pp[1] + pr[3] * t[0] + pr[4] * t[1] + pr[5] * t[2],
                        pp[2] + pr[6] * t[0] + pr[7] * t[1] + pr[8] * t[2],
                    };
                    rot[n] = Mul(pr, local);
                }
            }
            return pos;
        }

        /// <summary>Index of a node by name, or -1.</summary>
        public int IndexOf(string name) => Nodes.FindIndex(n => n.Name == name);

        static double[] Identity() => new double[] { 1, 0, 0, 0, 1, 0, 0, 0, 1 };

        static double[] Axis(int axis, double deg)
        {
            double a = deg * Math.PI / 180.0, c = Math.Cos(a), s = Math.Sin(a);
            switch (axis)
            {
                case 0: return new[] { 1, 0, 0, 0, c, -s, 0, s, c };
                case 1: return new[] { c, 0, s, 0, 1, 0, -s, 0, c };
                default: return new[] { c, -s, 0, s, c, 0, 0, 0, 1 };
            }
        }

        static double[] Mul(double[] a, double[] b)
        {
            var r = new double[9];
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++)
                    r[i * 3 + j] = a[i * 3] * b[j] + a[i * 3 + 1] * b[3 + j] + a[i * 3 + 2] * b[6 + j];
            return r;
        }
    }
}
