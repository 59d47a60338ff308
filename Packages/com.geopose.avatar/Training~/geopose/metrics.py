"""Pose metrics (the GeoPose paper's; definitions in Documentation~/conventions.md): one implementation for training reports, evaluation,
recordings and the C# parity target. Inputs are world positions (T, 22, 3) in metres and global
rotations (T, 18, 3, 3); the floor is y = 0."""
from __future__ import annotations

import numpy as np

from . import geometry as g
from . import skeleton as sk

CONTACT_HEIGHT = 0.05      # a foot point this close to the floor counts as in contact (m)


def _local(glob):
    """(T, 18, 3, 3) global -> parent-local rotations of the 17 articulated joints (T, 17, 3, 3)."""
    par = sk.PARENTS[1: sk.N_ROT]
    return np.swapaxes(glob[:, par], -1, -2) @ glob[:, 1: sk.N_ROT]


def per_frame(pred_pos, pred_rot, true_pos, true_rot, fps: float = 60.0) -> dict:
    """Per-frame error series (T,) of every metric; `summarize` averages them.

    Two definitions of the rotation errors (conventions.md, "Metrics"):
      mpjre, root_re   Eq. 16 of the paper: geodesic angle of R^ R^T of global rotations (headline)
      mpjre_aa         AvatarPoser's evaluation code (until early 2023): the mean absolute difference
                       of the axis-angle components of the 17 joints' local rotations
      root_pe_xyz      pelvis position error per component: the mean of |dx|, |dy|, |dz|
      root_re_xyz      pelvis rotation error per component: the mean absolute x, y, z components of
                       the axis-angle vector of R^ R^T (a split of root_re over the three axes)"""
    ra_p = pred_pos - pred_pos[:, :1]
    ra_t = true_pos - true_pos[:, :1]
    jpe = np.linalg.norm(ra_p - ra_t, axis=-1) * 100                     # (T, 22) cm, root aligned
    jre = np.degrees(g.angle_between(pred_rot, true_rot))                 # (T, 18) deg
    out = {
        "mpjpe": jpe.mean(1),
        "mpjre": jre.mean(1),
        "root_pe": np.linalg.norm(pred_pos[:, 0] - true_pos[:, 0], axis=-1) * 100,
        "root_re": jre[:, 0],
        "mpjre_aa": np.degrees(np.abs(g.rotation_vector(_local(pred_rot)) - g.rotation_vector(_local(true_rot)))).mean((1, 2)),
        "root_pe_xyz": np.abs(pred_pos[:, 0] - true_pos[:, 0]).mean(-1) * 100,
        "root_re_xyz": np.degrees(np.abs(g.rotation_vector(pred_rot[:, 0] @ np.swapaxes(true_rot[:, 0], -1, -2)))).mean(-1),
        "hand_pe": jpe[:, list(sk.HAND_POINTS)].mean(1),
        "upper_pe": jpe[:, list(sk.UPPER_POINTS)].mean(1),
        "lower_pe": jpe[:, list(sk.LOWER_POINTS)].mean(1),
    }
    vel_p = np.diff(pred_pos, axis=0) * fps
    vel_t = np.diff(true_pos, axis=0) * fps
    out["mpjve"] = _pad(np.linalg.norm(vel_p - vel_t, axis=-1).mean(1) * 100, len(jpe))
    jerk = np.diff(pred_pos, n=3, axis=0) * fps ** 3
    out["jitter"] = _pad(np.linalg.norm(jerk, axis=-1).mean(1), len(jpe))
    jerk_t = np.diff(true_pos, n=3, axis=0) * fps ** 3
    out["jitter_truth"] = _pad(np.linalg.norm(jerk_t, axis=-1).mean(1), len(jpe))
    feet = list(sk.FOOT_POINTS)
    fy = pred_pos[:, feet, 1]
    contact = (fy[1:] < CONTACT_HEIGHT) & (fy[:-1] < CONTACT_HEIGHT)
    slide = np.linalg.norm(np.diff(pred_pos[:, feet][..., [0, 2]], axis=0), axis=-1) * 100    # cm per frame
    with np.errstate(invalid="ignore"):
        fs = np.where(contact.any(1), (slide * contact).sum(1) / np.maximum(contact.sum(1), 1), np.nan)
    out["foot_sliding"] = _pad(fs, len(jpe))
    out["floor_penetration"] = np.maximum(0.0, -fy).max(1) * 100                                 # cm
    return out


def _pad(a, n):
    out = np.full(n, np.nan)
    out[n - len(a):] = a
    return out


def summarize(series: dict, mask=None) -> dict:
    """Mean of each per-frame series over the frames in mask (NaNs, e.g. no foot contact, ignored)."""
    res = {}
    for k, v in series.items():
        v = v if mask is None else v[mask]
        v = v[np.isfinite(v)]
        res[k] = float(v.mean()) if len(v) else float("nan")
    return res


UNITS = {"mpjpe": "cm", "mpjre": "deg", "root_pe": "cm", "root_re": "deg", "mpjre_aa": "deg", "root_pe_xyz": "cm",
         "root_re_xyz": "deg", "hand_pe": "cm", "upper_pe": "cm",
         "lower_pe": "cm", "mpjve": "cm/s", "jitter": "m/s^3", "jitter_truth": "m/s^3",
         "foot_sliding": "cm/frame", "floor_penetration": "cm"}
