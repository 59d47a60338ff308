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

import json

from pathlib import Path

import numpy as np

from . import geometry as g
from . import skeleton as sk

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
    if len(keys) == 0:
        raise SystemExit(f"controller-prior: no cube holds {MIN_FRAMES} frames of one hand: too little data for a prior")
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


def estimate(prior: dict, x: np.ndarray) -> list:
    """The runtime's estimate (ControllerOffsetEstimator once it has seen every frame) for each hand of
    tracker inputs X (T, 27) in the avatar frame, where the heading is the identity: the Davenport
    average of conj(R_hand) P_cube weighted by the cube's weight. None for a hand never in a cube."""
    out = []
    for hand, (p, q) in zip(HANDS, _hand_samples(x)):
        cells = prior[hand]
        keys = [tuple(int(v) for v in k) for k in np.floor(p / CELL).astype(np.int64)]
        hit = [i for i, k in enumerate(keys) if k in cells]
        if not hit:
            out.append(None)
            continue
        mean = np.array([cells[keys[i]][1] for i in hit])
        w = np.array([cells[keys[i]][2] for i in hit])
        qc = q[hit] * np.array([-1.0, -1.0, -1.0, 1.0])
        x1, y1, z1, w1 = qc.T
        x2, y2, z2, w2 = mean.T
        s = np.stack([w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2, w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                      w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2, w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2], axis=1)
        out.append(mean_rotation(s * np.sqrt(w)[:, None] / np.sqrt(w.mean()))[0])
    return out


def swing_twist_deg(q: np.ndarray, hand: str) -> tuple[float, float]:
    """An offset error q (x, y, z, w) split about the hand's forearm axis (the tracker's axis along
    the T-pose arm, towards the fingers: CONTROLLER_OFFSET's direction), degrees: the swing, how far
    it turns that axis, and the twist, the rest, a turn about the axis. The forearm's pronation is a
    twist; hand positions constrain only the swing (where the forearm can point from the shoulder)."""
    a = g.normalize(np.asarray(sk.CONTROLLER_OFFSET[hand], dtype=np.float64))
    q = g.normalize(np.asarray(q, dtype=np.float64))
    r = g.quat_to_mat(q)
    swing = float(np.degrees(np.arccos(np.clip(a @ (r @ a), -1.0, 1.0))))
    twist = float(np.degrees(2 * np.arctan2(abs(q[:3] @ a), abs(q[3]))))
    return swing, twist


def heldout_bias(d, prior: dict, split: str, min_frames: int = 600) -> list:
    """Per test-side clip of at least min_frames (10 s): the estimate's angle from the truth (no
    offset: the identity), degrees, per hand, then per hand its swing and twist (swing_twist_deg).
    Equivariance makes this the error for any offset."""
    rows = []
    for c, s, e in d.segments(split, "test"):
        if e - s < min_frames:
            continue
        est = estimate(prior, d.x[d.starts[c] + s:d.starts[c] + e].astype(np.float64))
        ang = [float(np.degrees(2 * np.arccos(min(1.0, abs(q[3]))))) if q is not None else float("nan") for q in est]
        parts = [swing_twist_deg(q, hand) if q is not None else (float("nan"), float("nan"))
                 for q, hand in zip(est, HANDS)]
        rows.append((d.clips[c]["clip"], e - s, ang[0], ang[1], parts[0], parts[1]))
    return rows


def hanging_hands(x: np.ndarray) -> list:
    """What the tracker axes mean on a real hand: over frames where a hand hangs at the side (more
    than 0.65 m below the HMD, over 0.12 m out to the side, within 0.2 m of it front to back), the
    mean direction (avatar axes) of the fingers (the tracker's -X left, +X right), of the palm's
    normal on its inner side (-Y) and of the thumb (+Z): (hand, frames, fingers, palm, thumb)."""
    rows = []
    for k, hand, sign in ((1, "left", -1.0), (2, "right", 1.0)):
        rel = x[:, 9 * k:9 * k + 3] - x[:, 0:3]
        low = (rel[:, 1] < -0.65) & (np.abs(rel[:, 0]) > 0.12) & (np.abs(rel[:, 2]) < 0.2)
        r = g.sixd_decode(x[low, 9 * k + 3:9 * k + 9])
        rows.append((hand, int(low.sum()), (r @ np.array([sign, 0.0, 0.0])).mean(0),
                     (r @ np.array([0.0, -1.0, 0.0])).mean(0), (r @ np.array([0.0, 0.0, 1.0])).mean(0)))
    return rows


def from_dataset(dataset: Path, out: Path, split: str = "heldout", report: Path | None = None) -> str:
    """The prior from the train side of a prepared dataset's split (no test clip contributes), and
    the estimate's error on the test side's clips of 10 s or more (also as JSON into ``report``,
    which the docs' measured spans read)."""
    from .dataset import Dataset
    d = Dataset.load(Path(dataset))
    segs = d.segments(split, "train")
    x = np.concatenate([d.x[d.starts[c] + s:d.starts[c] + e] for c, s, e in segs]).astype(np.float64)
    prior = build(x)
    path = write(prior, out, f"the {split} split's train side ({len(x)} frames)")
    rows = heldout_bias(d, prior, split)
    v = lambda a: "(" + ", ".join(f"{c:+.2f}" for c in a) + ")"
    lines = [str(path), "hands hanging at the side, mean directions in avatar axes (x right, y up, z forward):"]
    lines += [f"  {h} ({n} frames): fingers {v(f)}, palm {v(p)}, thumb {v(t)}" for h, n, f, p, t in hanging_hands(x)]
    lines += [f"auto estimate on the {split} test side, {len(rows)} clips of 10 s or more (degrees from the truth):"]
    lines += [f"  {clip} ({n} frames): left {l:.1f} (swing {ls:.1f}, twist {lt:.1f}), "
              f"right {r:.1f} (swing {rs:.1f}, twist {rt:.1f})" for clip, n, l, r, (ls, lt), (rs, rt) in rows]
    doc = {"split": split, "train_frames": int(len(x)),
           "hanging_hands": {h: {"frames": n, "fingers": list(map(float, f)), "palm": list(map(float, p)),
                                 "thumb": list(map(float, t))} for h, n, f, p, t in hanging_hands(x)},
           "clips": [{"clip": clip, "frames": int(n), "left_deg": float(l), "right_deg": float(r),
                      "left_swing_deg": float(ls), "left_twist_deg": float(lt),
                      "right_swing_deg": float(rs), "right_twist_deg": float(rt)}
                     for clip, n, l, r, (ls, lt), (rs, rt) in rows]}
    quartiles = lambda v: [float(np.percentile(v, 25)), float(np.percentile(v, 50)), float(np.percentile(v, 75))]
    for k, name in ((2, "left"), (3, "right")):
        ok = [row for row in rows if np.isfinite(row[k])]
        v = np.array([row[k] for row in ok])
        if len(v):
            q = quartiles(v)
            swing = quartiles([row[k + 2][0] for row in ok])
            twist = quartiles([row[k + 2][1] for row in ok])
            doc[name] = {"quartiles_deg": q, "within_10_deg": int((v <= 10).sum()), "clips": int(len(v)),
                         "worst_deg": float(v.max()), "swing_quartiles_deg": swing, "twist_quartiles_deg": twist}
            lines.append(f"  {name}: quartiles {q[0]:.1f} / {q[1]:.1f} / {q[2]:.1f}, "
                         f"within 10 deg: {int((v <= 10).sum())} of {len(v)}; swing {swing[0]:.1f} / {swing[1]:.1f} / "
                         f"{swing[2]:.1f}, twist {twist[0]:.1f} / {twist[1]:.1f} / {twist[2]:.1f}")
    if report is not None:
        Path(report).write_text(json.dumps(doc, indent=1) + "\n")
    return "\n".join(lines)
