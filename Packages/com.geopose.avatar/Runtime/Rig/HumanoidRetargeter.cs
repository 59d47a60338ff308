using GeoPose.Core;
using UnityEngine;

namespace GeoPose.Avatar
{
    /// <summary>
    /// Drives any Humanoid rig from its own T-pose: per bone,
    /// <c>world = trackingToWorld * canonicalGlobal * restRelative</c> (<see cref="RetargetMath"/>),
    /// the hips' position from the model, then the head to the HMD, two-bone arm IK to the
    /// controllers, foot lock and floor clamp (<see cref="RigOptions"/>). Bones the rig lacks
    /// (UpperChest, Neck, Shoulders are optional in Unity's Humanoid) are skipped: their children
    /// still get absolute world rotations. Allocation-free per frame.
    /// </summary>
    public sealed class HumanoidRetargeter : IPoseRetargeter
    {
        /// <summary>The Humanoid bone that carries each canonical rotation joint (conventions.md order).</summary>
        public static readonly HumanBodyBones[] CanonicalBones =
        {
            HumanBodyBones.Hips, HumanBodyBones.Spine, HumanBodyBones.Chest, HumanBodyBones.UpperChest,
            HumanBodyBones.Neck, HumanBodyBones.Head,
            HumanBodyBones.LeftShoulder, HumanBodyBones.LeftUpperArm, HumanBodyBones.LeftLowerArm,
            HumanBodyBones.RightShoulder, HumanBodyBones.RightUpperArm, HumanBodyBones.RightLowerArm,
            HumanBodyBones.LeftUpperLeg, HumanBodyBones.LeftLowerLeg,
            HumanBodyBones.RightUpperLeg, HumanBodyBones.RightLowerLeg,
            HumanBodyBones.LeftFoot, HumanBodyBones.RightFoot,
        };

        const int Pelvis = 0, HeadJoint = 5, LUpper = 7, LLower = 8, RUpper = 10, RLower = 11;
        const int LHip = 12, LKnee = 13, RHip = 14, RKnee = 15, LAnkle = 16, RAnkle = 17;
        static readonly Vec3 EyeOffset = new Vec3(0f, 0.08f, 0.10f); // conventions.md, imaginary HMD

        readonly Animator _animator;
        readonly RigOptions _options;
        readonly Transform[] _bones = new Transform[CanonicalBones.Length];
        readonly Quat[] _restRelative = new Quat[CanonicalBones.Length];
        Transform _leftHand, _rightHand;
        Quat _leftHandRest, _rightHandRest;
        float _ankleHeight, _eyeHeight;
        readonly FootLock _leftFoot = new FootLock(), _rightFoot = new FootLock();

        sealed class FootLock
        {
            public bool Locked, HasPrevious;
            public Vec3 LockedAt, Previous;
        }

        /// <summary>Wraps a Humanoid Animator. Call <see cref="CaptureRestPose"/> while the rig is in T-pose.</summary>
        public HumanoidRetargeter(Animator animator, RigOptions options)
        {
            _animator = animator;
            _options = options ?? new RigOptions();
        }

        /// <inheritdoc/>
        public bool IsReady { get; private set; }

        /// <inheritdoc/>
        public float RigEyeHeight => _eyeHeight;

        /// <summary>Why the rig cannot be driven (null when it can).</summary>
        public string Problem { get; private set; }

        /// <inheritdoc/>
        public void CaptureRestPose()
        {
            IsReady = false;
            if (_animator == null) { Problem = "no Animator"; return; }
            if (_animator.avatar == null || !_animator.avatar.isHuman || !_animator.avatar.isValid)
            {
                Problem = "the Animator has no valid Humanoid Avatar";
                return;
            }
            Transform root = _animator.transform;
            Quat rootRot = UnityConvert.ToCore(root.rotation);
            for (int j = 0; j < CanonicalBones.Length; j++)
            {
                _bones[j] = _animator.GetBoneTransform(CanonicalBones[j]);
                _restRelative[j] = _bones[j] != null
                    ? RetargetMath.RestRelative(rootRot, UnityConvert.ToCore(_bones[j].rotation))
                    : Quat.Identity;
            }
            _leftHand = _animator.GetBoneTransform(HumanBodyBones.LeftHand);
            _rightHand = _animator.GetBoneTransform(HumanBodyBones.RightHand);
            if (_leftHand != null) _leftHandRest = RetargetMath.RestRelative(rootRot, UnityConvert.ToCore(_leftHand.rotation));
            if (_rightHand != null) _rightHandRest = RetargetMath.RestRelative(rootRot, UnityConvert.ToCore(_rightHand.rotation));
            Problem = null;
            foreach (int j in new[] { Pelvis, 1, HeadJoint, LUpper, LLower, RUpper, RLower, LHip, LKnee, RHip, RKnee, LAnkle, RAnkle })
                if (_bones[j] == null) { Problem = "the Humanoid has no " + CanonicalBones[j] + " bone"; return; }
            if (_leftHand == null || _rightHand == null) { Problem = "the Humanoid has no hand bones"; return; }
            float rootY = root.position.y;
            _ankleHeight = System.Math.Max(0f, 0.5f * (_bones[LAnkle].position.y + _bones[RAnkle].position.y) - rootY);
            Vec3 eye = UnityConvert.ToCore(_bones[HeadJoint].position) + rootRot * EyeOffset;
            _eyeHeight = eye.Y - rootY;
            _leftFoot.Locked = _rightFoot.Locked = false;
            _leftFoot.HasPrevious = _rightFoot.HasPrevious = false;
            IsReady = _eyeHeight > 0.3f;
            if (!IsReady) Problem = "the rig's head is not above its root (is the rig in T-pose, upright?)";
        }

        /// <inheritdoc/>
        public void Apply(in RetargetInput input)
        {
            if (!IsReady || input.Pose == null) return;
            AvatarPose pose = input.Pose;
            Transform space = input.TrackingSpace;
            Quat toWorld = space != null ? UnityConvert.ToCore(space.rotation) : Quat.Identity;
            Vec3 spacePos = space != null ? UnityConvert.ToCore(space.position) : Vec3.Zero;
            float user = Finite(input.UserScale, 1f), rig = Finite(input.RigScale, 1f);

            // 1. Hips position: horizontal at the user's scale (the avatar stays under the user),
            //    height at the rig's (a short rig does not float).
            Vec3 p = pose.PelvisPosition;
            Vec3 hipsTracking = new Vec3(p.X * user, p.Y * rig, p.Z * user);
            Vec3 hipsWorld = toWorld * hipsTracking + spacePos;

            // 2. Rotations, parents first (the canonical order is topological).
            for (int j = 0; j < _bones.Length; j++)
            {
                if (_bones[j] == null) continue;
                Quat g = j == Pelvis ? pose.PelvisRotation : pose.GlobalRotations[j];
                if (!g.IsFinite) continue;
                _bones[j].rotation = UnityConvert.ToUnity(RetargetMath.BoneWorld(toWorld, g, _restRelative[j]));
            }
            _bones[Pelvis].position = UnityConvert.ToUnity(hipsWorld);

            TrackerFrame t = input.Trackers;
            // 3. Head: rotation to the HMD, hips shifted (bounded) so the eyes meet it (heights at rig scale).
            if (t.Head.Tracked && t.Head.Position.IsFinite && t.Head.Rotation.IsFinite)
            {
                Quat headWorld = toWorld * t.Head.Rotation;
                if (_options.headRotation)
                    _bones[HeadJoint].rotation = UnityConvert.ToUnity(RetargetMath.BoneWorld(toWorld, t.Head.Rotation, _restRelative[HeadJoint]));
                if (_options.headPositionMaxShift > 0f)
                {
                    Vec3 eye = UnityConvert.ToCore(_bones[HeadJoint].position) + headWorld * (EyeOffset * rig);
                    // Heights on the rig's scale, like the hips: a rig taller or shorter than the
                    // user keeps its own standing eye height instead of being pulled to the HMD's.
                    Vec3 hmd = t.Head.Position;
                    Vec3 target = toWorld * new Vec3(hmd.X, hmd.Y * (rig / user), hmd.Z) + spacePos;
                    Vec3 shift = SolverMath.ClampLength(target - eye, _options.headPositionMaxShift);
                    _bones[Pelvis].position = UnityConvert.ToUnity(UnityConvert.ToCore(_bones[Pelvis].position) + shift);
                }
            }

            // 4. Legs: foot lock (leg IK to the pinned point), then the floor clamp.
            float floorY = spacePos.Y;
            if (_options.footLock)
            {
                LockFoot(_leftFoot, LHip, LKnee, LAnkle, toWorld, floorY, input.DeltaTime);
                LockFoot(_rightFoot, RHip, RKnee, RAnkle, toWorld, floorY, input.DeltaTime);
            }
            if (_options.floorClamp)
            {
                float lowest = System.Math.Min(_bones[LAnkle].position.y, _bones[RAnkle].position.y) - _ankleHeight;
                if (lowest < floorY)
                {
                    Vector3 hp = _bones[Pelvis].position;
                    hp.y += floorY - lowest;
                    _bones[Pelvis].position = hp;
                }
            }

            // 5. Arms: hands on the controllers.
            Arm(t.Left, LUpper, LLower, _leftHand, _leftHandRest, -1f, toWorld, spacePos, user);
            Arm(t.Right, RUpper, RLower, _rightHand, _rightHandRest, 1f, toWorld, spacePos, user);
        }

        void Arm(TrackerSample c, int upper, int lower, Transform hand, Quat handRest, float side, Quat toWorld, Vec3 spacePos, float user)
        {
            if (!c.Tracked || !c.Position.IsFinite || !c.Rotation.IsFinite) return;
            Quat ctrlWorld = (toWorld * c.Rotation).Normalized;
            if (_options.armIK)
            {
                // The tracked point is controllerToWrist beyond the wrist along the T-pose hand (x axis).
                Vec3 ctrl = toWorld * c.Position + spacePos;
                Vec3 wrist = ctrl - ctrlWorld * new Vec3(side * _options.controllerToWrist * user, 0f, 0f);
                Vec3 root = UnityConvert.ToCore(_bones[upper].position);
                Vec3 mid = UnityConvert.ToCore(_bones[lower].position);
                Vec3 tip = UnityConvert.ToCore(hand.position);
                // Elbows hang down and back: bias the model's elbow that way so a straight arm still bends sensibly.
                Vec3 hint = mid + toWorld * new Vec3(0f, -0.1f, -0.05f);
                if (TwoBoneIK.Solve(root, mid, tip, wrist, hint, out Quat rd, out Quat md))
                {
                    Quat up = UnityConvert.ToCore(_bones[upper].rotation), lo = UnityConvert.ToCore(_bones[lower].rotation);
                    _bones[upper].rotation = UnityConvert.ToUnity((rd * up).Normalized);
                    _bones[lower].rotation = UnityConvert.ToUnity((rd * md * lo).Normalized);
                }
            }
            if (_options.handRotation)
                hand.rotation = UnityConvert.ToUnity(RetargetMath.BoneWorld(toWorld, c.Rotation, handRest));
        }

        void LockFoot(FootLock f, int hip, int knee, int ankle, Quat toWorld, float floorY, float dt)
        {
            Vec3 a = UnityConvert.ToCore(_bones[ankle].position);
            bool onFloor = a.Y - _ankleHeight - floorY < 0.04f;
            float speed = 0f;
            if (f.HasPrevious && dt > 1e-4f)
            {
                Vec3 d = a - f.Previous;
                speed = (float)System.Math.Sqrt(d.X * d.X + d.Z * d.Z) / dt;
            }
            f.Previous = a;
            f.HasPrevious = true;
            if (!f.Locked)
            {
                if (onFloor && speed < _options.footLockSpeed) { f.Locked = true; f.LockedAt = a; }
                return;
            }
            Vec3 drift = a - f.LockedAt;
            if (!onFloor || (drift.X * drift.X + drift.Z * drift.Z) > _options.footLockRelease * _options.footLockRelease)
            {
                f.Locked = false;
                return;
            }
            Vec3 target = new Vec3(f.LockedAt.X, a.Y, f.LockedAt.Z);
            Vec3 root = UnityConvert.ToCore(_bones[hip].position), mid = UnityConvert.ToCore(_bones[knee].position);
            Vec3 hint = mid + toWorld * new Vec3(0f, 0f, 0.1f); // knees forward
            if (TwoBoneIK.Solve(root, mid, a, target, hint, out Quat rd, out Quat md))
            {
                Quat footWorld = UnityConvert.ToCore(_bones[ankle].rotation);
                Quat up = UnityConvert.ToCore(_bones[hip].rotation), lo = UnityConvert.ToCore(_bones[knee].rotation);
                _bones[hip].rotation = UnityConvert.ToUnity((rd * up).Normalized);
                _bones[knee].rotation = UnityConvert.ToUnity((rd * md * lo).Normalized);
                _bones[ankle].rotation = UnityConvert.ToUnity(footWorld); // the foot keeps its predicted orientation
            }
        }

        static float Finite(float v, float fallback) => MathUtil.IsFinite(v) && v > 1e-3f ? v : fallback;
    }
}
