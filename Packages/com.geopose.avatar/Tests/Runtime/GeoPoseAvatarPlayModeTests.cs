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
    /// GeoPoseAvatar from a bundled tracker recording, and from hostile frames.
    /// </summary>
    public class GeoPoseAvatarPlayModeTests
    {
        const string PackageRoot = "Packages/com.geopose.avatar";
        static readonly string[] RecordingCandidates =
        {
            PackageRoot + "/Tests/Data~/replay.csv",
            PackageRoot + "/Samples~/Multiplayer/Recordings/player1.csv",
        };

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
            if (_rig != null) Object.Destroy(_rig.gameObject);
            if (_space != null) Object.Destroy(_space);
            if (_resources != null) Object.Destroy(_resources);
        }

        GeoPoseAvatar AddAvatar(ITrackerSource source, PoseBackend backend = PoseBackend.InferenceEngine)
        {
            _rig.gameObject.SetActive(false); // configure before OnEnable
            var avatar = _rig.gameObject.AddComponent<GeoPoseAvatar>();
            avatar.animator = _rig;
            avatar.resources = _resources;
            avatar.backend = backend;
            avatar.autoCalibrateHeight = false;
            avatar.Source = source;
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
        public IEnumerator ReplayedRecordingPutsHipsAtTheTrueHeightAndHandsOnTheControllers() => Replay(PoseBackend.InferenceEngine);

        [UnityTest]
        public IEnumerator ReplayedRecordingWithTheManagedBackendDoesTheSame() => Replay(PoseBackend.Managed);

        IEnumerator Replay(PoseBackend backend)
        {
            string path = FindRecording();
            if (path == null) Assert.Ignore("no bundled tracker CSV yet (Tests/Data~/replay.csv)");
            TrackerFrame[] frames = TrackerCsvFile.ReadFrames(path);
            Assert.That(frames.Length, Is.GreaterThan(60), path);
            // Ground truth of the same clip (replay-truth.json: positions[frame][point][xyz], point 0 = pelvis).
            string truthPath = Path.Combine(Path.GetDirectoryName(path), "replay-truth.json");
            float[] truthPelvisY = File.Exists(truthPath) ? TruthPelvisHeights(File.ReadAllText(truthPath), frames.Length) : null;

            var source = new PlaybackSource(frames, _space.transform);
            var avatar = AddAvatar(source, backend);
            // The subject's standing eye height: the highest HMD sample of the recording.
            float userEye = 0f;
            foreach (var f in frames) if (f.Head.Tracked && f.Head.Position.Y > userEye) userEye = f.Head.Position.Y;
            Assert.That(avatar.CalibrateHeight(userEye), Is.True, "eye height " + userEye);
            var humanoid = (HumanoidRetargeter)avatar.Retargeter;
            float toRig = humanoid.RigEyeHeight / userEye; // the subject's heights on the rig
            float restHips = _rig.GetBoneTransform(HumanBodyBones.Hips).position.y;
            Transform leftHand = _rig.GetBoneTransform(HumanBodyBones.LeftHand);
            Transform rightHand = _rig.GetBoneTransform(HumanBodyBones.RightHand);

            int counted = 0, handsOk = 0;
            double hipsError = 0, hipsSum = 0;
            while (!source.Done)
            {
                yield return null; // LateUpdate steps one recorded frame
                int i = source.Index;
                if (i < 35) continue; // the window fills
                TrackerFrame f = source.Current;
                float hips = _rig.GetBoneTransform(HumanBodyBones.Hips).position.y;
                hipsSum += hips;
                if (truthPelvisY != null) hipsError += System.Math.Abs(hips - truthPelvisY[i] * toRig);
                counted++;
                if (f.Left.Tracked && f.Right.Tracked)
                {
                    float el = Vector3.Distance(leftHand.position, Wrist(f.Left, -1f, 1f / avatar.Height.InputScale));
                    float er = Vector3.Distance(rightHand.position, Wrist(f.Right, 1f, 1f / avatar.Height.InputScale));
                    if (el < 0.05f && er < 0.05f) handsOk++;
                }
            }
            Assert.That(counted, Is.GreaterThan(0));
            if (truthPelvisY != null)
            {
                // The shipped model's root error on this clip is ~9 cm (replay-truth.json "expected"); on the rig's scale, a margin.
                Assert.That(hipsError / counted, Is.LessThan(0.15), "mean |hips height - true pelvis height on the rig's scale|, m");
            }
            else
            {
                Assert.That(hipsSum / counted, Is.EqualTo(restHips).Within(0.25), "mean hips height");
            }
            // Arm IK: hands within 5 cm of the controllers' wrist point whenever the arm can reach.
            Assert.That(handsOk, Is.GreaterThan(counted * 7 / 10), "frames with both hands within 5 cm");
        }

        /// <summary>Pelvis heights from replay-truth.json without a JSON library: the numbers after "positions", 66 per frame.</summary>
        static float[] TruthPelvisHeights(string json, int frames)
        {
            int at = json.IndexOf("\"positions\"", System.StringComparison.Ordinal);
            if (at < 0) return null;
            at = json.IndexOf('[', at);
            var y = new float[frames];
            int number = 0, n = frames * 66;
            for (int i = at; i < json.Length && number < n; i++)
            {
                char c = json[i];
                if (c != '-' && (c < '0' || c > '9')) continue;
                int j = i;
                while (j < json.Length && "+-.eE0123456789".IndexOf(json[j]) >= 0) j++;
                float v = float.Parse(json.Substring(i, j - i), System.Globalization.CultureInfo.InvariantCulture);
                if (number % 66 == 1) y[number / 66] = v;
                number++;
                i = j - 1;
            }
            return number == n ? y : null;
        }

        static Vector3 Wrist(TrackerSample c, float side, float userScale)
        {
            Vec3 w = c.Position - c.Rotation * new Vec3(side * 0.08f * userScale, 0f, 0f);
            return UnityConvert.ToUnity(w);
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
