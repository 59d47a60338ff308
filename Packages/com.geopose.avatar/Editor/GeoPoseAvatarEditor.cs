#if GEOPOSE_INFERENCE_ENGINE || GEOPOSE_SENTIS
using UnityEditor;
using UnityEngine;

namespace GeoPose.Avatar.Editor
{
    /// <summary>
    /// The GeoPoseAvatar inspector: the usual fields, then what is missing (no Humanoid avatar, no
    /// model, trackers not found) with a button that fixes it where it can, and height calibration.
    /// </summary>
    [CustomEditor(typeof(GeoPoseAvatar))]
    public sealed class GeoPoseAvatarEditor : UnityEditor.Editor
    {
        /// <inheritdoc/>
        public override void OnInspectorGUI()
        {
            DrawDefaultInspector();
            var avatar = (GeoPoseAvatar)target;

            // Animator / Humanoid
            if (avatar.animator == null)
            {
                var found = avatar.GetComponentInChildren<Animator>();
                EditorGUILayout.HelpBox("No Animator assigned.", MessageType.Error);
                if (found != null && GUILayout.Button("Use the Animator on '" + found.name + "'"))
                {
                    Undo.RecordObject(avatar, "Assign Animator");
                    avatar.animator = found;
                    EditorUtility.SetDirty(avatar);
                }
            }
            else if (avatar.animator.avatar == null || !avatar.animator.avatar.isHuman || !avatar.animator.avatar.isValid)
            {
                EditorGUILayout.HelpBox("The Animator has no valid Humanoid Avatar. Select the model asset, set Rig > Animation Type " +
                    "to Humanoid and assign the generated Avatar.", MessageType.Error);
            }
            else if (HumanoidRig.BonesStripped(avatar.animator))
            {
                EditorGUILayout.HelpBox("The Animator's bones have no Transforms: the model was imported with Rig > Optimize Game Objects. " +
                    "Select the model asset, untick Rig > Optimize Game Objects and press Apply.", MessageType.Error);
            }

            // Models
            if (avatar.resources == null)
            {
                EditorGUILayout.HelpBox("No GeoPose resource set (models) assigned.", MessageType.Error);
                if (GUILayout.Button("Find or create a GeoPose Resource Set"))
                {
                    var set = GeoPoseSetup.FindResourceSet();
                    if (set != null)
                    {
                        Undo.RecordObject(avatar, "Assign GeoPose resources");
                        avatar.resources = set;
                        EditorUtility.SetDirty(avatar);
                    }
                    else Debug.LogWarning("GeoPose: no GeoPoseResourceSet and no models in " + GeoPoseSetup.ModelsFolder + ". Create one with Assets > Create > GeoPose > Resource Set.");
                }
            }
            else if (avatar.backend == PoseBackend.InferenceEngine && avatar.resources.ModelFor(avatar.mode) == null)
            {
                EditorGUILayout.HelpBox("The resource set has no " + avatar.mode + " model.", MessageType.Error);
            }
            else if (avatar.backend == PoseBackend.Managed && avatar.resources.managedWeights == null)
            {
                EditorGUILayout.HelpBox("The resource set has no managed weights: assign " + GeoPoseSetup.ModelsFolder + "geopose-weights.bytes.", MessageType.Error);
            }
            if (avatar.controllers == ControllerOffsets.Auto && avatar.resources != null && avatar.resources.controllerPrior == null)
                EditorGUILayout.HelpBox("Controllers = Auto needs the resource set's controller prior: assign " + GeoPoseSetup.ModelsFolder + GeoPose.Core.ControllerPrior.FileName + ".", MessageType.Error);
            if (avatar.backend == PoseBackend.Managed)
                EditorGUILayout.HelpBox("Managed backend: plain C# SIMD. It is fast where System.Numerics vectors are hardware-accelerated (.NET hosts); " +
                    "Unity's Mono and IL2CPP run them without SIMD, so profile it in your player before shipping it there.", MessageType.Info);

            // Trackers
            if (avatar.trackerSource == null)
            {
                EditorGUILayout.HelpBox("No tracker source.", MessageType.Error);
                if (GUILayout.Button("Add a Transform Tracker Source (auto-find XR Origin)"))
                    GeoPoseSetup.AddTransformSource(avatar);
            }
            else
            {
                string problem = avatar.trackerSource.Problem;
                if (problem != null)
                {
                    EditorGUILayout.HelpBox("Tracker source: " + problem + ".", MessageType.Warning);
                    var transforms = avatar.trackerSource as TransformTrackerSource;
                    if (transforms != null && GUILayout.Button("Find trackers (XR Origin: Main Camera, Left/Right Controller)"))
                    {
                        Undo.RecordObject(transforms, "Find GeoPose trackers");
                        if (!transforms.AutoFind()) Debug.LogWarning("GeoPose: some trackers were not found: " + transforms.Problem, transforms);
                        EditorUtility.SetDirty(transforms);
                    }
                }
            }

            // Run-time state
            if (EditorApplication.isPlaying)
            {
                if (avatar.Problem != null) EditorGUILayout.HelpBox("Not running: " + avatar.Problem, MessageType.Warning);
                if (avatar.HeightCalibration != null)
                    EditorGUILayout.LabelField("User eye height", avatar.HeightCalibration.IsCalibrated ? avatar.HeightCalibration.UserEyeHeight.ToString("0.00") + " m" : "not calibrated");
                GeoPose.Core.ControllerOffsetEstimator estimate = avatar.ControllerOffsetEstimate;
                if (estimate != null)
                    for (int hand = 0; hand < 2; hand++)
                        EditorGUILayout.LabelField(hand == 0 ? "Left controller offset" : "Right controller offset",
                            estimate.IsReady(hand) ? "estimated, Euler " + Degrees(GeoPose.Core.DeviceOffsetRotations.ToEuler(estimate.Offset(hand))) : "gathering (" + estimate.Evidence(hand).ToString("0.0") + " s)");
                if (avatar.HeightWarning != null) EditorGUILayout.HelpBox("Height: " + avatar.HeightWarning + ".", MessageType.Warning);
                if (GUILayout.Button("Calibrate height (stand straight, look ahead)"))
                {
                    if (!avatar.CalibrateHeight()) Debug.LogWarning("GeoPose: the HMD height is not a plausible standing eye height.", avatar);
                }
                if (GUILayout.Button("Re-read the rig's Humanoid definition")) avatar.RebuildRig();
            }
        }

        static string Degrees(GeoPose.Core.Vec3 e) => "(" + e.X.ToString("0") + ", " + e.Y.ToString("0") + ", " + e.Z.ToString("0") + ") deg";
    }
}
#endif
