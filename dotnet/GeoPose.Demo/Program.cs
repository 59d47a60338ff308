using GeoPose.Replay;

namespace GeoPose.Demo
{
    /// <summary>
    /// `make demo`: the bundled recording (Tests/Data~/replay.csv, a held-out clip's imaginary
    /// trackers) through the avatar driver with the component's defaults, streaming and windowed,
    /// against the clip's ground truth; `replay &lt;trackers.csv&gt; --out &lt;dir&gt;` does the same for any
    /// tracker CSV. Everything lives in <see cref="ReplayCommand"/> (GeoPose.Replay) so the integration
    /// tests run the same command in-process.
    /// </summary>
    static class Program
    {
        static int Main(string[] args) => ReplayCommand.Main(args);
    }
}
