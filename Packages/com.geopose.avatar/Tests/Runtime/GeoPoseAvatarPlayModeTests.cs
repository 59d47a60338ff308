#if GEOPOSE_INFERENCE_ENGINE || GEOPOSE_SENTIS
using System.Collections;
using System.IO;
using GeoPose.Avatar;
using GeoPose.Core;
using NUnit.Framework;
using UnityEngine;
using UnityEngine.TestTools;
#if GEOPOSE_INFERENCE_ENGINE
using Unity.InferenceEngine;
#elif GEOPOSE_SENTIS
using Unity.Sentis;
#endif

namespace GeoPose.Tests.Unity
{
    /// <summary>
    /// PlayMode: a Humanoid built at run time (AvatarBuilder on a procedural hierarchy) driven by
    /// GeoPoseAvatar (and so by the engine-free AvatarDriver) from a bundled tracker recording, and
    /// from hostile frames; measured on the Transforms Unity ends up with.
    /// </summary>
    public class GeoPoseAvatarPlayModeTests
    {
        const string PackageRoot = "Packages/com.geopose.avatar";
        // The training-side clip the engine-free driver tests and the headset recordings use
        // (131_01: standing, then walking), so one set of bounds holds for all of them.
        static readonly string[] RecordingCandidates =
        {
            PackageRoot + "/Tests/Data~/train-clip.csv",
        };
        const string TruthFile = "train-clip-truth.json";

        Animator _rig;
        GameObject _space;
        GeoPoseResourceSet _resources;

        static T LoadModel<T>(string file) where T : Object
        {
#if UNITY_EDITOR
            return UnityEditor.AssetDatabase.LoadAssetAtPath<T>(PackageRoot + "/Runtime/Models/" + file);
#else
            return null;
#endif
        }

        [SetUp]
        public void SetUp()
        {
            var windowed = LoadModel<ModelAsset>("geopose-windowed.onnx");
            var streaming = LoadModel<ModelAsset>("geopose-streaming.onnx");
            var weights = LoadModel<TextAsset>("geopose-weights.bytes");
            if (windowed == null || streaming == null || weights == null)
                Assert.Ignore("Runtime/Models/ lacks geopose-windowed.onnx, geopose-streaming.onnx or geopose-weights.bytes (run `make ship`).");
            _resources = ScriptableObject.CreateInstance<GeoPoseResourceSet>();
            _resources.windowedModel = windowed;
            _resources.streamingModel = streaming;
            _resources.managedWeights = weights;
            _space = new GameObject("Tracking Space");
            _rig = ProceduralHumanoid.Build("Test Rig");
        }

        [TearDown]
        public void TearDown()
        {
            UnityEngine.Avatar avatar = _rig != null ? _rig.avatar : null;
            Kill(_rig != null ? _rig.gameObject : null);
            Kill(avatar); // AvatarBuilder's Avatar is an object of its own
            Kill(_space);
            Kill(_resources);
        }

        // Destroy only schedules (and in Edit mode never runs); DestroyImmediate outside Play mode.
        static void Kill(Object o)
        {
            if (o == null) return;
            if (Application.isPlaying) Object.Destroy(o);
            else Object.DestroyImmediate(o);
        }

        GeoPoseAvatar AddAvatar(ITrackerSource source, PoseBackend backend = PoseBackend.InferenceEngine, System.Action<GeoPoseAvatar> configure = null)
        {
            _rig.gameObject.SetActive(false); // configure before OnEnable
            var avatar = _rig.gameObject.AddComponent<GeoPoseAvatar>();
            avatar.animator = _rig;
            avatar.resources = _resources;
            avatar.backend = backend;
            avatar.Source = source;
            configure?.Invoke(avatar);
            _rig.gameObject.SetActive(true);
            Assert.That(avatar.Problem, Is.Null);
            Assert.That(avatar.IsRunning, Is.True);
            return avatar;
        }

        static string FindRecording()
        {
            foreach (var c in RecordingCandidates)
            {
                string full = Path.GetFullPath(c);
                if (File.Exists(full)) return full;
            }
            return null;
        }

        [UnityTest]
        public IEnumerator ReplayPutsHandsOnTheControllersTheEyesOnTheHmdAndTheFeetOnTheFloor() => Replay(PoseBackend.InferenceEngine);

        [UnityTest]
        public IEnumerator ReplayWithTheManagedBackendDoesTheSame() => Replay(PoseBackend.Managed);

        // The component's defaults (automatic calibration included) on the bundled 60 Hz recording,
        // measured on the Transforms, against the bounds of avatar-bounds.json (their reasons are in
        // avatar-driver.md, "Bounds").
        IEnumerator Replay(PoseBackend backend)
        {
            string path = FindRecording();
            if (path == null) Assert.Fail("no bundled tracker CSV (" + RecordingCandidates[0] + ")");
            TrackerFrame[] frames = TrackerCsvFile.ReadFrames(path);
            Assert.That(frames.Length, Is.GreaterThan(120), path);
            var source = new PlaybackSource(frames, _space.transform);
            var avatar = AddAvatar(source, backend);
            var humanoid = (HumanoidRetargeter)avatar.Retargeter;
            RigDescription rig = humanoid.Rig;
            Transform leftHand = _rig.GetBoneTransform(HumanBodyBones.LeftHand);
            Transform rightHand = _rig.GetBoneTransform(HumanBodyBones.RightHand);
            Transform head = _rig.GetBoneTransform(HumanBodyBones.Head);
            Transform leftFoot = _rig.GetBoneTransform(HumanBodyBones.LeftFoot);
            Transform rightFoot = _rig.GetBoneTransform(HumanBodyBones.RightFoot);
            Quat headRest = rig.RestRotation(rig.BoneOf(5));

            int counted = 0, hands = 0, heads = 0, contact = 0;
            double handError = 0, headError = 0, sole = 0;
            while (!source.Done)
            {
                yield return null; // LateUpdate steps one recorded frame
                if (source.Index < 60) continue; // the automatic calibration settles (0.5 s of a level head)
                RigPose pose = avatar.RigPose;
                counted++;
                if (pose.LeftTracked) { handError += Vector3.Distance(leftHand.position, UnityConvert.ToUnity(pose.LeftWristTarget)); hands++; }
                if (pose.RightTracked) { handError += Vector3.Distance(rightHand.position, UnityConvert.ToUnity(pose.RightWristTarget)); hands++; }
                if (pose.HeadTracked)
                {
                    Quat canonicalHead = UnityConvert.ToCore(head.rotation) * headRest.Conjugate;
                    Vec3 eye = UnityConvert.ToCore(head.position) + canonicalHead * (rig.EyeOffset * pose.Scale);
                    headError += Vec3.Distance(eye, pose.HeadTarget);
                    heads++;
                }
                float lowest = System.Math.Min(leftFoot.position.y, rightFoot.position.y) - rig.AnkleHeight * pose.Scale;
                sole += lowest;
                if (System.Math.Abs(lowest) <= 0.02f) contact++;
            }
            Assert.That(counted, Is.GreaterThan(0));
            TestContext.WriteLine(backend + ": hands " + handError / hands + " m, eyes " + headError / heads + " m, lowest sole " + sole / counted +
                " m, contact " + (double)contact / counted + " over " + counted + " frames");
            Assert.That(handError / hands, Is.LessThanOrEqualTo(AvatarBounds.Get("hands_to_controllers_mean_m")), "mean |hand - wrist target implied by the controller|, m");
            Assert.That(headError / heads, Is.LessThanOrEqualTo(AvatarBounds.Get("eyes_to_hmd_mean_m")), "mean |eye point - HMD|, m");
            Assert.That(System.Math.Abs(sole / counted), Is.LessThanOrEqualTo(AvatarBounds.Get("lowest_sole_mean_standing_m")), "mean lowest sole height, m");
            Assert.That((double)contact / counted, Is.GreaterThanOrEqualTo(AvatarBounds.Get("foot_contact_fraction_standing", "min")), "frames with the lower foot within 2 cm of the floor");
        }

        // With the head shift and the foot logic off the hips are the model's pelvis on the user's
        // scale: within hips_over_root_error_m (avatar-bounds.json) of the Python evaluation's root
        // error on the clip (the truth file's "expected"), as for the engine-free driver.
        [UnityTest]
        public IEnumerator WithoutHeadAndFootFittingTheHipsFollowTheTruePelvis()
        {
            string path = FindRecording();
            if (path == null) Assert.Fail("no bundled tracker CSV (" + RecordingCandidates[0] + ")");
            TrackerFrame[] frames = TrackerCsvFile.ReadFrames(path);
            string truthPath = Path.Combine(Path.GetDirectoryName(path), TruthFile);
            if (!File.Exists(truthPath)) Assert.Fail("no " + TruthFile + " next to " + path);
            string truthJson = File.ReadAllText(truthPath);
            Vector3[] truth = TruthPelvis(truthJson, frames.Length);
            Assert.That(truth, Is.Not.Null, truthPath);
            var source = new PlaybackSource(frames, _space.transform);
            var avatar = AddAvatar(source, PoseBackend.Managed, a =>
            {
                a.rig.headPositionMaxShift = 0f; a.rig.groundContact = false; a.rig.floorClamp = false; a.rig.footLock = false;
                a.interpolateTicks = false;   // the interpolated pose is one tick late against the truth,
                a.pipeline.smoothing = false; a.pipeline.inputSmoothing = false;   // the smoothed one lags it
            });
            Transform hips = _rig.GetBoneTransform(HumanBodyBones.Hips);
            int counted = 0;
            double error = 0;
            while (!source.Done)
            {
                yield return null;
                int i = source.Index;
                if (i < 60) continue;
                error += Vector3.Distance(hips.position, truth[i]);
                counted++;
            }
            Assert.That(counted, Is.GreaterThan(0));
            double expected = ExpectedRootError(truthJson);
            TestContext.WriteLine("hips to the true pelvis " + error / counted + " m, Python's root error " + expected + " m");
            Assert.That(error / counted, Is.LessThanOrEqualTo(expected + AvatarBounds.Get("hips_over_root_error_m")),
                "mean |hips - true pelvis|, m (Python's root error on the clip: " + expected + " m)");
        }

        [UnityTest]
        public IEnumerator ADestroyedTrackerComponentIsNoSource()
        {
            var frames = new TrackerFrame[4];
            var avatar = AddAvatar(new PlaybackSource(frames, _space.transform), PoseBackend.Managed);
            var component = new GameObject("Transform Source").AddComponent<TransformTrackerSource>();
            avatar.Source = component;
            Assert.That(avatar.Source, Is.SameAs(component));
            Kill(component.gameObject);
            yield return null;
            Assert.That(avatar.Source, Is.Null, "a destroyed component still counted as a source");
            Assert.That(GeoPoseAvatar.IsAlive(component), Is.False);
        }

        /// <summary>The streaming model's root position error by the Python evaluation (the truth file's expected.streaming.root_pe_cm), metres.</summary>
        static double ExpectedRootError(string json)
        {
            int at = json.IndexOf("\"expected\"", System.StringComparison.Ordinal);
            at = at < 0 ? -1 : json.IndexOf("\"streaming\"", at, System.StringComparison.Ordinal);
            at = at < 0 ? -1 : json.IndexOf("\"root_pe_cm\"", at, System.StringComparison.Ordinal);
            Assert.That(at, Is.GreaterThanOrEqualTo(0), "no expected.streaming.root_pe_cm in the truth file");
            int i = json.IndexOf(':', at) + 1, j = i;
            while (j < json.Length && " +-.eE0123456789".IndexOf(json[j]) >= 0) j++;
            return double.Parse(json.Substring(i, j - i).Trim(), System.Globalization.CultureInfo.InvariantCulture) / 100.0;
        }

        /// <summary>Pelvis positions from the truth file without a JSON library: the numbers after "positions", 66 per frame.</summary>
        static Vector3[] TruthPelvis(string json, int frames)
        {
            int at = json.IndexOf("\"positions\"", System.StringComparison.Ordinal);
            if (at < 0) return null;
            at = json.IndexOf('[', at);
            var p = new Vector3[frames];
            var v = new float[3];
            int number = 0, n = frames * 66;
            for (int i = at; i < json.Length && number < n; i++)
            {
                char c = json[i];
                if (c != '-' && (c < '0' || c > '9')) continue;
                int j = i;
                while (j < json.Length && "+-.eE0123456789".IndexOf(json[j]) >= 0) j++;
                float x = float.Parse(json.Substring(i, j - i), System.Globalization.CultureInfo.InvariantCulture);
                int k = number % 66;
                if (k < 3) { v[k] = x; if (k == 2) p[number / 66] = new Vector3(v[0], v[1], v[2]); }
                number++;
                i = j - 1;
            }
            return number == n ? p : null;
        }

        [UnityTest]
        public IEnumerator HostileFramesNeverPutNaNIntoABone()
        {
            var frames = new TrackerFrame[240];
            var rnd = new System.Random(7);
            for (int i = 0; i < frames.Length; i++)
            {
                float bad = (i % 7) switch { 0 => float.NaN, 1 => float.PositiveInfinity, 2 => 1e30f, 3 => 0f, _ => (float)rnd.NextDouble() * 4f - 2f };
                var q = (i % 5) switch { 0 => new Quat(0f, 0f, 0f, 0f), 1 => new Quat(float.NaN, 0f, 0f, 1f), 2 => new Quat(3f, 1f, 0f, 0f), _ => Quat.Identity };
                double t = (i % 11) switch { 0 => double.NaN, 1 => i * 0.01 - 5.0, _ => i / 72.0 };
                var s = new TrackerSample(new Vec3(bad, 1.6f, bad), q, i % 3 != 0);
                frames[i] = new TrackerFrame(t, s, new TrackerSample(new Vec3(-0.4f, bad, 0.3f), q, i % 4 != 0), s);
            }
            var source = new PlaybackSource(frames, _space.transform);
            AddAvatar(source);
            while (!source.Done)
            {
                yield return null;
                AssertAllBonesFinite();
            }
        }

        void AssertAllBonesFinite()
        {
            for (var b = HumanBodyBones.Hips; b < HumanBodyBones.LastBone; b++)
            {
                Transform t = _rig.GetBoneTransform(b);
                if (t == null) continue;
                Vector3 p = t.position;
                Quaternion r = t.rotation;
                Assert.That(float.IsNaN(p.x) || float.IsNaN(p.y) || float.IsNaN(p.z) || float.IsInfinity(p.x) || float.IsInfinity(p.y) || float.IsInfinity(p.z), Is.False, b + " position");
                Assert.That(float.IsNaN(r.x) || float.IsNaN(r.y) || float.IsNaN(r.z) || float.IsNaN(r.w), Is.False, b + " rotation");
            }
        }
    }
}
#endif
