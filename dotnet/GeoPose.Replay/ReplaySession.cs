using System;
using System.Diagnostics;
using System.IO;
using GeoPose.Core;

namespace GeoPose.Replay
{
    /// <summary>What one mode of a replay measured.</summary>
    public sealed class ModeResult
    {
        /// <summary>The mode.</summary>
        public PoseModelKind Kind;
        /// <summary>The avatar measures (summary keys).</summary>
        public AvatarMetrics Metrics;
        /// <summary>Pipeline counters at the end.</summary>
        public PipelineStats Stats;
        /// <summary>The calibrated eye height at the end, metres, and whether it was measured or set.</summary>
        public float EyeHeight; /** <summary>See <see cref="EyeHeight"/>.</summary> */ public bool EyeHeightCalibrated;
        /// <summary>The other backend: mean ms per frame and the largest difference of the model's points, metres (NaN when not run).</summary>
        public double OtherMs = double.NaN, OtherMaxDifference = double.NaN;
        /// <summary>Ground-truth comparison (NaN without positions): the model's pose and the rig's, cm, and frames compared.</summary>
        public double MpjpeCm = double.NaN, RootPeCm = double.NaN, RigMpjpeCm = double.NaN, RigRootPeCm = double.NaN;
        /// <summary>See <see cref="MpjpeCm"/>.</summary>
        public long TruthFrames;
        /// <summary>The rig's feet against the truth's planted feet (canonical-layout rigs with ground truth).</summary>
        public readonly PlantedFeet Planted = new PlantedFeet();
        /// <summary>Frames written to the BVH, and its rate.</summary>
        public long BvhFrames; /** <summary>See <see cref="BvhFrames"/>.</summary> */ public double BvhRate;
        /// <summary>Files written.</summary>
        public string BvhPath, TimelinePath, StripPath;
        /// <summary>Input gaps cut out of the replay clock.</summary>
        public long GapsCut;
        /// <summary>The auto convention's offset estimate per hand (0 left, 1 right) at the end and after the first half of the rows; null for the other conventions.</summary>
        public Quat[] OffsetEstimate, OffsetEstimateAtHalf;
        /// <summary>Whether each hand's estimate had enough evidence to be used (else it is the starting offset).</summary>
        public bool[] OffsetEstimated;
        /// <summary>Frames whose output came from rejected or clamped input: a tracker the guard rejected or held, or an eye height clamped into the supported range.</summary>
        public long RejectedFrames;
        /// <summary>Whether the final eye height is a measured one clamped into the supported range, and the measured one, metres.</summary>
        public bool EyeHeightClamped; /** <summary>See <see cref="EyeHeightClamped"/>.</summary> */ public float MeasuredEyeHeight;
        /// <summary>What viewer.html shows beyond the BVH (null: no viewer).</summary>
        public ViewerTrack Viewer;
    }

    /// <summary>
    /// Replays a tracker recording through the avatar driver (<see cref="AvatarDriver"/>: device
    /// offsets, calibration, scaling, pipeline, smoothing, retarget solve) for one mode, streaming:
    /// one row read, one driver step, its measures and BVH samples written, nothing kept per frame.
    /// The other backend, when asked for, runs the same rows in lockstep.
    /// </summary>
    public static class ReplaySession
    {
        /// <summary>The files a mode writes into the output folder: its BVH, timeline and skeleton strip.</summary>
        public static string BvhPath(string dir, string mode) => Path.Combine(dir, "geopose-" + mode + ".bvh");
        /// <summary>See <see cref="BvhPath"/>.</summary>
        public static string TimelinePath(string dir, string mode) => Path.Combine(dir, "timeline-" + mode + ".png");
        /// <summary>See <see cref="BvhPath"/>.</summary>
        public static string StripPath(string dir, string mode) => Path.Combine(dir, "skeletons-" + mode + ".png");

        /// <summary>Driver settings for a replay: the component's defaults, then the options' switches.</summary>
        public static AvatarDriverSettings Settings(ReplayOptions o)
        {
            var s = new AvatarDriverSettings();
            ControllerConvention c = o.Controllers ?? ControllerConvention.Tracker;
            s.ApplyDeviceOffsets = c != ControllerConvention.Tracker;   // tracker poses need no offset
            s.DeviceOffsets.UseConvention(c);
            s.EstimateControllerOffsets = c == ControllerConvention.Auto;
            s.ControllerPrior = o.ControllerPrior;
            s.AutoCalibrateHeight = o.Calibration && float.IsNaN(o.EyeHeight);
            s.Pipeline.Smoothing = o.Smoothing;
            s.Pipeline.InputSmoothing = o.Smoothing && o.InputSmoothing;
            s.Rig.ArmIK = o.ArmIK;
            s.Rig.GroundContact = o.Feet;
            s.Rig.FootLock = o.Feet;
            s.Rig.Stance = o.StanceOn;
            s.Rig.FloorClamp = o.Feet;
            s.Rig.ScaleToUser = o.ScaleRigToUser;
            s.Rig.FloorHeight = o.FloorHeight;
            return s;
        }

        /// <summary>Runs one mode. progress(fraction) is called now and then; the rig is the avatar measured.</summary>
        public static ModeResult Run(ReplayOptions o, PoseModelKind kind, RigDescription rig, ReplayTruth truth, RecordingScan scan,
                                     string modeName, Action<long> progress = null)
        {
            var settings = Settings(o);
            string other = o.Backend == Backends.Managed ? Backends.OnnxRuntime : Backends.Managed;
            double bvhRate = o.BvhRate > 0 ? o.BvhRate : DefaultBvhRate(scan);
            var r = new ModeResult { Kind = kind, Metrics = new AvatarMetrics(rig, settings.Rig, 1.0 / DefaultBvhRate(scan)) };
            using IPoseModel model = ReplayRunner.Open(o.Backend, kind, o.ModelDir);
            using IPoseModel otherModel = o.Compare ? ReplayRunner.Open(other, kind, o.ModelDir) : null;
            if (o.Warmup)
            {
                Warm(model, rig, settings);
                if (otherModel != null) Warm(otherModel, rig, settings);
            }
            using var driver = new AvatarDriver(model, rig, settings);
            using var otherDriver = otherModel != null ? new AvatarDriver(otherModel, rig, Settings(o)) : null;
            if (!float.IsNaN(o.EyeHeight))
            {
                if (!driver.CalibrateHeight(o.EyeHeight))
                    throw new ReplayException("--eye-height " + o.EyeHeight + " m is not a plausible standing eye height (" + HeightCalibration.MinEyeHeight + "-" + HeightCalibration.MaxEyeHeight + " m)");
                otherDriver?.CalibrateHeight(o.EyeHeight);
            }
            var clock = new ReplayClock(settings.Pipeline.MaxGapSeconds, settings.Pipeline.NominalFrameSeconds);
            r.BvhRate = bvhRate;
            r.BvhPath = BvhPath(o.OutDir, modeName);
            var plots = o.Pictures ? new ReplayPlots(scan.Rows) : null;
            var truthNow = new Vec3[CanonicalSkeleton.PointCount];
            var modelNow = new Vec3[CanonicalSkeleton.PointCount];
            bool rigIsCanonical = rig.BoneCount == CanonicalSkeleton.PointCount;
            Skeleton truthSkeleton = truth != null && truth.Offsets != null ? Skeleton.CanonicalWithOffsets(truth.Offsets) : null;
            r.Viewer = o.Viewer ? new ViewerTrack(truthSkeleton != null) : null;
            double mp = 0, rp = 0, rmp = 0, rrp = 0, otherSeconds = 0, maxDiff = 0;
            long otherFrames = 0;
            float floor = settings.Rig.FloorHeight;
            using (var bvh = new RigBvhWriter(r.BvhPath, rig, bvhRate))
            using (var input = TrackerInput.Open(o.Recording, o.MaxLineChars))
            {
                input.RowClockSeconds = scan.RowClockSeconds;
                while (input.Next(out TrackerFrame frame, out _))
                {
                    long lost0 = driver.Pipeline.Stats.FramesWithLostTrackers;
                    long t0 = Stopwatch.GetTimestamp();
                    RigPose pose = driver.Step(in frame);
                    long t1 = Stopwatch.GetTimestamp();
                    bool advanced = clock.Advance(frame.Time);
                    AvatarPose canonical = driver.CanonicalPose();
                    if (otherDriver != null)
                    {
                        long u0 = Stopwatch.GetTimestamp();
                        otherDriver.Step(in frame);
                        otherSeconds += (Stopwatch.GetTimestamp() - u0) / (double)Stopwatch.Frequency;
                        otherFrames++;
                        Vec3[] a = canonical.Positions, b = otherDriver.CanonicalPose().Positions;
                        for (int j = 0; j < a.Length; j++) maxDiff = Math.Max(maxDiff, Vec3.Distance(a[j], b[j]));
                    }
                    TrackerFrame trackers = driver.Trackers();
                    HeightCalibration h = driver.Height();
                    if (driver.Pipeline.Stats.FramesWithLostTrackers != lost0 || h.IsClamped) r.RejectedFrames++;
                    bool haveTruth = truthSkeleton != null && truth.At(canonical.Time, truthNow);
                    r.Metrics.Add(pose, canonical, in trackers, h.UserEyeHeight, h.InputScale, clock.Now, advanced,
                                  (t1 - t0) / (double)Stopwatch.Frequency, h.IsCalibrated, haveTruth ? truthNow : null);
                    bvh.Sample(clock.Now, pose);

                    if (haveTruth)
                    {
                        // the model's pose on the truth's skeleton (forward kinematics here, whatever skeleton
                        // the driver decodes on), the pelvis back in tracking space at the user's scale
                        float s = h.InputScale;
                        Vec3 pel = canonical.PelvisPosition;
                        modelNow[0] = new Vec3(pel.X / s, pel.Y / s + floor, pel.Z / s);
                        for (int j = 1; j < modelNow.Length; j++)
                        {
                            int par = truthSkeleton.Parent(j);
                            modelNow[j] = modelNow[par] + canonical.GlobalMatrices[par] * truthSkeleton.Offset(j);
                        }
                        mp += PoseMetrics.MpjpeCm(modelNow, truthNow); rp += PoseMetrics.RootPeCm(modelNow, truthNow);
                        if (rigIsCanonical)
                        {
                            rmp += PoseMetrics.MpjpeCm(pose.Positions, truthNow); rrp += PoseMetrics.RootPeCm(pose.Positions, truthNow);
                            // after the height calibration, as the targets are: before it the rig
                            // is sized by a guess, and the model's first frames are its warm-up
                            if (h.IsCalibrated || !settings.AutoCalibrateHeight) r.Planted.Add(truthNow, canonical.Time, pose.Positions, clock.Now);
                        }
                        r.TruthFrames++;
                    }
                    r.Viewer?.Add(bvh.Frames, clock.Now, in trackers, r.Metrics.Last, haveTruth ? truthNow : null);
                    if (plots != null)
                    {
                        Hand(pose, rig, trackers, settings.Rig, h, out double le, out double re, out double he);
                        plots.Add(clock.Now, pose, rig.Hips, floor, trackers.Head.Tracked ? trackers.Head.Position.Y - floor : double.NaN,
                                  Math.Min(pose.LeftSoleHeight, pose.RightSoleHeight), le, re, he, haveTruth ? truthNow : null);
                    }
                    if (input.Rows == (scan.Rows + 1) / 2 && driver.ControllerOffsets() != null)
                        r.OffsetEstimateAtHalf = new[] { driver.ControllerOffsets().Offset(0), driver.ControllerOffsets().Offset(1) };
                    if (progress != null && (input.Rows & 1023) == 0) progress(input.Rows);
                }
                r.BvhFrames = bvh.Finish();
            }
            r.Stats = driver.Pipeline.Stats;
            r.EyeHeight = driver.Height().UserEyeHeight;
            r.EyeHeightCalibrated = driver.Height().IsCalibrated;
            r.EyeHeightClamped = driver.Height().IsClamped;
            r.MeasuredEyeHeight = driver.Height().MeasuredEyeHeight;
            r.GapsCut = clock.GapsCut;
            ControllerOffsetEstimator est = driver.ControllerOffsets();
            if (est != null)
            {
                r.OffsetEstimate = new[] { est.Offset(0), est.Offset(1) };
                r.OffsetEstimated = new[] { est.IsReady(0), est.IsReady(1) };
            }
            if (otherFrames > 0) { r.OtherMs = otherSeconds / otherFrames * 1000; r.OtherMaxDifference = maxDiff; }
            if (r.TruthFrames > 0)
            {
                r.MpjpeCm = mp / r.TruthFrames; r.RootPeCm = rp / r.TruthFrames;
                if (rigIsCanonical) { r.RigMpjpeCm = rmp / r.TruthFrames; r.RigRootPeCm = rrp / r.TruthFrames; }
            }
            if (plots != null)
            {
                string title = Path.GetFileName(o.Recording) + ": " + modeName + ", " + o.Backend;
                r.TimelinePath = TimelinePath(o.OutDir, modeName);
                plots.SaveTimeline(r.TimelinePath, SafeText.Of(title));
                r.StripPath = StripPath(o.OutDir, modeName);
                plots.SaveStrip(r.StripPath, SafeText.Of(title), rig, truth != null && truth.Frames > 0 ? Skeleton.CanonicalWithOffsets(truth.Offsets) : null);
            }
            return r;
        }

        // the same error measures as AvatarMetrics, per frame, for the timeline (NaN where untracked)
        static void Hand(RigPose o, RigDescription rig, in TrackerFrame t, RigSettings set, HeightCalibration h, out double left, out double right, out double head)
        {
            left = right = head = double.NaN;
            float map = o.HeightMap, floor = set.FloorHeight;
            Vec3 Map(Vec3 v) => new Vec3(v.X, floor + (v.Y - floor) * map, v.Z);
            float w = set.ControllerToWrist / h.InputScale;
            if (o.LeftTracked && Quat.TryNormalize(t.Left.Rotation, out Quat lq))
                left = Vec3.Distance(o.Positions[rig.BoneOf(RigDescription.LeftHandSlot)], Map(t.Left.Position - lq * new Vec3(-w, 0f, 0f)));
            if (o.RightTracked && Quat.TryNormalize(t.Right.Rotation, out Quat rq))
                right = Vec3.Distance(o.Positions[rig.BoneOf(RigDescription.RightHandSlot)], Map(t.Right.Position - rq * new Vec3(w, 0f, 0f)));
            if (o.HeadTracked)
            {
                int hb = rig.BoneOf(5);
                Vec3 eye = o.Positions[hb] + (o.Rotations[hb] * rig.RestRotation(hb).Conjugate) * (rig.EyeOffset * o.Scale);
                head = Vec3.Distance(eye, Map(t.Head.Position));
            }
        }

        static readonly double[] HeadsetRates = { 30, 50, 60, 72, 75, 80, 90, 100, 120, 144, 240 };

        /// <summary>
        /// The BVH rate for a recording: the headset rate (72, 90, 120 Hz, ...) its median step is
        /// within 1.5 % of (frame-time jitter moves the median a little), else the median rate
        /// rounded to 0.1 Hz; 60 when unknown.
        /// </summary>
        public static double DefaultBvhRate(RecordingScan scan)
        {
            double r = scan.Rate;
            if (!(r > 0) || double.IsInfinity(r)) return 60.0;
            foreach (double h in HeadsetRates) if (Math.Abs(r - h) <= 0.015 * h) return h;
            return Math.Clamp(Math.Round(r * 10) / 10, 1.0, 1000.0);
        }

        // First calls (ONNX Runtime's allocations and kernel choice, .NET promoting hot code to
        // optimised JIT) are not per-frame cost: run a throwaway driver on synthetic motion first.
        static void Warm(IPoseModel model, RigDescription rig, AvatarDriverSettings settings)
        {
            using var d = new AvatarDriver(model, rig, settings);
            var frames = SyntheticMotion.Stream(120, 90.0);
            var sw = Stopwatch.StartNew();
            int i = 0;
            while (sw.ElapsedMilliseconds < 300 || i < 120) { var f = frames[i % 120]; f.Time = i / 90.0; d.Step(in f); i++; }
        }
    }
}
