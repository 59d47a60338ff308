"""One meaning of the canonical pose for every source naming, from trials captured once and
converted several times.

The rest corrections (features.rest_corrections) swing each bone onto its T-pose direction, but a
conversion can also turn a joint's frame about its bone, or put the root at another physical point:
the CMU trials that exist both as ASF/AMC and as Daz BVH differ by constant global rotations of
15-31 degrees (neck, head, collars, elbows, wrists, ankles) and the Daz pelvis point sits about 8 cm
lower relative to the head. Such a constant is measured here, against the original ASF/AMC, over
every trial that exists in both forms (time-aligned by the knee angles), and stored in
`source_calibration.json`:
  rotations[j]    C_j with R_canon(j) = R_rest_corrected(j) C_j   (quaternion x, y, z, w)
  pelvis_offset   d with p_pelvis += R_canon(pelvis) d           (metres, canonical pelvis frame)
A naming without an entry is used as it is (ASF/AMC is the reference; cgspeed BVH agrees with it).
`python3 -m geopose calibrate-sources --data <mocap>` measures the table again.
"""
from __future__ import annotations

import json
import re
from functools import lru_cache
from pathlib import Path

import numpy as np

from . import geometry as g
from . import skeleton as sk

TABLE = Path(__file__).with_name("source_calibration.json")
REFERENCE = "asf"
MAX_LAG = 30          # frames at 60 Hz searched when aligning two conversions of one trial


@lru_cache(maxsize=1)
def table() -> dict:
    if not TABLE.exists():
        return {}
    raw = json.loads(TABLE.read_text())
    out = {}
    for naming, entry in raw.get("namings", {}).items():
        rot = np.stack([g.quat_to_mat(np.array(entry["rotations"][p], dtype=np.float64)) for p in sk.POINTS])
        out[naming] = (rot, np.array(entry["pelvis_offset"], dtype=np.float64))
    return out


def apply(naming: str, rotations: np.ndarray, positions: np.ndarray):
    """Rest-corrected global rotations (T, 22, 3, 3) and positions (T, 22, 3) of a clip of this
    naming -> the calibrated ones (copies; unchanged for a naming without an entry)."""
    entry = table().get(naming)
    if entry is None:
        return rotations, positions
    c, d = entry
    rot = rotations @ c
    pos = positions.copy()
    pos[:, 0] = pos[:, 0] + rot[:, 0] @ d
    return rot, pos


def _knees(clip) -> np.ndarray:
    from .features import local_rotations
    return g.rotation_angle(local_rotations(clip.rotations)[:, [sk.INDEX["left_knee"], sk.INDEX["right_knee"]]])


def align(a, b):
    """Frame indices (ia, ib) pairing two conversions of one trial: the lag that best matches the
    knee angles (which no frame convention changes)."""
    ka, kb = _knees(a), _knees(b)
    best = None
    for lag in range(-MAX_LAG, MAX_LAG + 1):
        ia = np.arange(max(0, -lag), min(a.frames, b.frames - lag))
        if len(ia) < 30:
            continue
        e = float(np.mean((ka[ia] - kb[ia + lag]) ** 2))
        if best is None or e < best[0]:
            best = (e, ia, ia + lag)
    if best is None:
        raise ValueError("clips too short to align")
    return best[1], best[2]


def paired_trials(data: Path, naming_folder: str = "bvh-daz", reference_folder: str = "asf-amc"):
    """(trial, reference file, other file) for every CMU trial present in both folders."""
    data = Path(data)
    ref = {}
    for p in (data / "cmu" / reference_folder).rglob("*.amc*"):
        ref[re.sub(r"\.amc(\.gz)?$", "", p.name)] = p
    out = []
    for p in sorted((data / "cmu" / naming_folder).glob("*.bvh*")):
        t = re.sub(r"\.bvh(\.gz)?$", "", p.name)
        if t in ref:
            out.append((t, ref[t], p))
    return out


def measure(pairs, calibrated: bool = False):
    """Per pair: the aligned global rotations and positions of reference and other clip."""
    from .features import canonicalize
    from .readers import load_motion
    out = []
    for trial, fa, fb in pairs:
        a = canonicalize(load_motion(str(fa)))
        b = canonicalize(load_motion(str(fb)), calibrate=calibrated)
        ia, ib = align(a, b)
        out.append((trial, a.rotations[ia], a.positions[ia], b.rotations[ib], b.positions[ib]))
    return out


def derive(pairs) -> dict:
    """The table entry of one naming from its paired trials, with the residuals it leaves."""
    m = measure(pairs, calibrated=False)
    d = np.concatenate([np.swapaxes(rb, -1, -2) @ ra for _, ra, _, rb, _ in m])
    c = []
    for j in range(sk.N_POINTS):
        u, _, vt = np.linalg.svd(d[:, j].mean(0))
        r = u @ vt
        if np.linalg.det(r) < 0:
            u[:, -1] *= -1
            r = u @ vt
        c.append(r)
    c = np.stack(c)
    h = sk.INDEX["head"]
    offs = []
    for _, ra, pa, rb, pb in m:
        rel = (pa[:, 0] - pa[:, h]) - (pb[:, 0] - pb[:, h])     # pelvis relative to the head
        offs.append(np.einsum("tji,tj->ti", ra[:, 0], rel))
    offs = np.concatenate(offs)
    res = [np.degrees(g.angle_between(rb @ c, ra)).mean(0) for _, ra, _, rb, _ in m]
    return {"reference": REFERENCE, "trials": [t for t, _, _ in pairs],
            "rotations": {p: [round(float(v), 6) for v in g.mat_to_quat(c[j])] for j, p in enumerate(sk.POINTS)},
            "pelvis_offset": [round(float(v), 4) for v in offs.mean(0)],
            "pelvis_offset_sd_m": [round(float(v), 4) for v in offs.std(0)],
            "correction_deg": {p: round(float(np.degrees(g.rotation_angle(c[j]))), 2) for j, p in enumerate(sk.POINTS)},
            "residual_mean_deg": {p: round(float(np.mean([r[j] for r in res])), 2) for j, p in enumerate(sk.POINTS)}}


def write(data: Path, out: Path = TABLE) -> Path:
    pairs = paired_trials(data)
    if not pairs:
        raise SystemExit(f"calibrate-sources: no trial of {data}/cmu/bvh-daz is also in {data}/cmu/asf-amc")
    doc = {"about": "constant corrections per source naming; see geopose/source_calibration.py",
           "namings": {"daz": derive(pairs)}}
    out.write_text(json.dumps(doc, indent=1) + "\n")
    table.cache_clear()
    return out


UPRIGHT_HEAD_ABOVE_PELVIS_M = 0.45


def pelvis_pitch(clip) -> float:
    """Median forward pitch (degrees, + = tilted forward) of the canonical pelvis over a clip's upright
    frames (head at least 0.45 m above the pelvis). With identity meaning the T-pose it should agree
    between sources for the same kind of motion."""
    r = clip.rotations[:, 0]
    up, fwd = r[:, :, 1], r[:, :, 2] * np.array([1.0, 0.0, 1.0])
    fwd = fwd / np.maximum(np.linalg.norm(fwd, axis=-1, keepdims=True), 1e-9)
    pitch = np.degrees(np.arctan2(np.sum(up * fwd, axis=-1), up[:, 1]))
    upright = clip.positions[:, sk.INDEX["head"], 1] - clip.positions[:, 0, 1] > UPRIGHT_HEAD_ABOVE_PELVIS_M
    return float(np.median(pitch[upright])) if upright.any() else float("nan")


def pelvis_pitch_by_source(data: Path, every: int = 4) -> dict:
    """Per ASF/AMC dataset (CMU, HDM05): median, quartiles and count of the clips' upright pelvis
    pitch, over every `every`-th clip. No pair of trials links the two datasets, so a difference
    here is a convention of the root's markers or the actors' posture; it is reported, not corrected."""
    from .features import canonicalize
    from .readers import load_motion
    data = Path(data)
    groups = {"CMU": sorted((data / "cmu" / "asf-amc").rglob("*.amc*")),
              "HDM05": sorted((data / "hdm05").rglob("*.amc*"))}
    out = {}
    for name, files in groups.items():
        vals = []
        for p in files[::every]:
            try:
                vals.append(pelvis_pitch(canonicalize(load_motion(str(p)))))
            except (OSError, ValueError) as e:
                print(f"pelvis-pitch: skipped {p}: {e}")
        vals = np.array([v for v in vals if np.isfinite(v)])
        if vals.size:
            q1, med, q3 = np.percentile(vals, [25, 50, 75])
            out[name] = {"clips": int(vals.size), "median_deg": round(float(med), 1),
                         "q1_deg": round(float(q1), 1), "q3_deg": round(float(q3), 1)}
    return out
