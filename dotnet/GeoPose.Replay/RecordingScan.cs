using System;
using System.Collections.Generic;
using GeoPose.Core;

namespace GeoPose.Replay
{
    /// <summary>
    /// One cheap pass over a recording before anything is computed: how many rows, how many bad,
    /// the time range and the typical frame interval (a bounded sample, so memory does not grow with
    /// the file). The replay uses it to refuse unusable input early (<see cref="Verdict"/>), to size
    /// progress reports, plots and picture frames, and to choose the BVH rate.
    /// </summary>
    public sealed class RecordingScan
    {
        /// <summary>Bad-row messages kept for the report.</summary>
        public const int MaxErrors = 10;
        const int Reservoir = 4096;

        /// <summary>All rows (good and bad).</summary>
        public long Rows;
        /// <summary>Why the reading stopped before the end of the file, or null.</summary>
        public string StoppedEarly;
        /// <summary>Rows with a problem (their trackers replay as lost).</summary>
        public long BadRows;
        /// <summary>The first <see cref="MaxErrors"/> problems, safe to print.</summary>
        public readonly List<string> Errors = new List<string>();
        /// <summary>First and last finite time stamp, seconds.</summary>
        public double FirstTime = double.NaN, LastTime = double.NaN;
        /// <summary>Median of the positive time steps, seconds (NaN with fewer than two stamps).</summary>
        public double MedianStep = double.NaN;
        /// <summary>Steps that did not advance (repeated or backwards stamps).</summary>
        public long NonAdvancingSteps;
        /// <summary>Steps longer than the gap limit (0.5 s: the pipeline restarts there).</summary>
        public long LongGaps;
        /// <summary>Rows whose three trackers are all untracked or lost.</summary>
        public long RowsWithNothingTracked;
        /// <summary>Steps from one row to the next whose stamps both parsed and advanced.</summary>
        public long AdvancingSteps;
        /// <summary>The replay's time covered (<see cref="ReplayClock"/>: steps back add nothing, a long gap one nominal frame), seconds.</summary>
        public double ClockSeconds;
        /// <summary>
        /// Seconds per row of the row clock when the stamps cannot time the replay (0: they can): fewer
        /// than half the row-to-row steps advance (stamps all equal, reversed, unreadable or past double
        /// precision). Rows are then timed at the median rate of the steps that did advance, or the
        /// pipeline's nominal rate when none did.
        /// </summary>
        public double RowClockSeconds;

        /// <summary>Rows that carry at least one usable tracker.</summary>
        public long UsableRows => Rows - RowsWithNothingTracked;
        /// <summary>Frames per second of the row clock, or implied by the median step (NaN when unknown).</summary>
        public double Rate => RowClockSeconds > 0 ? 1.0 / RowClockSeconds : MedianStep > 0 ? 1.0 / MedianStep : double.NaN;
        /// <summary>Time the replay covers, seconds: the replay clock's, or the row clock's when that times it.</summary>
        public double Duration => RowClockSeconds > 0 ? Math.Max(0, Rows - 1) * RowClockSeconds : ClockSeconds;

        /// <summary>Reads the whole recording once.</summary>
        public static RecordingScan Of(string path, double maxGapSeconds = 0.5, int maxLineChars = CappedLineReader.DefaultMaxLineChars,
                                       double nominalFrameSeconds = 1.0 / 72.0)
        {
            var s = new RecordingScan();
            var clock = new ReplayClock(maxGapSeconds, nominalFrameSeconds);
            var sample = new List<double>(Reservoir);
            var rng = new Random(12345);
            long positive = 0;
            double last = double.NaN;
            using (var input = TrackerInput.Open(path, maxLineChars))
            {
                while (input.Next(out TrackerFrame f, out string error))
                {
                    s.Rows++;
                    if (error != null)
                    {
                        s.BadRows++;
                        if (s.Errors.Count < MaxErrors) s.Errors.Add(error);
                    }
                    if (!f.Head.Tracked && !f.Left.Tracked && !f.Right.Tracked) s.RowsWithNothingTracked++;
                    double t = f.Time;
                    bool stampParsed = error == null || input.LastErrorColumn != 1;
                    if (clock.Advance(stampParsed ? t : double.NaN)) s.AdvancingSteps++;
                    if (!MathUtil.IsFinite(t) || !stampParsed) continue;
                    if (double.IsNaN(s.FirstTime)) s.FirstTime = t;
                    s.LastTime = Math.Max(double.IsNaN(s.LastTime) ? t : s.LastTime, t);
                    if (!double.IsNaN(last))
                    {
                        double dt = t - last;
                        if (!(dt > 0)) s.NonAdvancingSteps++;
                        else
                        {
                            if (dt > maxGapSeconds) s.LongGaps++;
                            positive++;
                            if (sample.Count < Reservoir) sample.Add(dt);
                            else
                            {
                                long k = (long)(rng.NextDouble() * positive);
                                if (k < Reservoir) sample[(int)k] = dt;
                            }
                        }
                    }
                    last = t;
                }
                s.StoppedEarly = input.StoppedEarly ?? input.Truncated;
            }
            s.ClockSeconds = clock.Now;
            if (sample.Count > 0)
            {
                sample.Sort();
                s.MedianStep = sample[sample.Count / 2];
            }
            if (s.Rows >= 2 && s.AdvancingSteps * 2 < s.Rows - 1)
                s.RowClockSeconds = s.MedianStep > 0 && s.MedianStep <= maxGapSeconds ? s.MedianStep : nominalFrameSeconds;
            return s;
        }

        /// <summary>
        /// Null when the recording can be replayed; otherwise why not, as a message for the user.
        /// Refused: no rows; no row with a usable tracker; time stamps whose typical step is over the
        /// gap limit (milliseconds or frame numbers in the seconds column: every frame would restart the model).
        /// </summary>
        public string Verdict(string name, double maxGapSeconds = 0.5)
        {
            if (Rows == 0) return name + ": no data rows after the header";
            if (UsableRows == 0)
                return name + ": none of its " + Rows + " rows has a usable tracker (" + BadRows + " bad rows" +
                    (Errors.Count > 0 ? "; first: " + Errors[0] : "") + ")";
            if (RowClockSeconds == 0 && MedianStep > maxGapSeconds)
                return name + ": the time stamps step by " + MedianStep.ToString("G4") + " on the median, longer than the " + maxGapSeconds +
                    " s gap limit: the t column must be in seconds" + (MedianStep >= 4 && MedianStep <= 60 ? " (these look like milliseconds: divide by 1000)" : "");
            return null;
        }
    }
}
