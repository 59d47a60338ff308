namespace GeoPose.Core
{
    /// <summary>Small scalar helpers shared by the math types.</summary>
    public static class MathUtil
    {
        /// <summary>True when f is neither NaN nor infinite (float.IsFinite is not in every Unity profile).</summary>
        public static bool IsFinite(float f) => !float.IsNaN(f) && !float.IsInfinity(f);

        /// <summary>True when d is neither NaN nor infinite.</summary>
        public static bool IsFinite(double d) => !double.IsNaN(d) && !double.IsInfinity(d);

        /// <summary>Clamps v to [lo, hi].</summary>
        public static float Clamp(float v, float lo, float hi) => v < lo ? lo : v > hi ? hi : v;

        /// <summary>Degrees per radian.</summary>
        public const float Rad2Deg = 57.29577951308232f;
    }
}
