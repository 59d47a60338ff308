using System.Collections.Generic;
using UnityEngine;

namespace GeoPose.Avatar.Samples.Multiplayer
{
    /// <summary>
    /// Makes a bones-only rig (<see cref="ProceduralHumanoid"/>) visible: a box from each bone
    /// towards its first child, and one for the head. Lives in the sample, not the package:
    /// primitives bring colliders, i.e. the Physics module, which the package does not declare.
    /// </summary>
    public static class AvatarBoxes
    {
        /// <summary>Adds the boxes under <paramref name="rig"/>; <paramref name="scale"/> is height / 1.75 m.</summary>
        public static void Add(Transform rig, float scale)
        {
            var bones = new List<Transform>();
            Collect(rig, bones);
            foreach (Transform bone in bones)
            {
                bool head = bone.name == "Head";
                Vector3 to = bone.childCount > 0 ? bone.GetChild(0).localPosition : head ? new Vector3(0f, 0.2f, 0f) * scale : Vector3.zero;
                float len = to.magnitude;
                if (len < 1e-3f) continue;
                var box = GameObject.CreatePrimitive(PrimitiveType.Cube);
                Object.Destroy(box.GetComponent<Collider>());
                box.name = bone.name + " Visual";
                box.transform.SetParent(bone, false);
                box.transform.localPosition = to * 0.5f;
                // The box's z axis along the bone; any up that is not parallel to it.
                Vector3 up = to.y * to.y > 0.5f * len * len ? new Vector3(0f, 0f, 1f) : Vector3.up;
                box.transform.localRotation = Quaternion.LookRotation(to, up);
                float w = (head ? 0.18f : 0.07f) * scale;
                box.transform.localScale = new Vector3(w, w, len);
            }
        }

        // Bones first, boxes after: adding a box adds a child.
        static void Collect(Transform t, List<Transform> into)
        {
            for (int i = 0; i < t.childCount; i++)
            {
                into.Add(t.GetChild(i));
                Collect(t.GetChild(i), into);
            }
        }
    }
}
