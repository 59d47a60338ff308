using System;
using System.Globalization;
using System.IO;
using System.Text;
using GeoPose.Core;

namespace GeoPose.Replay
{
    /// <summary>
    /// Writes the avatar as the user sees it (a <see cref="RigPose"/> per frame on its
    /// <see cref="RigDescription"/>) as BVH, streaming: motion rows go to a side file as they come and
    /// the header (bone offsets at the final scale, frame count, frame time) is written in front at
    /// <see cref="Finish"/>, so memory does not grow with the recording.
    /// <para>
    /// Frames are samples at a fixed rate of the replay clock (<see cref="ReplayClock"/>): after each
    /// input frame, every sample time it passed gets the current pose, so the file's Frame Time is
    /// true for any input rate and any irregular stamps.
    /// </para>
    /// <para>
    /// Bone lengths in BVH are constant: they are the rig's at its final scale, so frames before the
    /// height calibration settled (the rig at the training size) show the bones a little off.
    /// </para>
    /// <para>
    /// Hierarchy: every rig bone as ROOT/JOINT, a leaf's End Site continuing its bone (10 cm up for a
    /// bone of no length). Offsets are the rest pose's world offsets; a joint's channel rotation is its
    /// rotation relative to the rest pose: with <c>G = S (g R⁻¹) S</c> (g the bone's global rotation,
    /// R its rest rotation, S = diag(1, 1, -1) Unity to right-handed BVH), local = G_parent⁻¹ G.
    /// Channels: root <c>Xposition Yposition Zposition Zrotation Xrotation Yrotation</c>, others
    /// <c>Zrotation Xrotation Yrotation</c>, degrees (see <see cref="BvhWriter.EulerZxyDeg"/>).
    /// </para>
    /// </summary>
    public sealed class RigBvhWriter : IDisposable
    {
        readonly string _path, _motionPath;
        readonly RigDescription _rig;
        readonly double _rate;
        readonly StreamWriter _motion;
        readonly StringBuilder _line = new StringBuilder(256);
        readonly Mat3[] _g;
        long _frames, _next;
        float _scale = 1f;
        bool _done;

        /// <summary>Starts a BVH at a path with samples at rateHz.</summary>
        public RigBvhWriter(string path, RigDescription rig, double rateHz)
        {
            if (!(rateHz > 0 && rateHz <= 1000)) throw new ArgumentOutOfRangeException(nameof(rateHz), rateHz, "BVH rate must be within (0, 1000] Hz");
            _path = path; _rig = rig; _rate = rateHz;
            _motionPath = SideFile(path);
            _motion = new StreamWriter(_motionPath, false, new UTF8Encoding(false)) { NewLine = "\n" };
            _g = new Mat3[rig.BoneCount];
            // motion rows list the joints in the hierarchy's depth-first order, not the rig's index order
            _children = Children(rig);
            var order = new System.Collections.Generic.List<int>(rig.BoneCount);
            Walk((b, depth, enter) => { if (enter) order.Add(b); });
            _order = order.ToArray();
        }

        readonly int[] _order;
        readonly int[][] _children;

        static int[][] Children(RigDescription rig)
        {
            var lists = new System.Collections.Generic.List<int>[rig.BoneCount];
            for (int b = 0; b < rig.BoneCount; b++) lists[b] = new System.Collections.Generic.List<int>();
            for (int c = 0; c < rig.BoneCount; c++) if (rig.Parent(c) >= 0) lists[rig.Parent(c)].Add(c);
            var a = new int[rig.BoneCount][];
            for (int b = 0; b < a.Length; b++) a[b] = lists[b].ToArray();
            return a;
        }

        // Depth-first over the hierarchy with an explicit stack (a rig of any depth needs no call
        // stack): visit(bone, depth, true) on the way in, visit(bone, depth, false) on the way out.
        void Walk(Action<int, int, bool> visit)
        {
            var stack = new System.Collections.Generic.Stack<(int bone, int child)>();
            for (int r = 0; r < _rig.BoneCount; r++)
            {
                if (_rig.Parent(r) >= 0) continue;
                visit(r, 0, true);
                stack.Push((r, 0));
                while (stack.Count > 0)
                {
                    var (b, c) = stack.Pop();
                    if (c < _children[b].Length)
                    {
                        stack.Push((b, c + 1));
                        int child = _children[b][c];
                        visit(child, stack.Count, true);
                        stack.Push((child, 0));
                    }
                    else visit(b, stack.Count, false);
                }
            }
        }

        /// <summary>The side file the motion rows of a BVH at path stream to until <see cref="Finish"/>.</summary>
        public static string SideFile(string path) => path + ".motion.tmp";

        /// <summary>Frames written so far.</summary>
        public long Frames => _frames;
        /// <summary>The sampling rate, Hz.</summary>
        public double Rate => _rate;

        /// <summary>After an input frame at replay time `time`: writes the pose once for every sample time up to half a sample after it.</summary>
        public void Sample(double time, RigPose pose)
        {
            if (_done) throw new InvalidOperationException("the BVH is finished");
            bool built = false;
            // each sample takes the frame nearest to it, not the last one before it: with a headset's
            // jittered frame times at the BVH's own rate, the last-before rule repeats one frame and
            // skips the next now and then, a stutter the avatar does not have
            while ((_next - 0.5) / _rate <= time + 1e-9)
            {
                if (!built) { Build(pose); built = true; }
                _motion.WriteLine(_line.ToString());
                _frames++; _next++;
            }
            _scale = pose.Scale;
        }

        void Build(RigPose pose)
        {
            _line.Clear();
            int n = _rig.BoneCount;
            for (int b = 0; b < n; b++)
                _g[b] = ToRightHanded((pose.Rotations[b] * _rig.RestRotation(b).Conjugate).Normalized.ToMat3());
            Vec3 root = BvhWriter.ToRightHanded(pose.Positions[_order[0]]);
            _line.Append(F(root.X)).Append(' ').Append(F(root.Y)).Append(' ').Append(F(root.Z));
            foreach (int b in _order)
            {
                int p = _rig.Parent(b);
                Mat3 local = p < 0 ? _g[b] : _g[p].TransposeMultiply(_g[b]);
                Vec3 zxy = BvhWriter.EulerZxyDeg(local);
                _line.Append(' ').Append(F(zxy.Z)).Append(' ').Append(F(zxy.X)).Append(' ').Append(F(zxy.Y));
            }
        }

        /// <summary>Writes the header and the motion into the final file; returns the frame count.</summary>
        public long Finish()
        {
            if (_done) return _frames;
            _done = true;
            _motion.Dispose();
            using (var w = new StreamWriter(_path, false, new UTF8Encoding(false)) { NewLine = "\n" })
            {
                w.WriteLine("HIERARCHY");
                Walk((b, depth, enter) => { if (enter) OpenJoint(w, b, depth); else CloseJoint(w, b, depth); });
                w.WriteLine("MOTION");
                w.WriteLine("Frames: " + _frames);
                w.WriteLine("Frame Time: " + (1.0 / _rate).ToString("0.############", CultureInfo.InvariantCulture));
                w.Flush();
                using (var m = File.OpenRead(_motionPath)) m.CopyTo(w.BaseStream);
            }
            File.Delete(_motionPath);
            return _frames;
        }

        // the rest pose's world offset of a bone from its parent, right-handed, at the rig's final scale
        Vec3 Offset(int b)
        {
            int p = _rig.Parent(b);
            Vec3 d = p < 0 ? _rig.RestPosition(b) : _rig.RestPosition(b) - _rig.RestPosition(p);
            return BvhWriter.ToRightHanded(d * _scale);
        }

        void OpenJoint(TextWriter w, int b, int depth)
        {
            string ind = new string('\t', depth);
            bool root = _rig.Parent(b) < 0;
            Vec3 off = root ? Vec3.Zero : Offset(b);
            w.WriteLine(ind + (root ? "ROOT " : "JOINT ") + Name(b));
            w.WriteLine(ind + "{");
            w.WriteLine(ind + "\tOFFSET " + F(off.X) + " " + F(off.Y) + " " + F(off.Z));
            w.WriteLine(ind + "\t" + (root ? "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation" : "CHANNELS 3 Zrotation Xrotation Yrotation"));
        }

        void CloseJoint(TextWriter w, int b, int depth)
        {
            string ind = new string('\t', depth);
            if (_children[b].Length == 0)
            {
                Vec3 e = _rig.Parent(b) < 0 ? Vec3.Zero : Offset(b);
                e = e.Length > 1e-4f ? e * (0.05f / e.Length) : new Vec3(0f, 0.10f, 0f);
                w.WriteLine(ind + "\tEnd Site");
                w.WriteLine(ind + "\t{");
                w.WriteLine(ind + "\t\tOFFSET " + F(e.X) + " " + F(e.Y) + " " + F(e.Z));
                w.WriteLine(ind + "\t}");
            }
            w.WriteLine(ind + "}");
        }

        string Name(int b)
        {
            // BVH names are single tokens
            var s = new StringBuilder();
            foreach (char c in _rig.Name(b) ?? "") s.Append(char.IsLetterOrDigit(c) || c == '_' || c == ':' || c == '.' || c == '-' ? c : '_');
            return s.Length > 0 ? s.ToString() : "bone" + b;
        }

        static Mat3 ToRightHanded(Mat3 r) => BvhWriter.ToRightHanded(r);

        static string F(double v) => (Math.Abs(v) < 5e-7 ? 0.0 : v).ToString("0.######", CultureInfo.InvariantCulture);

        /// <summary>Removes the side file if the replay stopped before <see cref="Finish"/>.</summary>
        public void Dispose()
        {
            if (_done) return;
            _done = true;
            _motion.Dispose();
            try { File.Delete(_motionPath); } catch (IOException) { }
        }
    }
}
