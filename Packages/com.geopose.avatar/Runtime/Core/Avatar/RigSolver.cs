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
    /// the hips if a foot still sinks, or any other bone (a lying body);</item>
    /// <item>while the player stands (<see cref="RigSettings.Stance"/>), the feet on the fixed
    /// plants of a <see cref="FootStance"/> instead, the hips held still over them and the spine
    /// giving so the eyes stay on the HMD (avatar-driver.md, "Stance");</item>
    /// <item>two-bone arm IK so each hand lands on its controller's wrist target; a target beyond the
    /// arm's reach first turns the collar bone towards it (at most <see cref="MaxCollarTurnDegrees"/>),
    /// as a shoulder does when a real arm stretches.</item>
    /// </list>
    /// Keeps the foot-lock and stance state between frames; allocation-free after construction; never NaN.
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

        /// <summary>How far a planted foot may rise onto its toes before the body drops for it, metres at the training eye height.</summary>
        public const float HeelRise = 0.012f;

        /// <summary>Time constant of the body's drop towards the standing feet, seconds.</summary>
        public const float DropSeconds = 0.2f;

        /// <summary>Time constant of the hips' horizontal place while the stance holds the feet, seconds.</summary>
        public const float HipsSeconds = 0.5f;

        /// <summary>How far (horizontally) the hips' held place may be from the middle of the stance's plants, metres at the training eye height.</summary>
        public const float HipsOverSupport = 0.1f;

        /// <summary>Time constant of the pelvis's rotation while the stance holds the feet, seconds.</summary>
        public const float PelvisSeconds = 0.15f;

        /// <summary>How far the spine's lean may carry the eyes from over the hips' held place, metres at the training eye height.</summary>
        public const float MaxSpineLean = 0.2f;

        const int StraightenSteps = 3;

        /// <summary>Fraction of a leg's reach from which its IK target is approached softly (never quite straight).</summary>
        public const float SoftReachStart = 0.995f;

        /// <summary>How far a collar bone may turn to bring its shoulder within reach of the hand's target, degrees.</summary>
        public const float MaxCollarTurnDegrees = 35f;

        readonly int _hips, _head, _lCollar, _lUpper, _lLower, _lHand, _rCollar, _rUpper, _rLower, _rHand;
        readonly int _lHip, _lKnee, _lAnkle, _rHip, _rKnee, _rAnkle;
        FootState _leftFoot, _rightFoot;
        readonly bool[] _bodyBones;
        readonly FootStance _stance = new FootStance();
        float _drop; bool _hasDrop;
        readonly int _spine;
        readonly bool[] _upper;  // the spine's root and every bone above it
        Vec3 _hips0; bool _hasHips;
        Quat _pelvis = Quat.Identity; bool _hasPelvis;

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
            _spine = rig.BoneOf(1);
            _upper = new bool[rig.BoneCount];
            for (int b = 0; b < rig.BoneCount && _spine >= 0; b++)
                for (int x = b; x >= 0; x = rig.Parent(x))
                    if (x == _spine) { _upper[b] = true; break; }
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

        /// <summary>The stance's state (the plants, whether the player walks).</summary>
        public FootStance Stance => _stance;

        /// <summary>The rig solved for.</summary>
        public RigDescription Rig => _rig;

        /// <summary>The settings read each frame.</summary>
        public RigSettings Settings => _settings;

        /// <summary>Forgets the foot locks, the stance's plants and the body's drop (after a teleport or a restart).</summary>
        public void Reset()
        {
            _leftFoot = default(FootState);
            _rightFoot = default(FootState);
            _stance.Reset();
            _drop = 0f; _hasDrop = false;
            _hasHips = false; _hasPelvis = false;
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
            float user = Positive(input.UserEyeHeight, _rig.StandingEyeHeight);
            float train = Positive(input.TrainingEyeHeight, s * user);   // the model's (InputScale = train / user)
            // the rig standing as people do is as tall as the user (its rest pose is taller)
            float f = set.ScaleToUser ? user / _rig.StandingEyeHeight : 1f;
            float standingEye = _rig.StandingEyeHeight * f;
            float heightMap = standingEye / user;      // tracking heights -> rig heights (1 when scaled to the user)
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
            Vec3 hips = new Vec3(mp.X / s, floor + mp.Y * (standingEye / train), mp.Z / s);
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

            // 3b. While the stance holds the feet, the hips keep still over them: their horizontal
            // place follows the eyes' placement only slowly (HipsSeconds), their height stays where
            // the legs reach the plants, and the spine gives the difference (the upper body swings
            // about the spine's root towards the HMD), as a standing player leans and dodges from the
            // waist instead of sliding the feet.
            float dt = MathUtil.IsFinite(input.DeltaTime) && input.DeltaTime > 1e-4f && input.DeltaTime < 1f ? input.DeltaTime : 0f;
            Vec3 full = p[_hips];
            if (!_hasHips) { _hips0 = full; _hasHips = true; }
            _hips0 += new Vec3(full.X - _hips0.X, 0f, full.Z - _hips0.Z) * SolverMath.SmoothingAlpha(dt, HipsSeconds);
            if (_stance.Weight > 0f && !_stance.Left.Stepping && !_stance.Right.Stepping)
            {
                // and stay over the plants: where the network puts the pelvis under a still HMD
                // wanders with its reading of the arms, and the spine gives the rest, so a plant
                // goes out of reach only when the HMD has left the support
                Vec3 mid = 0.5f * (_stance.Left.Plant + _stance.Right.Plant);
                Vec3 off = SolverMath.ClampLength(new Vec3(_hips0.X - mid.X, 0f, _hips0.Z - mid.Z), HipsOverSupport / s);
                _hips0 = new Vec3(mid.X + off.X, _hips0.Y, mid.Z + off.Z);
            }
            Vec3 lean = SolverMath.ClampLength(new Vec3(full.X - _hips0.X, 0f, full.Z - _hips0.Z), MaxSpineLean / s);
            _hips0 = new Vec3(full.X - lean.X, full.Y, full.Z - lean.Z);
            float hold = set.Stance && set.GroundContact && headOk && set.HeadPositionMaxShift > 0f ? _stance.Weight : 0f;
            // the pelvis turns smoothly too (PelvisSeconds): its hip joints and the knees' plane
            // would otherwise carry the network's frame-to-frame wobble into the planted legs
            _pelvis = _hasPelvis ? Quat.Slerp(_pelvis, pelvis, SolverMath.SmoothingAlpha(dt, PelvisSeconds)) : pelvis;
            _hasPelvis = true;
            if (hold > 0f)
            {
                pelvis = Quat.Slerp(pelvis, _pelvis, hold);
                g[_hips] = RetargetMath.BoneWorld(Quat.Identity, pelvis, _rig.RestRotation(_hips));
                ForwardKinematics(g, p, p[_hips], f);
            }
            if (hold > 0f && _spine >= 0)
            {
                float lift = Math.Max(0f, Math.Min(Above(p, _lHip, _lKnee, _lAnkle, _stance.Left), Above(p, _rHip, _rKnee, _rAnkle, _stance.Right)));
                Vec3 move = (lean + new Vec3(0f, Math.Min(lift, MaxSpineLean / s), 0f)) * -hold;
                if (move.LengthSquared > 1e-10f)
                {
                    Translate(p, move);
                    Straighten(g, p, f, pose, output.HeadTarget, hold);
                    Vec3 eye = Eye(g, p, f), root = p[_spine];
                    Quat swing = SolverMath.FromTo(eye - root, output.HeadTarget - root);
                    for (int b = 0; b < g.Length; b++)
                        if (_upper[b] && !(b == _head && set.HeadRotation)) g[b] = (swing * g[b]).Normalized;
                    ForwardKinematics(g, p, p[_hips], f);
                    Translate(p, SolverMath.ClampLength(output.HeadTarget - Eye(g, p, f), set.HeadPositionMaxShift / s));
                }
            }

            // 4. Legs: ground contact and foot lock by leg IK (the network's feet), the stance's
            // plants while the player stands, then the floor clamp.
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
            // the feet that must reach their targets (the body drops for them): the lower foot on the
            // floor, or every planted foot of the stance
            bool lReach = dy != 0f && lSole <= rSole, rReach = dy != 0f && lSole > rSole;
            if (set.Stance && set.GroundContact)
            {
                var st = new FootStance.Input
                {
                    Hips = p[_hips], Pelvis = pelvis,
                    LeftHip = p[_lHip], RightHip = p[_rHip],
                    LeftAnkle = lTarget, RightAnkle = rTarget,
                    LeftFoot = pose.GlobalRotations[16], RightFoot = pose.GlobalRotations[17],
                    LeftLeg = LegLength(p, _lHip, _lKnee, _lAnkle), RightLeg = LegLength(p, _rHip, _rKnee, _rAnkle),
                    Head = output.HeadTarget, HeadTracked = headOk,
                    UprightHeight = FootStance.UprightFraction * standingEye,
                    AnkleY = floor + ankle, Floor = floor, MaxDrop = MaxContactDrop * f + HeelRise / s, Scale = s, DeltaTime = dt,
                };
                _stance.Update(in st, out Vec3 lPlant, out Quat lHeading, out Vec3 rPlant, out Quat rHeading);
                float w = _stance.Weight;
                if (w > 0f)
                {
                    lTarget = Vec3.Lerp(lTarget, lPlant, w);
                    rTarget = Vec3.Lerp(rTarget, rPlant, w);
                    g[_lAnkle] = RetargetMath.BoneWorld(Quat.Identity, Quat.Slerp(pose.GlobalRotations[16], lHeading, w), _rig.RestRotation(_lAnkle));
                    g[_rAnkle] = RetargetMath.BoneWorld(Quat.Identity, Quat.Slerp(pose.GlobalRotations[17], rHeading, w), _rig.RestRotation(_rAnkle));
                    // under one half (blending in or out, at every slow-down of a walk) the
                    // network's lower foot keeps its ground contact and the drop for it
                    if (w >= 0.5f)
                    {
                        bool lStands = !_stance.Left.Stepping, rStands = !_stance.Right.Stepping;
                        lGround = lStands; rGround = rStands;
                        lReach = lStands; rReach = rStands;
                    }
                }
            }
            Vec3 knee = pelvis * new Vec3(0f, 0f, 0.1f * f); // knees bend forward
            Leg(g, p, _lHip, _lKnee, _lAnkle, lTarget, knee);
            Leg(g, p, _rHip, _rKnee, _rAnkle, rTarget, knee);
            ForwardKinematics(g, p, p[_hips], f);
            // The standing feet's legs are too short from where the head put the hips (the network's
            // pelvis too high for its legs, the spine already straight, or the soft reach holding a
            // knee short of straight): a planted foot first rises onto its toes by at most HeelRise,
            // then the body drops by the rest, at most MaxContactDrop, so the feet stand rather than
            // float and the eyes give way last. The give eases in and out over DropSeconds: a drop
            // that follows each frame's knee flickers the eyes against the HMD.
            // (while walking the drop follows at once: a foot that swings through its reach lags otherwise)
            bool standing = _stance.Weight >= 0.5f && set.Stance && set.GroundContact;
            float heelMax = standing ? HeelRise / s : 0f;
            float miss = Math.Max(lReach ? p[_lAnkle].Y - lTarget.Y : 0f, rReach ? p[_rAnkle].Y - rTarget.Y : 0f);
            float wanted = MathUtil.Clamp(miss, 0f, MaxContactDrop * f + heelMax);
            _drop = _hasDrop && standing ? _drop + (wanted - _drop) * SolverMath.SmoothingAlpha(dt, DropSeconds) : wanted;
            _hasDrop = true;
            float heel = Math.Min(_drop, heelMax), drop = _drop - heel;
            if (_drop > 1e-5f)
            {
                if (lReach) lTarget.Y += heel;
                if (rReach) rTarget.Y += heel;
                Translate(p, new Vec3(0f, -drop, 0f));
                Leg(g, p, _lHip, _lKnee, _lAnkle, lTarget, knee);
                Leg(g, p, _rHip, _rKnee, _rAnkle, rTarget, knee);
                ForwardKinematics(g, p, p[_hips], f);
            }
            if (set.FloorClamp)
            {
                // no sole below the floor, and no other bone either (a body lying on it)
                float lowest = Math.Min(Math.Min(p[_lAnkle].Y - ankle, p[_rAnkle].Y - ankle) - floor, -BodyBelowFloor(p, _bodyBones, floor));
                if (lowest < 0f) Translate(p, new Vec3(0f, -lowest, 0f));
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
            output.HeightMap = heightMap;
            output.EyePoint = Eye(g, p, f);
            output.LeftSoleHeight = p[_lAnkle].Y - ankle - floor;
            output.RightSoleHeight = p[_rAnkle].Y - ankle - floor;
            output.LeftFootGrounded = lGround || (_stance.Weight < 0.5f && _leftFoot.Locked);
            output.RightFootGrounded = rGround || (_stance.Weight < 0.5f && _rightFoot.Locked);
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

        // The ankle aims short of a target near the leg's full reach, approaching it exponentially
        // (soft IK): a two-bone solve snaps the knee straight and back as the target crosses the
        // reach, which a standing leg does many times a second.
        static bool Leg(Quat[] g, Vec3[] p, int hip, int knee, int ankle, Vec3 target, Vec3 hint)
        {
            if (!target.IsFinite || Vec3.Distance(target, p[ankle]) < 1e-5f) return false;
            float reach = LegLength(p, hip, knee, ankle), start = SoftReachStart * reach, room = reach - start;
            Vec3 d = target - p[hip];
            float len = d.Length;
            if (len > start && room > 1e-5f)
                target = p[hip] + d * ((start + room * (1f - (float)Math.Exp(-(len - start) / room))) / len);
            return Chain(g, p, hip, knee, ankle, target, hint);
        }

        // The hips held low enough for the planted legs leave the eyes short of the HMD when the
        // network's spine is bent: unbend it (each spine and neck joint towards straight by the same
        // fraction, found by bisection) until the eye point is as far from the spine's root as the
        // HMD is, at most straight; the caller's swing then points it at the HMD.
        void Straighten(Quat[] g, Vec3[] p, float f, AvatarPose pose, Vec3 hmd, float weight)
        {
            Vec3 root = p[_spine];
            float want = Vec3.Distance(hmd, root);
            if (Vec3.Distance(Eye(g, p, f), root) >= want) return;
            float lo = 0f, hi = 1f, dLo = Vec3.Distance(Eye(g, p, f), root);
            SpineAt(g, p, f, pose, hi * weight);
            float dHi = Vec3.Distance(Eye(g, p, f), root);
            if (dHi <= want) return;
            for (int i = 0; i < StraightenSteps; i++)
            {
                float mid = 0.5f * (lo + hi);
                SpineAt(g, p, f, pose, mid * weight);
                float d = Vec3.Distance(Eye(g, p, f), root);
                if (d > want) { hi = mid; dHi = d; } else { lo = mid; dLo = d; }
            }
            // the last bracket interpolated: a bisection's steps alone would move the body by their
            // size from one frame to the next
            float k = dHi - dLo > 1e-7f ? lo + (hi - lo) * (want - dLo) / (dHi - dLo) : hi;
            SpineAt(g, p, f, pose, MathUtil.Clamp(k, lo, hi) * weight);
        }

        // the spine and neck joints' local rotations (canonical) a fraction k of the way to straight
        void SpineAt(Quat[] g, Vec3[] p, float f, AvatarPose pose, float k)
        {
            Quat parentIn = pose.GlobalRotations[0];
            Quat parent = Quat.Slerp(parentIn, FootStance.Yaw(parentIn), k);
            for (int slot = 1; slot <= 4; slot++)
            {
                Quat c = pose.GlobalRotations[slot];
                Quat local = parentIn.Conjugate * c;
                parentIn = c;
                parent = (parent * Quat.Slerp(local, Quat.Identity, k)).Normalized;
                int b = _rig.BoneOf(slot);
                if (b >= 0) g[b] = RetargetMath.BoneWorld(Quat.Identity, parent, _rig.RestRotation(b));
            }
            ForwardKinematics(g, p, p[_hips], f);
        }

        // How far the hips stand above the height from which the leg reaches its plant at the soft
        // reach (negative: below it; 0 for a foot not planted).
        static float Above(Vec3[] p, int hip, int knee, int ankle, in FootStance.Foot foot)
        {
            if (foot.Stepping) return float.PositiveInfinity;
            float reach = SoftReachStart * LegLength(p, hip, knee, ankle);
            Vec3 d = p[hip] - foot.Plant;
            float h2 = d.X * d.X + d.Z * d.Z;
            if (h2 >= reach * reach) return 0f;
            return d.Y - (float)Math.Sqrt(reach * reach - h2);
        }

        static float LegLength(Vec3[] p, int hip, int knee, int ankle) => Vec3.Distance(p[hip], p[knee]) + Vec3.Distance(p[knee], p[ankle]);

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
