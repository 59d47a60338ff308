using System;

namespace GeoPose.Core
{
    /// <summary>
    /// What a controller's rotation means, so the driver can turn it into the tracker rotation the
    /// model was trained on (conventions.md, Imaginary trackers: in the T-pose, palm down, every
    /// tracker is the identity). Documentation~/controllers.md derives each from its specification.
    /// </summary>
    public enum ControllerConvention
    {
        /// <summary>Already tracker rotations (a recording made from mocap, or one written by this package): no offset.</summary>
        Tracker,
        /// <summary>The OpenXR grip pose, <c>/input/grip/pose</c> (Unity: devicePosition / deviceRotation with the OpenXR plugin).</summary>
        OpenXrGrip,
        /// <summary>The OpenXR aim pose, <c>/input/aim/pose</c> (Unity: pointerPosition / pointerRotation), at its nominal angle.</summary>
        OpenXrAim,
        /// <summary>Unknown: the offsets are estimated while the user plays (<see cref="ControllerOffsetEstimator"/>), starting from the grip's.</summary>
        Auto,
    }

    /// <summary>Names and offsets of the <see cref="ControllerConvention"/>s.</summary>
    public static class ControllerConventions
    {
        /// <summary>The names used in recordings (<c># controllers: NAME</c>) and on the command line, in enum order.</summary>
        public static readonly string[] Names = { "tracker", "openxr-grip", "openxr-aim", "auto" };

        /// <summary>The name of a convention.</summary>
        public static string Name(ControllerConvention c) => Names[(int)c];

        /// <summary>Parses a name (case-insensitive, surrounding white space ignored); false for anything else.</summary>
        public static bool TryParse(string name, out ControllerConvention c)
        {
            string n = name?.Trim();
            for (int i = 0; i < Names.Length; i++)
                if (string.Equals(n, Names[i], StringComparison.OrdinalIgnoreCase)) { c = (ControllerConvention)i; return true; }
            c = ControllerConvention.Tracker;
            return false;
        }

        // Grip (OpenXR 1.1, "Standard pose identifiers"): +X the palm normal (the palm's side in the
        // left hand, the back's in the right), -Z from the little finger to the thumb; Unity's plugin
        // turns -Z into +Z. On a palm-down T-pose hand (tracker identity) that is the left device's
        // columns (-Y, +X, +Z) and the right's (+Y, -X, +Z): a roll of -90 / +90 degrees about Z,
        // undone by the offsets below (R_tracker = R_device * offset).
        static readonly Quat GripLeft = Quat.AngleAxis(90f, Vec3.UnitZ);
        static readonly Quat GripRight = Quat.AngleAxis(-90f, Vec3.UnitZ);
        // Aim: -Z (Unity +Z) forward along the pointing hand, +Y up (the thumb's side): the grip
        // turned by +90 degrees about its X axis, so the offset first turns back by -90.
        static readonly Quat AimFromGrip = Quat.AngleAxis(-90f, Vec3.UnitX);

        /// <summary>The left controller's device-to-tracker rotation (Auto: the grip's, the estimate's starting point).</summary>
        public static Quat LeftOffset(ControllerConvention c) =>
            c == ControllerConvention.Tracker ? Quat.Identity
            : c == ControllerConvention.OpenXrAim ? (AimFromGrip * GripLeft).Normalized
            : GripLeft;

        /// <summary>The right controller's device-to-tracker rotation (Auto: the grip's).</summary>
        public static Quat RightOffset(ControllerConvention c) =>
            c == ControllerConvention.Tracker ? Quat.Identity
            : c == ControllerConvention.OpenXrAim ? (AimFromGrip * GripRight).Normalized
            : GripRight;
    }
}
