using System;
using System.Globalization;
using System.IO;

namespace GeoPose.Core
{
    /// <summary>
    /// Where the training trackers' hands point, by where the hand is: the space around the HMD
    /// (avatar axes: heading-aligned, training scale) in cubes; per cube and hand, the training
    /// trackers' mean rotation in avatar axes and a weight in [0, 1] for how tightly they agree.
    /// Written by <c>python3 -m geopose controller-prior</c> as <see cref="FileName"/> beside the
    /// models (format: Documentation~/controllers.md). <see cref="ControllerOffsetEstimator"/> fits
    /// an unknown controller convention against it.
    /// </summary>
    public sealed class ControllerPrior
    {
        /// <summary>The file's name beside the models.</summary>
        public const string FileName = "geopose-controller-prior.csv";
        const string Columns = "hand,ix,iy,iz,frames,qx,qy,qz,qw,weight";

        readonly float _cell;
        readonly int _x0, _y0, _z0, _nx, _ny, _nz;
        readonly Quat[] _mean;      // [hand * cells + cell]
        readonly float[] _weight;   // 0: no data

        ControllerPrior(float cell, int x0, int y0, int z0, int nx, int ny, int nz)
        {
            _cell = cell; _x0 = x0; _y0 = y0; _z0 = z0; _nx = nx; _ny = ny; _nz = nz;
            _mean = new Quat[2 * nx * ny * nz];
            _weight = new float[_mean.Length];
        }

        /// <summary>Edge of a cube, metres.</summary>
        public float CellSize => _cell;
        /// <summary>Cubes with data, both hands together.</summary>
        public int CellsWithData { get; private set; }

        /// <summary>
        /// The mean tracker rotation (avatar axes) and its weight for a hand (0 left, 1 right) at a
        /// position relative to the HMD (avatar axes, training scale); false outside the data.
        /// </summary>
        public bool TryLookup(int hand, Vec3 relative, out Quat mean, out float weight)
        {
            mean = Quat.Identity;
            weight = 0f;
            if (!relative.IsFinite) return false;
            int ix = (int)Math.Floor(relative.X / _cell) - _x0, iy = (int)Math.Floor(relative.Y / _cell) - _y0, iz = (int)Math.Floor(relative.Z / _cell) - _z0;
            if (ix < 0 || iy < 0 || iz < 0 || ix >= _nx || iy >= _ny || iz >= _nz) return false;
            int i = hand * _nx * _ny * _nz + (ix * _ny + iy) * _nz + iz;
            weight = _weight[i];
            mean = _mean[i];
            return weight > 0f;
        }

        /// <summary>Reads the file's text; InvalidDataException names the source and line of anything wrong.</summary>
        public static ControllerPrior Parse(string text, string source = FileName)
        {
            if (text == null) throw new ArgumentNullException(nameof(text));
            float cell = float.NaN;
            int[] grid = null;
            ControllerPrior prior = null;
            bool header = false;
            string[] lines = text.Split('\n');
            for (int n = 0; n < lines.Length; n++)
            {
                string line = lines[n].Trim();
                string where = source + ":" + (n + 1) + ": ";
                if (line.Length == 0) continue;
                if (line[0] == '#')
                {
                    string c = line.Substring(1).Trim();
                    if (c.StartsWith("cell_m:", StringComparison.Ordinal))
                    {
                        if (!float.TryParse(c.Substring(7), NumberStyles.Float, CultureInfo.InvariantCulture, out cell) || !(cell > 0.01f && cell < 10f))
                            throw new InvalidDataException(where + "cell_m must be a size in metres, got '" + c.Substring(7).Trim() + "'");
                    }
                    else if (c.StartsWith("grid:", StringComparison.Ordinal))
                    {
                        string[] g = c.Substring(5).Split(new[] { ' ' }, StringSplitOptions.RemoveEmptyEntries);
                        grid = new int[6];
                        if (g.Length != 6) throw new InvalidDataException(where + "grid needs 6 integers (ix0 iy0 iz0 nx ny nz)");
                        for (int k = 0; k < 6; k++)
                            if (!int.TryParse(g[k], NumberStyles.Integer, CultureInfo.InvariantCulture, out grid[k]) || (k >= 3 && (grid[k] < 1 || grid[k] > 64)))
                                throw new InvalidDataException(where + "grid value " + (k + 1) + " is not usable: '" + g[k] + "'");
                    }
                    continue;
                }
                if (!header)
                {
                    if (line != Columns) throw new InvalidDataException(where + "expected the header '" + Columns + "'");
                    if (float.IsNaN(cell) || grid == null) throw new InvalidDataException(where + "the '# cell_m:' and '# grid:' lines must come before the header");
                    prior = new ControllerPrior(cell, grid[0], grid[1], grid[2], grid[3], grid[4], grid[5]);
                    header = true;
                    continue;
                }
                string[] f = line.Split(',');
                if (f.Length != 10) throw new InvalidDataException(where + "expected 10 fields, got " + f.Length);
                int hand = f[0] == "left" ? 0 : f[0] == "right" ? 1 : throw new InvalidDataException(where + "hand must be left or right, got '" + f[0] + "'");
                var v = new float[9];
                for (int k = 1; k < 10; k++)
                    if (!float.TryParse(f[k], NumberStyles.Float, CultureInfo.InvariantCulture, out v[k - 1]) || !MathUtil.IsFinite(v[k - 1]))
                        throw new InvalidDataException(where + "field '" + Columns.Split(',')[k] + "' is not a finite number: '" + f[k] + "'");
                int ix = (int)v[0] - grid[0], iy = (int)v[1] - grid[1], iz = (int)v[2] - grid[2];
                if (ix < 0 || iy < 0 || iz < 0 || ix >= grid[3] || iy >= grid[4] || iz >= grid[5])
                    throw new InvalidDataException(where + "cell (" + f[1] + ", " + f[2] + ", " + f[3] + ") is outside the grid");
                var raw = new Quat(v[4], v[5], v[6], v[7]);
                if (Math.Abs(raw.NormSquared - 1f) > 1e-3f || !Quat.TryNormalize(raw, out Quat q))
                    throw new InvalidDataException(where + "the rotation is not a unit quaternion");
                if (!(v[8] >= 0f && v[8] <= 1f)) throw new InvalidDataException(where + "weight must be within [0, 1], got " + f[9]);
                int i = hand * grid[3] * grid[4] * grid[5] + (ix * grid[4] + iy) * grid[5] + iz;
                prior._mean[i] = q;
                prior._weight[i] = v[8];
                if (v[8] > 0f) prior.CellsWithData++;
            }
            if (prior == null) throw new InvalidDataException(source + ": no header line '" + Columns + "': not a controller prior");
            if (prior.CellsWithData == 0) throw new InvalidDataException(source + ": no cell with data");
            return prior;
        }
    }
}
