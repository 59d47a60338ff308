using GeoPose.Core.Tests;
using NUnit.Framework;
using UnityEngine.TestTools.Constraints;
using Is = UnityEngine.TestTools.Constraints.Is;

namespace GeoPose.Tests.Harness
{
    /// <summary>
    /// The allocation measures the package's tests use in Unity really measure here: the Core tests'
    /// Allocations (its Unity branch, a GC.Alloc Recorder) and the Test Framework's
    /// Is.Not.AllocatingGCMemory(), each seeing an allocation and not seeing none.
    /// </summary>
    public class AllocationMeasureTests
    {
        static object s_Sink;

        [Test]
        public void TheCoreTestsMeasureCountsAnAllocationAndNothingElse()
        {
            var m = Allocations.Start();
            s_Sink = new byte[64];
            Assert.That(m.Stop(), Is.GreaterThan(0), "an array was allocated");
            long none = long.MaxValue;
            for (int attempt = 0; attempt < 3 && none != 0; attempt++) // best of three, as the Core tests: the first may JIT
            {
                m = Allocations.Start();
                s_Sink = null;
                none = m.Stop();
            }
            Assert.That(none, Is.EqualTo(0), "storing a reference allocates nothing");
        }

        [Test]
        public void TheTestFrameworksConstraintFailsAnAllocatingDelegate()
        {
            Assert.That(() => { s_Sink = new object(); }, Is.AllocatingGCMemory());
            Assert.That(() => { s_Sink = null; }, Is.Not.AllocatingGCMemory());
            Assert.Throws<AssertionException>(() => Assert.That(() => { s_Sink = new int[8]; }, Is.Not.AllocatingGCMemory()));
        }
    }
}
