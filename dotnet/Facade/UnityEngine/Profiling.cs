using System;

namespace UnityEngine.Profiling
{
    // Recorder.Get("GC.Alloc"), the counter the Test Framework's AllocatingGCMemoryConstraint reads.
    // Unity counts GC.Alloc samples; here the managed bytes this thread allocated while enabled
    // (GC.GetAllocatedBytesForCurrentThread, exact on CoreCLR), so zero means zero in both.
    public sealed class Recorder
    {
        readonly bool m_Valid;
        long m_Start, m_Count;
        bool m_Enabled;

        Recorder(bool valid) { m_Valid = valid; }

        public static Recorder Get(string samplerName) => new Recorder(samplerName == "GC.Alloc");

        public bool isValid => m_Valid;

        public bool enabled
        {
            get => m_Enabled;
            set
            {
                if (!m_Valid || value == m_Enabled) return;
                long now = GC.GetAllocatedBytesForCurrentThread();
                if (value) { m_Count = 0; m_Start = now; }
                else m_Count = now - m_Start;
                m_Enabled = value;
            }
        }

        // Only this thread is ever measured here.
        public void FilterToCurrentThread() { }
        public void CollectFromAllThreads() { }

        public int sampleBlockCount => m_Enabled ? 0 : (int)Math.Min(m_Count, int.MaxValue);
    }
}
