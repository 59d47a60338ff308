using System.Globalization;
using System.Text;

namespace GeoPose.Replay
{
    /// <summary>
    /// Text from a user's file made safe for a terminal: control, format (bidirectional overrides)
    /// and replacement characters are written as <c>\xNN</c> / <c>\uNNNN</c> escapes, so a binary file
    /// passed as a recording cannot move the cursor, change colours or reorder what is printed.
    /// </summary>
    public static class SafeText
    {
        /// <summary>The text with every non-printing character (newlines too) escaped; null stays null. Apply it to what came from the user's files and paths, not to whole messages.</summary>
        public static string Of(string s)
        {
            if (s == null) return null;
            StringBuilder b = null;
            for (int i = 0; i < s.Length; i++)
            {
                char c = s[i];
                if (!Unsafe(c))
                {
                    b?.Append(c);
                    continue;
                }
                if (b == null) { b = new StringBuilder(s.Length + 16); b.Append(s, 0, i); }
                b.Append(c < 0x100 ? "\\x" + ((int)c).ToString("X2") : "\\u" + ((int)c).ToString("X4"));
            }
            return b == null ? s : b.ToString();
        }

        static bool Unsafe(char c)
        {
            if (c < 0x20 || (c >= 0x7F && c <= 0x9F) || c == '\uFFFD') return true;
            var cat = CharUnicodeInfo.GetUnicodeCategory(c);
            return cat == UnicodeCategory.Format || cat == UnicodeCategory.Surrogate || cat == UnicodeCategory.LineSeparator ||
                   cat == UnicodeCategory.ParagraphSeparator || cat == UnicodeCategory.PrivateUse || cat == UnicodeCategory.OtherNotAssigned;
        }
    }
}
