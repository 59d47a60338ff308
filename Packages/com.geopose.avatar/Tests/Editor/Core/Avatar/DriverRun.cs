using System;
using System.Collections.Generic;
using System.IO;
using NUnit.Framework;

namespace GeoPose.Core.Tests.Avatar
{
    /// <summary>What a replay through the avatar driver measured (the avatar as the user sees it).</summary>
    sealed class DriverStats
    {
        public int Frames, NaNFrames, StandingFrames, ContactFrames;
        public double HandErrorMean, HandErrorMax, HeadErrorMean, HeadErrorMax, LowestSoleMeanStanding, PenetrationMax;
        public float EyeHeight;

        public override string ToString() =>
            "frames " + Frames + ", NaN " + NaNFrames + ", hand error mean " + Cm(HandErrorMean) + " max " + Cm(HandErrorMax) +
            ", head error mean " + Cm(HeadErrorMean) + " max " + Cm(HeadErrorMax) +
            ", standing " + StandingFrames + " frames: contact " + (StandingFrames > 0 ? (100.0 * ContactFrames / StandingFrames).ToString("0.#") : "-") +
            " %, lowest sole mean " + Cm(LowestSoleMeanStanding) + ", penetration max " + Cm(PenetrationMax) + ", eye height " + EyeHeight.ToString("0.###") + " m";

        static string Cm(double m) => (m * 100.0).ToString("0.##") + " cm";
    }

    /// <summary>Runs recordings through an <see cref="AvatarDriver"/> and measures the rig pose against the trackers.</summary>
    static class DriverRun
    {
        static PoseWeights _weights;

        public static PoseWeights Weights()
        {
            if (_weights != null) return _weights;
            string path = TestData.FindInPackage("Runtime/Models/geopose-weights.bytes");
            if (path == null) Assert.Ignore("Runtime/Models/geopose-weights.bytes not found (run `make ship`)");
            return _weights = PoseWeights.Read(path);
        }

        public static List<TrackerFrame> Replay()
        {
            string path = TestData.Find("replay.csv");
            if (path == null) Assert.Ignore("Tests/Data~/replay.csv not found");
            using (var r = new StreamReader(path)) return TrackerCsvReader.ReadAll(r, path);
        }

        /// <summary>The recording with every position scaled by k about the origin (a taller or shorter player).</summary>
        public static List<TrackerFrame> Scaled(List<TrackerFrame> frames, float k)
        {
            var o = new List<TrackerFrame>(frames.Count);
            foreach (var f in frames)
            {
                var g = f;
                g.Head.Position = f.Head.Position * k; g.Left.Position = f.Left.Position * k; g.Right.Position = f.Right.Position * k;
                o.Add(g);
            }
            return o;
        }

        /// <summary>Recordings hold tracker poses (no device offsets); otherwise the component's defaults.</summary>
        public static AvatarDriverSettings RecordingSettings()
        {
            var s = new AvatarDriverSettings { ApplyDeviceOffsets = false };
            return s;
        }

        public static AvatarDriver Driver(AvatarDriverSettings settings = null, RigDescription rig = null, PoseModelKind kind = PoseModelKind.Streaming, int avatars = 1) =>
            new AvatarDriver(new ManagedPoseModel(Weights(), kind, avatars), rig ?? RigDescription.Canonical(), settings ?? RecordingSettings(), avatars, ownsModel: true);

        public static bool Finite(RigPose p)
        {
            if (!p.HipsPosition.IsFinite || !p.EyePoint.IsFinite || !MathUtil.IsFinite(p.Scale)) return false;
            foreach (var q in p.Rotations) if (!q.IsFinite || Math.Abs(q.NormSquared - 1f) > 1e-3f) return false;
            foreach (var v in p.Positions) if (!v.IsFinite) return false;
            return true;
        }

        /// <summary>
        /// Replays frames through a driver, measuring from frame <paramref name="skip"/> on (the
        /// calibration settles first). standing[i]: whether frame i counts for the floor metrics.
        /// </summary>
        public static DriverStats Measure(AvatarDriver d, IList<TrackerFrame> frames, int skip, Func<int, bool> standing = null)
        {
            var st = new DriverStats();
            RigDescription rig = d.Rig(0);
            int lh = rig.BoneOf(RigDescription.LeftHandSlot), rh = rig.BoneOf(RigDescription.RightHandSlot);
            int handN = 0, headN = 0;
            for (int i = 0; i < frames.Count; i++)
            {
                RigPose p = d.Step(frames[i]);
                if (i < skip) continue;
                st.Frames++;
                if (!Finite(p)) { st.NaNFrames++; continue; }
                if (p.LeftTracked) { double e = Vec3.Distance(p.Positions[lh], p.LeftWristTarget); st.HandErrorMean += e; st.HandErrorMax = Math.Max(st.HandErrorMax, e); handN++; }
                if (p.RightTracked) { double e = Vec3.Distance(p.Positions[rh], p.RightWristTarget); st.HandErrorMean += e; st.HandErrorMax = Math.Max(st.HandErrorMax, e); handN++; }
                if (p.HeadTracked) { double e = Vec3.Distance(p.EyePoint, p.HeadTarget); st.HeadErrorMean += e; st.HeadErrorMax = Math.Max(st.HeadErrorMax, e); headN++; }
                st.PenetrationMax = Math.Max(st.PenetrationMax, -p.LowestSoleHeight);
                if (standing == null || standing(i))
                {
                    st.StandingFrames++;
                    st.LowestSoleMeanStanding += p.LowestSoleHeight;
                    if (Math.Abs(p.LowestSoleHeight) <= 0.02f) st.ContactFrames++;
                }
            }
            if (handN > 0) st.HandErrorMean /= handN;
            if (headN > 0) st.HeadErrorMean /= headN;
            if (st.StandingFrames > 0) st.LowestSoleMeanStanding /= st.StandingFrames;
            st.EyeHeight = d.Height(0).UserEyeHeight;
            return st;
        }
    }
}
