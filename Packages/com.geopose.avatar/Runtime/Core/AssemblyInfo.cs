using System.Runtime.CompilerServices;

// Runtime/Core's public surface is what a package user calls (pipeline, models, skeleton, poses,
// trackers, recordings, packets); the kernels, filters and frame maths behind it are internal.
// These assemblies see them: the package's own Unity layer, its test assemblies (Unity asmdefs and
// the dotnet test projects compile the same files under the same names where they share them), and
// the multiplayer sample, and the .NET harness that measures and replays the internals.
[assembly: InternalsVisibleTo("GeoPose.Avatar")]                 // Runtime/ (Unity layer)
[assembly: InternalsVisibleTo("GeoPose.Avatar.Editor")]          // Editor/ (the model import check)
[assembly: InternalsVisibleTo("GeoPose.Core.Tests")]             // Tests/Editor/Core asmdef; dotnet/GeoPose.Core.Tests
[assembly: InternalsVisibleTo("GeoPose.Core.Tests.Portable")]    // dotnet/GeoPose.Core.Tests.Portable
[assembly: InternalsVisibleTo("GeoPose.Avatar.Tests.Editor")]    // Tests/Editor asmdef
[assembly: InternalsVisibleTo("GeoPose.Avatar.Tests.Runtime")]   // Tests/Runtime asmdef
[assembly: InternalsVisibleTo("GeoPose.Avatar.Solvers.Tests")]   // dotnet/GeoPose.Avatar.Solvers.Tests
[assembly: InternalsVisibleTo("GeoPose.Integration.Tests")]      // dotnet/GeoPose.Integration.Tests
[assembly: InternalsVisibleTo("GeoPose.Avatar.Samples.Multiplayer")] // Samples~/Multiplayer/Runtime asmdef (its made-up motion)
[assembly: InternalsVisibleTo("GeoPose.Replay")]                 // dotnet harness
[assembly: InternalsVisibleTo("GeoPose.OnnxRuntime")]
[assembly: InternalsVisibleTo("GeoPose.Benchmarks")]
[assembly: InternalsVisibleTo("GeoPose.Demo")]
