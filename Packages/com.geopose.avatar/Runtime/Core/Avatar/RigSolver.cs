using System;

namespace GeoPose.Core
{
    /// <summary>What the retarget solve needs for one frame (values, no allocation).</summary>
    internal struct RigSolveInput
    {
        /// <summary>The model's pose in tracking space at the training scale (floor at y = 0).</summary>
        public AvatarPose Pose;
        /// <summary>The tracker poses (device offsets applied) in tracking space, at the user's scale.</summary>
        public TrackerFrame Trackers;
        /// <summary>User scale to training scale (training eye height / user eye height).</summary>
        public float InputScale;
        /// <summary>The user's standing eye height, metres.</summary>
        public float UserEyeHeight;
        /// <summary>The training data's standing eye height, metres.</summary>
        public float TrainingEyeHeight;
        /// <summary>Seconds since the last solve (0 when unknown).</summary>
        public float DeltaTime;
    }

    /// <summary>
    /// The retarget solve for one rig (Animation Rigging style: this solver, the
    /// <see cref="RigDescription"/> data and a thin engine-side writer). Per frame, on plain arrays:
    /// <list type="number">
    /// <item>bone rotations from the canonical globals through the rig's T-pose
    /// (<c>boneGlobal = canonicalGlobal * restRotation</c>), head and hands to the HMD and controllers;</item>
    /// <item>hips position with the scale split: horizontal at the user's scale (the avatar stays
    /// under the user), height at the rig's (a rig scaled to the user: the same);</item>
    /// <item>head on the HMD: the hips shift (at most <see cref="RigSettings.HeadPositionMaxShift"/>)
    /// so the eye point meets it;</item>
    /// <item>ground contact: the lower foot is brought onto the floor when it is within
    /// <see cref="RigSettings.GroundContactRange"/> (the other moves with it, never below the
    /// floor), a still foot is pinned (foot lock), both by two-bone leg IK; the floor clamp lifts
    /// the hips if a foot still sinks, and the body if any joint above the feet does (lying down);</item>
    /// <item>two-bone arm IK so each hand lands on its controller's wrist target; a target beyond the
    /// arm's reach first turns the collar bone towards it (at most <see cref="MaxCollarTurnDegrees"/>),
    /// as a shoulder does when a real arm stretches.</item>
    /// </list>
    /// Keeps the foot-lock state between frames; allocation-free after construction; never NaN.
    /// </summary>
    internal sealed class RigSolver
    {
        struct FootState
        {
            public bool Locked, HasPrevious;
            public Vec3 LockedAt, Previous;
        }

        readonly RigDescription _rig;
        readonly RigSettings _settings;
        /// <summary>How far the body may drop below the head's placement so a standing foot reaches the floor, metres on the rig's own scale.</summary>
        public const float MaxContactDrop = 0.03f;

        /// <summary>How far a collar bone may turn to bring its shoulder within reach of the hand's target, degrees.</summary>
        public const float MaxCollarTurnDegrees = 35f;

        readonly int _hips, _head, _lCollar, _lUpper, _lLower, _lHand, _rCollar, _rUpper, _rLower, _rHand;
        readonly int _lHip, _lKnee, _lAnkle, _rHip, _rKnee, _rAnkle;
        FootState _leftFoot, _rightFoot;
        readonly bool[] _bodyBones;

        /// <summary>Creates a solver for a rig; <paramref name="settings"/> is read every frame (live tuning).</summary>
        public RigSolver(RigDescription rig, RigSettings settings)
        {
            _rig = rig ?? throw new ArgumentNullException(nameof(rig));
            _settings = settings ?? new RigSettings();
            _hips = rig.Hips; _head = rig.BoneOf(5);
            _lCollar = rig.BoneOf(6); _rCollar = rig.BoneOf(9);
            _lUpper = rig.BoneOf(7); _lLower = rig.BoneOf(8); _lHand = rig.BoneOf(RigDescription.LeftHandSlot);
            _rUpper = rig.BoneOf(10); _rLower = rig.BoneOf(11); _rHand = rig.BoneOf(RigDescription.RightHandSlot);
            _lHip = rig.BoneOf(12); _lKnee = rig.BoneOf(13); _rHip = rig.BoneOf(14); _rKnee = rig.BoneOf(15);
            _lAnkle = rig.BoneOf(16); _rAnkle = rig.BoneOf(17);
            _bodyBones = BodyBones(rig);
        }

        /// <summary>
        /// The bones the floor clamp keeps above the floor besides the soles: every bone under the
        /// hips but the feet (the ankles and below, whose soles are clamped at the ankle height).
        /// </summary>
        public static bool[] BodyBones(RigDescription rig)
        {
            int lAnkle = rig.BoneOf(16), rAnkle = rig.BoneOf(17);
            var body = new bool[rig.BoneCount];
            for (int b = 0; b < body.Length; b++)
            {
                if (!rig.UnderHips[b]) continue;
                bool foot = false;
                for (int x = b; x >= 0 && !foot; x = rig.Parent(x)) foot = x == lAnkle || x == rAnkle;
                body[b] = !foot;
            }
            return body;
        }

        /// <summary>
        /// How far the lowest body joint (<paramref name="body"/>[b]) is below the floor, metres; 0
        /// when none is. A player lying down: the network's torso may sink through the floor while
        /// the soles stay on it, so the soles alone cannot keep the body up.
        /// </summary>
        public static float BodyBelowFloor(Vec3[] positions, bool[] body, float floor)
        {
            float below = 0f;
            for (int b = 0; b < positions.Length; b++)
                if (body[b] && floor - positions[b].Y > below) below = floor - positions[b].Y;
            return below;
        }

        /// <summary>The rig solved for.</summary>
        public RigDescription Rig => _rig;

        /// <summary>The settings read each frame.</summary>
        public RigSettings Settings => _settings;

        /// <summary>Forgets the foot locks (after a teleport or a restart).</summary>
        public void Reset()
        {
            _leftFoot = default(FootState);
            _rightFoot = default(FootState);
        }

        /// <summary>Solves one frame into <paramref name="output"/> (a pose made for this rig).</summary>
        public void Solve(in RigSolveInput input, RigPose output)
        {
            if (output == null) throw new ArgumentNullException(nameof(output));
            if (output.Rotations.Length != _rig.BoneCount) throw new ArgumentException("the pose was made for another rig", nameof(output));
            AvatarPose pose = input.Pose;
            if (pose == null) return;
            RigSettings set = _settings;
            Quat[] g = output.Rotations;
            Vec3[] p = output.Positions;
            float floor = MathUtil.IsFinite(set.FloorHeight) ? set.FloorHeight : 0f;
            float s = Positive(input.InputScale, 1f);
            float user = Positive(input.UserEyeHeight, _rig.EyeHeight);
            float train = Positive(input.TrainingEyeHeight, s * user);   // the model's (InputScale = train / user)
            float f = set.ScaleToUser ? user / _rig.EyeHeight : 1f;
            float heightMap = _rig.EyeHeight * f / user;      // tracking heights -> rig heights (1 when scaled to the user)
            float ankle = _rig.AnkleHeight * f;
            TrackerFrame t = input.Trackers;

            // 1. Rotations of the mapped bones: canonical global times the bone's T-pose rotation.
            for (int b = 0; b < g.Length; b++)
            {
                int slot = _rig.SlotOf(b);
                if (slot < 0) continue;
                Quat c = slot == 0 ? pose.PelvisRotation
                    : slot == RigDescription.LeftHandSlot ? pose.GlobalRotations[8]
                    : slot == RigDescription.RightHandSlot ? pose.GlobalRotations[11]
                    : pose.GlobalRotations[slot];
                g[b] = RetargetMath.BoneWorld(Quat.Identity, c, _rig.RestRotation(b));
            }
            Quat pelvis = pose.PelvisRotation;
            bool headOk = Usable(t.Head, out Quat headRot);
            bool leftOk = Usable(t.Left, out Quat leftRot);
            bool rightOk = Usable(t.Right, out Quat rightRot);
            if (headOk && set.HeadRotation) g[_head] = RetargetMath.BoneWorld(Quat.Identity, headRot, _rig.RestRotation(_head));
            if (set.HandRotation)
            {
                if (leftOk) g[_lHand] = RetargetMath.BoneWorld(Quat.Identity, leftRot, _rig.RestRotation(_lHand));
                if (rightOk) g[_rHand] = RetargetMath.BoneWorld(Quat.Identity, rightRot, _rig.RestRotation(_rHand));
            }

            // 2. Hips: horizontal back to the user's scale, height at the rig's.
            Vec3 mp = pose.PelvisPosition;
            Vec3 hips = new Vec3(mp.X / s, floor + mp.Y * (_rig.EyeHeight * f / train), mp.Z / s);
            ForwardKinematics(g, p, hips, f);

            // 3. Head: the eyes onto the HMD by a bounded shift of the whole body.
            output.HeadTracked = headOk;
            if (headOk)
            {
                output.HeadTarget = MapHeight(t.Head.Position, floor, heightMap);
                if (set.HeadPositionMaxShift > 0f)
                {
                    Vec3 shift = SolverMath.ClampLength(output.HeadTarget - Eye(g, p, f), set.HeadPositionMaxShift / s);
                    Translate(p, shift);
                }
            }

            // 4. Legs: ground contact and foot lock by leg IK, then the floor clamp.
            float dt = MathUtil.IsFinite(input.DeltaTime) && input.DeltaTime > 1e-4f && input.DeltaTime < 1f ? input.DeltaTime : 0f;
            float lSole = p[_lAnkle].Y - ankle - floor, rSole = p[_rAnkle].Y - ankle - floor;
            float lower = Math.Min(lSole, rSole);
            float dy = 0f;
            bool keepAbove = set.GroundContact; // without it the floor clamp lifts the hips instead
            if (set.GroundContact && lower < set.GroundContactRange / s) dy = -lower;
            Vec3 lTarget = p[_lAnkle] + new Vec3(0f, dy, 0f), rTarget = p[_rAnkle] + new Vec3(0f, dy, 0f);
            if (keepAbove)
            {
                if (lTarget.Y - ankle < floor) lTarget.Y = floor + ankle;
                if (rTarget.Y - ankle < floor) rTarget.Y = floor + ankle;
            }
            bool lGround = set.GroundContact && lTarget.Y - ankle - floor < 0.02f / s;
            bool rGround = set.GroundContact && rTarget.Y - ankle - floor < 0.02f / s;
            if (set.FootLock)
            {
                Lock(ref _leftFoot, ref lTarget, lGround || (!set.GroundContact && lSole < 0.04f / s), dt, s);
                Lock(ref _rightFoot, ref rTarget, rGround || (!set.GroundContact && rSole < 0.04f / s), dt, s);
            }
            Vec3 knee = pelvis * new Vec3(0f, 0f, 0.1f * f); // knees bend forward
            bool moved = Leg(g, p, _lHip, _lKnee, _lAnkle, lTarget, knee);
            moved |= Leg(g, p, _rHip, _rKnee, _rAnkle, rTarget, knee);
            if (moved) ForwardKinematics(g, p, p[_hips], f);
            if (dy != 0f)
            {
                // The floor foot's leg is too short from where the head put the hips (a rig whose
                // legs are short for its eye height): lower the body by what is missing, at most
                // MaxContactDrop, so the foot stands rather than floats; the eyes give way first.
                bool left = lSole <= rSole;
                float miss = left ? p[_lAnkle].Y - lTarget.Y : p[_rAnkle].Y - rTarget.Y;
                if (miss > 1e-4f)
                {
                    Translate(p, new Vec3(0f, -Math.Min(miss, MaxContactDrop * f), 0f));
                    Leg(g, p, _lHip, _lKnee, _lAnkle, lTarget, knee);
                    Leg(g, p, _rHip, _rKnee, _rAnkle, rTarget, knee);
                    ForwardKinematics(g, p, p[_hips], f);
                }
            }
            if (set.FloorClamp)
            {
                float lowest = Math.Min(p[_lAnkle].Y, p[_rAnkle].Y) - ankle - floor;
                if (lowest < 0f) Translate(p, new Vec3(0f, -lowest, 0f));
                float below = BodyBelowFloor(p, _bodyBones, floor);
                if (below > 0f) Translate(p, new Vec3(0f, below, 0f));
            }

            // 5. Arms: the hands onto the controllers' wrist targets.
            float toWrist = set.ControllerToWrist / s;
            output.LeftTracked = leftOk;
            output.RightTracked = rightOk;
            Vec3 elbow = pelvis * new Vec3(0f, -0.1f * f, -0.05f * f); // elbows hang down and back
            bool armMoved = false;
            if (leftOk)
            {
                output.LeftWristTarget = MapHeight(t.Left.Position - leftRot * new Vec3(-toWrist, 0f, 0f), floor, heightMap);
                if (set.ArmIK)
                {
                    if (Reach(g, p, _lCollar, _lUpper, _lLower, _lHand, output.LeftWristTarget)) ForwardKinematics(g, p, p[_hips], f);
                    armMoved |= Arm(g, p, _lUpper, _lLower, _lHand, output.LeftWristTarget, elbow);
                }
            }
            if (rightOk)
            {
                output.RightWristTarget = MapHeight(t.Right.Position - rightRot * new Vec3(toWrist, 0f, 0f), floor, heightMap);
                if (set.ArmIK)
                {
                    if (Reach(g, p, _rCollar, _rUpper, _rLower, _rHand, output.RightWristTarget)) ForwardKinematics(g, p, p[_hips], f);
                    armMoved |= Arm(g, p, _rUpper, _rLower, _rHand, output.RightWristTarget, elbow);
                }
            }
            if (armMoved) ForwardKinematics(g, p, p[_hips], f);

            output.HipsPosition = p[_hips];
            output.Scale = f;
            output.EyePoint = Eye(g, p, f);
            output.LeftSoleHeight = p[_lAnkle].Y - ankle - floor;
            output.RightSoleHeight = p[_rAnkle].Y - ankle - floor;
            output.LeftFootGrounded = lGround || _leftFoot.Locked;
            output.RightFootGrounded = rGround || _rightFoot.Locked;
            output.Time = pose.Time;
            output.Frames++;
        }

        Vec3 Eye(Quat[] g, Vec3[] p, float f) =>
            p[_head] + (g[_head] * _rig.RestRotation(_head).Conjugate) * (_rig.EyeOffset * f);

        // Positions of the hips' subtree from the hips position and the mapped rotations; unmapped
        // bones keep their rest pose relative to their parent.
        void ForwardKinematics(Quat[] g, Vec3[] p, Vec3 hips, float f)
        {
            for (int b = 0; b < g.Length; b++)
            {
                if (!_rig.UnderHips[b]) { p[b] = _rig.RestPosition(b) * f; continue; }
                if (b == _hips) { p[b] = hips; continue; }
                int parent = _rig.Parent(b);
                if (_rig.SlotOf(b) < 0) g[b] = (g[parent] * _rig.LocalRotations[b]).Normalized;
                p[b] = p[parent] + g[parent] * (_rig.LocalOffsets[b] * f);
            }
        }

        void Translate(Vec3[] p, Vec3 d)
        {
            for (int b = 0; b < p.Length; b++) if (_rig.UnderHips[b]) p[b] += d;
        }

        // Two-bone IK on a chain; the tip bone keeps its world rotation (it is a mapped bone).
        static bool Chain(Quat[] g, Vec3[] p, int upper, int lower, int tip, Vec3 target, Vec3 hint)
        {
            if (!target.IsFinite || Vec3.Distance(target, p[tip]) < 1e-5f) return false;
            if (!TwoBoneIK.Solve(p[upper], p[lower], p[tip], target, p[lower] + hint, out Quat rd, out Quat md)) return false;
            g[upper] = (rd * g[upper]).Normalized;
            g[lower] = (rd * md * g[lower]).Normalized;
            return true;
        }

        static bool Leg(Quat[] g, Vec3[] p, int hip, int knee, int ankle, Vec3 target, Vec3 hint) => Chain(g, p, hip, knee, ankle, target, hint);

        // A target beyond the arm's reach: turn the collar towards it by the smallest angle (found by
        // bisection, at most MaxCollarTurnDegrees) that brings the shoulder within reach. The arm's
        // own mapped rotations are global, so they are kept; the caller redoes the positions.
        static bool Reach(Quat[] g, Vec3[] p, int collar, int upper, int lower, int hand, Vec3 target)
        {
            if (collar < 0 || !target.IsFinite) return false;
            float reach = Vec3.Distance(p[upper], p[lower]) + Vec3.Distance(p[lower], p[hand]);
            float d = Vec3.Distance(target, p[upper]);
            if (!(d > reach * 0.999f) || d > 3f) return false;
            Vec3 bone = p[upper] - p[collar];
            float angle = SolverMath.Angle(bone, target - p[collar]);
            if (!(angle > 1e-4f)) return false;
            Quat full = SolverMath.FromTo(SolverMath.NormalizeOr(bone, Vec3.UnitX), SolverMath.NormalizeOr(target - p[collar], Vec3.UnitX));
            float tMax = Math.Min(1f, MaxCollarTurnDegrees * (float)(Math.PI / 180.0) / angle);
            float lo = 0f, hi = tMax;
            if (Vec3.Distance(target, p[collar] + Quat.Slerp(Quat.Identity, full, hi) * bone) > reach) lo = hi;
            else
                for (int i = 0; i < 8; i++)
                {
                    float mid = 0.5f * (lo + hi);
                    if (Vec3.Distance(target, p[collar] + Quat.Slerp(Quat.Identity, full, mid) * bone) > reach) lo = mid; else hi = mid;
                }
            float t = lo == tMax ? tMax : hi;
            g[collar] = (Quat.Slerp(Quat.Identity, full, t) * g[collar]).Normalized;
            return true;
        }

        static bool Arm(Quat[] g, Vec3[] p, int upper, int lower, int hand, Vec3 target, Vec3 hint)
        {
            // A target metres away (a glitch the guard has not flagged yet) is not reached for.
            if (Vec3.Distance(target, p[upper]) > 3f) return false;
            return Chain(g, p, upper, lower, hand, target, hint);
        }

        void Lock(ref FootState foot, ref Vec3 target, bool onFloor, float dt, float s)
        {
            float speed = 0f;
            if (foot.HasPrevious && dt > 0f)
            {
                Vec3 d = target - foot.Previous;
                speed = (float)Math.Sqrt(d.X * d.X + d.Z * d.Z) / dt;
            }
            foot.Previous = target;
            foot.HasPrevious = true;
            if (!foot.Locked)
            {
                if (onFloor && speed < _settings.FootLockSpeed / s) { foot.Locked = true; foot.LockedAt = target; }
                return;
            }
            Vec3 drift = target - foot.LockedAt;
            float release = _settings.FootLockRelease / s;
            if (!onFloor || drift.X * drift.X + drift.Z * drift.Z > release * release)
            {
                foot.Locked = false;
                return;
            }
            target = new Vec3(foot.LockedAt.X, target.Y, foot.LockedAt.Z);
        }

        static Vec3 MapHeight(Vec3 v, float floor, float heightMap) => new Vec3(v.X, floor + (v.Y - floor) * heightMap, v.Z);

        static bool Usable(TrackerSample sample, out Quat rotation)
        {
            rotation = Quat.Identity;
            if (!sample.Tracked || !sample.Position.IsFinite || sample.Position.LengthSquared > 1e8f) return false;
            return Quat.TryNormalize(sample.Rotation, out rotation);
        }

        static float Positive(float v, float fallback) => MathUtil.IsFinite(v) && v > 1e-3f ? v : fallback;
    }
}
