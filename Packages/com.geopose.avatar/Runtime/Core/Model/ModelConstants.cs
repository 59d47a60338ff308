using System;
using System.Collections.Generic;
using System.Globalization;
using System.IO;

namespace GeoPose.Core
{
    /// <summary>
    /// The constants a trained network was made with, read from the model files themselves (the
    /// weights file's constants block and the ONNX graphs' <c>geopose.*</c> metadata, written by
    /// Training~'s export; conventions.md, "Model constants"). The runtime takes the training eye
    /// height and the canonical skeleton from here, so a model trained on other data brings its own.
    /// The window and the rate are compiled into the pipeline (<see cref="ModelShape"/>): a model
    /// with other values is refused by name.
    /// </summary>
    public sealed class ModelConstants
    {
        /// <summary>The names in the model files, in the weights file's order.</summary>
        public static readonly string[] Names =
        {
            "training_eye_height", "window", "rate_hz", "hmd_offset", "left_controller_offset",
            "right_controller_offset", "rest_offsets",
        };

        static readonly int[] Counts = { 1, 1, 1, 3, 3, 3, 3 * CanonicalSkeleton.PointCount };

        /// <summary>
        /// The optional constant of a network that reads the heading history after the tracker
        /// columns: its time constants, seconds (absent: the network reads the tracker columns only).
        /// </summary>
        public const string HeadingHistoryName = "heading_history_s";

        /// <summary>Standing HMD (eye) height of the training subjects, metres: every user is scaled to it.</summary>
        public float TrainingEyeHeight { get; }
        /// <summary>Frames of a windowed input (<see cref="ModelShape.Window"/>).</summary>
        public int Window { get; }
        /// <summary>The model's clock, Hz (<see cref="ModelShape.RateHz"/>).</summary>
        public int RateHz { get; }
        /// <summary>The HMD point in the head joint's canonical frame, metres.</summary>
        public Vec3 HmdOffset { get; }
        /// <summary>The left controller point in the left wrist's canonical frame, metres.</summary>
        public Vec3 LeftControllerOffset { get; }
        /// <summary>The right controller point in the right wrist's canonical frame, metres.</summary>
        public Vec3 RightControllerOffset { get; }
        /// <summary>The reference adult's rest offsets (parent frame, metres), one per canonical point.</summary>
        public IReadOnlyList<Vec3> RestOffsets => _rest;
        /// <summary>The heading history's time constants, seconds (<see cref="HeadingHistory"/>); empty when the network reads none.</summary>
        public IReadOnlyList<float> HeadingHistorySeconds => _headingHistory;
        /// <summary>Floats of X per frame: the tracker columns, then the heading history's.</summary>
        public int FeatureSize => Features.Size + HeadingHistory.PerTimeConstant * _headingHistory.Length;
        /// <summary>Where the values were read from, for messages.</summary>
        public string Source { get; }

        readonly Vec3[] _rest;
        readonly float[] _headingHistory;

        /// <summary>
        /// Constants from their values by name (<see cref="Names"/>); throws InvalidDataException
        /// naming <paramref name="source"/> and the field when one is missing, of the wrong length,
        /// not finite, out of range, or a window or rate this runtime is not built for.
        /// </summary>
        public ModelConstants(IReadOnlyDictionary<string, float[]> values, string source)
        {
            if (values == null) throw new ArgumentNullException(nameof(values));
            Source = source ?? "model";
            var v = new float[Names.Length][];
            for (int i = 0; i < Names.Length; i++)
            {
                if (!values.TryGetValue(Names[i], out v[i]) || v[i] == null)
                    throw Error(Names[i] + " is missing (a model exported before the constants travelled with it: export it again with `python3 -m geopose export`)");
                if (v[i].Length != Counts[i]) throw Error(Names[i] + " has " + v[i].Length + " values, not " + Counts[i]);
                foreach (float x in v[i])
                    if (!MathUtil.IsFinite(x)) throw Error(Names[i] + " is not finite");
            }
            TrainingEyeHeight = v[0][0];
            if (!(TrainingEyeHeight >= HeightCalibration.MinEyeHeight && TrainingEyeHeight <= HeightCalibration.MaxEyeHeight))
                throw Error("training_eye_height " + Text(TrainingEyeHeight) + " m is outside [" + Text(HeightCalibration.MinEyeHeight) + ", " + Text(HeightCalibration.MaxEyeHeight) + "] m");
            Window = Whole(v[1][0], "window");
            RateHz = Whole(v[2][0], "rate_hz");
            if (Window != ModelShape.Window) throw Error("window is " + Window + " frames; this runtime's pipeline is built for " + ModelShape.Window);
            if (RateHz != ModelShape.RateHz) throw Error("rate_hz is " + RateHz + " Hz; this runtime's pipeline is built for " + ModelShape.RateHz);
            HmdOffset = Vector(v[3], 0);
            LeftControllerOffset = Vector(v[4], 0);
            RightControllerOffset = Vector(v[5], 0);
            _rest = new Vec3[CanonicalSkeleton.PointCount];
            for (int i = 0; i < _rest.Length; i++) _rest[i] = Vector(v[6], 3 * i);
            _headingHistory = values.TryGetValue(HeadingHistoryName, out float[] taus) && taus != null ? (float[])taus.Clone() : new float[0];
            if (_headingHistory.Length > MaxHeadingHistory) throw Error(HeadingHistoryName + " has " + _headingHistory.Length + " time constants; at most " + MaxHeadingHistory + " are plausible");
            for (int k = 0; k < _headingHistory.Length; k++)
                if (!(_headingHistory[k] > 0f) || float.IsInfinity(_headingHistory[k]))
                    throw Error(HeadingHistoryName + "[" + k + "] is " + Text(_headingHistory[k]) + ", not a time constant > 0 s");
        }

        // a bound on a damaged file, not a modelling choice: a network reads a handful of time constants
        const int MaxHeadingHistory = 64;

        /// <summary>A new heading history for this network's time constants, stepped at the model's rate (null when it reads none).</summary>
        internal HeadingHistory NewHeadingHistory() => _headingHistory.Length == 0 ? null : new HeadingHistory(_headingHistory, RateHz);

        /// <summary>
        /// Constants from an ONNX graph's metadata (<c>geopose.NAME</c> = comma-separated numbers);
        /// throws InvalidDataException naming the source and the key.
        /// </summary>
        public static ModelConstants FromMetadata(IReadOnlyDictionary<string, string> metadata, string source)
        {
            if (metadata == null) throw new ArgumentNullException(nameof(metadata));
            var values = new Dictionary<string, float[]>(StringComparer.Ordinal);
            foreach (string name in Names) ReadMetadata(metadata, name, source, values);
            ReadMetadata(metadata, HeadingHistoryName, source, values);
            return new ModelConstants(values, source);
        }

        static void ReadMetadata(IReadOnlyDictionary<string, string> metadata, string name, string source, Dictionary<string, float[]> values)
        {
            if (!metadata.TryGetValue(MetadataPrefix + name, out string text)) return;
            string[] parts = text.Split(',');
            var f = new float[parts.Length];
            for (int i = 0; i < parts.Length; i++)
                if (!float.TryParse(parts[i], NumberStyles.Float, CultureInfo.InvariantCulture, out f[i]))
                    throw new InvalidDataException((source ?? "model") + ": metadata " + MetadataPrefix + name + ": '" + parts[i] + "' is not a number");
            values[name] = f;
        }

        /// <summary>The metadata key prefix of the ONNX graphs.</summary>
        public const string MetadataPrefix = "geopose.";

        /// <summary>
        /// Null when <paramref name="other"/> holds the same constants (within float rounding of the
        /// two files' encodings), else a message naming the first field that differs and both sources.
        /// </summary>
        public string Mismatch(ModelConstants other)
        {
            if (other == null) return "no constants to compare with";
            const float tol = 1e-6f;
            if (Math.Abs(TrainingEyeHeight - other.TrainingEyeHeight) > tol) return Differs("training_eye_height", Text(TrainingEyeHeight), Text(other.TrainingEyeHeight), other);
            if (Window != other.Window) return Differs("window", Window.ToString(CultureInfo.InvariantCulture), other.Window.ToString(CultureInfo.InvariantCulture), other);
            if (RateHz != other.RateHz) return Differs("rate_hz", RateHz.ToString(CultureInfo.InvariantCulture), other.RateHz.ToString(CultureInfo.InvariantCulture), other);
            if (!Near(HmdOffset, other.HmdOffset, tol)) return Differs("hmd_offset", HmdOffset.ToString(), other.HmdOffset.ToString(), other);
            if (!Near(LeftControllerOffset, other.LeftControllerOffset, tol)) return Differs("left_controller_offset", LeftControllerOffset.ToString(), other.LeftControllerOffset.ToString(), other);
            if (!Near(RightControllerOffset, other.RightControllerOffset, tol)) return Differs("right_controller_offset", RightControllerOffset.ToString(), other.RightControllerOffset.ToString(), other);
            for (int i = 0; i < _rest.Length; i++)
                if (!Near(_rest[i], other._rest[i], tol)) return Differs("rest_offsets[" + CanonicalSkeleton.Names[i] + "]", _rest[i].ToString(), other._rest[i].ToString(), other);
            if (!SameList(_headingHistory, other._headingHistory, tol)) return Differs(HeadingHistoryName, ListText(_headingHistory), ListText(other._headingHistory), other);
            return null;
        }

        /// <summary>The canonical skeleton with the model's rest offsets (what the pipeline poses).</summary>
        public Skeleton Skeleton() => GeoPose.Core.Skeleton.CanonicalWithOffsets((Vec3[])_rest.Clone());

        string Differs(string field, string mine, string theirs, ModelConstants other) =>
            field + " is " + mine + " in " + Source + " but " + theirs + " in " + other.Source + ": the files come from different exports";

        static bool Near(Vec3 a, Vec3 b, float tol) => Math.Abs(a.X - b.X) <= tol && Math.Abs(a.Y - b.Y) <= tol && Math.Abs(a.Z - b.Z) <= tol;

        static bool SameList(float[] a, float[] b, float tol)
        {
            if (a.Length != b.Length) return false;
            for (int i = 0; i < a.Length; i++) if (Math.Abs(a[i] - b[i]) > tol) return false;
            return true;
        }

        static string ListText(float[] a)
        {
            var parts = new string[a.Length];
            for (int i = 0; i < a.Length; i++) parts[i] = Text(a[i]);
            return "[" + string.Join(", ", parts) + "]";
        }

        static Vec3 Vector(float[] v, int at) => new Vec3(v[at], v[at + 1], v[at + 2]);

        int Whole(float x, string name)
        {
            if (x != Math.Floor(x) || x < 1f || x > 100000f) throw Error(name + " is " + Text(x) + ", not a whole positive number");
            return (int)x;
        }

        InvalidDataException Error(string what) => new InvalidDataException(Source + ": model constant " + what);

        static string Text(float v) => v.ToString("R", CultureInfo.InvariantCulture);
    }
}
