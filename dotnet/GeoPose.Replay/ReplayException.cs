using System;

namespace GeoPose.Replay
{
    /// <summary>
    /// A replay that cannot go on, with a message for the user (file, line or field, and what to do)
    /// and the process exit code; the command prints the message, never a stack trace.
    /// </summary>
    public sealed class ReplayException : Exception
    {
        /// <summary>Exit code for bad input or arguments: nothing was computed.</summary>
        public const int InputError = 2;

        /// <summary>The exit code the command returns.</summary>
        public int ExitCode { get; }

        /// <summary>Creates the error (the message should already be safe to print: see <see cref="SafeText"/>).</summary>
        public ReplayException(string message, int exitCode = InputError, Exception inner = null) : base(message, inner)
        {
            ExitCode = exitCode;
        }
    }
}
