using System;
using System.Collections.Generic;
using System.Globalization;
using System.IO;
using GeoPose.Core;

namespace GeoPose.Replay
{
    /// <summary>
    /// A rig for the replay from a BVH file (`--rig some.bvh`): its joints are the bones, its
    /// OFFSETs with every channel at zero are the rest pose (which must be a T-pose), and the
    /// canonical joints are found by name (CMU cgspeed / 3ds Max / Daz, Mixamo and Unity-Humanoid-like
    /// names; a prefix such as "mixamorig:" is ignored). Handedness: BVH is right-handed, so every
    /// position gets z negated; a rig facing -Z afterwards is turned 180 degrees about Y so it faces
    /// +Z as <see cref="RigDescription"/> requires. Units are recognised from the standing height
    /// (metres, centimetres, inches or the CMU unit of 1/0.45 inch) unless given.
    /// </summary>
    public static class BvhRig
    {
        /// <summary>Largest rig file read, bytes.</summary>
        public const long MaxBytes = 64L << 20;

        // candidate names per slot, most specific first (lower case, letters and digits only)
        static readonly string[][] Names =
        {
            new[] { "hips", "hip", "pelvis" },
            new[] { "spine", "lowerback", "abdomen", "spine01", "abdomenlower" },
            new[] { "spine1", "chest", "spine02", "upperback", "abdomenupper" },
            new[] { "spine2", "chest2", "upperchest", "spine03", "thorax", "chestupper" },
            new[] { "neck", "lowerneck", "neck1", "necklower" },
            new[] { "head" },
            new[] { "leftcollar", "lcollar", "lclavicle", "leftclavicle", "claviclel", "leftshoulder" },
            new[] { "leftarm", "leftupperarm", "lshldr", "lhumerus", "upperarml", "leftshoulder", "lshldrbend" },
            new[] { "leftforearm", "leftlowerarm", "lforearm", "lradius", "leftelbow", "forearml", "lforearmbend" },
            new[] { "rightcollar", "rcollar", "rclavicle", "rightclavicle", "clavicler", "rightshoulder" },
            new[] { "rightarm", "rightupperarm", "rshldr", "rhumerus", "upperarmr", "rightshoulder", "rshldrbend" },
            new[] { "rightforearm", "rightlowerarm", "rforearm", "rradius", "rightelbow", "forearmr", "rforearmbend" },
            new[] { "leftupleg", "leftupperleg", "lthigh", "lfemur", "lefthip", "thighl", "lthighbend" },
            new[] { "leftleg", "leftlowerleg", "lshin", "ltibia", "leftknee", "shinl", "calfl" },
            new[] { "rightupleg", "rightupperleg", "rthigh", "rfemur", "righthip", "thighr", "rthighbend" },
            new[] { "rightleg", "rightlowerleg", "rshin", "rtibia", "rightknee", "shinr", "calfr" },
            new[] { "leftfoot", "lfoot", "leftankle", "footl" },
            new[] { "rightfoot", "rfoot", "rightankle", "footr" },
            new[] { "lefthand", "lhand", "leftwrist", "lwrist", "handl" },
            new[] { "righthand", "rhand", "rightwrist", "rwrist", "handr" },
        };

        /// <summary>Reads a rig; unitMetres 0 = recognise. note says what was assumed. Errors are ReplayExceptions naming the file.</summary>
        public static RigDescription Load(string path, double unitMetres, out string note)
        {
            string name = SafeText.Of(path);
            long size = new FileInfo(path).Length;
            if (size > MaxBytes) throw new ReplayException("rig (--rig) " + name + ": " + size + " bytes, more than a rig file may hold (" + MaxBytes + ")");
            List<RigNode> nodes = ReadHierarchy(path, name);
            // the joints (End Sites carry no bone), rest world positions with all channels zero
            var joints = new List<int>();
            var index = new Dictionary<int, int>();
            for (int n = 0; n < nodes.Count; n++)
                if (!nodes[n].End) { index[n] = joints.Count; joints.Add(n); }
            int count = joints.Count;
            var world = new double[nodes.Count][];
            for (int n = 0; n < nodes.Count; n++)
            {
                var node = nodes[n];
                double[] o = node.Offset;
                world[n] = node.Parent < 0 ? new[] { 0.0, 0.0, 0.0 } : new[] { world[node.Parent][0] + o[0], world[node.Parent][1] + o[1], world[node.Parent][2] + o[2] };
            }
            double lo = double.MaxValue, hi = double.MinValue;
            for (int n = 0; n < nodes.Count; n++) { lo = Math.Min(lo, world[n][1]); hi = Math.Max(hi, world[n][1]); }
            double height = hi - lo;
            string unitNote;
            if (unitMetres > 0) unitNote = unitMetres + " m per unit (given)";
            else if (height >= 0.8 && height <= 2.6) { unitMetres = 1; unitNote = "metres"; }
            else if (height >= 80 && height <= 260) { unitMetres = 0.01; unitNote = "centimetres"; }
            else if (height >= 45 && height < 80) { unitMetres = 0.0254; unitNote = "inches"; }
            else if (height >= 14 && height < 45) { unitMetres = 0.0254 / 0.45; unitNote = "CMU units of 1/0.45 inch"; }
            else throw new ReplayException("rig (--rig) " + name + ": its rest pose is " + height.ToString("G4") + " units tall; give --rig-unit (metres per unit)");

            // no body has a bone longer than it is tall (a wrist 1e20 units out, a typo in an OFFSET)
            for (int n = 0; n < nodes.Count; n++)
            {
                if (nodes[n].Parent < 0) continue;
                double[] o = nodes[n].Offset;
                double len = Math.Sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]);
                if (!(len <= height) || !(len * unitMetres <= MaxBoneMetres))
                    throw new ReplayException("rig (--rig) " + name + ":" + nodes[n].Line + ": the bone to " + SafeText.Of(nodes[n].Label) + " is " + (len * unitMetres).ToString("G4") +
                        " m long, in a rig " + (height * unitMetres).ToString("G4") + " m tall: no body has such a bone (a wrong OFFSET?)");
            }
            var names = new string[count];
            var parents = new int[count];
            var pos = new Vec3[count];
            var rot = new Quat[count];
            for (int k = 0; k < count; k++)
            {
                var node = nodes[joints[k]];
                names[k] = node.Name;
                parents[k] = node.Parent < 0 ? -1 : index[node.Parent];
                double[] w = world[joints[k]];
                pos[k] = new Vec3((float)(w[0] * unitMetres), (float)((w[1] - lo) * unitMetres), (float)(-w[2] * unitMetres));
                rot[k] = Quat.Identity;
            }
            int[] slots = Slots(names, name);
            // face +Z: the right hip must be at +X of the left one
            bool turned = false;
            if (pos[slots[14]].X < pos[slots[12]].X)
            {
                turned = true;
                Quat yaw = Quat.AngleAxis(180f, Vec3.UnitY);
                for (int k = 0; k < count; k++) { pos[k] = yaw * pos[k]; rot[k] = yaw; }
            }
            Vec3 upper = pos[slots[8]] - pos[slots[7]];
            string pose = Math.Abs(upper.Y) > 0.5f * upper.Length ? "; WARNING: the left upper arm is not horizontal at rest: the rest pose must be a T-pose" : "";
            note = unitNote + (turned ? ", turned to face +Z" : "") + pose;
            try { return new RigDescription(names, parents, pos, rot, slots); }
            catch (ArgumentException e) { throw new ReplayException("rig (--rig) " + name + ": " + SafeText.Of(e.Message), ReplayException.InputError, e); }
        }

        static string Key(string n)
        {
            int colon = n.LastIndexOf(':');
            if (colon >= 0) n = n.Substring(colon + 1);
            var b = new System.Text.StringBuilder();
            foreach (char c in n) if (char.IsLetterOrDigit(c)) b.Append(char.ToLowerInvariant(c));
            return b.ToString();
        }

        static int[] Slots(string[] names, string file)
        {
            var byKey = new Dictionary<string, int>();
            for (int i = 0; i < names.Length; i++) { string k = Key(names[i]); if (!byKey.ContainsKey(k)) byKey[k] = i; }
            var slots = new int[RigDescription.SlotCount];
            var used = new HashSet<int>();
            // a rig in the canonical naming (the replay's own BVH files) maps one to one
            var canonical = new string[RigDescription.SlotCount];
            for (int s = 0; s < CanonicalSkeleton.RotationJointCount; s++) canonical[s] = Key(CanonicalSkeleton.Names[s]);
            canonical[RigDescription.LeftHandSlot] = "leftwrist";
            canonical[RigDescription.RightHandSlot] = "rightwrist";
            bool all = true;
            foreach (string c in canonical) if (!byKey.ContainsKey(c)) { all = false; break; }
            if (all)
            {
                for (int s = 0; s < slots.Length; s++) slots[s] = byKey[canonical[s]];
                return slots;
            }
            // arms first where "shoulder" is ambiguous: with a LeftArm bone, LeftShoulder is the collar
            int[] order = { 0, 1, 2, 3, 4, 5, 7, 8, 10, 11, 6, 9, 12, 13, 14, 15, 16, 17, 18, 19 };
            foreach (int s in order)
            {
                slots[s] = -1;
                foreach (string c in Names[s])
                    if (byKey.TryGetValue(c, out int b) && !used.Contains(b)) { slots[s] = b; used.Add(b); break; }
            }
            // a rig in the canonical naming with bones missing: name those, not a slot of the fallback
            int present = 0;
            foreach (string c in canonical) if (byKey.ContainsKey(c)) present++;
            if (present * 2 > canonical.Length)
            {
                var missing = new List<string>();
                for (int s = 0; s < canonical.Length; s++)
                    if (!byKey.ContainsKey(canonical[s]) && Array.IndexOf(RequiredSlots, s) >= 0) missing.Add(CanonicalName(s));
                if (missing.Count > 0)
                    throw new ReplayException("rig (--rig) " + file + ": it uses the canonical bone names but has no bone named " + string.Join(", ", missing));
                for (int s = 0; s < slots.Length; s++) slots[s] = byKey.TryGetValue(canonical[s], out int b) ? b : -1;
                return slots;
            }
            foreach (int s in RequiredSlots)
                if (slots[s] < 0)
                    throw new ReplayException("rig (--rig) " + file + ": no bone for " + RigDescription.SlotName(s) + " (tried: " + string.Join(", ", Names[s]) +
                        "; the bones are: " + SafeText.Of(string.Join(", ", names)) + ")");
            return slots;
        }

        static string CanonicalName(int slot) =>
            slot == RigDescription.LeftHandSlot ? "left_wrist" : slot == RigDescription.RightHandSlot ? "right_wrist" : CanonicalSkeleton.Names[slot];

        /// <summary>Most joints and End Sites a rig file may hold (a humanoid with fingers and face has a few hundred).</summary>
        public const int MaxNodes = 4096;
        /// <summary>Longest line of a rig's hierarchy, characters.</summary>
        public const int MaxLineChars = 4096;
        /// <summary>Longest bone a rig may have, metres.</summary>
        public const double MaxBoneMetres = 3.0;

        static readonly HashSet<string> ChannelNames = new HashSet<string> { "Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation" };

        sealed class RigNode
        {
            public string Name;
            public int Parent;
            public bool End;
            public int Line;
            public readonly double[] Offset = new double[3];
            public string Label => End ? "an End Site" : Name;
        }

        // The HIERARCHY of a BVH, one line at a time, with an explicit stack (a rig of any depth needs
        // no call stack), stopping at MOTION (a rig needs no motion). Every malformed token is a
        // ReplayException naming the file, the line and the token.
        static List<RigNode> ReadHierarchy(string path, string name)
        {
            var nodes = new List<RigNode>();
            var firstLine = new Dictionary<string, int>(StringComparer.Ordinal);
            var stack = new Stack<int>();
            using var lines = new CappedLineReader(new StreamReader(path, new System.Text.UTF8Encoding(false), true, 1 << 16), MaxLineChars);
            string[] tok = Array.Empty<string>();
            int ti = 0, lineNo = 0;
            bool rootSeen = false;
            ReplayException Bad(string what, string found) =>
                new ReplayException("rig (--rig) " + name + ":" + lineNo + ": " + what + (found == null ? ", found the end of the file" : ", found '" + SafeText.Of(found.Length > 40 ? found.Substring(0, 40) + "..." : found) + "'"));
            string Next()
            {
                while (ti >= tok.Length)
                {
                    string l = lines.ReadLine();
                    if (l == null) return null;
                    lineNo++;
                    if (l == CappedLineReader.OverlongMarker) throw Bad("a line longer than " + MaxLineChars + " characters in the hierarchy", l);
                    tok = l.Split((char[])null, StringSplitOptions.RemoveEmptyEntries);
                    ti = 0;
                }
                return tok[ti++];
            }
            string RestOfLine()
            {
                var parts = new List<string>();
                while (ti < tok.Length && tok[ti] != "{") parts.Add(tok[ti++]);
                return string.Join(" ", parts);
            }
            double Number()
            {
                string t = Next();
                if (!double.TryParse(t, NumberStyles.Float, CultureInfo.InvariantCulture, out double v)) throw Bad("expected a number", t);
                if (double.IsNaN(v) || double.IsInfinity(v)) throw Bad("expected a finite number", t);
                return v;
            }
            void Expect(string want) { string t = Next(); if (t != want) throw Bad("expected '" + want + "'", t); }

            Expect("HIERARCHY");
            while (true)
            {
                string kw = Next();
                if (kw == null)
                {
                    if (stack.Count > 0 || !rootSeen) throw Bad(rootSeen ? "the hierarchy ends inside " + nodes[stack.Peek()].Label : "expected ROOT", null);
                    break;
                }
                if (kw == "}")
                {
                    if (stack.Count == 0) throw Bad("a '}' with no joint open", kw);
                    stack.Pop();
                    continue;
                }
                if (stack.Count == 0 && rootSeen)
                {
                    if (kw == "MOTION") break;
                    throw Bad(kw == "ROOT" ? "a second ROOT (a rig has one)" : "expected MOTION after the hierarchy", kw);
                }
                if (!rootSeen && kw != "ROOT") throw Bad("expected ROOT", kw);
                var n = new RigNode { Parent = stack.Count > 0 ? stack.Peek() : -1, Line = lineNo };
                if (kw == "ROOT" || kw == "JOINT")
                {
                    if ((kw == "ROOT") != (stack.Count == 0)) throw Bad(kw == "ROOT" ? "a ROOT inside a joint" : "expected ROOT", kw);
                    if (n.Parent >= 0 && nodes[n.Parent].End) throw Bad("an End Site holds no joints", kw);
                    n.Name = RestOfLine();
                    if (n.Name.Length == 0) throw Bad("a " + kw + " needs a name", Next());
                    if (firstLine.TryGetValue(n.Name, out int first))
                        throw Bad("the joint name '" + SafeText.Of(n.Name) + "' is used twice (first on line " + first + ")", n.Name);
                    firstLine[n.Name] = lineNo;
                    rootSeen = true;
                }
                else if (kw == "End")
                {
                    if (n.Parent < 0) throw Bad("expected ROOT", kw);
                    if (nodes[n.Parent].End) throw Bad("an End Site holds nothing but its OFFSET", kw);
                    Expect("Site");
                    n.End = true;
                }
                else throw Bad("expected JOINT, End Site or '}'", kw);
                Expect("{");
                Expect("OFFSET");
                for (int k = 0; k < 3; k++) n.Offset[k] = Number();
                if (!n.End)
                {
                    Expect("CHANNELS");
                    string c = Next();
                    if (!int.TryParse(c, NumberStyles.None, CultureInfo.InvariantCulture, out int channels) || channels > 6)
                        throw Bad("expected a channel count from 0 to 6", c);
                    for (int k = 0; k < channels; k++)
                    {
                        string ch = Next();
                        if (ch == null || !ChannelNames.Contains(ch)) throw Bad("expected a channel name (Xposition ... Zrotation)", ch);
                    }
                }
                if (nodes.Count >= MaxNodes) throw Bad("more than " + MaxNodes + " joints and End Sites: not a humanoid rig", n.Name ?? "End Site");
                nodes.Add(n);
                stack.Push(nodes.Count - 1);
            }
            return nodes;
        }

        static readonly int[] RequiredSlots = { 0, 1, 5, 7, 8, 10, 11, 12, 13, 14, 15, 16, 17, RigDescription.LeftHandSlot, RigDescription.RightHandSlot };
    }
}
