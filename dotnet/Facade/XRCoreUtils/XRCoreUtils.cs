using System;
using UnityEngine;

namespace Unity.XR.CoreUtils
{
    public class XROrigin : MonoBehaviour
    {
        public Camera Camera { get => throw new NotImplementedException(); set => throw new NotImplementedException(); }
        public GameObject Origin { get => throw new NotImplementedException(); set => throw new NotImplementedException(); }
        public GameObject CameraFloorOffsetObject { get => throw new NotImplementedException(); set => throw new NotImplementedException(); }
    }
}
