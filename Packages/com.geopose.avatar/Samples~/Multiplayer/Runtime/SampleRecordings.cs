using System;
using GeoPose.Core;

namespace GeoPose.Avatar.Samples.Multiplayer
{
    /// <summary>The sample's recordings (tracker CSV text assets), through Runtime/Core's CSV reader.</summary>
    public static class SampleRecordings
    {
        /// <summary>Frames of a recording; null when it cannot be read (the error is logged).</summary>
        public static TrackerFrame[] Parse(string text, string name)
        {
            try
            {
                return TrackerCsvFile.ParseFrames(text, name);
            }
            catch (FormatException e)
            {
                UnityEngine.Debug.LogWarning("GeoPose sample: recording '" + name + "' unusable: " + e.Message);
                return null;
            }
        }
    }
}
