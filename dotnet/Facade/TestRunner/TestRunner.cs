using System;

namespace UnityEngine.TestTools
{
    [AttributeUsage(AttributeTargets.Method, AllowMultiple = false)]
    public class UnityTestAttribute : Attribute { }
}

namespace UnityEngine.TestTools.Constraints
{
    // Unity's NUnit extension that counts GC.Alloc samples (a Profiler Recorder on this thread)
    // while the delegate runs: the allocation measure that holds under Unity's Mono.
    public class AllocatingGCMemoryConstraint : NUnit.Framework.Constraints.Constraint
    {
        // Unity's NUnit 3.5 overrides ApplyTo(object); the NUnit 3.14 compiled against here makes
        // ApplyTo<TActual>(TActual) the abstract member. Package code only passes it to Assert.That.
        public override NUnit.Framework.Constraints.ConstraintResult ApplyTo<TActual>(TActual actual) => throw new NotImplementedException("compile-only TestRunner facade");
        public override NUnit.Framework.Constraints.ConstraintResult ApplyTo<TActual>(NUnit.Framework.Constraints.ActualValueDelegate<TActual> del) => throw new NotImplementedException("compile-only TestRunner facade");
        public override string Description => throw new NotImplementedException("compile-only TestRunner facade");
    }

    public static class ConstraintExtensions
    {
        public static AllocatingGCMemoryConstraint AllocatingGCMemory(this NUnit.Framework.Constraints.ConstraintExpression chain) => throw new NotImplementedException("compile-only TestRunner facade");
    }

    public class Is : NUnit.Framework.Is
    {
        public static AllocatingGCMemoryConstraint AllocatingGCMemory() => throw new NotImplementedException("compile-only TestRunner facade");
    }
}
