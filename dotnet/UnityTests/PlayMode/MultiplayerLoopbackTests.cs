using System.Collections;
using GeoPose.Avatar;
using GeoPose.Avatar.Samples.Multiplayer;
using NUnit.Framework;
using Unity.InferenceEngine;
using UnityEngine;
using UnityEngine.TestTools;

namespace GeoPose.Tests.Harness
{
    /// <summary>
    /// The multiplayer sample as a user opens it: MultiplayerSample with no network transport runs
    /// its loopback of four recorded players through the Inference Engine backend; after two
    /// seconds every remote avatar stands in its room, finite, from received packets.
    /// </summary>
    public class MultiplayerLoopbackTests
    {
        const string Models = "Packages/com.geopose.avatar/Runtime/Models/";
        const string Recording = "Packages/com.geopose.avatar/Samples~/Multiplayer/Recordings/cmu-09_12.csv";

        [UnityTest]
        public IEnumerator FourLoopbackPlayersAreDrivenInTheirRooms()
        {
            var resources = ScriptableObject.CreateInstance<GeoPoseResourceSet>();
            resources.streamingModel = UnityEditor.AssetDatabase.LoadAssetAtPath<ModelAsset>(Models + "geopose-streaming.onnx");
            Assert.That(resources.streamingModel, Is.Not.Null);
            resources.managedWeights = UnityEditor.AssetDatabase.LoadAssetAtPath<TextAsset>(Models + "geopose-weights.bytes");   // the model's constants
            Assert.That(resources.managedWeights, Is.Not.Null);
            var scene = new GameObject("Multiplayer Sample");
            scene.SetActive(false);
            var sample = scene.AddComponent<MultiplayerSample>();
            sample.resources = resources;
            sample.remotePlayers = 4;
            sample.recordings = new[] { UnityEditor.AssetDatabase.LoadAssetAtPath<TextAsset>(Recording) };
            Assert.That(sample.recordings[0], Is.Not.Null, Recording);
            scene.SetActive(true);
            try
            {
                for (int frame = 0; frame < 180; frame++) yield return null; // 2 s at the facade's 90 Hz
                Assert.That(sample.enabled, Is.True, "the sample disabled itself");
                Assert.That(sample.Received, Is.GreaterThan(4 * 60), "packets received");
                Assert.That(sample.Rejected, Is.EqualTo(0));
                Assert.That(scene.transform.childCount, Is.EqualTo(4));
                for (int i = 0; i < 4; i++)
                {
                    Transform room = scene.transform.GetChild(i);
                    var rig = room.GetChild(0).GetComponent<Animator>();
                    Vector3 hips = rig.GetBoneTransform(HumanBodyBones.Hips).position;
                    Vector3 local = room.InverseTransformPoint(hips);
                    Assert.That(float.IsNaN(local.x + local.y + local.z), Is.False, room.name);
                    Assert.That(local.y, Is.InRange(0.4f, 1.3f), room.name + ": hips height above its floor");
                    Assert.That(new Vector3(local.x, 0f, local.z).magnitude, Is.LessThan(3f), room.name + ": hips within the room");
                }
            }
            finally
            {
                Object.Destroy(scene);
                Object.Destroy(resources);
            }
        }
    }
}
