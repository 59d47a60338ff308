using System;
#if UNITY_5_3_OR_NEWER
using UnityEngine.Profiling;
#endif

namespace GeoPose.Core.Tests
{
    /// <summary>
    /// Managed allocations on this thread between <see cref="Start"/> and <see cref="Measurement.Stop"/>.
    /// In Unity the GC.Alloc samples of a Profiler Recorder (what the Test Framework's
    /// Is.Not.AllocatingGCMemory() counts): Unity's Mono answers GC.GetAllocatedBytesForCurrentThread
    /// with 0 whatever is allocated. On .NET the bytes GC.GetAllocatedBytesForCurrentThread counts.
    /// Either way 0 means nothing was allocated.
    /// </summary>
    static class Allocations
    {
        public struct Measurement
        {
#if UNITY_5_3_OR_NEWER
            internal Recorder Recorder;
#else
            internal long Before;
#endif

            /// <summary>Stops and returns what was allocated since Start (samples in Unity, bytes on .NET).</summary>
            public long Stop()
            {
#if UNITY_5_3_OR_NEWER
                Recorder.enabled = false;
                Recorder.CollectFromAllThreads();
                return Recorder.sampleBlockCount;
#else
                return GC.GetAllocatedBytesForCurrentThread() - Before;
#endif
            }
        }

        /// <summary>Starts counting (the recorder is made before it counts).</summary>
        public static Measurement Start()
        {
#if UNITY_5_3_OR_NEWER
            var recorder = Recorder.Get("GC.Alloc");
            recorder.enabled = false;
            recorder.FilterToCurrentThread();
            recorder.enabled = true;
            return new Measurement { Recorder = recorder };
#else
            return new Measurement { Before = GC.GetAllocatedBytesForCurrentThread() };
#endif
        }
    }
}
