using System;
using System.Collections;
using System.Reflection;
using NUnit.Framework;
using NUnit.Framework.Interfaces;
using NUnit.Framework.Internal;
using NUnit.Framework.Internal.Builders;
using NUnit.Framework.Internal.Commands;
using UnityEngine.Internal.Facade;

namespace UnityEngine.TestTools
{
    // [UnityTest]: an IEnumerator test, each `yield return null` one frame (BEHAVIOUR.md, "[UnityTest]").
    // Built as the Test Framework builds it: a test case with an expected result, so NUnit accepts
    // the non-void method; the method command is replaced by one that steps the enumerator
    // through the facade's frames.
    [AttributeUsage(AttributeTargets.Method, AllowMultiple = false)]
    public class UnityTestAttribute : NUnitAttribute, ISimpleTestBuilder, IImplyFixture, IWrapTestMethod
    {
        readonly NUnitTestCaseBuilder m_Builder = new NUnitTestCaseBuilder();

        TestMethod ISimpleTestBuilder.BuildFrom(IMethodInfo method, Test suite)
        {
            var parms = new TestCaseParameters { ExpectedResult = new object(), HasExpectedResult = true };
            return m_Builder.BuildTestMethod(method, suite, parms); // the result is never compared: Wrap replaces the method command
        }

        TestCommand ICommandWrapper.Wrap(TestCommand command) => new EnumeratorCommand(command.Test);

        sealed class EnumeratorCommand : TestCommand
        {
            const int MaxFrames = 1_000_000; // a coroutine that never ends fails instead of hanging

            public EnumeratorCommand(Test test) : base(test) { }

            public override TestResult Execute(TestExecutionContext context)
            {
                try
                {
                    var method = (TestMethod)Test;
                    var e = (IEnumerator)method.Method.Invoke(context.TestObject, method.Arguments);
                    int frames = 0;
                    while (e.MoveNext())
                    {
                        if (e.Current != null) throw new NotSupportedException("the facade steps only `yield return null` (one frame), not " + e.Current.GetType().Name);
                        if (++frames > MaxFrames) throw new InvalidOperationException("[UnityTest] ran " + MaxFrames + " frames without ending");
                        if (Application.isPlaying) { Player.EndFrame(); Player.BeginFrame(); }
                    }
                    context.CurrentResult.SetResult(ResultState.Success);
                }
                catch (Exception ex)
                {
                    context.CurrentResult.RecordException(ex is TargetInvocationException t && t.InnerException != null ? t.InnerException : ex);
                }
                return context.CurrentResult;
            }
        }
    }
}

namespace UnityEngine.TestTools.Constraints
{
    // The Test Framework's constraint (Constraints/AllocatingGCMemoryConstraint.cs): a GC.Alloc
    // Recorder on this thread around the delegate; "allocating" when it counted anything.
    public class AllocatingGCMemoryConstraint : NUnit.Framework.Constraints.Constraint
    {
        sealed class Result : NUnit.Framework.Constraints.ConstraintResult
        {
            readonly int m_Diff;
            public Result(NUnit.Framework.Constraints.IConstraint constraint, object actual, int diff) : base(constraint, actual, diff > 0) { m_Diff = diff; }

            public override void WriteMessageTo(NUnit.Framework.Constraints.MessageWriter writer)
            {
                if (m_Diff == 0) writer.WriteMessageLine("The provided delegate did not make any GC allocations.");
                else writer.WriteMessageLine("The provided delegate made {0} GC allocation samples (facade: bytes).", m_Diff);
            }
        }

        // Unity's NUnit 3.5 overrides ApplyTo(object); the NUnit 3.14 compiled against here makes
        // ApplyTo<TActual>(TActual) the abstract member. Package code only passes it to Assert.That.
        public override NUnit.Framework.Constraints.ConstraintResult ApplyTo<TActual>(TActual actual)
        {
            Action run = actual switch
            {
                TestDelegate d => () => d(),
                Action a => a,
                _ => throw new ArgumentException("The actual value must be a TestDelegate or Action", nameof(actual)),
            };
            return new Result(this, actual, Measure(run));
        }

        public override NUnit.Framework.Constraints.ConstraintResult ApplyTo<TActual>(NUnit.Framework.Constraints.ActualValueDelegate<TActual> del) =>
            new Result(this, del, Measure(() => del()));

        static int Measure(Action action)
        {
            var recorder = Profiling.Recorder.Get("GC.Alloc");
            recorder.enabled = false;
            recorder.FilterToCurrentThread();
            recorder.enabled = true;
            try { action(); }
            finally
            {
                recorder.enabled = false;
                recorder.CollectFromAllThreads();
            }
            return recorder.sampleBlockCount;
        }

        public override string Description => "allocates GC memory";
    }

    public static class ConstraintExtensions
    {
        public static AllocatingGCMemoryConstraint AllocatingGCMemory(this NUnit.Framework.Constraints.ConstraintExpression chain)
        {
            var constraint = new AllocatingGCMemoryConstraint();
            chain.Append(constraint);
            return constraint;
        }
    }

    public class Is : NUnit.Framework.Is
    {
        public static AllocatingGCMemoryConstraint AllocatingGCMemory() => new AllocatingGCMemoryConstraint();
    }
}

namespace UnityEngine.Internal.Facade
{
    /// <summary>
    /// What Unity's test runner does around every test, for the harness (assembly attribute): in
    /// Play mode the frame a test ends in is finished (LateUpdate, onBeforeRender, scheduled Destroy
    /// calls); a test that logged an error or an exception fails, as Unity's LogScope fails it
    /// ("Unhandled log message"; the facade has no LogAssert.Expect).
    /// </summary>
    [AttributeUsage(AttributeTargets.Assembly)]
    public sealed class UnityTestRunAttribute : Attribute, ITestAction
    {
        public ActionTargets Targets => ActionTargets.Test;

        public void BeforeTest(ITest test) => Player.ClearLog();

        public void AfterTest(ITest test)
        {
            if (Application.isPlaying) Player.EndFrame();
            else Player.FlushDestroy();
            foreach (var (type, message) in Player.Logged)
                if (type == LogType.Error || type == LogType.Exception || type == LogType.Assert)
                    Assert.Fail("Unhandled log message: '[" + type + "] " + message + "'");
        }
    }
}
