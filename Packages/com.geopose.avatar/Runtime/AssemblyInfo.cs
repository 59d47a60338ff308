using System.Runtime.CompilerServices;

// The Unity layer's public surface is what a Unity user wires up (Documentation~/index.md, "API
// surface"); its helpers (Unity/Core conversions, the Humanoid reader, the CSV file loader, the
// procedural test rig) are internal. These assemblies see them: the package's Editor (its inspector
// reads the Humanoid reader's stripped-bones check), the test assemblies and the multiplayer sample,
// which builds its avatars on the procedural rig and plays the recordings.
[assembly: InternalsVisibleTo("GeoPose.Avatar.Editor")]                 // Editor asmdef
[assembly: InternalsVisibleTo("GeoPose.Avatar.Tests.Editor")]           // Tests/Editor asmdef
[assembly: InternalsVisibleTo("GeoPose.Avatar.Tests.Runtime")]          // Tests/Runtime asmdef
[assembly: InternalsVisibleTo("GeoPose.Avatar.Samples.Multiplayer")]    // Samples~/Multiplayer/Runtime asmdef
