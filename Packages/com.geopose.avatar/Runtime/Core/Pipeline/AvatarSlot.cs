namespace GeoPose.Core
{
    /// <summary>Per-avatar state of a <see cref="PosePipeline"/>: input guard, 60 Hz clock, history, filters, output.</summary>
    sealed class AvatarSlot
    {
        public readonly TrackerGuard Guard;
        public readonly TrackerResampler Resampler = new TrackerResampler();
        public readonly WindowedHistory History;            // windowed models only
        public readonly ModelInput Input;                   // X as the model reads it, with its own heading history
        public readonly TrackerFrame[] Ticks = new TrackerFrame[ModelShape.Window];
        public int TickCount;
        public bool Restart = true;                          // next tick restarts the model's history
        public Vec3 Forward = Vec3.UnitZ;                    // last avatar heading (the frame's final fallback)
        public AvatarFrame LastFrame = AvatarFrame.Identity; // avatar frame of the newest tick
        public double LastStepTime;
        public double LastTickTime;
        public bool ResetFiltersPending = true;    // a restart happened since the last emitted pose
        public bool HasStepped;
        public readonly AvatarPose Pose;
        public OneEuroVec3 PelvisFilter;
        public readonly OneEuroQuat[] RotationFilters;       // 0: pelvis world rotation, j: local rotation of joint j
        public OneEuroTrackers InputFilter;                  // the trackers the model reads (input smoothing)

        public AvatarSlot(PipelineSettings settings, Skeleton skeleton, ModelConstants model, bool windowed)
        {
            Guard = new TrackerGuard(settings);
            History = windowed ? new WindowedHistory(ModelShape.Window, model.FeatureSize) : null;
            Input = new ModelInput(model);
            Pose = new AvatarPose(skeleton);
            RotationFilters = new OneEuroQuat[skeleton.RotationJointCount];
        }

        public void ResetFilters()
        {
            PelvisFilter.Reset();
            for (int i = 0; i < RotationFilters.Length; i++) RotationFilters[i].Reset();
        }
    }
}
