"""Resampling a clip to the training rate: positions linearly, rotations by quaternion slerp
(shortest arc). The output spans the same duration: frames at t = k / target for
t <= (T - 1) / source, so 120 -> 60 Hz keeps every other frame and 30 -> 60 Hz interpolates."""
from __future__ import annotations

import numpy as np


from ..geometry import mat_to_quat as matrix_to_quat, quat_to_mat as quat_to_matrix, slerp  # noqa: F401


def sample_times(frames: int, source_fps: float, target_fps: float) -> np.ndarray:
    """Source-frame coordinates of the output frames (same duration, (T-1)/source seconds)."""
    duration = (frames - 1) / source_fps
    n = int(np.floor(duration * target_fps + 1e-6)) + 1
    return np.arange(n) * (source_fps / target_fps)


def resample(positions: np.ndarray, rotations: np.ndarray, source_fps: float,
             target_fps: float):
    """positions (T, J, 3), rotations (T, J, 3, 3) at source_fps -> the same at target_fps."""
    frames = positions.shape[0]
    if frames < 2 or abs(source_fps - target_fps) < 1e-9:
        return positions.copy(), rotations.copy()
    s = sample_times(frames, source_fps, target_fps)
    i0 = np.minimum(np.floor(s + 1e-9).astype(int), frames - 1)
    u = s - i0
    u[np.abs(u) < 1e-9] = 0.0
    i1 = np.minimum(i0 + 1, frames - 1)
    pos = positions[i0] + u[:, None, None] * (positions[i1] - positions[i0])
    rot = rotations[i0].copy()
    inter = u > 0
    if np.any(inter):
        q0 = matrix_to_quat(rotations[i0[inter]])
        q1 = matrix_to_quat(rotations[i1[inter]])
        rot[inter] = quat_to_matrix(slerp(q0, q1, u[inter][:, None, None]))
    return pos, rot
