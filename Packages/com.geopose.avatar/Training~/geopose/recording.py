"""`recording`: a tracker CSV (the runtime's recording contract, Documentation~/tracker-formats.md) made
from a mocap clip's imaginary trackers, plus its ground truth for the C# replay parity and the demo.

The CSV is in tracking space (Unity axes, metres, seconds, floor y = 0). At rate 60 the timestamps
are exact model ticks; another rate (a headset's 72/90/120 Hz) interpolates the trackers
(positions linearly, rotations by slerp) at that rate.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from . import features as F
from . import geometry as g
from . import metrics as MX
from . import skeleton as sk
from .readers import load_motion
from .geometry import slerp

HEADER = ["t"] + [f"{t}_{c}" for t in sk.TRACKERS for c in ("px", "py", "pz", "qx", "qy", "qz", "qw")] + \
         [f"{t}_tracked" for t in sk.TRACKERS]


def _interp(tp, tq, times, fps):
    u = times * fps
    i0 = np.clip(np.floor(u).astype(int), 0, len(tp) - 1)
    i1 = np.clip(i0 + 1, 0, len(tp) - 1)
    a = (u - i0)[:, None, None]
    p = tp[i0] * (1 - a) + tp[i1] * a
    q = slerp(tq[i0], tq[i1], a[..., 0])
    return p, q


def write_csv(path: Path, times, pos, quat, comment: str):
    rows = np.concatenate([times[:, None], np.concatenate([pos, quat], axis=-1).reshape(len(times), -1),
                           np.ones((len(times), 3))], axis=1)
    with open(path, "w", newline="\n") as fh:
        fh.write(f"# {comment}\n")
        fh.write(",".join(HEADER) + "\n")
        for r in rows:
            fh.write(",".join([f"{r[0]:.6f}"] + [f"{v:.6f}" for v in r[1:22]] + [str(int(v)) for v in r[22:]]) + "\n")


def write_recording(file: Path, out: Path, seconds: float = 8.0, start: float = 0.0, rate: float = 60.0,
                    model: Path | None = None, name: str = "replay") -> list[Path]:
    clip = F.canonicalize(load_motion(str(file)))
    f0 = int(round(start * clip.fps))
    n = min(int(round(seconds * clip.fps)), clip.frames - f0)
    if n < 35:
        raise SystemExit(f"recording: {file} has only {clip.frames - f0} frames after {start} s")
    tp, tr = F.trackers(clip)
    x, y, origin, m = F.features(clip)
    sl = slice(f0, f0 + n)
    tq = g.mat_to_quat(tr[sl])
    out.mkdir(parents=True, exist_ok=True)
    if abs(rate - clip.fps) < 1e-6:
        times, pos, quat = np.arange(n) / clip.fps, tp[sl], tq
    else:
        times = np.arange(0.0, (n - 1) / clip.fps, 1.0 / rate)
        pos, quat = _interp(tp[sl], tq, times, clip.fps)
    csv_path = out / f"{name}.csv"
    write_csv(csv_path, times, pos, quat, f"GeoPose tracker recording from {Path(file).name} frames {f0}-{f0 + n} "
                                          f"({n} frames), {rate:g} Hz, Unity tracking space, metres, seconds")
    true_p, true_r = F.decode_y(y[sl], origin[sl], m[sl], clip.offsets)
    truth = {"schema": "offsets [22][3] canonical skeleton of the clip (parent frame, m); positions [frames][22][3] "
                       "ground-truth world positions at the 60 Hz ticks t = i/60 (FK of the true pose over offsets); "
                       "expected: Python's metrics for this recording with the shipped model (windowed: first frame "
                       "repeated to fill the window; streaming: zero state at frame 0; MPJPE root-aligned over 22 "
                       "points, all frames).",
             "source": Path(file).name, "start_frame": f0, "frames": n, "rate_hz": clip.fps, "points": list(sk.POINTS),
             "offsets": np.round(clip.offsets, 6).tolist(), "positions": np.round(true_p, 5).tolist()}
    if model is not None:
        truth["expected"] = expected_metrics(model, x[sl], y[sl], origin[sl], m[sl], clip.offsets)
    truth_path = out / f"{name}-truth.json"
    truth_path.write_text(json.dumps(truth))
    return [csv_path, truth_path]


def expected_metrics(model: Path, x, y, origin, m, offsets) -> dict:
    from .inference import run_streaming, run_windowed
    from .train import model_from_checkpoint
    net = model_from_checkpoint(model)
    true_p, true_r = F.decode_y(y, origin, m, offsets)
    res = {}
    for mode, yp in (("windowed", run_windowed(net, x)), ("streaming", run_streaming(net, [x])[0])):
        pp, pr = F.decode_y(yp, origin, m, offsets)
        s = MX.summarize(MX.per_frame(pp, pr, true_p, true_r))
        res[mode] = {"mpjpe_cm": s["mpjpe"], "root_pe_cm": s["root_pe"], "mpjre_deg": s["mpjre"]}
    return res
