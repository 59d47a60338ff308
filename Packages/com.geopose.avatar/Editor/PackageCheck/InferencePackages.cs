namespace GeoPose.Avatar.Editor
{
    /// <summary>
    /// Which inference packages are installed, and what is wrong with that, if anything. Engine-free
    /// so it is tested outside Unity; <see cref="InferencePackageCheck"/> feeds it the asmdef's
    /// version defines and reports in the Console.
    /// </summary>
    public static class InferencePackages
    {
        /// <summary>
        /// Both packages claim .onnx and .sentis: Unity then rejects every importer of those
        /// extensions ("Multiple scripted importers are targeting the extension 'onnx' and have all
        /// been rejected") and no model imports, whichever API the scripts compile against.
        /// </summary>
        public const string BothInstalled =
            "GeoPose Avatar: both Inference Engine (com.unity.ai.inference) and Sentis (com.unity.sentis) are installed. " +
            "Both register the importer for .onnx and .sentis files, so Unity rejects both and no model imports " +
            "(the GeoPose resource set's models stay empty). Fix: Window > Package Manager > In Project > Sentis > Remove. " +
            "GeoPose Avatar depends on Inference Engine, which replaces Sentis (its upgrade guide removes Sentis first).";

        /// <summary>
        /// Neither a supported Inference Engine nor a supported Sentis: the GeoPose scripts compile, but
        /// only the Managed backend runs and the .onnx models do not import.
        /// </summary>
        public const string NoneSupported =
            "GeoPose Avatar: no supported inference package is installed (com.unity.ai.inference 2.2 or newer, or " +
            "com.unity.sentis 2.0 to 2.1), so the .onnx models do not import and only the Managed backend runs " +
            "(GeoPoseAvatar > Backend = Managed). Fix: Window > Package Manager > Unity Registry > Inference Engine > " +
            "Install (or update), and remove an older Sentis.";

        /// <summary>
        /// The problem with this set of packages, or null when there is none. <paramref name="hasInferenceEngine"/>
        /// and <paramref name="hasSentis"/>: installed at any version; the <c>supported</c> flags: in
        /// the version range the GeoPose asmdefs compile against.
        /// </summary>
        public static string Problem(bool hasInferenceEngine, bool hasSentis, bool inferenceEngineSupported, bool sentisSupported)
        {
            if (hasInferenceEngine && hasSentis) return BothInstalled;
            if (!inferenceEngineSupported && !sentisSupported) return NoneSupported;
            return null;
        }
    }
}
