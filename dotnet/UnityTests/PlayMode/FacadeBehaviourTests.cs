using System.Collections;
using System.Collections.Generic;
using NUnit.Framework;
using UnityEngine;
using UnityEngine.TestTools;

namespace GeoPose.Tests.Harness
{
    /// <summary>
    /// The facade behaves as Unity documents (BEHAVIOUR.md), checked against hand-derived values:
    /// the message order, Unity's null after a deferred Destroy, and Transform composition.
    /// </summary>
    public class FacadeBehaviourTests
    {
        sealed class Recorder : MonoBehaviour
        {
            public static readonly List<string> Calls = new List<string>();
            void Awake() => Calls.Add("Awake");
            void OnEnable() { Calls.Add("OnEnable"); Application.onBeforeRender += BeforeRender; }
            void Start() => Calls.Add("Start");
            void Update() => Calls.Add("Update");
            void LateUpdate() => Calls.Add("LateUpdate");
            void BeforeRender() => Calls.Add("onBeforeRender");
            void OnDisable() { Calls.Add("OnDisable"); Application.onBeforeRender -= BeforeRender; }
            void OnDestroy() => Calls.Add("OnDestroy");
        }

        [UnityTest]
        public IEnumerator MessagesComeInUnitysOrderAndDestroyWaitsForTheEndOfTheFrame()
        {
            Recorder.Calls.Clear();
            var go = new GameObject("Recorder");
            go.SetActive(false);
            var r = go.AddComponent<Recorder>();
            Assert.That(Recorder.Calls, Is.Empty, "an inactive GameObject's component is not awoken");
            go.SetActive(true);
            Assert.That(Recorder.Calls, Is.EqualTo(new[] { "Awake", "OnEnable" }));
            yield return null; // this frame's LateUpdate and onBeforeRender, then the next frame's Start and Update
            // no LateUpdate before the script's Start (Start comes before its first Update or LateUpdate)
            Assert.That(Recorder.Calls, Is.EqualTo(new[] { "Awake", "OnEnable", "onBeforeRender", "Start", "Update" }));
            Recorder.Calls.Clear();
            Object.Destroy(go);
            Assert.That(r == null, Is.False, "Destroy waits for the end of the frame");
            yield return null;
            Assert.That(Recorder.Calls, Is.EqualTo(new[] { "LateUpdate", "onBeforeRender", "OnDisable", "OnDestroy" }));
            Assert.That(r == null, Is.True, "a destroyed component equals null");
            Assert.That((object)r, Is.Not.Null, "while the C# reference stays");
        }

        [Test]
        public void ChildrenComposeTheParentsScaleRotationAndPosition()
        {
            var parent = new GameObject("Parent");
            var child = new GameObject("Child");
            try
            {
                parent.transform.position = new Vector3(1f, 2f, 3f);
                parent.transform.rotation = Quaternion.Euler(0f, 90f, 0f);
                parent.transform.localScale = new Vector3(2f, 2f, 2f);
                child.transform.SetParent(parent.transform, false);
                child.transform.localPosition = new Vector3(1f, 0f, 0f);
                // Ry(90) maps +X to -Z; scaled by 2 then moved: (1, 2, 3) + (0, 0, -2)
                Assert.That(Vector3.Distance(child.transform.position, new Vector3(1f, 2f, 1f)), Is.LessThan(1e-5f));
                child.transform.SetParent(null, true);
                Assert.That(Vector3.Distance(child.transform.position, new Vector3(1f, 2f, 1f)), Is.LessThan(1e-5f), "worldPositionStays");
                Assert.That(Quaternion.Angle(child.transform.rotation, Quaternion.Euler(0f, 90f, 0f)), Is.LessThan(0.01f));
                Assert.That(child.transform.localScale.x, Is.EqualTo(2f).Within(1e-6f));
            }
            finally
            {
                Object.DestroyImmediate(child);
                Object.DestroyImmediate(parent);
            }
        }
    }
}
