using System;
using System.Text.RegularExpressions;
using UnityEngine;

namespace UnityEngine.TestTools
{
    [AttributeUsage(AttributeTargets.Method, AllowMultiple = false)]
    public class UnityTestAttribute : Attribute { }

    [AttributeUsage(AttributeTargets.Method, AllowMultiple = false)]
    public class UnitySetUpAttribute : Attribute { }

    [AttributeUsage(AttributeTargets.Method, AllowMultiple = false)]
    public class UnityTearDownAttribute : Attribute { }

    public static class LogAssert
    {
        public static void Expect(LogType type, string message) => throw new NotImplementedException();
        public static void Expect(LogType type, Regex message) => throw new NotImplementedException();
        public static void NoUnexpectedReceived() => throw new NotImplementedException();
        public static bool ignoreFailingMessages { get => throw new NotImplementedException(); set => throw new NotImplementedException(); }
    }
}
