"""Training-time augmentation of (X, Y) batches: mirroring, body scale, controller grip offsets,
tracker noise, and arms of one clip over the standing body of another. All of it acts on the
stored representation, so no clip is re-read.

Mirroring is exact: reflecting a clip through the body's sagittal plane (S = diag(-1, 1, 1) in the
avatar frame, left and right swapped) maps the avatar frame to S M S, every avatar-frame position
p to S p and every rotation R to S R S (tests/test_augment.py checks it against mirroring a real
clip and recomputing its features). On the 6D columns of a rotation, S R S flips the signs below.
Scaling the body about the avatar frame's origin is exact too: the origin and heading do not move,
every position scales, no rotation changes.
"""
from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np
import torch

from . import features as F
from . import geometry as g
from . import skeleton as sk

SIXD_MIRROR = np.array([1, -1, -1, -1, 1, 1], dtype=np.float32)   # S R S on [column 0, column 1]
POS_MIRROR = np.array([-1, 1, 1], dtype=np.float32)


def _mirror_joint(name: str) -> str:
    for a, b in (("left_", "right_"), ("right_", "left_")):
        if name.startswith(a):
            return b + name[len(a):]
    return name


def mirror_maps():
    """(x_index, x_sign, y_index, y_sign): mirrored[..., i] = v[..., index[i]] * sign[i]."""
    tracker_swap = [0, 2, 1]                       # head, left, right
    xi, xs = [], []
    for s in tracker_swap:
        xi += list(range(9 * s, 9 * s + 9))
        xs += list(POS_MIRROR) + list(SIXD_MIRROR)
    yi, ys = list(range(9)), list(POS_MIRROR) + list(SIXD_MIRROR)
    for j in range(1, sk.N_ROT):
        m = sk.INDEX[_mirror_joint(sk.JOINTS[j])]
        yi += list(range(9 + 6 * (m - 1), 15 + 6 * (m - 1)))
        ys += list(SIXD_MIRROR)
    return (np.array(xi), np.array(xs, dtype=np.float32), np.array(yi), np.array(ys, dtype=np.float32))


def mirror_points() -> np.ndarray:
    """Index map of the 22 skeleton points under mirroring (left <-> right)."""
    return np.array([sk.INDEX[_mirror_joint(n)] for n in sk.POINTS])


def mirror_arrays(x: np.ndarray, y: np.ndarray):
    xi, xs, yi, ys = mirror_maps()
    hist = x[..., sk.X_DIM:] * F.history_mirror_signs(x.shape[-1] - sk.X_DIM)
    return np.concatenate([x[..., :sk.X_DIM][..., xi] * xs, hist], axis=-1), y[..., yi] * ys


@dataclass
class AugmentConfig:
    mirror: bool = False              # half the sequences mirrored left/right
    scale: tuple = (1.0, 1.0)         # uniform body scale range (log-uniform per sequence)
    grip_m: float = 0.0               # controller grip offset: std of the position offset (m) ...
    grip_deg: float = 0.0             # ... and of the rotation offset angle (deg), per sequence
    noise_m: float = 0.0              # per-frame tracker position noise std (m)
    noise_deg: float = 0.0            # per-frame tracker rotation noise std (deg)

    @property
    def active(self) -> bool:
        return (self.mirror or self.scale[0] != 1.0 or self.scale[1] != 1.0 or self.grip_m > 0
                or self.grip_deg > 0 or self.noise_m > 0 or self.noise_deg > 0)


class SequenceAugmenter:
    """Per-row parameters drawn when a row starts a new sequence and kept while it continues, so a
    streaming sequence is one consistent (mirrored, scaled, gripped) player."""

    def __init__(self, cfg: AugmentConfig, batch: int, gen: torch.Generator):
        self.cfg, self.gen, self.batch = cfg, gen, batch
        xi, xs, yi, ys = mirror_maps()
        self.xi, self.xs = torch.from_numpy(xi), torch.from_numpy(xs)
        self.yi, self.ys = torch.from_numpy(yi), torch.from_numpy(ys)
        self.flip = torch.zeros(batch, dtype=torch.bool)
        self.scale = torch.ones(batch)
        self.grip_p = torch.zeros(batch, 2, 3)
        self.grip_r = torch.eye(3).repeat(batch, 2, 1, 1)
        self.renew(torch.ones(batch, dtype=torch.bool))

    def renew(self, rows: torch.Tensor) -> None:
        n = int(rows.sum())
        if n == 0:
            return
        c, g = self.cfg, self.gen
        if c.mirror:
            self.flip[rows] = torch.rand(n, generator=g) < 0.5
        lo, hi = np.log(c.scale[0]), np.log(c.scale[1])
        self.scale[rows] = torch.exp(lo + (hi - lo) * torch.rand(n, generator=g))
        self.grip_p[rows] = torch.randn(n, 2, 3, generator=g) * c.grip_m
        self.grip_r[rows] = _random_rotations((n, 2), np.radians(c.grip_deg), g)

    def __call__(self, x: torch.Tensor, y: torch.Tensor):
        """Raw x [B, T, 27 (+ the heading history)], y [B, T, 111] -> augmented copies. The history
        (features.heading_history) is the head's, which grip and noise leave alone; a mirror turns
        its angles the other way."""
        c = self.cfg
        if not c.active:
            return x, y
        x, hist = x[..., :sk.X_DIM], x[..., sk.X_DIM:]
        if self.flip.any():
            f = self.flip[:, None, None]
            x = torch.where(f, x[..., self.xi] * self.xs, x)
            y = torch.where(f, y[..., self.yi] * self.ys, y)
            signs = torch.from_numpy(F.history_mirror_signs(hist.shape[-1])).to(hist.dtype)
            hist = torch.where(f, hist * signs, hist)
        b, t, _ = x.shape
        tr = x.reshape(b, t, 3, 9)
        p, r = tr[..., 0:3], _sixd_to_mat(tr[..., 3:9])
        if c.grip_m > 0 or c.grip_deg > 0:
            # The controller is the wrist target held with an offset: p' = p + R dp, R' = R dR.
            rc = r[:, :, 1:]
            p = torch.cat([p[:, :, :1], p[:, :, 1:] + (rc @ self.grip_p[:, None, :, :, None])[..., 0]], 2)
            r = torch.cat([r[:, :, :1], rc @ self.grip_r[:, None]], 2)
        p, r = tracker_noise(p, r, c.noise_m, c.noise_deg, self.gen)
        s = self.scale[:, None, None, None]
        x = torch.cat([p * s, r[..., :, 0], r[..., :, 1]], -1).reshape(b, t, sk.X_DIM)
        y = torch.cat([y[..., 0:3] * self.scale[:, None, None], y[..., 3:]], -1)
        return torch.cat([x, hist], -1), y


def tracker_noise(p: torch.Tensor, r: torch.Tensor, noise_m: float, noise_deg: float, gen: torch.Generator):
    """Per-frame white tracker noise, the same for training and the evaluation's noisy rows: positions
    (..., 3) get N(0, noise_m) per axis, rotations (..., 3, 3) turn by an N(0, noise_deg) angle about a
    uniformly random axis of the tracker's own frame."""
    if noise_m > 0:
        p = p + torch.randn(p.shape, generator=gen) * noise_m
    if noise_deg > 0:
        r = r @ _random_rotations(r.shape[:-2], np.radians(noise_deg), gen)
    return p, r


def _sixd_to_mat(d: torch.Tensor) -> torch.Tensor:
    a1, a2 = d[..., 0:3], d[..., 3:6]
    b1 = a1 / a1.norm(dim=-1, keepdim=True).clamp_min(1e-8)
    u = a2 - (b1 * a2).sum(-1, keepdim=True) * b1
    b2 = u / u.norm(dim=-1, keepdim=True).clamp_min(1e-8)
    return torch.stack([b1, b2, torch.cross(b1, b2, dim=-1)], -1)


def _random_rotations(shape, std_rad: float, gen: torch.Generator) -> torch.Tensor:
    """Rotations about uniformly random axes with normally distributed angles (std in radians)."""
    if std_rad <= 0:
        return torch.eye(3).expand(*shape, 3, 3).clone()
    axis = torch.randn(*shape, 3, generator=gen)
    axis = axis / axis.norm(dim=-1, keepdim=True).clamp_min(1e-8)
    ang = (torch.randn(*shape, generator=gen) * std_rad)[..., None, None]
    k = torch.zeros(*shape, 3, 3)
    k[..., 0, 1], k[..., 0, 2] = -axis[..., 2], axis[..., 1]
    k[..., 1, 0], k[..., 1, 2] = axis[..., 2], -axis[..., 0]
    k[..., 2, 0], k[..., 2, 1] = -axis[..., 1], axis[..., 0]
    return torch.eye(3) + torch.sin(ang) * k + (1 - torch.cos(ang)) * (k @ k)


# The arm chains whose local rotations an arm composition takes from the arm clip; the wrists (end
# points, whose rotation is the controller's) follow them.
ARM_JOINTS = tuple(sk.INDEX[n] for n in ("left_collar", "left_shoulder", "left_elbow",
                                         "right_collar", "right_shoulder", "right_elbow"))
ARM_WRISTS = ((sk.INDEX["left_wrist"], sk.INDEX["left_elbow"], 1), (sk.INDEX["right_wrist"], sk.INDEX["right_elbow"], 2))
STILL_POINTS = (sk.INDEX["head"], sk.INDEX["left_ankle"], sk.INDEX["right_ankle"])


def compose_arms(arms_x, arms_y, body_y, body_origin, body_m, body_offsets) -> F.Clip:
    """The clip of a body that moves its arms as another clip does: the collar, shoulder and elbow
    local rotations and the wrists' rotations relative to their forearms from the arm clip (X, Y
    (T, 27), (T, 111) of its avatar frame: only local rotations are read from it), the pelvis,
    spine, head and legs and the skeleton from the body clip (Y (T, 111) and its avatar frame).
    Positions by forward kinematics on the body's skeleton; features() re-derives the trackers."""
    arms_x = np.asarray(arms_x, np.float64).reshape(len(arms_x), 3, 9)
    _, arm_loc = F.decode_locals(arms_y, np.zeros((len(arms_y), 3)), np.broadcast_to(np.eye(3), (len(arms_y), 3, 3)))
    _, arm_glob = F.forward_kinematics(np.zeros((len(arms_y), 3)), arm_loc, body_offsets)
    pel_p, loc = F.decode_locals(body_y, body_origin, body_m)
    loc[:, ARM_JOINTS] = arm_loc[:, ARM_JOINTS]
    pos, glob = F.forward_kinematics(pel_p, loc, body_offsets)
    rot = np.empty((len(pos), sk.N_POINTS, 3, 3))
    rot[:, : sk.N_ROT] = glob
    for j in range(sk.N_ROT, sk.N_POINTS):
        rot[:, j] = glob[:, sk.PARENTS[j]]
    for wrist, elbow, tracker in ARM_WRISTS:
        # In the arm clip's avatar frame both rotations carry the same M, which cancels in elbow^T wrist.
        wrist_local = np.swapaxes(arm_glob[:, elbow], -1, -2) @ g.sixd_decode(arms_x[:, tracker, 3:9])
        rot[:, wrist] = glob[:, elbow] @ wrist_local
    return F.Clip("arms-over-body", 60.0, rot, pos, np.asarray(body_offsets, np.float64).copy())


@dataclass
class ArmConfig:
    """TrainConfig.arms: the share of training sequences whose arms come from the row's own clip over
    the body of a standing clip, and what counts as standing."""
    p: float = 0.0                 # share of sequences composed
    still_m_per_s: float = 0.2     # a body frame stands while its head and both ankles move slower
                                   # than this horizontally (mean over 0.25 s), for a whole sequence

    @classmethod
    def from_dict(cls, d: dict) -> "ArmConfig":
        if not isinstance(d, dict):
            raise ValueError(f"TrainConfig.arms must be an object {{\"p\": ..., \"still_m_per_s\": ...}}, got {d!r}")
        unknown = set(d) - {f.name for f in fields(cls)}
        if unknown:
            raise ValueError(f"TrainConfig.arms: unknown fields {sorted(unknown)}")
        c = cls(**d)
        if not 0.0 <= c.p <= 1.0:
            raise ValueError(f"TrainConfig.arms.p must be in [0, 1], got {c.p}")
        if not c.still_m_per_s > 0:
            raise ValueError(f"TrainConfig.arms.still_m_per_s must be > 0, got {c.still_m_per_s}")
        return c


def standing_starts(y, origin, m, offsets, runs, length: int, still_m_per_s: float, fps: float = 60.0) -> np.ndarray:
    """Global first frames of every `length`-frame stretch of the runs (start, end, clip) during
    which the body stands: head and both ankles slower than still_m_per_s horizontally."""
    k = max(1, int(round(0.25 * fps)))
    out = []
    for a, b, c in runs:
        if b - a < length:
            continue
        pos, _ = F.decode_y(y[a:b], origin[a:b], m[a:b], offsets[c])
        pts = pos[:, STILL_POINTS][..., [0, 2]]
        speed = np.linalg.norm(np.gradient(pts, axis=0), axis=-1).max(axis=1) * fps
        speed = np.convolve(speed, np.ones(k) / k, mode="same")
        still = speed < still_m_per_s
        # a start s qualifies when all of still[s:s+length] hold
        ok = np.convolve(still.astype(np.int64), np.ones(length, dtype=np.int64), mode="valid") == length
        out.append(a + np.flatnonzero(ok))
    return np.concatenate(out) if out else np.zeros(0, dtype=np.int64)


class ArmComposer:
    """Per batch row, drawn when the row starts a new sequence: with probability p, a standing
    stretch of a training clip, whose body the row's arms are composed onto (compose_arms) for the
    whole sequence; the stretch advances one frame per frame read, so the body moves on as the
    arms do across the sequence's windows. y, origin, m are the training arrays in the network's
    reference frame `frame` (train.load_arrays); the composed rows are re-expressed in it."""

    def __init__(self, cfg: ArmConfig, y, origin, m, offsets, clip_of_frame, runs, length: int, batch: int,
                 rng: np.random.Generator, frame: str = "avatar", history=None):
        self.cfg, self.rng, self.frame = cfg, rng, frame
        # The composed body's head is the standing clip's, so its heading history is that clip's.
        self.history = history if history is not None and history.shape[-1] > 0 else None
        self.y, self.origin, self.m, self.offsets, self.clip_of = y, origin, m, offsets, clip_of_frame
        self.starts = standing_starts(y, origin, m, offsets, runs, length, cfg.still_m_per_s) if cfg.p > 0 else None
        if cfg.p > 0 and len(self.starts) == 0:
            raise SystemExit(f"train: TrainConfig.arms.p = {cfg.p} but no training run stands still "
                             f"(head and ankles < {cfg.still_m_per_s} m/s) for {length} frames")
        self.on = np.zeros(batch, dtype=bool)
        self.body = np.zeros(batch, dtype=np.int64)
        self.renew(np.ones(batch, dtype=bool))

    def renew(self, rows: np.ndarray) -> None:
        rows = np.asarray(rows, dtype=bool)
        n = int(rows.sum())
        if n == 0 or self.cfg.p <= 0:
            return
        self.on[rows] = self.rng.random(n) < self.cfg.p
        self.body[rows] = self.starts[self.rng.integers(0, len(self.starts), n)]

    def __call__(self, x: torch.Tensor, y: torch.Tensor):
        """Raw x [B, T, 27], y [B, T, 111] -> copies with the chosen rows composed."""
        if not self.on.any():
            return x, y
        x, y = x.clone(), y.clone()
        t = x.shape[1]
        for r in np.flatnonzero(self.on):
            idx = self.body[r] + np.arange(t)
            clip = compose_arms(x[r, :, :sk.X_DIM].numpy(), y[r].numpy(), self.y[idx], self.origin[idx], self.m[idx],
                                self.offsets[self.clip_of[idx[0]]])
            xc, yc, o, mm = F.features(clip)
            xc, yc = F.reframe(xc, yc, o, mm, self.frame)
            if self.history is not None:
                xc = np.concatenate([xc, self.history[idx]], axis=-1)
            x[r], y[r] = torch.from_numpy(xc.astype(np.float32)), torch.from_numpy(yc.astype(np.float32))
        self.body[self.on] += t
        return x, y
