"""Resampling a clip to the training rate: positions linearly, rotations by quaternion slerp
(shortest arc). The output spans the same duration: frames at t = k / target for
t <= (T - 1) / source, so 120 -> 60 Hz keeps every other frame and 30 -> 60 Hz interpolates."""
from __future__ import annotations

import numpy as np


def matrix_to_quat(r: np.ndarray) -> np.ndarray:
    """(..., 3, 3) rotation matrices -> (..., 4) unit quaternions (x, y, z, w), w >= 0."""
    m = r
    t = np.stack([1 + m[..., 0, 0] - m[..., 1, 1] - m[..., 2, 2],
                  1 - m[..., 0, 0] + m[..., 1, 1] - m[..., 2, 2],
                  1 - m[..., 0, 0] - m[..., 1, 1] + m[..., 2, 2],
                  1 + m[..., 0, 0] + m[..., 1, 1] + m[..., 2, 2]], axis=-1)
    k = np.argmax(t, axis=-1)  # Shepperd: divide by the largest component
    q = np.empty(m.shape[:-2] + (4,))
    x = np.stack([t[..., 0], m[..., 0, 1] + m[..., 1, 0], m[..., 0, 2] + m[..., 2, 0], m[..., 2, 1] - m[..., 1, 2]], -1)
    y = np.stack([m[..., 0, 1] + m[..., 1, 0], t[..., 1], m[..., 1, 2] + m[..., 2, 1], m[..., 0, 2] - m[..., 2, 0]], -1)
    z = np.stack([m[..., 0, 2] + m[..., 2, 0], m[..., 1, 2] + m[..., 2, 1], t[..., 2], m[..., 1, 0] - m[..., 0, 1]], -1)
    w = np.stack([m[..., 2, 1] - m[..., 1, 2], m[..., 0, 2] - m[..., 2, 0], m[..., 1, 0] - m[..., 0, 1], t[..., 3]], -1)
    for i, v in enumerate((x, y, z, w)):
        sel = k == i
        q[sel] = v[sel]
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    return q * np.where(q[..., 3:] < 0, -1.0, 1.0)


def quat_to_matrix(q: np.ndarray) -> np.ndarray:
    x, y, z, w = np.moveaxis(q / np.linalg.norm(q, axis=-1, keepdims=True), -1, 0)
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
        np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
        np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
    ], -2)


def slerp(q0: np.ndarray, q1: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Shortest-arc slerp of (..., 4) quaternions, u broadcast over the last axis."""
    d = np.sum(q0 * q1, axis=-1, keepdims=True)
    q1 = np.where(d < 0, -q1, q1)
    d = np.abs(d).clip(max=1.0)
    theta = np.arccos(d)
    sin = np.sin(theta)
    small = sin < 1e-8
    safe = np.where(small, 1.0, sin)
    a = np.where(small, 1.0 - u, np.sin((1.0 - u) * theta) / safe)
    b = np.where(small, u, np.sin(u * theta) / safe)
    q = a * q0 + b * q1
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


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
