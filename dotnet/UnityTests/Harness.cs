using System.IO;
using NUnit.Framework;
using UnityEngine.Internal.Facade;

// Unity's runner around each test: the frame finished, a logged error fails the test.
[assembly: UnityTestRun]

/// <summary>
/// The Editor's setting for the whole assembly (a set-up fixture outside any namespace): the
/// working directory is the project folder (the repository root holds Packages/com.geopose.avatar),
/// and PlayMode tests run in Play mode.
/// </summary>
[SetUpFixture]
public sealed class UnityEditorSession
{
    [OneTimeSetUp]
    public void Enter()
    {
        string dir = TestContext.CurrentContext.TestDirectory;
        while (dir != null && !Directory.Exists(Path.Combine(dir, "Packages", "com.geopose.avatar"))) dir = Path.GetDirectoryName(dir);
        Assert.That(dir, Is.Not.Null, "no Packages/com.geopose.avatar above " + TestContext.CurrentContext.TestDirectory);
        Directory.SetCurrentDirectory(dir);
#if GEOPOSE_PLAY_MODE
        Player.EnterPlayMode();
#endif
    }

    [OneTimeTearDown]
    public void Leave()
    {
#if GEOPOSE_PLAY_MODE
        Player.ExitPlayMode();
#endif
    }
}
