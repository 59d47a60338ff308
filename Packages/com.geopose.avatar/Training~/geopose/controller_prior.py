"""`controller-prior`: where the training trackers' hands point, by hand position relative to the HMD.

The runtime's `auto` controller convention (Runtime/Core ControllerOffsetEstimator) fits the constant
rotation between an unknown controller pose and the tracker the model expects. What it fits against
is this prior: the space around the HMD (heading-aligned avatar axes, training scale) cut into cubes
of CELL metres; in each cube, for each hand, the mean rotation (Davenport: the top eigenvector of
sum q q^T) of the training-side trackers whose hand is in it, with a weight that says how tightly they
agree (0 for rotations spread uniformly, 1 for identical ones). Written as
Runtime/Models/geopose-controller-prior.csv (format in Documentation~/controllers.md).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from . import geometry as g

CELL = 0.15            # metres: a hand moves through several per second, and each keeps >= MIN_FRAMES
MIN_FRAMES = 200       # a cube with fewer training frames is left out (its mean is noise)
HANDS = ("left", "right")
FILE_NAME = "geopose-controller-prior.csv"


def _hand_samples(x: np.ndarray):
    """Per hand: positions relative to the HMD (T, 3) and rotation quaternions (T, 4), avatar axes."""
    head = x[:, 0:3]
    out = []
    for k in (1, 2):
        p = x[:, 9 * k:9 * k + 3] - head
        r = g.sixd_decode(x[:, 9 * k + 3:9 * k + 9])
        out.append((p, g.mat_to_quat(r)))
    return out


def mean_rotation(q: np.ndarray) -> tuple[np.ndarray, float]:
    """Davenport mean of quaternions (N, 4) and its concentration weight in [0, 1]."""
    k = q.T @ q / len(q)
    w, v = np.linalg.eigh(k)
    mean = v[:, -1]
    if mean[3] < 0:
        mean = -mean
    return mean, float(np.clip((4.0 * w[-1] - 1.0) / 3.0, 0.0, 1.0))


def build(x: np.ndarray) -> dict:
    """The prior from tracker inputs X (T, 27) in the avatar frame: {hand: {(ix, iy, iz): (frames, q, weight)}}."""
    prior = {}
    for hand, (p, q) in zip(HANDS, _hand_samples(x)):
        idx = np.floor(p / CELL).astype(np.int64)
        keys, inverse, counts = np.unique(idx, axis=0, return_inverse=True, return_counts=True)
        inverse = inverse.reshape(-1)
        order = np.argsort(inverse, kind="stable")
        bounds = np.concatenate([[0], np.cumsum(counts)])
        cells = {}
        for c, key in enumerate(keys):
            if counts[c] < MIN_FRAMES:
                continue
            mean, weight = mean_rotation(q[order[bounds[c]:bounds[c + 1]]])
            cells[tuple(int(v) for v in key)] = (int(counts[c]), mean, weight)
        prior[hand] = cells
    return prior


def write(prior: dict, out: Path, source: str) -> Path:
    keys = np.array([k for cells in prior.values() for k in cells])
    lo, hi = keys.min(axis=0), keys.max(axis=0)
    n = hi - lo + 1
    lines = [f"# GeoPose controller prior from {source}: per {CELL:g} m cube of hand position relative to the HMD "
             "(avatar axes, training scale), the training trackers' mean rotation (avatar axes) and its weight",
             f"# cell_m: {CELL:g}",
             f"# grid: {lo[0]} {lo[1]} {lo[2]} {n[0]} {n[1]} {n[2]}",
             "hand,ix,iy,iz,frames,qx,qy,qz,qw,weight"]
    for hand in HANDS:
        for key in sorted(prior[hand]):
            frames, q, w = prior[hand][key]
            lines.append(f"{hand},{key[0]},{key[1]},{key[2]},{frames},{q[0]:.6f},{q[1]:.6f},{q[2]:.6f},{q[3]:.6f},{w:.4f}")
    out = Path(out)
    if out.is_dir():
        out = out / FILE_NAME
    out.write_text("\n".join(lines) + "\n")
    return out


def from_dataset(dataset: Path, out: Path, split: str = "heldout") -> Path:
    """The prior from the train side of a prepared dataset's split (no test clip contributes)."""
    from .dataset import Dataset
    d = Dataset.load(Path(dataset))
    segs = d.segments(split, "train")
    x = np.concatenate([d.x[d.starts[c] + s:d.starts[c] + e] for c, s, e in segs]).astype(np.float64)
    return write(build(x), out, f"the {split} split's train side ({len(x)} frames)")
