using System;
using System.Collections.Generic;
using System.IO;
using System.Text;
using NUnit.Framework;

namespace GeoPose.Core.Tests
{
    public class TrackerCsvTests
    {
        const string Header22 = "t,head_px,head_py,head_pz,head_qx,head_qy,head_qz,head_qw,left_px,left_py,left_pz,left_qx,left_qy,left_qz,left_qw,right_px,right_py,right_pz,right_qx,right_qy,right_qz,right_qw";

        static string Row(double t) =>
            t.ToString(System.Globalization.CultureInfo.InvariantCulture) + ",0,1.6,0,0,0,0,1,-0.3,1,0.2,0,0,0,1,0.3,1,0.2,0,0,0,1";

        [Test]
        public void HeaderConstant_IsTheContract()
        {
            Assert.That(TrackerCsv.Header(false), Is.EqualTo(Header22));
            Assert.That(TrackerCsv.Header(true), Is.EqualTo(Header22 + ",head_tracked,left_tracked,right_tracked"));
        }

        [Test]
        public void WriteThenRead_RoundTripsExactly()
        {
            var rng = new Random(61);
            var frames = new List<TrackerFrame>();
            for (int i = 0; i < 500; i++)
            {
                TrackerFrame f = TestMotion.At(1.0 + i * 0.0111 + rng.NextDouble() * 1e-3);
                var l = f.Left; l.Tracked = i % 7 != 0; f.Left = l;
                frames.Add(f);
            }
            var sw = new StringWriter();
            using (var w = new TrackerCsvWriter(sw))
            {
                w.WriteComment("recorded by a test");
                foreach (var f in frames) w.WriteFrame(f);
            }
            var errors = new List<TrackerCsvError>();
            List<TrackerFrame> back = TrackerCsvReader.ReadAll(new StringReader(sw.ToString()), "mem", errors);
            Assert.That(errors, Is.Empty);
            Assert.That(back.Count, Is.EqualTo(frames.Count));
            for (int i = 0; i < frames.Count; i++)
            {
                Assert.That(back[i].Time, Is.EqualTo(frames[i].Time));
                for (int s = 0; s < 3; s++)
                {
                    Assert.That(back[i][s].Position, Is.EqualTo(frames[i][s].Position));
                    Assert.That(back[i][s].Rotation.X, Is.EqualTo(frames[i][s].Rotation.X));
                    Assert.That(back[i][s].Rotation.W, Is.EqualTo(frames[i][s].Rotation.W));
                    Assert.That(back[i][s].Tracked, Is.EqualTo(frames[i][s].Tracked));
                }
            }
        }

        [Test]
        public void WithoutTrackedColumns_AllTracked_CommentsAndBlankLinesSkipped()
        {
            string text = "# a comment\n\n" + Header22 + "\n" + Row(0.5) + "\n  # another\n" + Row(0.51) + "\n";
            var r = new TrackerCsvReader(new StringReader(text), "x.csv");
            Assert.That(r.HasTrackedColumns, Is.False);
            TrackerFrame f; TrackerCsvError e;
            Assert.That(r.ReadRow(out f, out e), Is.EqualTo(TrackerCsvRowStatus.Frame));
            Assert.That(f.Time, Is.EqualTo(0.5));
            Assert.That(f.Head.Tracked && f.Left.Tracked && f.Right.Tracked, Is.True);
            Assert.That(f.Left.Position.X, Is.EqualTo(-0.3f));
            Assert.That(r.ReadRow(out f, out e), Is.EqualTo(TrackerCsvRowStatus.Frame));
            Assert.That(r.Line, Is.EqualTo(6));
            Assert.That(r.ReadRow(out f, out e), Is.EqualTo(TrackerCsvRowStatus.End));
        }

        [Test]
        public void BadHeader_ThrowsNamedErrorWithColumn()
        {
            var ex = Assert.Throws<TrackerCsvException>(() => new TrackerCsvReader(new StringReader("# c\n" + Header22.Replace("left_qy", "left_qq") + "\n"), "bad.csv"));
            Assert.That(ex.Error.Line, Is.EqualTo(2));
            Assert.That(ex.Error.Column, Is.EqualTo(13));
            Assert.That(ex.Error.Kind, Is.EqualTo(TrackerCsvErrorKind.BadHeader));
            Assert.That(ex.Message, Does.Contain("bad.csv:2:13"));
            var ex2 = Assert.Throws<TrackerCsvException>(() => new TrackerCsvReader(new StringReader("# only comments\n"), "empty.csv"));
            Assert.That(ex2.Error.Kind, Is.EqualTo(TrackerCsvErrorKind.MissingHeader));
        }

        [Test]
        public void BadRows_ReportLineAndColumn_AndComeBackAsLostTracking()
        {
            var sb = new StringBuilder();
            sb.Append(Header22).Append(",head_tracked,left_tracked,right_tracked\n");
            sb.Append(Row(1.0)).Append(",1,1,1\n");                                  // line 2 good
            sb.Append(Row(1.01).Replace(",-0.3,", ",abc,")).Append(",1,1,1\n");     // line 3: left_px not a number
            sb.Append(Row(1.02)).Append(",1,1\n");                                   // line 4: wrong field count
            sb.Append(Row(1.03).Replace(",0.3,", ",NaN,")).Append(",1,1,1\n");      // line 5: right_px NaN
            sb.Append(Row(1.04)).Append(",1,yes,1\n");                               // line 6: bad flag
            sb.Append(Row(1.05)).Append(",1,0,1\n");                                 // line 7 good, left untracked
            sb.Append("zz").Append(Row(1.06).Substring(4)).Append(",1,1,1\n");      // line 8: time not a number
            var r = new TrackerCsvReader(new StringReader(sb.ToString()), "rec.csv");
            TrackerFrame f; TrackerCsvError e;
            Assert.That(r.ReadRow(out f, out e), Is.EqualTo(TrackerCsvRowStatus.Frame));

            Assert.That(r.ReadRow(out f, out e), Is.EqualTo(TrackerCsvRowStatus.BadRow));
            Assert.That(e.Line, Is.EqualTo(3)); Assert.That(e.Column, Is.EqualTo(9)); Assert.That(e.ColumnName, Is.EqualTo("left_px"));
            Assert.That(e.Kind, Is.EqualTo(TrackerCsvErrorKind.NotANumber));
            Assert.That(e.ToString(), Does.StartWith("rec.csv:3:9: NotANumber in 'left_px'"));
            Assert.That(f.Left.Tracked, Is.False); Assert.That(f.Head.Tracked && f.Right.Tracked, Is.True);
            Assert.That(f.Time, Is.EqualTo(1.01));

            Assert.That(r.ReadRow(out f, out e), Is.EqualTo(TrackerCsvRowStatus.BadRow));
            Assert.That(e.Line, Is.EqualTo(4)); Assert.That(e.Kind, Is.EqualTo(TrackerCsvErrorKind.WrongFieldCount));
            Assert.That(f.Head.Tracked || f.Left.Tracked || f.Right.Tracked, Is.False);

            Assert.That(r.ReadRow(out f, out e), Is.EqualTo(TrackerCsvRowStatus.BadRow));
            Assert.That(e.Line, Is.EqualTo(5)); Assert.That(e.ColumnName, Is.EqualTo("right_px")); Assert.That(e.Kind, Is.EqualTo(TrackerCsvErrorKind.NotFinite));
            Assert.That(f.Right.Tracked, Is.False);

            Assert.That(r.ReadRow(out f, out e), Is.EqualTo(TrackerCsvRowStatus.BadRow));
            Assert.That(e.Line, Is.EqualTo(6)); Assert.That(e.ColumnName, Is.EqualTo("left_tracked")); Assert.That(e.Kind, Is.EqualTo(TrackerCsvErrorKind.BadTrackedFlag));

            Assert.That(r.ReadRow(out f, out e), Is.EqualTo(TrackerCsvRowStatus.Frame));
            Assert.That(f.Left.Tracked, Is.False);

            Assert.That(r.ReadRow(out f, out e), Is.EqualTo(TrackerCsvRowStatus.BadRow));
            Assert.That(e.Line, Is.EqualTo(8)); Assert.That(e.ColumnName, Is.EqualTo("t"));
            Assert.That(f.Time, Is.EqualTo(1.05), "a bad time keeps the last good one");
            Assert.That(r.ReadRow(out f, out e), Is.EqualTo(TrackerCsvRowStatus.End));
        }

        [Test]
        public void ReplayingABadFile_ThroughThePipeline_NeverNaN()
        {
            var sb = new StringBuilder(Header22 + "\n");
            for (int i = 0; i < 300; i++) sb.Append(i % 10 == 3 ? "garbage,,," : Row(i / 90.0)).Append('\n');
            var errors = new List<TrackerCsvError>();
            List<TrackerFrame> frames = TrackerCsvReader.ReadAll(new StringReader(sb.ToString()), "mixed.csv", errors);
            Assert.That(frames.Count, Is.EqualTo(300));
            Assert.That(errors.Count, Is.EqualTo(30));
            using (var p = new PosePipeline(new FakePoseModel(PoseModelKind.Windowed), Skeleton.Canonical()))
                foreach (var f in frames) foreach (var v in p.Push(f).Positions) Assert.That(v.IsFinite, Is.True);
        }

        [Test]
        public void WriterRow_AllocatesNothing()
        {
            var sink = new NullWriter();
            var w = new TrackerCsvWriter(sink);
            TrackerFrame f = TestMotion.At(12.345);
            for (int i = 0; i < 10; i++) w.WriteFrame(f);
            long bytes = long.MaxValue;
            for (int attempt = 0; attempt < 3 && bytes != 0; attempt++)   // best of three, as in AllocationTests
            {
                var before = Allocations.Start();
                for (int i = 0; i < 10000; i++) { f.Time += 0.011; w.WriteFrame(f); }
                bytes = Math.Min(bytes, before.Stop());
            }
            TestContext.WriteLine("tracker CSV writer: " + bytes + " bytes over 10000 rows (" + sink.Chars / 10010 + " chars a row)");
            Assert.That(bytes, Is.EqualTo(0));
        }

        sealed class NullWriter : TextWriter
        {
            public long Chars;
            public override Encoding Encoding => Encoding.UTF8;
            public override void Write(char value) { Chars++; }
            public override void Write(char[] buffer, int index, int count) { Chars += count; }
            public override void Write(string value) { Chars += value == null ? 0 : value.Length; }
        }
    }
}
