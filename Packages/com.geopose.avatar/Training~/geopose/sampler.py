"""Which frames a training batch reads: truncated-BPTT sequences that cover every training frame.

A batch row walks through up to `chunks` consecutive windows of one contiguous run of training
frames, carrying its LSTM state, then restarts at a random place with a zero state. A sequence may
start at any window of a run and stops at the run's end, so runs shorter than `window * chunks`
frames are trained on too; a run shorter than one window is read with its first frame repeated in
front (the runtime's WindowedHistory pads the same way). With time warping a row reads its run at
`rate` frames per step (linear interpolation between neighbouring frames), the same rate for its
whole sequence.
"""
from __future__ import annotations

import numpy as np


def window_starts_of(a: int, b: int, window: int, min_length: int = 0) -> np.ndarray:
    """First frames of the windows a sequence may start with in the run [a, b): every window that
    fits, or for a run shorter than one window the one padded in front (start b - window < a).
    min_length > window keeps only starts with that many frames ahead (the first recipe's sampler)."""
    return np.arange(min(a, b - window), b - max(window, min_length) + 1)


class SequenceSampler:
    def __init__(self, runs, window: int, chunks: int, batch: int, rng: np.random.Generator,
                 warp: tuple[float, float] = (1.0, 1.0), min_length: int = 0, groups=None, shares=None):
        """groups (one label per run) and shares ({label: share}) draw that share of the sequences
        from the runs of each named group, uniformly over its starts; the groups not named share
        what is left in proportion to their starts. Without them every start is equally likely."""
        keep = [i for i, (a, b) in enumerate(runs) if b > a]
        runs = [(int(runs[i][0]), int(runs[i][1])) for i in keep]
        if not runs:
            raise ValueError("SequenceSampler: no training frames")
        self.window, self.chunks, self.batch, self.rng = window, chunks, batch, rng
        self.warp = (float(warp[0]), float(warp[1]))
        starts, run_of = [], []
        for r, (a, b) in enumerate(runs):
            s = window_starts_of(a, b, window, min_length)
            starts.append(s)
            run_of.append(np.full(len(s), r))
        self.starts = np.concatenate(starts)
        if len(self.starts) == 0:
            raise ValueError(f"SequenceSampler: no run holds {max(window, min_length)} frames")
        self.run_of = np.concatenate(run_of)
        self.p = None if not shares else start_probabilities(
            np.asarray([groups[i] for i in keep])[self.run_of], shares)
        self.run_start = np.array([a for a, _ in runs])
        self.run_end = np.array([b for _, b in runs])
        self.pos = np.zeros(batch)
        self.rate = np.ones(batch)
        self.lo = np.zeros(batch, dtype=np.int64)
        self.hi = np.zeros(batch, dtype=np.int64)
        self.left = np.zeros(batch, dtype=np.int64)
        self._restart(np.ones(batch, dtype=bool))
        # The first batch's rows are at random points of their sequences, so restarts spread out.
        self.left = rng.integers(1, chunks + 1, batch)

    def _restart(self, rows: np.ndarray) -> None:
        n = int(rows.sum())
        k = (self.rng.integers(0, len(self.starts), n) if self.p is None
             else self.rng.choice(len(self.starts), n, p=self.p))
        start, run = self.starts[k].astype(np.float64), self.run_of[k]
        lo, hi = self.run_start[run], self.run_end[run]
        lw, hw = np.log(self.warp[0]), np.log(self.warp[1])
        rate = np.exp(self.rng.uniform(lw, hw, n)) if hw > lw else np.full(n, self.warp[0])
        # A rate that would read past the run's end from this start is lowered until it fits; a
        # window fits at rate 1 from every start (that is how starts were chosen), and a padded
        # window of a run shorter than one window reads at rate 1.
        first = np.maximum(start, lo)
        room = (hi - 1 - first) / max(self.window - 1, 1)
        rate = np.where(start < lo, 1.0, np.minimum(rate, np.maximum(room, 1.0)))
        self.pos[rows], self.rate[rows], self.lo[rows], self.hi[rows] = start, rate, lo, hi
        self.left[rows] = self.chunks

    def next(self):
        """(fresh rows [B] bool, frame index lower [B, W] int, upper [B, W] int, weight of upper [B, W])."""
        fresh = self.left <= 0
        if fresh.any():
            self._restart(fresh)
        t = self.pos[:, None] + np.arange(self.window)[None] * self.rate[:, None]
        t = np.clip(t, self.lo[:, None], (self.hi - 1)[:, None])
        i0 = np.floor(t).astype(np.int64)
        i1 = np.minimum(i0 + 1, (self.hi - 1)[:, None])
        u = t - i0
        # Advance: the next window of the sequence, or a restart when it would leave the run.
        self.pos += self.window * self.rate
        self.left -= 1
        over = self.pos + (self.window - 1) * self.rate > self.hi - 1
        self.left[over] = 0
        return fresh, i0, i1, u


def start_probabilities(group_of_start: np.ndarray, shares: dict) -> np.ndarray:
    """Probability of each start: shares[g] spread evenly over group g's starts, and the rest over
    the starts of the groups not named, evenly."""
    present = set(group_of_start.tolist())
    missing = sorted(set(shares) - present)
    if missing:
        raise ValueError(f"SequenceSampler: shares name {missing}, which hold no training start "
                         f"(the groups present: {sorted(present)})")
    p = np.zeros(len(group_of_start))
    named = np.isin(group_of_start, list(shares))
    for g, share in shares.items():
        mine = group_of_start == g
        p[mine] = share / mine.sum()
    rest = 1.0 - sum(shares.values())
    if (~named).any():
        p[~named] = rest / (~named).sum()
    elif rest > 1e-9:
        raise ValueError(f"SequenceSampler: shares {shares} name every group but sum to {1 - rest:g}, not 1")
    return p / p.sum()


def window_coverage(runs, window: int) -> float:
    """Fraction of the runs' frames that at least one possible training window contains."""
    total = sum(b - a for a, b in runs)
    covered = 0
    for a, b in runs:
        seen = np.zeros(b - a, dtype=bool)
        for s in window_starts_of(a, b, window):
            seen[max(s, a) - a: min(s + window, b) - a] = True
        covered += int(seen.sum())
    return covered / max(total, 1)
