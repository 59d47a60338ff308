"""The runtime's smoothing, for evaluating the body a user sees: the one-euro filter (Casiez et al.
2012) that Runtime/Core's pose pipeline runs on the trackers the network reads (INPUT) and on the
decoded pose (Smoothing()), both on by default.

Tracker noise reaches the network's output amplified (its jerk rises about fivefold under 5 mm /
1 deg of white noise), so on noisy trackers it is cheaper to take out before the network than after:
the input filter works on three smooth tracker paths instead of a body of 22 joints. Only the
network's copy of the trackers is filtered; the rig's IK keeps the raw poses so that the eyes and
hands stay on the devices. The two default settings are one pair, chosen together on the shipped
network's validation runs under tracker noise (`make smoothing-sweep`, evaluate.pick_smoothing): of
the pairs whose jitter stays within 1.2 times the true motion's for 95 % of the validation sets drawn
again person by person, the one with the least root error (tests/test_evaluate.py holds these
defaults to that pick).

Per avatar the pipeline filters three things before forward kinematics: the pelvis world position,
the pelvis world rotation and each joint's local rotation. A rotation is filtered by slerp with the
same adaptive blend, its speed being the angular speed. The C# side (OneEuroFilter.cs) is checked
against this file through the `smoothing_cases` and `input_smoothing_cases` of golden-frame.json.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import features as F
from . import geometry as g
from . import skeleton as sk
from .constants import RATE_HZ


@dataclass(frozen=True)
class Smoothing:
    """PipelineSettings' defaults (SmoothingMinCutoffHz, SmoothingBeta, SmoothingDerivativeCutoffHz)."""
    min_cutoff_hz: float = 1.0
    beta: float = 3.0
    derivative_cutoff_hz: float = 1.0


# PipelineSettings' InputSmoothing defaults (InputSmoothing, InputSmoothingMinCutoffHz,
# InputSmoothingBeta, InputSmoothingDerivativeCutoffHz): the filter on each tracker before the avatar
# frame and the features, on by default.
INPUT_ON = True
INPUT = Smoothing(min_cutoff_hz=0.5, beta=3.0, derivative_cutoff_hz=1.0)


def alpha(cutoff_hz, dt: float):
    """Blend factor of a first-order low-pass of cutoff_hz over dt seconds."""
    tau = 1.0 / (2.0 * np.pi * np.asarray(cutoff_hz, dtype=np.float64))
    return 1.0 / (1.0 + tau / dt)


def _angle(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Angle (rad) between unit quaternions (..., 4), as Quat.AngleDeg computes it (atan2, not acos)."""
    w = np.abs(np.sum(a * b, axis=-1))
    # |vector part of conj(a) b|, written out so that it stays accurate near zero
    v = a[..., 3:] * b[..., :3] - b[..., 3:] * a[..., :3] - np.cross(a[..., :3], b[..., :3])
    return 2.0 * np.arctan2(np.linalg.norm(v, axis=-1), w)


def _one_euro(x: np.ndarray, dt: float, s: Smoothing, distance, blend) -> np.ndarray:
    """The filter over (T, ..., k) samples dt apart, one state per leading index; the first passes."""
    out = np.array(x, dtype=np.float64, copy=True)
    value, speed = out[0].copy(), np.zeros(out.shape[1:-1])
    da = alpha(s.derivative_cutoff_hz, dt)
    for t in range(1, len(out)):
        speed += da * (distance(out[t], value) / dt - speed)
        value = blend(value, out[t], alpha(s.min_cutoff_hz + s.beta * speed, dt)[..., None])
        out[t] = value
    return out


def filter_positions(x: np.ndarray, dt: float, s: Smoothing = Smoothing()) -> np.ndarray:
    """(T, ..., 3) samples dt apart -> filtered (Vec3.Lerp by the adaptive blend)."""
    return _one_euro(x, dt, s, lambda a, b: np.linalg.norm(a - b, axis=-1), lambda v, x, a: v + (x - v) * a)


def filter_rotations(q: np.ndarray, dt: float, s: Smoothing = Smoothing()) -> np.ndarray:
    """(T, ..., 4) unit quaternions (x, y, z, w) dt apart -> filtered (slerp by the adaptive blend).
    The runtime's Quat.Slerp blends linearly below 3.6 deg; geometry.slerp does not, a difference
    under 1e-5 rad."""
    return _one_euro(q, dt, s, _angle, g.slerp)


def smooth_trackers(p: np.ndarray, r: np.ndarray, dt: float, s: Smoothing = INPUT):
    """World tracker positions (T, 3, 3) and rotation matrices (T, 3, 3, 3) dt apart as the network
    reads them: each tracker's position and rotation through its own filter state."""
    return filter_positions(p, dt, s), g.quat_to_mat(filter_rotations(g.mat_to_quat(r), dt, s))


def smooth_pose(positions: np.ndarray, rotations: np.ndarray, offsets: np.ndarray, dt: float,
                s: Smoothing = Smoothing()):
    """A decoded pose sequence (positions (T, 22, 3), global rotations (T, 18, 3, 3)) as the runtime
    shows it: pelvis position, pelvis rotation and local rotations filtered, then forward kinematics
    over the same offsets."""
    local = F.local_rotations(rotations)
    quats = filter_rotations(g.mat_to_quat(local), dt, s)
    pelvis = filter_positions(positions[:, 0], dt, s)
    return F.forward_kinematics(pelvis, g.quat_to_mat(quats), offsets)


def golden_cases(rng: np.random.Generator, frames: int = 90, dt: float = 1.0 / 72.0) -> list:
    """Seeded input sequences (a smooth path plus noise, with jumps) and their filtered output."""
    s = Smoothing()
    cases = []
    for i in range(2):
        t = np.arange(frames) * dt
        p = np.stack([np.sin(2.0 * t), 0.9 + 0.1 * np.cos(3.0 * t), 0.5 * t], -1) + rng.normal(0, 0.01, (frames, 3))
        p[frames // 2:] += np.array([0.3, 0.0, 0.0]) * i                       # a step in the second case
        axes = rng.normal(size=(sk.N_ROT, 3))
        ang = 0.8 * np.sin(t[:, None] * rng.uniform(1, 6, sk.N_ROT)) + rng.normal(0, 0.03, (frames, sk.N_ROT))
        q = g.mat_to_quat(g.axis_angle(np.broadcast_to(axes, (frames, sk.N_ROT, 3)), ang))
        q[1::7] *= -1.0                                                       # sign flips: same rotations
        cases.append(_case(f"smooth{i}", dt, s, p, q))
    return cases


def input_golden_cases(rng: np.random.Generator, frames: int = 90, dt: float = 1.0 / RATE_HZ) -> list:
    """Seeded tracker sequences at the model's tick rate (head, left, right: smooth paths with noise, a fast swing of the
    right hand in the second case) and what the input filter with INPUT makes of them."""
    cases = []
    for i in range(2):
        t = np.arange(frames) * dt
        base = np.array([[0.0, 1.6, 0.0], [-0.3, 1.1, 0.3], [0.3, 1.1, 0.3]])
        p = base + 0.2 * np.sin(t[:, None, None] * rng.uniform(1, 4, (1, 3, 3))) + rng.normal(0, 0.005, (frames, 3, 3))
        if i:
            p[:, 2] += np.stack([np.sin(8.0 * t), np.cos(8.0 * t), np.zeros_like(t)], -1) * 0.5   # 4 m/s
        axes = rng.normal(size=(3, 3))
        ang = 0.6 * np.sin(t[:, None] * rng.uniform(1, 6, 3)) + rng.normal(0, np.radians(1.0), (frames, 3))
        q = g.mat_to_quat(g.axis_angle(np.broadcast_to(axes, (frames, 3, 3)), ang))
        q[2::5] *= -1.0                                                       # sign flips: same rotations
        cases.append(_case(f"trackers{i}", dt, INPUT, p, q))
    return cases


def _case(name: str, dt: float, s: Smoothing, p: np.ndarray, q: np.ndarray) -> dict:
    """One golden case: the filter's settings, its input and what it makes of it."""
    return {"name": name, "dt": dt, "min_cutoff_hz": s.min_cutoff_hz, "beta": s.beta,
            "derivative_cutoff_hz": s.derivative_cutoff_hz, "positions": p.tolist(), "rotations": q.tolist(),
            "filtered_positions": filter_positions(p, dt, s).tolist(),
            "filtered_rotations": filter_rotations(q, dt, s).tolist()}
