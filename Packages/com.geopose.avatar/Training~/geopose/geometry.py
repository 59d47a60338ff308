"""Rotation maths shared by the whole Python side (numpy, float64, vectorised over leading axes).

Conventions (Documentation~/conventions.md): Unity space, quaternions (x, y, z, w), matrices act on
column vectors, 6D = the first two *columns* of the matrix.
"""
from __future__ import annotations

import numpy as np

EPS = 1e-9


def normalize(v: np.ndarray, axis: int = -1) -> np.ndarray:
    n = np.linalg.norm(v, axis=axis, keepdims=True)
    return v / np.maximum(n, EPS)


def mat_to_quat(r: np.ndarray) -> np.ndarray:
    """(..., 3, 3) rotation matrices -> (..., 4) unit quaternions (x, y, z, w), w >= 0."""
    m = np.asarray(r, dtype=np.float64)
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


def quat_to_mat(q: np.ndarray) -> np.ndarray:
    """(..., 4) xyzw -> (..., 3, 3); non-unit input is normalised first."""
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


def sixd_encode(r: np.ndarray) -> np.ndarray:
    """(..., 3, 3) -> (..., 6): [first column, second column]."""
    r = np.asarray(r)
    return np.concatenate([r[..., :, 0], r[..., :, 1]], axis=-1)


def sixd_decode(d: np.ndarray) -> np.ndarray:
    """(..., 6) -> (..., 3, 3) by Gram-Schmidt. Degenerate input still gives a rotation, never NaN:
    a1 ~ 0 falls back to +X; a2 parallel to a1 falls back to the axis least aligned with b1."""
    d = np.asarray(d, dtype=np.float64)
    a1, a2 = d[..., 0:3], d[..., 3:6]
    # Non-finite columns first become +X and +Y, as in C#'s SixD.Decode (an Inf would otherwise
    # pass the length test and divide into NaN).
    a1 = np.where(np.isfinite(a1).all(-1, keepdims=True), a1, np.array([1.0, 0.0, 0.0]))
    a2 = np.where(np.isfinite(a2).all(-1, keepdims=True), a2, np.array([0.0, 1.0, 0.0]))
    n1 = np.linalg.norm(a1, axis=-1, keepdims=True)
    b1 = np.where(n1 > 1e-8, a1 / np.maximum(n1, EPS), np.array([1.0, 0.0, 0.0]))
    u = a2 - np.sum(b1 * a2, -1, keepdims=True) * b1
    nu = np.linalg.norm(u, axis=-1, keepdims=True)
    # Fallback helper: the world axis least aligned with b1, orthogonalised.
    idx = np.argmin(np.abs(b1), axis=-1)
    helper = np.eye(3)[idx]
    hu = helper - np.sum(b1 * helper, -1, keepdims=True) * b1
    u = np.where(nu > 1e-8, u, hu)
    b2 = normalize(u)
    b3 = np.cross(b1, b2)
    return np.stack([b1, b2, b3], axis=-1)


def rot_y(angle: np.ndarray | float) -> np.ndarray:
    """Rotation by `angle` radians about +Y (maps +Z towards +X for positive angles)."""
    a = np.asarray(angle, dtype=np.float64)
    c, s = np.cos(a), np.sin(a)
    r = np.zeros(a.shape + (3, 3))
    r[..., 0, 0] = c
    r[..., 0, 2] = s
    r[..., 1, 1] = 1
    r[..., 2, 0] = -s
    r[..., 2, 2] = c
    return r


def axis_angle(axis, angle) -> np.ndarray:
    """Rotation matrix about a unit axis (Rodrigues)."""
    axis = normalize(np.asarray(axis, dtype=np.float64))
    a = np.asarray(angle, dtype=np.float64)[..., None, None]
    k = np.zeros(axis.shape[:-1] + (3, 3))
    k[..., 0, 1], k[..., 0, 2] = -axis[..., 2], axis[..., 1]
    k[..., 1, 0], k[..., 1, 2] = axis[..., 2], -axis[..., 0]
    k[..., 2, 0], k[..., 2, 1] = -axis[..., 1], axis[..., 0]
    return np.eye(3) + np.sin(a) * k + (1 - np.cos(a)) * (k @ k)


def rotation_angle(r: np.ndarray) -> np.ndarray:
    """Geodesic angle (radians) of rotation matrices (..., 3, 3)."""
    tr = np.trace(r, axis1=-2, axis2=-1)
    return np.arccos(np.clip((tr - 1) / 2, -1.0, 1.0))


def rotation_vector(r: np.ndarray) -> np.ndarray:
    """(..., 3, 3) -> (..., 3) axis * angle (radians, angle in [0, pi]), via the unit quaternion."""
    q = mat_to_quat(r)
    v = q[..., :3]
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    ang = 2.0 * np.arctan2(n, q[..., 3:])
    return np.where(n > 1e-12, v / np.maximum(n, 1e-300) * ang, 2.0 * v)


def angle_between(ra: np.ndarray, rb: np.ndarray) -> np.ndarray:
    """Angle of ra rb^T (Eq. 16), radians."""
    return rotation_angle(ra @ np.swapaxes(rb, -1, -2))
