using UnityEngine;
using UnityEngine.XR;

namespace Unity.XR.CoreUtils
{
    // XR Core Utils 2.5.3's XROrigin (Runtime/XROrigin.cs) as far as tracking goes: the tracking
    // origin mode is settled when the camera is set up (Start) and, in Play mode, moves the Camera
    // Offset (CameraFloorOffsetObject) to y = CameraYOffset in Device mode and to y = 0 in Floor
    // mode (MoveOffsetHeight). The facade's input subsystem grants the requested mode; NotSpecified
    // is Device (BEHAVIOUR.md, "XR Origin").
    public class XROrigin : MonoBehaviour
    {
        public enum TrackingOriginMode
        {
            NotSpecified, Device, Floor,
        }

        const float k_DefaultCameraYOffset = 1.1176f;
        float m_CameraYOffset = k_DefaultCameraYOffset;
        TrackingOriginMode m_RequestedTrackingOriginMode = TrackingOriginMode.NotSpecified;

        public Camera Camera { get; set; }
        public GameObject Origin { get; set; }
        public GameObject CameraFloorOffsetObject { get; set; }

        public TrackingOriginMode RequestedTrackingOriginMode
        {
            get => m_RequestedTrackingOriginMode;
            set { m_RequestedTrackingOriginMode = value; TryInitializeCamera(); }
        }

        public float CameraYOffset
        {
            get => m_CameraYOffset;
            set { m_CameraYOffset = value; MoveOffsetHeight(); }
        }

        public TrackingOriginModeFlags CurrentTrackingOriginMode { get; private set; }

        void Start() => TryInitializeCamera();

        void TryInitializeCamera()
        {
            if (!Application.isPlaying) return;
            CurrentTrackingOriginMode = m_RequestedTrackingOriginMode == TrackingOriginMode.Floor ? TrackingOriginModeFlags.Floor : TrackingOriginModeFlags.Device;
            MoveOffsetHeight();
        }

        void MoveOffsetHeight()
        {
            if (!Application.isPlaying) return;
            switch (CurrentTrackingOriginMode)
            {
                case TrackingOriginModeFlags.Floor: MoveOffsetHeight(0f); break;
                case TrackingOriginModeFlags.Device: MoveOffsetHeight(m_CameraYOffset); break;
            }
        }

        void MoveOffsetHeight(float y)
        {
            if (CameraFloorOffsetObject == null) return;
            Transform offset = CameraFloorOffsetObject.transform;
            Vector3 p = offset.localPosition;
            p.y = y;
            offset.localPosition = p;
        }
    }
}
