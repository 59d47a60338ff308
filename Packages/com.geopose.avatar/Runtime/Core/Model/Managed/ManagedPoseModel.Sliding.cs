using System;

namespace GeoPose.Core
{
    // Sliding windows: the windowed model's answer for frame t is the chain run from zero state
    // over frames t-34..t. Consecutive windows share 34 frames but not a state (each starts from
    // zero at a different frame), so instead of one sequence per window this keeps 35 staggered
    // sequences per avatar, one started on each of the last 35 frames: every new frame advances
    // all 35 by one step (one matrix product per layer, rows = 35 x avatars, the frame's own input
    // projection computed once and shared), and the sequence started 34 frames ago has then seen
    // exactly the window: its output is the answer. The same arithmetic as a window from scratch
    // (equal to float rounding: which path answered a call, and so its last bits, depends on the
    // caller's history), less work, and all of it in cache-friendly matrix products instead of a
    // frame-by-frame recurrence.
    //
    // The caller stays stateless (IPoseModel): every call is checked against the frames the memo
    // has actually consumed, bit for bit. Same window again -> the stored answer; the window moved
    // on by k <= 4 frames -> k steps; anything else (a restart, a different avatar in the row) ->
    // the memo restarts, and until it has seen 35 frames that row's answer is computed from
    // scratch. The answer is therefore always the window's, whatever the caller does. A caller
    // whose windows never overlap (unrelated windows every call) pays a memo step on top of each
    // from-scratch window: build that backend with slidingWindows: false.
    public sealed partial class ManagedPoseModel
    {
        const int MaxCatchUp = 4;

        /// <summary>
        /// True when this windowed backend reuses work between calls whose windows overlap (the
        /// default): one step of 35 staggered sequences per new frame instead of a 35-frame
        /// window. Results equal a from-scratch window to float rounding; calls with unrelated
        /// windows are answered from scratch.
        /// </summary>
        public bool SlidingWindows { get; }

        /// <summary>Windows answered by the sliding sequences (no from-scratch window).</summary>
        public long WindowsFromMemo { get; private set; }

        /// <summary>Windows computed from scratch (first 35 frames of a row, or after a jump).</summary>
        public long WindowsFromScratch { get; private set; }

        float[] _memoH, _memoC;     // [unit][avatar * 35 + slot][hidden]
        float[] _memoFrames;        // [avatar * 35 + slot][XDim]: the raw frame each slot's sequence started on
        float[] _memoY;             // [avatar][YDim]: the answer for the memo's last 35 frames
        int[] _memoCount;           // frames consumed since the memo (re)started, at most 35
        int[] _memoPhase;           // slot the next frame's sequence starts in
        int[] _advance, _frameAt;   // per call: steps to take, and where the step's frame is in x

        void AllocateMemo()
        {
            int rows = MaxBatch * ModelShape.Window;
            _memoH = new float[_units.Length * rows * _hidden];
            _memoC = new float[_units.Length * rows * _hidden];
            _memoFrames = new float[rows * _xMean.Length];
            _memoY = new float[MaxBatch * _yMean.Length];
            _memoCount = new int[MaxBatch];
            _memoPhase = new int[MaxBatch];
            _advance = new int[MaxBatch];
            _frameAt = new int[MaxBatch];
        }

        unsafe void RunSliding(int batch, float* px, float* py, float* s)
        {
            const int T = ModelShape.Window;
            int fx = _xMean.Length, fy = _yMean.Length, win = T * fx;
            int rounds = 0;
            fixed (float* mf = _memoFrames)
                for (int b = 0; b < batch; b++)
                {
                    _advance[b] = Plan(b, px + b * win, mf);
                    rounds = Math.Max(rounds, _advance[b]);
                }
            for (int r = 0; r < rounds; r++)
            {
                // avatars that step this round, in contiguous runs (their memo rows are contiguous)
                int b = 0;
                while (b < batch)
                {
                    if (_advance[b] <= r) { b++; continue; }
                    int start = b;
                    while (b < batch && _advance[b] > r)
                    {
                        _frameAt[b] = b * win + (T - _advance[b] + r) * fx;
                        b++;
                    }
                    Step(start, b - start, px, s);
                }
            }
            int scratch = 0;
            float* gx = s + _gxAt, gy = s + _gyAt;
            for (int b = 0; b < batch; b++)
            {
                if (_memoCount[b] >= T) continue;
                Buffer.MemoryCopy(px + b * win, gx + scratch * win, win * 4L, win * 4L);
                scratch++;
            }
            if (scratch > 0) RunDirect(scratch, gx, gy, s);
            WindowsFromScratch += scratch;
            WindowsFromMemo += batch - scratch;
            scratch = 0;
            fixed (float* my = _memoY)
                for (int b = 0; b < batch; b++)
                {
                    float* src = _memoCount[b] >= T ? my + b * fy : gy + scratch++ * fy;
                    Buffer.MemoryCopy(src, py + b * fy, fy * 4L, fy * 4L);
                }
        }

        // How many of the window's newest frames the memo must consume to end on this window:
        // the smallest k <= 4 for which the frames it has consumed are the window's frames before
        // its last k. None: restart the memo on the newest frame.
        unsafe int Plan(int b, float* w, float* mf)
        {
            int c = _memoCount[b];
            if (c > 0)
                for (int k = 0; k <= MaxCatchUp; k++)
                    if (Consumed(b, w, k, c, mf)) return k;
            _memoCount[b] = 0;
            return 1;
        }

        unsafe bool Consumed(int b, float* w, int k, int c, float* mf)
        {
            const int T = ModelShape.Window;
            int fx = _xMean.Length;
            int m = Math.Min(c, T - k);
            for (int j = 1; j <= m; j++)
            {
                int slot = (_memoPhase[b] - j + T) % T;
                var mine = new ReadOnlySpan<byte>(mf + (b * T + slot) * fx, fx * 4);
                var theirs = new ReadOnlySpan<byte>(w + (T - k - j) * fx, fx * 4);
                if (!mine.SequenceEqual(theirs)) return false;      // bitwise: NaN == NaN, -0 != 0
            }
            return true;
        }

        // One frame for avatars b0..b0+nb-1: start a sequence in each one's slot, advance all 35.
        unsafe void Step(int b0, int nb, float* px, float* s)
        {
            const int T = ModelShape.Window;
            int H = _hidden, fx = _xMean.Length, rows = nb * T, unitRows = MaxBatch * T;
            float* z = s + _zAt, uc = s + _uAt, g = s + _gAt, h1 = s + _h1At, o = s + _oAt;
            float* pg = s + _pxAt, fz = s + _fzAt, hf = s + _hfAt;
            fixed (float* mh = _memoH)
            fixed (float* mc = _memoC)
            fixed (float* mf = _memoFrames)
            fixed (float* my = _memoY)
            {
                for (int i = 0; i < nb; i++)
                {
                    int b = b0 + i, row = b * T + _memoPhase[b];
                    for (int k = 0; k < _units.Length; k++)
                    {
                        new Span<float>(mh + (k * unitRows + row) * H, H).Clear();
                        new Span<float>(mc + (k * unitRows + row) * H, H).Clear();
                    }
                    Buffer.MemoryCopy(px + _frameAt[b], mf + row * fx, fx * 4L, fx * 4L);
                    for (int j = 0; j < fx; j++) fz[i * _zStride + j] = (px[_frameAt[b] + j] - _xMean[j]) / _xStd[j];
                }
                for (int k = 0; k < _units.Length; k++)
                {
                    var u = _units[k];
                    float* hk = mh + (k * unitRows + b0 * T) * H, ck = mc + (k * unitRows + b0 * T) * H;
                    u.InputX.Forward(nb, fz, _zStride, pg, _gStride, relu: false);     // the frame's share, once per avatar
                    for (int i = 0; i < nb; i++)
                        for (int j = 0; j < T; j++)
                            Buffer.MemoryCopy(pg + i * _gStride, g + (i * T + j) * _gStride, _gates * 4L, _gates * 4L);
                    if (u.InputCue != null)
                    {
                        AssembleCue(u, rows, z, uc);
                        u.InputCue.Forward(rows, uc, _uStride, g, _gStride, relu: false, accumulate: true);
                    }
                    u.Recurrent.Forward(rows, hk, H, g, _gStride, relu: false, accumulate: true);
                    for (int r = 0; r < rows; r++) Cell(g + r * _gStride, ck + r * H, hk + r * H, ck + r * H, H);
                    if (u.IsCue)
                    {
                        u.Fc1.Forward(rows, hk, H, h1, _h1Stride, relu: true);
                        u.Fc2.Forward(rows, h1, _h1Stride, o, _oStride, relu: false);
                        Scatter(u, rows, o, _oStride, z, _zStride);
                        for (int i = 0; i < nb; i++)
                        {
                            int fin = i * T + Finishing(b0 + i);
                            Buffer.MemoryCopy(z + fin * _zStride + u.ZOffset, fz + i * _zStride + u.ZOffset, u.OutDim * 4L, u.OutDim * 4L);
                        }
                    }
                    else                                 // no later unit reads it: the finishing sequences only
                    {
                        for (int i = 0; i < nb; i++)
                            Buffer.MemoryCopy(hk + (i * T + Finishing(b0 + i)) * H, hf + i * H, H * 4L, H * 4L);
                        u.Fc1.Forward(nb, hf, H, h1, _h1Stride, relu: true);
                        u.Fc2.Forward(nb, h1, _h1Stride, o, _oStride, relu: false);
                        Scatter(u, nb, o, _oStride, fz, _zStride);
                    }
                }
                Final(nb, fz, _zStride, s, my + b0 * _yMean.Length);
                for (int i = 0; i < nb; i++)
                {
                    int b = b0 + i;
                    _memoPhase[b] = (_memoPhase[b] + 1) % T;
                    if (_memoCount[b] < T) _memoCount[b]++;
                }
            }
        }

        // The slot whose sequence started 34 frames before the current one: it ends on this frame.
        int Finishing(int b) => (_memoPhase[b] + 1) % ModelShape.Window;

        unsafe void AssembleCue(Unit u, int rows, float* z, float* dst)
        {
            for (int r = 0; r < rows; r++)
            {
                float* src = z + r * _zStride, d = dst + r * _uStride;
                for (int i = 0; i < u.CueOffsets.Length; i++)
                {
                    long bytes = u.CueLengths[i] * 4;
                    Buffer.MemoryCopy(src + u.CueOffsets[i], d, bytes, bytes);
                    d += u.CueLengths[i];
                }
            }
        }
    }
}
