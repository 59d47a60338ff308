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
        /// been rejected") and no model imports, whichever API the scripts compile against. The fix
        /// names packages by id: com.unity.ai.inference 2.4's display name is "Sentis" as well.
        /// </summary>
        public const string BothInstalled =
            "GeoPose Avatar: both Inference Engine (com.unity.ai.inference) and Sentis (com.unity.sentis) are installed. " +
            "Both register the importer for .onnx and .sentis files, so Unity rejects both and no model imports " +
            "(the GeoPose resource set's models stay empty). Fix: Window > Package Manager > In Project, select the package " +
            "whose id (under its name in the details) is com.unity.sentis, and Remove it; keep com.unity.ai.inference " +
            "(Inference Engine 2.4 is listed under the name \"Sentis\" too, so go by the id). " +
            "GeoPose Avatar depends on com.unity.ai.inference, which replaces com.unity.sentis (its upgrade guide removes com.unity.sentis first).";

        /// <summary>
        /// Neither a supported Inference Engine nor a supported Sentis: the GeoPose scripts compile, but
        /// only the Managed backend runs and the .onnx models do not import.
        /// </summary>
        public const string NoneSupported =
            "GeoPose Avatar: no supported inference package is installed (com.unity.ai.inference 2.2 or newer, or " +
            "com.unity.sentis 2.0 to 2.1), so the .onnx models do not import and only the Managed backend runs " +
            "(GeoPoseAvatar > Backend = Managed). Fix: Window > Package Manager > + > Install package by name > " +
            "com.unity.ai.inference (2.2 or newer, or update it), and remove a com.unity.sentis older than 2.0 " +
            "(packages go by their id here: Inference Engine 2.4 is listed under the name \"Sentis\").";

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
