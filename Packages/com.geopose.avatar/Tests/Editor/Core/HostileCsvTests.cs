using System;
using System.Collections.Generic;
using System.IO;
using System.Text;
using NUnit.Framework;

namespace GeoPose.Core.Tests
{
    // The hostile tracker-CSV corpus: every file is generated here (nothing big is committed), each
    // case asserts the exact outcome, and each is time-bound so a hang fails instead of stalling CI.
    [Timeout(60000)]
    public class HostileCsvTests
    {
        const string Header22 = "t,head_px,head_py,head_pz,head_qx,head_qy,head_qz,head_qw,left_px,left_py,left_pz,left_qx,left_qy,left_qz,left_qw,right_px,right_py,right_pz,right_qx,right_qy,right_qz,right_qw";

        static string Row(double t) =>
            t.ToString("R", System.Globalization.CultureInfo.InvariantCulture) + ",0,1.6,0,0,0,0,1,-0.3,1,0.2,0,0,0,1,0.3,1,0.2,0,0,0,1";

        static string File(params string[] rows) => Header22 + "\n" + string.Join("\n", rows) + "\n";

        static bool HasControlCharacter(string s)
        {
            foreach (char c in s) if (c < 0x20 || c == 0x7F || (c >= 0x80 && c <= 0x9F)) return true;
            return false;
        }

        // A reader that produces `count` copies of one character, then `tail`, without ever holding
        // the long part in memory: a line of any length costs the test nothing.
        sealed class LongLineReader : TextReader
        {
            long _left;
            readonly char _c;
            readonly string _tail;
            int _tailPos;
            public LongLineReader(string head, long count, char c, string tail) { _tail = tail; _left = count; _c = c; _head = head; }
            readonly string _head;
            int _headPos;
            public override int Read(char[] buffer, int index, int count)
            {
                int n = 0;
                while (n < count && _headPos < _head.Length) buffer[index + n++] = _head[_headPos++];
                while (n < count && _left > 0) { buffer[index + n++] = _c; _left--; }
                while (n < count && _left == 0 && _tailPos < _tail.Length) buffer[index + n++] = _tail[_tailPos++];
                return n;
            }
            public override int Read()
            {
                var one = new char[1];
                return Read(one, 0, 1) == 1 ? one[0] : -1;
            }
        }

        [Test]
        public void AnEightMillionCharacterLine_IsSkippedAsLineTooLong_AndReadingGoesOn()
        {
            var reader = new LongLineReader(Header22 + "\n" + Row(0.0) + "\n", 8L << 20, 'A', "\n" + Row(0.02) + "\n");
            var errors = new List<TrackerCsvError>();
            List<TrackerFrame> frames = TrackerCsvReader.ReadAll(reader, "huge.csv", errors, out TrackerCsvWarnings warnings);
            Assert.That(frames.Count, Is.EqualTo(3));
            Assert.That(errors.Count, Is.EqualTo(1));
            Assert.That(errors[0].Kind, Is.EqualTo(TrackerCsvErrorKind.LineTooLong));
            Assert.That(errors[0].ToString(), Is.EqualTo("huge.csv:3:0: LineTooLong: '" + new string('A', 40) +
                "...' (longer than 4096 characters: not a tracker CSV row)"));
            Assert.That(frames[1].Head.Tracked || frames[1].Left.Tracked || frames[1].Right.Tracked, Is.False);
            Assert.That(frames[1].Time, Is.EqualTo(0.0), "a skipped line keeps the last good time");
            Assert.That(frames[2].Time, Is.EqualTo(0.02));
            Assert.That(warnings, Is.EqualTo(TrackerCsvWarnings.None));
        }

        [Test]
        public void CommentsOverTheCap_AreComments_BeforeTheHeaderAndInTheBody()
        {
            string comment = "  # " + new string('c', 3 * TrackerCsvReader.MaxLineLength);
            var errors = new List<TrackerCsvError>();
            List<TrackerFrame> frames = TrackerCsvReader.ReadAll(new StringReader(comment + "\n" + File(Row(0.0), comment, Row(0.02))), "long-comments.csv", errors);
            Assert.That(errors, Is.Empty);
            Assert.That(frames.Count, Is.EqualTo(2));
            Assert.That(frames[1].Time, Is.EqualTo(0.02));
        }

        [Test]
        public void AHeaderLineOverTheCap_Throws_NamingTheLine()
        {
            var ex = Assert.Throws<TrackerCsvException>(() => new TrackerCsvReader(new LongLineReader("# ok\n", 5000, ',', "\n"), "wide.csv"));
            Assert.That(ex.Error.Kind, Is.EqualTo(TrackerCsvErrorKind.LineTooLong));
            Assert.That(ex.Message, Does.StartWith("wide.csv:2:0: LineTooLong: '"));
        }

        [Test]
        public void ABinaryFile_GivesABadHeaderWithEveryControlCharacterEscaped()
        {
            var bytes = new byte[600];
            for (int i = 0; i < bytes.Length; i++) bytes[i] = (byte)(i * 37 + 11);
            bytes[0] = 0x1B; bytes[1] = (byte)'['; bytes[2] = (byte)'2'; bytes[3] = (byte)'J'; // "clear screen"
            string text = Encoding.GetEncoding("iso-8859-1").GetString(bytes).Replace("\n", "").Replace("\r", "");
            var ex = Assert.Throws<TrackerCsvException>(() => new TrackerCsvReader(new StringReader(text), "model\u001b.bin"));
            Assert.That(ex.Error.Kind, Is.EqualTo(TrackerCsvErrorKind.BadHeader));
            Assert.That(HasControlCharacter(ex.Message), Is.False, ex.Message);
            Assert.That(ex.Message, Does.StartWith("model\\x1B.bin:1:"));
        }

        [Test]
        public void ControlCharactersInARow_AreEscapedInTheMessage()
        {
            var errors = new List<TrackerCsvError>();
            TrackerCsvReader.ReadAll(new StringReader(File(Row(0.0), "\u001b[2J\u0007" + Row(0.5).Substring(3))), "esc.csv", errors);
            Assert.That(errors.Count, Is.EqualTo(1));
            Assert.That(errors[0].Text, Is.EqualTo("\u001b[2J\u0007"), "the error keeps the raw text for programs");
            Assert.That(errors[0].ToString(), Is.EqualTo("esc.csv:3:1: NotANumber in 't': '\\x1B[2J\\x07'"));
            Assert.That(TrackerCsv.Printable("tab\there\u0085\ud800"), Is.EqualTo("tab\\there\\x85\\uD800"));
        }

        [Test]
        public void MillisecondTimes_AreFlagged_SecondsAreNot()
        {
            var ms = new StringBuilder(Header22 + "\n");
            var s = new StringBuilder(Header22 + "\n");
            for (int i = 0; i < 300; i++) { ms.Append(Row(i * 1000.0 / 60.0)).Append('\n'); s.Append(Row(i / 60.0)).Append('\n'); }
            TrackerCsvReader.ReadAll(new StringReader(ms.ToString()), "ms.csv", null, out TrackerCsvWarnings wms);
            TrackerCsvReader.ReadAll(new StringReader(s.ToString()), "s.csv", null, out TrackerCsvWarnings ws);
            Assert.That(wms, Is.EqualTo(TrackerCsvWarnings.TimesLookLikeMilliseconds));
            Assert.That(ws, Is.EqualTo(TrackerCsvWarnings.None));
            // 1 Hz in seconds is not flagged (a step of 1 is below the 2-unit threshold), 5 Hz in ms is.
            var slow = File(Row(0), Row(1), Row(2), Row(3));
            TrackerCsvReader.ReadAll(new StringReader(slow), "slow.csv", null, out TrackerCsvWarnings wslow);
            Assert.That(wslow, Is.EqualTo(TrackerCsvWarnings.None));
            TrackerCsvReader.ReadAll(new StringReader(File(Row(0), Row(200), Row(400))), "5hz-ms.csv", null, out TrackerCsvWarnings w5);
            Assert.That(w5, Is.EqualTo(TrackerCsvWarnings.TimesLookLikeMilliseconds));
        }

        [Test]
        public void BackwardsTimes_AndAllBadRows_AreFlagged()
        {
            TrackerCsvReader.ReadAll(new StringReader(File(Row(1.0), Row(0.5), Row(0.6))), "back.csv", null, out TrackerCsvWarnings wb);
            Assert.That(wb, Is.EqualTo(TrackerCsvWarnings.TimesNotIncreasing));
            var errors = new List<TrackerCsvError>();
            var frames = TrackerCsvReader.ReadAll(new StringReader(File("a,b", "c,d", "")), "bad.csv", errors, out TrackerCsvWarnings wbad);
            Assert.That(frames.Count, Is.EqualTo(2));
            Assert.That(errors.Count, Is.EqualTo(2));
            Assert.That(wbad, Is.EqualTo(TrackerCsvWarnings.NoGoodRows));
            TrackerCsvReader.ReadAll(new StringReader(Header22 + "\n"), "header-only.csv", null, out TrackerCsvWarnings wh);
            Assert.That(wh, Is.EqualTo(TrackerCsvWarnings.None), "no rows at all is not 'no good rows'");
        }

        [Test]
        public void MoreRowsThanTheLimit_ThrowsTooManyRows_AtTheFirstRowOver()
        {
            var sb = new StringBuilder("# recorded\n" + Header22 + "\n");
            for (int i = 0; i < 20; i++) sb.Append(Row(i / 90.0)).Append('\n');
            var ex = Assert.Throws<TrackerCsvException>(() => TrackerCsvReader.ReadAll(new StringReader(sb.ToString()), "long.csv", null, out _, maxRows: 10));
            Assert.That(ex.Error.Kind, Is.EqualTo(TrackerCsvErrorKind.TooManyRows));
            Assert.That(ex.Message, Is.EqualTo("long.csv:13:0: TooManyRows: 'more than 10 rows'"));
            Assert.That(TrackerCsvReader.ReadAll(new StringReader(sb.ToString()), "long.csv", null, out _, maxRows: 20).Count, Is.EqualTo(20));
        }

        [Test]
        public void LineEndings_CrLf_Cr_AndAByteOrderMark_AllRead()
        {
            string[] rows = { Row(0.0), Row(0.5) };
            foreach (string nl in new[] { "\r\n", "\r", "\n" })
            {
                string text = "\uFEFF" + Header22 + nl + string.Join(nl, rows) + nl;
                var errors = new List<TrackerCsvError>();
                var frames = TrackerCsvReader.ReadAll(new StringReader(text), "nl.csv", errors);
                Assert.That(frames.Count, Is.EqualTo(2), Printable(nl));
                Assert.That(errors.Count, Is.EqualTo(0), Printable(nl));
                Assert.That(frames[1].Time, Is.EqualTo(0.5));
            }
        }

        static string Printable(string s) => TrackerCsv.Printable(s);

        [Test]
        public void WideRows_OverflowingFloats_AndBadFlags_GiveTheirNamedErrors()
        {
            var errors = new List<TrackerCsvError>();
            string wide = Row(0.1) + new string(',', 3000);
            string overflow = Row(0.2).Replace(",1.6,", ",1e39,");
            TrackerCsvReader.ReadAll(new StringReader(File(Row(0.0), wide, overflow)), "w.csv", errors);
            Assert.That(errors.Count, Is.EqualTo(2));
            Assert.That(errors[0].ToString(), Is.EqualTo("w.csv:3:0: WrongFieldCount: '3022 fields, header has 22'"));
            Assert.That(errors[1].ToString(), Is.EqualTo("w.csv:4:3: NotFinite in 'head_py': '1e39'"));
            errors.Clear();
            string h25 = TrackerCsv.Header(true);
            TrackerCsvReader.ReadAll(new StringReader(h25 + "\n" + Row(0.0) + ",1,2,1\n"), "f.csv", errors);
            Assert.That(errors[0].ToString(), Is.EqualTo("f.csv:2:24: BadTrackedFlag in 'left_tracked': '2'"));
            Assert.Throws<TrackerCsvException>(() => new TrackerCsvReader(new StringReader(""), "empty.csv"));
        }

        [Test]
        public void RandomlyMutatedFiles_NeverThrowPastTheHeader_NeverGiveNaN_NeverEchoControlCharacters()
        {
            var sb = new StringBuilder();
            var sw = new StringWriter(sb);
            using (var w = new TrackerCsvWriter(sw))
                for (int i = 0; i < 40; i++) w.WriteFrame(TestMotion.At(i / 72.0));
            string clean = sb.ToString();
            var rng = new Random(11);
            int headerFailures = 0, badRows = 0;
            for (int trial = 0; trial < 400; trial++)
            {
                char[] text = clean.ToCharArray();
                int edits = 1 + rng.Next(12);
                for (int k = 0; k < edits; k++)
                {
                    int at = rng.Next(text.Length);
                    switch (rng.Next(4))
                    {
                        case 0: text[at] = (char)rng.Next(0, 0x100); break;                 // any Latin-1 byte, control characters included
                        case 1: text[at] = "0123456789.-+eE,\n"[rng.Next(17)]; break;     // plausible CSV characters
                        case 2: text[at] = (char)rng.Next(0xD800, 0xE000); break;          // a lone surrogate
                        default: Array.Resize(ref text, Math.Max(1, at)); break;            // truncated
                    }
                    if (text.Length == 1) break;
                }
                var errors = new List<TrackerCsvError>();
                List<TrackerFrame> frames;
                try { frames = TrackerCsvReader.ReadAll(new StringReader(new string(text)), "fuzz.csv", errors); }
                catch (TrackerCsvException e)
                {
                    headerFailures++;
                    Assert.That(HasControlCharacter(e.Message), Is.False, e.Message);
                    continue;
                }
                badRows += errors.Count;
                foreach (var e in errors) Assert.That(HasControlCharacter(e.ToString()), Is.False, e.ToString());
                foreach (var f in frames)
                    for (int s = 0; s < 3; s++)
                        Assert.That(f[s].Position.IsFinite && f[s].Rotation.IsFinite, Is.True);
            }
            Assert.That(headerFailures, Is.GreaterThan(0), "some mutations hit the header");
            Assert.That(badRows, Is.GreaterThan(100), "most mutations hit a row");
        }
    }
}
