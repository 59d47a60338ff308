using System;
using System.Collections.Generic;
using System.Linq;
using System.Reflection;
using GeoPose.Avatar;
using GeoPose.Core;
using NUnit.Framework;

namespace GeoPose.Tests.Editor
{
    // The Inspector's option classes against Runtime/Core's settings: every Inspector field maps to
    // one Core field (found through CopyTo, not by name), starts at Core's default and has Core's
    // range (its [Range] read from metadata: the facade's attributes are never constructed), and
    // Core's Validate accepts exactly that range, the slider's ends included.
    public class OptionRangesTests
    {
        [Test]
        public void PipelineOptionsAgreeWithPipelineSettings() =>
            Agree<PipelineOptions, PipelineSettings>((o, s) => o.CopyTo(s), s => s.Validate());

        [Test]
        public void RigOptionsAgreeWithRigSettings() =>
            Agree<RigOptions, RigSettings>((o, s) => o.CopyTo(s), s => s.Validate());

        static void Agree<TOptions, TSettings>(Action<TOptions, TSettings> copy, Func<TSettings, string> validate)
            where TOptions : new() where TSettings : new()
        {
            var problems = new List<string>();
            var mapped = new HashSet<FieldInfo>();
            FieldInfo[] coreFields = typeof(TSettings).GetFields(BindingFlags.Public | BindingFlags.Instance);
            foreach (FieldInfo option in typeof(TOptions).GetFields(BindingFlags.Public | BindingFlags.Instance))
            {
                FieldInfo core = CoreFieldOf<TOptions, TSettings>(option, coreFields, copy);
                string name = typeof(TOptions).Name + "." + option.Name;
                if (core == null) { problems.Add(name + " reaches no " + typeof(TSettings).Name + " field through CopyTo"); continue; }
                mapped.Add(core);
                name += " (" + core.Name + ")";

                double optionDefault = ToDouble(option.GetValue(new TOptions()));
                double coreDefault = ToDouble(core.GetValue(new TSettings()));
                if ((float)optionDefault != (float)coreDefault)
                    problems.Add(name + ": default " + optionDefault + " in the Inspector, " + coreDefault + " in Core");

                CustomAttributeData range = option.CustomAttributes.FirstOrDefault(a => a.AttributeType.Name == "RangeAttribute");
                FieldInfo min = typeof(TSettings).GetField(core.Name + "Min", BindingFlags.Public | BindingFlags.Static);
                FieldInfo max = typeof(TSettings).GetField(core.Name + "Max", BindingFlags.Public | BindingFlags.Static);
                if (range == null && min == null && max == null) continue; // a switch: no range
                if (range == null) { problems.Add(name + ": Core has a range, the Inspector has no [Range]"); continue; }
                if (min == null || max == null || !min.IsLiteral || !max.IsLiteral) { problems.Add(name + ": the Inspector has a [Range], Core has no " + core.Name + "Min/Max constants"); continue; }
                double coreMin = ToDouble(min.GetRawConstantValue()), coreMax = ToDouble(max.GetRawConstantValue());
                double optionMin = ToDouble(range.ConstructorArguments[0].Value), optionMax = ToDouble(range.ConstructorArguments[1].Value);
                if ((float)optionMin != (float)coreMin || (float)optionMax != (float)coreMax)
                    problems.Add(name + ": range [" + optionMin + ", " + optionMax + "] in the Inspector, [" + coreMin + ", " + coreMax + "] in Core");
                if (!(coreMin <= coreDefault && coreDefault <= coreMax))
                    problems.Add(name + ": default " + coreDefault + " outside Core's range [" + coreMin + ", " + coreMax + "]");

                // The slider's ends, copied over (float to double where Core holds a double), are accepted.
                foreach (double end in new[] { optionMin, optionMax })
                {
                    var o = new TOptions();
                    option.SetValue(o, Convert.ChangeType(end, option.FieldType));
                    var s = new TSettings();
                    copy(o, s);
                    string message = validate(s);
                    if (message != null) problems.Add(name + ": the Inspector's " + end + " is refused by Core (" + message + ")");
                }

                // Validate accepts the ends of Core's range and refuses just beyond them.
                double step = core.FieldType == typeof(int) ? 1.0 : 0.01 * (coreMax - coreMin);
                foreach ((double value, bool valid) in new[] { (coreMin, true), (coreMax, true), (coreMin - step, false), (coreMax + step, false) })
                {
                    var s = new TSettings();
                    core.SetValue(s, Convert.ChangeType(value, core.FieldType));
                    string message = validate(s);
                    if (valid != (message == null))
                        problems.Add(name + ": Validate " + (valid ? "refuses " : "accepts ") + value + (message != null ? " (" + message + ")" : ""));
                    else if (!valid && !message.Contains(core.Name))
                        problems.Add(name + ": Validate's message does not name the field: " + message);
                }
            }
            foreach (FieldInfo core in coreFields)
                if (!mapped.Contains(core)) problems.Add(typeof(TSettings).Name + "." + core.Name + " has no Inspector field in " + typeof(TOptions).Name);
            Assert.That(problems, Is.Empty, string.Join("\n", problems));
        }

        // The Core field that CopyTo writes from this Inspector field: copy a default instance and
        // one with only this field changed, and see which Core field differs.
        static FieldInfo CoreFieldOf<TOptions, TSettings>(FieldInfo option, FieldInfo[] coreFields, Action<TOptions, TSettings> copy)
            where TOptions : new() where TSettings : new()
        {
            var plain = new TOptions();
            var changed = new TOptions();
            object v = option.GetValue(changed);
            option.SetValue(changed, v is bool b ? (object)!b : Convert.ChangeType(ToDouble(v) + 1.0, option.FieldType));
            var a = new TSettings();
            var c = new TSettings();
            copy(plain, a);
            copy(changed, c);
            FieldInfo[] differ = coreFields.Where(f => !Equals(f.GetValue(a), f.GetValue(c))).ToArray();
            return differ.Length == 1 ? differ[0] : null;
        }

        static double ToDouble(object v) => v is bool b ? (b ? 1.0 : 0.0) : Convert.ToDouble(v);
    }
}
