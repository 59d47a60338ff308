using System;
using GeoPose.Core;

namespace GeoPose.Avatar
{
    /// <summary>
    /// How a running <see cref="GeoPoseAvatar"/> takes an Inspector change of mode, backend or device
    /// in Play mode: the new model is built first, and only when it loads and a driver accepts it does
    /// it replace the running one (the user's height calibration carried over); otherwise the running
    /// driver and model are kept and the reason is returned. Engine-free, so it is tested outside Unity.
    /// </summary>
    internal static class ModelSwitch
    {
        /// <summary>
        /// Replaces <paramref name="driver"/> by one on the model <paramref name="create"/> builds;
        /// returns null when done, else why not (the running driver untouched). <paramref name="create"/>
        /// returns null with a problem, or throws, when the model cannot be built.
        /// </summary>
        internal static string Rebuild(ref AvatarDriver driver, CreateModel create, AvatarDriverSettings settings)
        {
            if (driver == null) return "not running";
            IPoseModel model;
            string problem;
            try
            {
                model = create(out problem);
            }
            catch (Exception e)
            {
                return "the model could not be loaded: " + e.Message;
            }
            if (model == null) return problem ?? "no model";
            var rigs = new RigDescription[driver.AvatarCount];
            for (int i = 0; i < rigs.Length; i++) rigs[i] = driver.Rig(i);
            AvatarDriver next;
            try
            {
                next = new AvatarDriver(model, rigs, settings, ownsModel: true);
            }
            catch (ArgumentException e)
            {
                model.Dispose();
                return e.Message;
            }
            for (int i = 0; i < driver.AvatarCount; i++)
            {
                HeightCalibration height = driver.Height(i);
                if (height.IsCalibrated) next.CalibrateHeight(height.UserEyeHeight, i);
            }
            driver.Dispose();
            driver = next;
            return null;
        }

        /// <summary>Builds a model, or returns null and says why.</summary>
        internal delegate IPoseModel CreateModel(out string problem);
    }
}
