"""golden-frame.json: cases computed by the Python feature functions for the C# tests (1e-5).

Every case is synthetic (no mocap needed), seeded, and includes the hand-checkable ones: the rest
pose, a 90-degree yaw, the head pitched straight down and up (both heading fallbacks).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from . import features as F
from . import geometry as g
from . import jsonio
from . import skeleton as sk
from . import smoothing

SCHEMA = ("skeleton: points, parents, offsets [22][3] (parent canonical frame, m). "
          "frame_cases: trackers head/left/right {p [3], q [4] xyzw, Unity space} + previous_heading [3] "
          "-> origin [3], m_rows [3][3] (rows x_a, y_a, z_a), x [27]. "
          "sixd_cases: matrix_rows [3][3] -> sixd [6] (columns 0 and 1); decode_cases of noisy sixd [6] -> "
          "matrix_rows. decode_cases: y [111] + origin + m_rows + skeleton -> positions [22][3] world, "
          "rotations [18][4] xyzw global. Tolerance 1e-5. smoothing_cases: the pipeline's one-euro filter, "
          "dt + min_cutoff_hz + beta + derivative_cutoff_hz, positions [T][3] and rotations [T][18][4] xyzw -> "
          "filtered_positions, filtered_rotations (each joint its own filter state; tolerance 1e-4). "
          "input_smoothing_cases: the same filter on the trackers the network reads, with the input defaults: "
          "positions [T][3][3] and rotations [T][3][4] xyzw of head, left, right -> filtered_positions, "
          "filtered_rotations. input_smoothing_on: whether the input filter is on by default. "
          "heading_history_cases: rate_hz + tau_s [K] + m_rows [T][3][3] (the avatar frames of one stream from its "
          "start) -> history [T][2K] (features.heading_history; tolerance 1e-5).")


def _case_trackers(rng, name, head_rot, yaw=0.0, shift=(0.0, 0.0)):
    base = np.array([[0.0, 1.62, 0.05], [-0.35, 1.05, 0.25], [0.33, 1.0, 0.3]])
    ry = g.rot_y(yaw)
    pos = base @ ry.T + np.array([shift[0], 0.0, shift[1]])
    rots = np.stack([ry @ head_rot, ry @ g.axis_angle(rng.normal(size=3), rng.uniform(0, 1)),
                     ry @ g.axis_angle(rng.normal(size=3), rng.uniform(0, 1))])
    return name, pos, rots


def frame_cases(rng):
    cases = [("rest", np.array([[0.0, 1.6, 0.0], [-0.7, 1.4, 0.0], [0.7, 1.4, 0.0]]), np.stack([np.eye(3)] * 3))]
    cases.append(_case_trackers(rng, "yaw90", np.eye(3), yaw=np.pi / 2, shift=(1.0, -2.0)))
    cases.append(_case_trackers(rng, "pitch_down_89.99", g.axis_angle([1, 0, 0], np.radians(89.99)), yaw=0.3))
    cases.append(_case_trackers(rng, "pitch_down_90", g.axis_angle([1, 0, 0], np.pi / 2), yaw=-0.7))
    cases.append(_case_trackers(rng, "pitch_up_90", g.axis_angle([1, 0, 0], -np.pi / 2), yaw=2.0))
    for i in range(8):
        head = g.axis_angle(rng.normal(size=3), rng.uniform(0, 1.2))
        cases.append(_case_trackers(rng, f"random{i}", head, yaw=rng.uniform(-np.pi, np.pi),
                                    shift=tuple(rng.uniform(-3, 3, 2))))
    out = []
    for name, pos, rots in cases:
        prev = g.normalize(np.array([rng.uniform(-1, 1), 0.0, rng.uniform(-1, 1)]))
        origin, m = F.avatar_frame(pos[None], rots[None], previous_heading=prev)
        x = F.encode_x(pos[None], rots[None], origin, m)
        q = g.mat_to_quat(rots)
        out.append({"name": name,
                    **{t: {"p": pos[k].tolist(), "q": q[k].tolist()} for k, t in enumerate(sk.TRACKERS)},
                    "previous_heading": prev.tolist(), "origin": origin[0].tolist(), "m_rows": m[0].tolist(),
                    "x": x[0].tolist()})
    return out


def sixd_cases(rng):
    out = {"encode": [], "decode": []}
    for i in range(6):
        r = g.axis_angle(rng.normal(size=3), rng.uniform(0, np.pi))
        out["encode"].append({"matrix_rows": r.tolist(), "sixd": g.sixd_encode(r).tolist()})
        noisy = g.sixd_encode(r) + rng.normal(scale=0.2, size=6)
        out["decode"].append({"sixd": noisy.tolist(), "matrix_rows": g.sixd_decode(noisy).tolist()})
    for d in ([0, 0, 0, 0, 0, 0], [1, 0, 0, 2, 0, 0], [0, 0, 0, 0, 1, 0], [1e-12, 0, 0, 0, 1, 0]):
        out["decode"].append({"sixd": d, "matrix_rows": g.sixd_decode(np.array(d, float)).tolist()})
    return out


def decode_cases(rng):
    out = []
    for i in range(5):
        y = np.zeros(sk.Y_DIM)
        y[0:3] = [rng.uniform(-0.1, 0.1), rng.uniform(0.8, 1.0), rng.uniform(-0.1, 0.1)]
        rots = g.axis_angle(rng.normal(size=(sk.N_ROT, 3)), rng.uniform(0, 0.8 if i else 0.0, sk.N_ROT))
        six = g.sixd_encode(rots) + (rng.normal(scale=0.05, size=(sk.N_ROT, 6)) if i > 1 else 0)
        y[3:9] = six[0]
        y[9:] = six[1:].reshape(-1)
        yaw = rng.uniform(-np.pi, np.pi)
        m = g.rot_y(yaw).T[None]            # rows of a heading frame
        origin = np.array([[rng.uniform(-2, 2), 0.0, rng.uniform(-2, 2)]])
        pos, glob = F.decode_y(y[None], origin, m, sk.REFERENCE_OFFSETS)
        out.append({"name": f"decode{i}", "y": y.tolist(), "origin": origin[0].tolist(), "m_rows": m[0].tolist(),
                    "positions": pos[0].tolist(), "rotations": g.mat_to_quat(glob[0]).tolist()})
    return out


def heading_history_cases(rng):
    """Streams of avatar frames: a wandering heading with a sudden look back (180 degrees, where an
    average of opposite headings must not collapse), at the model's rate and at another."""
    cases = []
    for rate, taus, n in ((60.0, (0.5, 2.0), 150), (24.0, (0.25, 1.0, 8.0), 60)):
        psi = np.cumsum(rng.normal(0.0, 0.08, n)) + 0.3
        psi[n // 2:] += np.pi
        m = np.stack([g.rot_y(a).T for a in psi]).round(9)
        h, _ = F.heading_history(m, rate, taus)
        cases.append({"rate_hz": rate, "tau_s": list(taus), "m_rows": m.tolist(), "history": h.tolist()})
    return cases


def write_frame_golden(folder: Path, seed: int = 7) -> Path:
    rng = np.random.default_rng(seed)
    doc = {"schema": SCHEMA, "version": 1,
           "skeleton": {"points": list(sk.POINTS), "parents": sk.PARENTS.tolist(),
                        "offsets": sk.REFERENCE_OFFSETS.tolist(), "ankle_height": sk.REFERENCE_ANKLE_HEIGHT,
                        "standing_eye_share": sk.STANDING_EYE_SHARE},
           "frame_cases": frame_cases(rng), "sixd_cases": sixd_cases(rng), "decode_cases": decode_cases(rng),
           "smoothing_cases": smoothing.golden_cases(rng), "input_smoothing_cases": smoothing.input_golden_cases(rng),
           "input_smoothing_on": smoothing.INPUT_ON, "heading_history_cases": heading_history_cases(rng)}
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "golden-frame.json"
    path.write_text(jsonio.dumps(doc, indent=0))
    return path
