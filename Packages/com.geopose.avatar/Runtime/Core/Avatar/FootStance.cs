using System;

namespace GeoPose.Core
{
    /// <summary>
    /// Where the feet stand while the player stands (<see cref="RigSolver"/>'s stance, VRIK-style
    /// procedural stepping): each foot keeps a fixed plant on the floor while the body's support
    /// holds, and takes one step (lift, travel, plant) when the hips leave the support, when its
    /// plant goes out of the leg's reach, or after the body turned away from it. While the HMD moves
    /// at walking speed, or the player is low (crawling, lying), the network's feet lead instead,
    /// blended in and out over <see cref="BlendSeconds"/>. Lengths are at the training eye height
    /// and scaled with the user by the caller. Allocation-free; never NaN (non-finite input leaves
    /// the state as it was).
    /// </summary>
    public sealed class FootStance
    {
        /// <summary>The hips this far (horizontally) from the middle of the plants start a step, metres (VRIK's default).</summary>
        public const float SupportDistance = 0.4f;
        /// <summary>A plant further from its hip joint than this times the leg's length (and not under it) starts a step.</summary>
        public const float ReachFactor = 1.0f;
        /// <summary>How far beyond <see cref="ReachFactor"/> times the leg a plant may lie (from the hip lowered by the body's largest drop) before its foot steps, metres at the training eye height: closer, the foot stays and its ankle may stop that much short of the plant, since a step for a few cm is a lift the player never made.</summary>
        public const float ReachSlack = 0.03f;
        /// <summary>The body's heading turned this far since a foot landed starts a step of that foot, degrees (VRIK's default angle threshold). Measured against the body's heading at the landing, not the foot's own: a foot stands turned out from the body (each by its own amount), so a foot's heading would take the outer foot's splay for a turn.</summary>
        public const float TurnDegrees = 60f;
        /// <summary>Time constant of the body's heading that <see cref="TurnDegrees"/> is measured on (the network's pelvis turns back and forth faster than a player turns), seconds.</summary>
        public const float HeadingSeconds = 0.5f;
        /// <summary>Duration of one step, seconds.</summary>
        public const float StepSeconds = 0.3f;
        /// <summary>Highest a stepping sole rises, metres.</summary>
        public const float StepHeight = 0.06f;
        /// <summary>A step lands at most this far from the foot's place under its hip (the network's foot, clamped), metres.</summary>
        public const float StepRadius = 0.04f;
        /// <summary>The HMD's smoothed horizontal speed above which the player walks (the network's feet lead), m/s; below half of it the stance comes back.</summary>
        public const float WalkSpeed = 0.6f;
        /// <summary>Time constant of the HMD speed used for <see cref="WalkSpeed"/>, seconds.</summary>
        public const float SpeedSeconds = 0.25f;
        /// <summary>The stance holds while the HMD is above this fraction of the standing eye height.</summary>
        public const float UprightFraction = 0.6f;
        /// <summary>Time to hand the feet between the stance and the network, seconds.</summary>
        public const float BlendSeconds = 0.25f;

        /// <summary>One foot's state.</summary>
        public struct Foot
        {
            /// <summary>Where the ankle stands (floor height plus the ankle height).</summary>
            public Vec3 Plant;
            /// <summary>The foot's heading on its plant (a rotation about the vertical, canonical frame).</summary>
            public Quat Heading;
            /// <summary>The body's heading when the foot landed (what <see cref="TurnDegrees"/> is measured from).</summary>
            public Quat BodyHeading;
            /// <summary>Stepping: where the step left from, and its progress 0-1.</summary>
            public Vec3 From; /** <summary>See <see cref="From"/>.</summary> */ public Quat FromHeading;
            /// <summary>See <see cref="From"/>.</summary>
            public float Progress;
            /// <summary>Whether a step is under way.</summary>
            public bool Stepping;
        }

        Foot _left, _right;
        bool _planted, _walking, _haveHead, _haveHeading;
        Quat _heading = Quat.Identity;
        Vec3 _lastHead;
        float _speed, _weight;

        /// <summary>The left foot.</summary>
        public Foot Left => _left;
        /// <summary>The right foot.</summary>
        public Foot Right => _right;
        /// <summary>How much the stance holds the feet (0: the network's feet, 1: the plants).</summary>
        public float Weight => _weight;
        /// <summary>Whether the player is taken to walk.</summary>
        public bool Walking => _walking;

        /// <summary>Forgets the plants (after a teleport or a restart): the next frame plants where the network's feet are.</summary>
        public void Reset()
        {
            _left = default(Foot); _right = default(Foot);
            _planted = false; _walking = false; _haveHead = false; _haveHeading = false; _speed = 0f; _weight = 0f;
        }

        /// <summary>What the stance sees of one frame (tracking space, the user's scale).</summary>
        public struct Input
        {
            /// <summary>The hips (after the eyes were put on the HMD) and the pelvis rotation.</summary>
            public Vec3 Hips; /** <summary>See <see cref="Hips"/>.</summary> */ public Quat Pelvis;
            /// <summary>The hip joints.</summary>
            public Vec3 LeftHip, RightHip;
            /// <summary>The network's ankles, already on the floor where ground contact put them.</summary>
            public Vec3 LeftAnkle, RightAnkle;
            /// <summary>The network's feet (canonical global rotations).</summary>
            public Quat LeftFoot, RightFoot;
            /// <summary>Leg length (hip to knee to ankle).</summary>
            public float LeftLeg, RightLeg;
            /// <summary>The HMD's position and whether it is tracked.</summary>
            public Vec3 Head; /** <summary>See <see cref="Head"/>.</summary> */ public bool HeadTracked;
            /// <summary>The HMD's height that counts as upright (a fraction of the standing eye height), above the floor.</summary>
            public float UprightHeight;
            /// <summary>Floor height plus the ankle height: where a planted ankle stands.</summary>
            public float AnkleY, Floor;
            /// <summary>How far the body may drop and a heel rise so the feet reach their plants.</summary>
            public float MaxDrop;
            /// <summary>Training scale to the user's: lengths here are divided by it.</summary>
            public float Scale;
            /// <summary>Seconds since the last frame (0: unknown).</summary>
            public float DeltaTime;
        }

        /// <summary>
        /// Advances the stance by one frame and writes each foot's ankle target and heading (the
        /// caller blends them with the network's by <see cref="Weight"/>).
        /// </summary>
        public void Update(in Input x, out Vec3 leftTarget, out Quat leftHeading, out Vec3 rightTarget, out Quat rightHeading)
        {
            float s = x.Scale > 1e-3f ? x.Scale : 1f;
            float dt = x.DeltaTime;
            if (x.HeadTracked && x.Head.IsFinite)
            {
                if (_haveHead && dt > 0f)
                {
                    float v = Horizontal(x.Head - _lastHead) / dt;
                    _speed += (v - _speed) * SolverMath.SmoothingAlpha(dt, SpeedSeconds);
                }
                _lastHead = x.Head; _haveHead = true;
            }
            if (x.Pelvis.IsFinite)
            {
                Quat yaw = Yaw(x.Pelvis);
                _heading = _haveHeading ? Quat.Slerp(_heading, yaw, SolverMath.SmoothingAlpha(dt, HeadingSeconds)) : yaw;
                _haveHeading = true;
            }
            float walk = WalkSpeed / s;
            if (_walking ? _speed < 0.5f * walk : _speed > walk) _walking = !_walking;
            bool upright = x.HeadTracked && x.Head.Y - x.Floor > x.UprightHeight;
            bool hold = !_walking && upright;
            if (!_planted || !hold || _weight < 1f)
            {
                // the network leads, or the stance is still taking over: the plants wait where its
                // feet are, so the feet freeze where the network last put them instead of sliding
                // to where they stood when the player stopped (a model's first frames, a walk's
                // last step, are not where the feet come to rest)
                Plant(ref _left, Place(x.LeftHip, x.LeftAnkle, s), x.LeftFoot, x.AnkleY, _heading);
                Plant(ref _right, Place(x.RightHip, x.RightAnkle, s), x.RightFoot, x.AnkleY, _heading);
                _planted = true;
            }
            float rate = dt > 0f ? dt / BlendSeconds : 0f;
            _weight = MathUtil.Clamp(_weight + (hold ? rate : -rate), 0f, 1f);

            if (hold && !_left.Stepping && !_right.Stepping)
            {
                // which foot, if any, must step: out of reach first, then the turn, then the support
                float lNeed = Need(_left, x.LeftHip - new Vec3(0f, x.MaxDrop, 0f), x.LeftLeg, _heading, s);
                float rNeed = Need(_right, x.RightHip - new Vec3(0f, x.MaxDrop, 0f), x.RightLeg, _heading, s);
                if (lNeed <= 0f && rNeed <= 0f)
                {
                    Vec3 mid = 0.5f * (_left.Plant + _right.Plant);
                    if (Horizontal(x.Hips - mid) > SupportDistance / s)
                    {
                        // the foot further from where it belongs under the body steps first
                        lNeed = Horizontal(Place(x.LeftHip, x.LeftAnkle, s) - _left.Plant);
                        rNeed = Horizontal(Place(x.RightHip, x.RightAnkle, s) - _right.Plant);
                    }
                }
                if (lNeed > 0f || rNeed > 0f)
                {
                    ref Foot f = ref (lNeed >= rNeed ? ref _left : ref _right);
                    f.Stepping = true; f.Progress = 0f; f.From = f.Plant; f.FromHeading = f.Heading;
                }
            }
            Step(ref _left, x.LeftHip, x.LeftAnkle, x.LeftFoot, x.AnkleY, dt, s);
            Step(ref _right, x.RightHip, x.RightAnkle, x.RightFoot, x.AnkleY, dt, s);
            leftTarget = Target(_left, x.AnkleY, s); leftHeading = _left.Heading;
            rightTarget = Target(_right, x.AnkleY, s); rightHeading = _right.Heading;
        }

        // > 0: this foot must step (how urgently)
        static float Need(in Foot f, Vec3 hip, float leg, Quat heading, float s)
        {
            float away = Horizontal(f.Plant - hip);
            if (Vec3.Distance(f.Plant, hip) > ReachFactor * leg + ReachSlack / s && away > 0.15f / s) return 2f + away;
            if (Quat.AngleDeg(heading, f.BodyHeading) > TurnDegrees) return 1f;
            return 0f;
        }

        // the network's foot, within StepRadius of the point under its hip joint
        static Vec3 Place(Vec3 hip, Vec3 ankle, float s)
        {
            Vec3 d = new Vec3(ankle.X - hip.X, 0f, ankle.Z - hip.Z);
            d = SolverMath.ClampLength(d, StepRadius / s);
            return new Vec3(hip.X + d.X, ankle.Y, hip.Z + d.Z);
        }

        void Step(ref Foot f, Vec3 hip, Vec3 ankle, Quat foot, float ankleY, float dt, float s)
        {
            if (!f.Stepping) return;
            f.Progress = dt > 0f ? Math.Min(1f, f.Progress + dt / StepSeconds) : f.Progress;
            Vec3 to = Place(hip, ankle, s);
            float u = f.Progress * f.Progress * (3f - 2f * f.Progress);
            f.Plant = new Vec3(f.From.X + (to.X - f.From.X) * u, ankleY, f.From.Z + (to.Z - f.From.Z) * u);
            f.Heading = Quat.Slerp(f.FromHeading, Yaw(foot), u);
            if (f.Progress >= 1f) { f.Stepping = false; f.BodyHeading = _heading; }
        }

        static Vec3 Target(in Foot f, float ankleY, float s)
        {
            float lift = f.Stepping ? StepHeight / s * (float)Math.Sin(Math.PI * f.Progress) : 0f;
            return new Vec3(f.Plant.X, ankleY + lift, f.Plant.Z);
        }

        static void Plant(ref Foot f, Vec3 ankle, Quat foot, float ankleY, Quat body)
        {
            if (!ankle.IsFinite || !foot.IsFinite) return;
            f.Plant = new Vec3(ankle.X, ankleY, ankle.Z);
            f.Heading = Yaw(foot);
            f.BodyHeading = body;
            f.Stepping = false;
        }

        /// <summary>The rotation about the vertical that turns +Z to where <paramref name="q"/> turns it (its heading, level).</summary>
        public static Quat Yaw(Quat q)
        {
            Vec3 fw = q * Vec3.UnitZ;
            if (fw.X * fw.X + fw.Z * fw.Z < 1e-8f) return Quat.Identity;
            return Quat.AngleAxis((float)(Math.Atan2(fw.X, fw.Z) * (180.0 / Math.PI)), Vec3.UnitY);
        }

        static float Horizontal(Vec3 d) => (float)Math.Sqrt(d.X * d.X + d.Z * d.Z);
    }
}
