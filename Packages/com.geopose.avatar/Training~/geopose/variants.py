"""`variants`: a real headset recording written again as other setups would have recorded the same
session, to check that the avatar's targets hold beyond the one file they were measured on
(`RealRecordingVariantsTests`, the last table of driver-report.md).

- turned: the tracking space turned 137 deg about the vertical and moved 3 m (a headset started
  facing elsewhere, somewhere else in the room); the body must not change.
- shorter, taller: the player and every motion scaled about the floor point under the first HMD
  pose by 0.85 and 1.1 (HMD heights of 1.68 and 2.17 m on the Beat Saber recording).
- noisier: the training's and the evaluation's tracker noise (augment.tracker_noise) at 1 mm and
  0.5 deg per frame, seeded: more than current inside-out tracking shows at rest.
- 72hz: resampled to a 72 Hz display clock (positions interpolated, rotations slerped), the time
  stamps uniform.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import torch

from . import geometry as g
from .augment import tracker_noise
from .recording import read_csv, write_csv

TURN_DEG, MOVE_M = 137.0, (3.0, 0.0, -2.0)


def turned(t, p, q):
    r = g.rot_y(np.radians(TURN_DEG))
    return t, p @ r.T + np.array(MOVE_M), g.mat_to_quat(r @ g.quat_to_mat(q))


def scaled(k):
    def f(t, p, q):
        c = p[0, 0] * np.array([1.0, 0.0, 1.0])
        return t, c + k * (p - c), q
    return f


def noisier(t, p, q):
    gen = torch.Generator().manual_seed(0)
    pn, rn = tracker_noise(torch.from_numpy(p).float(), torch.from_numpy(g.quat_to_mat(q)).float(), 0.001, 0.5, gen)
    return t, pn.double().numpy(), g.mat_to_quat(rn.double().numpy())


def resampled(rate):
    def f(t, p, q):
        keep = np.concatenate([[True], np.diff(t) > 0])      # repeated time stamps: the first of each
        t, p, q = t[keep], p[keep], q[keep]
        tt = np.arange(t[0], t[-1], 1.0 / rate)
        i = np.clip(np.searchsorted(t, tt, side="right") - 1, 0, len(t) - 2)
        u = ((tt - t[i]) / (t[i + 1] - t[i]))[:, None, None]
        return tt, p[i] + u * (p[i + 1] - p[i]), g.slerp(q[i], q[i + 1], u)
    return f


VARIANTS = {
    "turned": (turned, f"the tracking space turned {TURN_DEG:g} deg about the vertical and moved 3 m"),
    "shorter": (scaled(0.85), "the player and the motion scaled by 0.85 about the floor"),
    "taller": (scaled(1.1), "the player and the motion scaled by 1.1 about the floor"),
    "noisier": (noisier, "white tracker noise of 1 mm and 0.5 deg per frame"),
    "72hz": (resampled(72.0), "resampled to 72 Hz"),
}


def write_variants(recording: Path, out: Path) -> dict:
    """Each variant of the recording as out/NAME.csv, every device tracked: {name: path}."""
    comments, t, p, q = read_csv(Path(recording))
    out.mkdir(parents=True, exist_ok=True)
    paths = {}
    for name, (f, note) in VARIANTS.items():
        tv, pv, qv = f(t, p, q)
        paths[name] = out / f"{name}.csv"
        write_csv(paths[name], tv, pv, qv, "\n".join(comments + [f"variant: {note}"]))
    return paths
