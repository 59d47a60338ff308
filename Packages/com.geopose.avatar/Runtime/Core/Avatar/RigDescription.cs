using System;

namespace GeoPose.Core
{
    /// <summary>
    /// A rig as the avatar driver sees it, without engine types: its bones (parents first), their
    /// rest pose and which bone carries each canonical joint. The rest pose is given in the rig
    /// root's space with the rig standing in T-pose, facing +Z, feet on y = 0: a canonical global
    /// rotation of identity then means "this bone at its rest rotation" (see <see cref="RetargetMath"/>).
    /// Bones not mapped to a slot (twist bones, toes, a root above the hips) follow their parent
    /// with their rest local pose.
    /// </summary>
    public sealed class RigDescription
    {
        /// <summary>Slots 0..17 are the canonical rotation joints (conventions.md order); then the hands.</summary>
        public const int LeftHandSlot = 18, RightHandSlot = 19, SlotCount = 20;

        /// <summary>Slots every rig must map: pelvis, spine1, head, both arms, both legs and both feet (canonical indices).</summary>
        internal static readonly int[] RequiredSlots = { 0, 1, 5, 7, 8, 10, 11, 12, 13, 14, 15, 16, 17, LeftHandSlot, RightHandSlot };

        /// <summary>The canonical eye point relative to the head joint, in the head's T-pose frame (conventions.md: the imaginary HMD).</summary>
        public static readonly Vec3 DefaultEyeOffset = new Vec3(0f, 0.08f, 0.10f);

        readonly string[] _names;
        readonly int[] _parents;
        readonly Vec3[] _restPositions;
        readonly Quat[] _restRotations;
        readonly int[] _slotBones;
        readonly int[] _slotOfBone;
        // Derived once: each bone's rest pose in its parent's frame, and whether it sits under the hips.
        internal readonly Vec3[] LocalOffsets;
        internal readonly Quat[] LocalRotations;
        internal readonly bool[] UnderHips;

        /// <summary>Number of bones.</summary>
        public int BoneCount => _names.Length;
        /// <summary>Name of bone i.</summary>
        public string Name(int i) => _names[i];
        /// <summary>Parent of bone i (-1 for a root).</summary>
        public int Parent(int i) => _parents[i];
        /// <summary>Rest position of bone i in the rig root's space, metres.</summary>
        public Vec3 RestPosition(int i) => _restPositions[i];
        /// <summary>Rest rotation of bone i in the rig root's space.</summary>
        public Quat RestRotation(int i) => _restRotations[i];
        /// <summary>The bone that carries a slot (canonical joint or hand), -1 when the rig has none (optional slots).</summary>
        public int BoneOf(int slot) => _slotBones[slot];
        /// <summary>The slot a bone carries, -1 for a bone that only follows its parent.</summary>
        public int SlotOf(int bone) => _slotOfBone[bone];
        /// <summary>The hips bone (slot 0).</summary>
        public int Hips => _slotBones[0];
        /// <summary>The eye point relative to the head bone, in the head's T-pose frame, metres at the rig's size.</summary>
        public Vec3 EyeOffset { get; }
        /// <summary>The rig's eye height above its floor in its rest pose (upright, legs straight), metres.</summary>
        public float EyeHeight { get; }
        /// <summary>Where the rig's eye stands when it stands as people do (<see cref="CanonicalSkeleton.StandingEyeShare"/> of <see cref="EyeHeight"/>), metres: the height a user's measured standing eye height is matched to.</summary>
        public float StandingEyeHeight => EyeHeight * CanonicalSkeleton.StandingEyeShare;
        /// <summary>The ankles' mean height above the floor at rest (the sole lies this far below the ankle bone), metres.</summary>
        public float AnkleHeight { get; }

        /// <summary>
        /// Creates a rig description. Rules (checked, the offending bone or slot named): equal
        /// lengths, every parent precedes its child, finite positions, normalisable rotations,
        /// <paramref name="slotBones"/> has <see cref="SlotCount"/> entries naming distinct bones
        /// under the hips, every required slot is mapped (only upper chest, neck and the collars may
        /// be -1), and the eye stands at least 0.3 m above the floor.
        /// </summary>
        /// <param name="names">Bone names (for messages and writers).</param>
        /// <param name="parents">Parent of each bone, -1 for a root; parents precede children.</param>
        /// <param name="restPositions">Rest positions in the rig root's space (T-pose, facing +Z, floor y = 0).</param>
        /// <param name="restRotations">Rest rotations in the rig root's space.</param>
        /// <param name="slotBones">For each slot (canonical joints 0..17, <see cref="LeftHandSlot"/>, <see cref="RightHandSlot"/>) its bone or -1.</param>
        /// <param name="eyeOffset">The eye point from the head bone in the head's T-pose frame; null: <see cref="DefaultEyeOffset"/>.</param>
        public RigDescription(string[] names, int[] parents, Vec3[] restPositions, Quat[] restRotations, int[] slotBones, Vec3? eyeOffset = null)
        {
            if (names == null) throw new ArgumentNullException(nameof(names));
            if (parents == null) throw new ArgumentNullException(nameof(parents));
            if (restPositions == null) throw new ArgumentNullException(nameof(restPositions));
            if (restRotations == null) throw new ArgumentNullException(nameof(restRotations));
            if (slotBones == null) throw new ArgumentNullException(nameof(slotBones));
            int n = names.Length;
            if (n == 0 || parents.Length != n || restPositions.Length != n || restRotations.Length != n)
                throw new ArgumentException("names, parents, restPositions and restRotations must have the same, non-zero length (" +
                    n + ", " + parents.Length + ", " + restPositions.Length + ", " + restRotations.Length + ")");
            if (slotBones.Length != SlotCount)
                throw new ArgumentException("slotBones must have " + SlotCount + " entries, has " + slotBones.Length, nameof(slotBones));
            _names = (string[])names.Clone();
            _parents = (int[])parents.Clone();
            _restPositions = (Vec3[])restPositions.Clone();
            _restRotations = new Quat[n];
            for (int i = 0; i < n; i++)
            {
                if (_parents[i] < -1 || _parents[i] >= i)
                    throw new ArgumentException("bone " + i + " (" + names[i] + "): parent " + _parents[i] + " must precede it", nameof(parents));
                if (!_restPositions[i].IsFinite)
                    throw new ArgumentException("bone " + i + " (" + names[i] + "): rest position is not finite", nameof(restPositions));
                if (!Quat.TryNormalize(restRotations[i], out _restRotations[i]))
                    throw new ArgumentException("bone " + i + " (" + names[i] + "): rest rotation is not a rotation", nameof(restRotations));
            }
            _slotBones = (int[])slotBones.Clone();
            _slotOfBone = new int[n];
            for (int i = 0; i < n; i++) _slotOfBone[i] = -1;
            for (int s = 0; s < SlotCount; s++)
            {
                int b = _slotBones[s];
                if (b < -1 || b >= n) throw new ArgumentException("slot " + SlotName(s) + ": bone " + b + " does not exist", nameof(slotBones));
                if (b < 0) continue;
                if (_slotOfBone[b] >= 0) throw new ArgumentException("bone " + b + " (" + names[b] + ") carries two slots: " + SlotName(_slotOfBone[b]) + " and " + SlotName(s), nameof(slotBones));
                _slotOfBone[b] = s;
            }
            foreach (int s in RequiredSlots)
                if (_slotBones[s] < 0) throw new ArgumentException("the rig has no bone for " + SlotName(s), nameof(slotBones));

            int hips = _slotBones[0];
            UnderHips = new bool[n];
            LocalOffsets = new Vec3[n];
            LocalRotations = new Quat[n];
            for (int i = 0; i < n; i++)
            {
                int p = _parents[i];
                UnderHips[i] = i == hips || (p >= 0 && UnderHips[p]);
                if (p < 0) { LocalRotations[i] = _restRotations[i]; LocalOffsets[i] = _restPositions[i]; continue; }
                Quat inv = _restRotations[p].Conjugate;
                LocalRotations[i] = (inv * _restRotations[i]).Normalized;
                LocalOffsets[i] = inv * (_restPositions[i] - _restPositions[p]);
            }
            for (int s = 0; s < SlotCount; s++)
                if (_slotBones[s] >= 0 && !UnderHips[_slotBones[s]])
                    throw new ArgumentException("slot " + SlotName(s) + " (bone " + names[_slotBones[s]] + ") is not under the hips bone", nameof(slotBones));

            EyeOffset = eyeOffset ?? DefaultEyeOffset;
            if (!EyeOffset.IsFinite) throw new ArgumentException("eye offset is not finite", nameof(eyeOffset));
            EyeHeight = (_restPositions[_slotBones[5]] + EyeOffset).Y;
            AnkleHeight = Math.Max(0f, 0.5f * (_restPositions[_slotBones[16]].Y + _restPositions[_slotBones[17]].Y));
            if (!(EyeHeight > 0.3f))
                throw new ArgumentException("the rig's eye is " + EyeHeight.ToString("0.###", System.Globalization.CultureInfo.InvariantCulture) +
                    " m above its floor: is it standing upright in T-pose, feet on y = 0?", nameof(restPositions));
        }

        /// <summary>A slot's name: the canonical joint's name, or left_hand / right_hand.</summary>
        public static string SlotName(int slot) =>
            slot == LeftHandSlot ? "left_hand" : slot == RightHandSlot ? "right_hand" :
            slot >= 0 && slot < CanonicalSkeleton.RotationJointCount ? CanonicalSkeleton.Names[slot] : "slot " + slot;

        /// <summary>
        /// The rig of a canonical-layout <see cref="Skeleton"/> (22 points; the wrists are the hands,
        /// the toes follow the ankles): rest rotations identity, positions from forward kinematics
        /// with the ankles at <see cref="CanonicalSkeleton.DefaultAnkleHeight"/> (scaled by the legs'
        /// length) above y = 0, where a sole stands. This is the avatar the replay and the tests measure.
        /// </summary>
        public static RigDescription FromSkeleton(Skeleton skeleton)
        {
            if (skeleton == null) throw new ArgumentNullException(nameof(skeleton));
            if (skeleton.RotationJointCount != CanonicalSkeleton.RotationJointCount || skeleton.PointCount != CanonicalSkeleton.PointCount)
                throw new ArgumentException("a canonical-layout skeleton has " + CanonicalSkeleton.PointCount + " points, " + CanonicalSkeleton.RotationJointCount + " rotation joints", nameof(skeleton));
            var pose = new AvatarPose(skeleton); // rest, lowest point on the floor
            int n = skeleton.PointCount;
            Vec3[] positions = pose.Positions;
            float ankle = AnkleHeightOf(skeleton);
            float lift = ankle - 0.5f * (positions[16].Y + positions[17].Y);
            for (int i = 0; i < n; i++) positions[i] = positions[i] + new Vec3(0f, lift, 0f);
            var names = new string[n];
            var parents = new int[n];
            var rotations = new Quat[n];
            for (int i = 0; i < n; i++) { names[i] = skeleton.Name(i); parents[i] = skeleton.Parent(i); rotations[i] = Quat.Identity; }
            var slots = new int[SlotCount];
            for (int j = 0; j < CanonicalSkeleton.RotationJointCount; j++) slots[j] = j;
            slots[LeftHandSlot] = 18;
            slots[RightHandSlot] = 19;
            return new RigDescription(names, parents, positions, rotations, slots);
        }

        // the reference ankle height for a skeleton of these legs (hip to knee to ankle)
        static float AnkleHeightOf(Skeleton skeleton)
        {
            float Leg(Vec3 knee, Vec3 ankle) => knee.Length + ankle.Length;
            Vec3[] d = CanonicalSkeleton.DefaultOffsets;
            float reference = Leg(d[13], d[16]) + Leg(d[15], d[17]);
            float legs = Leg(skeleton.Offset(13), skeleton.Offset(16)) + Leg(skeleton.Offset(15), skeleton.Offset(17));
            return CanonicalSkeleton.DefaultAnkleHeight * (legs > 1e-3f ? legs / reference : 1f);
        }

        /// <summary>The rig of the default canonical skeleton.</summary>
        public static RigDescription Canonical() => FromSkeleton(Skeleton.Canonical());
    }
}
