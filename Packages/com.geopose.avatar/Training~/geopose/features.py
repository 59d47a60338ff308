"""The one feature function of GeoPose: mocap -> imaginary trackers -> avatar frame -> X, Y, and back.

Training, evaluation, golden vectors and replay all call these functions; nothing else computes
the representation. Everything is in Unity space (Documentation~/conventions.md).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import geometry as g
from . import skeleton as sk

HEADING_EPS = 1e-3
UP = np.array([0.0, 1.0, 0.0])


@dataclass
class Clip:
    """One clip on the canonical skeleton at 60 Hz."""
    name: str
    fps: float
    rotations: np.ndarray   # (T, 22, 3, 3) canonical global rotations (identity = T-pose facing +Z)
    positions: np.ndarray   # (T, 22, 3) source world positions (metres)
    offsets: np.ndarray     # (22, 3) bone offsets in the parent's canonical frame; row 0 unused

    @property
    def frames(self) -> int:
        return self.rotations.shape[0]


def rest_facing(rest_positions: np.ndarray) -> np.ndarray:
    """O = [right up forward] (columns) of a rest pose, from the hips (conventions.md)."""
    right = rest_positions[sk.INDEX["right_hip"]] - rest_positions[sk.INDEX["left_hip"]]
    right = g.normalize(right * np.array([1.0, 0.0, 1.0]))
    fwd = np.cross(right, UP)
    return np.stack([right, UP, fwd], axis=-1)


def swing(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The smallest rotation taking unit direction a onto unit direction b."""
    axis = np.cross(a, b)
    s, c = np.linalg.norm(axis), float(np.dot(a, b))
    if s < 1e-9:
        return np.eye(3) if c > 0 else g.axis_angle(np.array([0.0, 0.0, 1.0]), np.pi)
    return g.axis_angle(axis / s, np.arctan2(s, c))


def rest_corrections(rest_positions: np.ndarray) -> np.ndarray:
    """(22, 3, 3) per-point right-multipliers Q with R_canon = R_source Q (conventions.md).
    Q = swing(O b, d_rest) O: O removes the rest facing; the swing makes each bone's rest
    direction d_rest the canonical T-pose direction b (a no-op for sources already in a T-pose)."""
    o = rest_facing(rest_positions)
    q = np.broadcast_to(o, (sk.N_POINTS, 3, 3)).copy()
    for name, (child, b) in sk.REST_BONES.items():
        j = sk.INDEX[name]
        d = rest_positions[sk.INDEX[child]] - rest_positions[j]
        if np.linalg.norm(d) > 1e-3:   # zero-length bones (cgspeed spine2 -> spine3) keep O
            q[j] = swing(o @ b, d / np.linalg.norm(d)) @ o
    for name, same in sk.REST_SAME_AS.items():
        q[sk.INDEX[name]] = q[sk.INDEX[same]]
    return q


def canonicalize(motion, calibrate: bool = True) -> Clip:
    """SourceMotion (readers) -> Clip: rest facing and rest bone directions removed, the source
    naming's constant corrections applied (source_calibration.py; calibrate=False only to measure
    them), offsets measured."""
    from . import source_calibration
    rot = motion.rotations @ rest_corrections(motion.rest_positions)
    pos = motion.positions
    if calibrate:
        rot, pos = source_calibration.apply(motion.naming, rot, pos)
    par = sk.PARENTS
    offsets = np.zeros((sk.N_POINTS, 3))
    for j in range(1, sk.N_POINTS):
        p = par[j]
        d = pos[:, j] - pos[:, p]
        offsets[j] = np.mean(np.einsum("tji,tj->ti", rot[:, p], d), axis=0)
    # The canonical body is rigid between its 22 points; a source is not quite (ASF's lower back,
    # HDM05 above all: its head sat 3-5 cm from where the canonical skeleton puts it). Positions are
    # therefore re-derived by forward kinematics, so the imaginary trackers sit exactly on the body
    # that the targets describe.
    pos, _ = forward_kinematics(pos[:, 0], local_rotations(rot), offsets)
    clip = Clip(name=str(motion.path), fps=float(motion.fps), rotations=rot, positions=pos, offsets=offsets)
    # A skeleton that no hand-written naming reads has no correction measured against the ASF
    # bodies, and where such a rig puts its joints follows no anatomy (ReActIdle's pelvis sits at the
    # hip joints, its pelvis at 0.51 of the HMD's height against 0.61-0.65 in CMU and HDM05): its
    # motion goes onto the reference proportions, so every clip tells the network one body.
    return retarget_to_reference(clip) if motion.naming == "auto" else clip


BODY_CHAIN = ("spine1", "spine2", "spine3", "neck", "head", "left_hip", "left_knee", "left_ankle")


def body_size(offsets: np.ndarray) -> float:
    """Length of the chain from the ankle up to the head (metres): the size a retarget keeps."""
    return float(sum(np.linalg.norm(offsets[sk.INDEX[n]]) for n in BODY_CHAIN))


def retarget_to_reference(clip: Clip) -> Clip:
    """The clip's rotations on the reference adult's proportions (skeleton.REFERENCE_OFFSETS) scaled
    to the clip's own size; the pelvis keeps its horizontal path and moves vertically by one constant
    that keeps the lower ankle at the height it had on average."""
    offsets = sk.REFERENCE_OFFSETS * (body_size(clip.offsets) / body_size(sk.REFERENCE_OFFSETS))
    pos, _ = forward_kinematics(clip.positions[:, 0], local_rotations(clip.rotations), offsets)
    ankles = [sk.INDEX["left_ankle"], sk.INDEX["right_ankle"]]
    pos[..., 1] += float(np.mean(clip.positions[:, ankles, 1].min(1) - pos[:, ankles, 1].min(1)))
    return Clip(name=clip.name, fps=clip.fps, rotations=clip.rotations, positions=pos, offsets=offsets)


def local_rotations(glob: np.ndarray) -> np.ndarray:
    """(T, 22, 3, 3) global -> (T, 18, 3, 3) parent-local for the rotation joints (pelvis: global)."""
    loc = glob[:, : sk.N_ROT].copy()
    par = sk.PARENTS[1: sk.N_ROT]
    loc[:, 1:] = np.swapaxes(glob[:, par], -1, -2) @ glob[:, 1: sk.N_ROT]
    return loc


def trackers(clip: Clip):
    """Imaginary trackers (T, 3, 3) positions and (T, 3, 3, 3) rotations: head, left, right."""
    r, p = clip.rotations, clip.positions
    h, lw, rw = sk.INDEX["head"], sk.INDEX["left_wrist"], sk.INDEX["right_wrist"]
    tp = np.stack([
        p[:, h] + r[:, h] @ sk.HMD_OFFSET,
        p[:, lw] + r[:, lw] @ sk.CONTROLLER_OFFSET["left"],
        p[:, rw] + r[:, rw] @ sk.CONTROLLER_OFFSET["right"],
    ], axis=1)
    tr = np.stack([r[:, h], r[:, lw], r[:, rw]], axis=1)
    return tp, tr


def heading(head_rot: np.ndarray, previous: np.ndarray | None = None) -> np.ndarray:
    """Horizontal forward z_a per frame (T, 3) with both fallbacks of conventions.md; never NaN."""
    head_rot = np.asarray(head_rot)
    f = head_rot[..., :, 2]
    u = head_rot[..., :, 1]
    h = f * np.array([1.0, 0.0, 1.0])
    ok = np.linalg.norm(h, axis=-1) >= HEADING_EPS
    sign = -np.where(f[..., 1] > 0, 1.0, -1.0)[..., None]
    h2 = sign * u * np.array([1.0, 0.0, 1.0])
    h = np.where(ok[..., None], h, h2)
    ok = np.linalg.norm(h, axis=-1) >= HEADING_EPS
    h = np.nan_to_num(h)
    ok &= np.isfinite(head_rot).all(axis=(-1, -2))
    # Fallback 2: the previous good frame's heading (initially +Z), forward-filled.
    prev = np.array([0.0, 0.0, 1.0]) if previous is None else np.asarray(previous, dtype=np.float64)
    flat_h, flat_ok = h.reshape(-1, 3), ok.reshape(-1)
    idx = np.where(flat_ok, np.arange(flat_ok.size), -1)
    idx = np.maximum.accumulate(idx)
    out = np.where((idx >= 0)[:, None], flat_h[np.maximum(idx, 0)], prev)
    return g.normalize(out).reshape(h.shape)


def avatar_frame(tracker_pos: np.ndarray, tracker_rot: np.ndarray, previous_heading=None):
    """Origin a (T, 3) on the floor and M (T, 3, 3) with rows x_a, y_a, z_a (Eqs. 1-7).

    The bounding box of step 1 is taken in the heading-aligned axes (x_a, z_a), not in the world
    axes: a world-axis box moves relative to the body as the user turns (up to ~2.5 cm on real
    clips), which breaks the yaw invariance GeoPose rests on (tests/test_features.py)."""
    z = heading(tracker_rot[..., 0, :, :], previous_heading)
    y = np.broadcast_to(UP, z.shape)
    x = np.cross(y, z)
    m = np.stack([x, y, z], axis=-2)
    local = np.einsum("...ij,...sj->...si", m, tracker_pos)
    c = 0.5 * (local.min(axis=-2) + local.max(axis=-2))
    c[..., 1] = 0.0                                   # onto the floor (Eq. 4)
    a = np.einsum("...ji,...j->...i", m, c)
    return a, m


def encode_x(tracker_pos, tracker_rot, origin, m) -> np.ndarray:
    """X (T, 27): per tracker p_a (3) then 6D(R_a) (6)."""
    pa = np.einsum("tij,tsj->tsi", m, tracker_pos - origin[:, None])
    ra = m[:, None] @ tracker_rot
    return np.concatenate([pa, g.sixd_encode(ra)], axis=-1).reshape(len(origin), sk.X_DIM)


HISTORY_DIM = 2   # columns of heading_history per time constant, appended to X (ModelConfig.heading_history_s)


def heading_history(m: np.ndarray, rate_hz: float, tau_s, previous=None):
    """(T, 2 K) per frame, in the current avatar frame: for each time constant tau_s[k], the
    (sin, cos) of the angle from the heading to an exponential average of the headings over tau_s[k]
    seconds. The avatar frame turns with the head, so its own X cannot say where the head has been
    facing, which the pelvis's facing follows. An average, not a turn rate, because tracker noise
    differentiated at 60 Hz would drown a turn rate.

    m (T, 3, 3): the avatar frames of one continuous stream. previous: the K averages (horizontal
    unit vectors) after the frame before m[0], or None at a stream's start (each average starts at
    the first heading). Returns (H, the K averages after the last frame)."""
    m = np.asarray(m, np.float64)
    taus = np.asarray(tau_s, np.float64).reshape(-1)
    alpha = 1.0 - np.exp(-1.0 / (rate_hz * taus))
    z = m[:, 2]
    avg = np.repeat(z[:1], len(taus), axis=0) if previous is None else np.array(previous, np.float64)
    out = np.empty((len(m), HISTORY_DIM * len(taus)))
    for t in range(len(m)):
        avg = (1.0 - alpha[:, None]) * avg + alpha[:, None] * z[t]
        avg = avg / np.maximum(np.linalg.norm(avg, axis=-1, keepdims=True), 1e-9)
        out[t, 0::2] = avg @ m[t, 0]
        out[t, 1::2] = avg @ m[t, 2]
    return out, avg


def history_mirror_signs(columns: int) -> np.ndarray:
    """Per column of heading_history, its sign under a left-right mirror: every angle turns the other
    way, so the sines change sign and the cosines keep theirs."""
    return np.where(np.arange(columns) % HISTORY_DIM == 0, -1.0, 1.0)


def history_columns(m: np.ndarray, clip_starts, rate_hz: float, tau_s) -> np.ndarray:
    """heading_history over each clip of a concatenation (clip_starts: each clip's first row)."""
    bounds = sorted(set(int(b) for b in clip_starts) | {0, len(m)})
    return np.concatenate([heading_history(m[a:b], rate_hz, tau_s)[0] for a, b in zip(bounds[:-1], bounds[1:])])


def encode_y(clip: Clip, origin, m) -> np.ndarray:
    """Y (T, 111): pelvis p_a, 6D(R_a(pelvis)), then 6D of the 17 local rotations."""
    loc = local_rotations(clip.rotations)
    pel_p = np.einsum("tij,tj->ti", m, clip.positions[:, 0] - origin)
    pel_r = m @ clip.rotations[:, 0]
    return np.concatenate([pel_p, g.sixd_encode(pel_r), g.sixd_encode(loc[:, 1:]).reshape(len(origin), -1)],
                          axis=-1)


def features(clip: Clip):
    """(X, Y, origin, M) of a clip: the training, evaluation and replay input in one call."""
    tp, tr = trackers(clip)
    origin, m = avatar_frame(tp, tr)
    return encode_x(tp, tr, origin, m), encode_y(clip, origin, m), origin, m


def forward_kinematics(pelvis_pos, local, offsets):
    """Pelvis world position (T, 3), local rotations (T, 18, 3, 3) (pelvis global) and offsets (22, 3)
    -> world positions (T, 22, 3) and global rotations (T, 18, 3, 3). End points take their parent's
    rotation."""
    t = pelvis_pos.shape[0]
    glob = np.empty((t, sk.N_ROT, 3, 3))
    pos = np.empty((t, sk.N_POINTS, 3))
    glob[:, 0] = local[:, 0]
    pos[:, 0] = pelvis_pos
    for j in range(1, sk.N_POINTS):
        p = sk.PARENTS[j]
        pos[:, j] = pos[:, p] + glob[:, p] @ offsets[j]
        if j < sk.N_ROT:
            glob[:, j] = glob[:, p] @ local[:, j]
    return pos, glob


def decode_locals(y, origin, m):
    """Y (T, 111) + avatar frame -> the pelvis world position (T, 3) and the local rotations
    (T, 18, 3, 3) (pelvis: global, in world): the pose before forward kinematics (Eqs. 8-9)."""
    y = np.asarray(y, dtype=np.float64)
    t = y.shape[0]
    a_t = np.swapaxes(m, -1, -2)
    pel_p = np.einsum("tij,tj->ti", a_t, y[:, 0:3]) + origin
    loc = np.empty((t, sk.N_ROT, 3, 3))
    loc[:, 0] = a_t @ g.sixd_decode(y[:, 3:9])
    loc[:, 1:] = g.sixd_decode(y[:, 9:].reshape(t, sk.N_ROT - 1, 6))
    return pel_p, loc


def decode_y(y, origin, m, offsets):
    """Inverse path (Eqs. 8-9 + FK): Y (T, 111) + avatar frame + skeleton -> world (positions (T, 22, 3),
    global rotations (T, 18, 3, 3))."""
    return forward_kinematics(*decode_locals(y, origin, m), offsets)


def to_world(p_a, r_a, origin, m):
    """Avatar-frame poses back to world (Eqs. 8-9): p_w = M^T p_a + a, R_w = M^T R_a."""
    a_t = np.swapaxes(m, -1, -2)
    return np.einsum("tij,tsj->tsi", a_t, p_a) + origin[:, None], a_t[:, None] @ r_a


def decode_trackers(x, origin, m):
    """X (T, 27) + avatar frame -> world tracker positions (T, 3, 3) and rotations (T, 3, 3, 3)."""
    x = np.asarray(x, dtype=np.float64).reshape(len(x), 3, 9)
    return to_world(x[..., 0:3], g.sixd_decode(x[..., 3:9]), np.asarray(origin, np.float64), np.asarray(m, np.float64))


def head_world_frame(tracker_pos):
    """The baseline frame: origin under the head, world axes (no heading, no AABB)."""
    origin = tracker_pos[:, 0] * np.array([1.0, 0.0, 1.0])
    return origin, np.broadcast_to(np.eye(3), (len(origin), 3, 3)).copy()


def reframe(x, y, origin, m, frame: str):
    """Re-express stored (X, Y) in another reference frame: 'avatar' (unchanged) or 'head-world'
    (baseline b). Only X and the pelvis part of Y depend on the frame."""
    if frame == "avatar":
        return x, y
    if frame != "head-world":
        raise ValueError(f"unknown frame '{frame}' (avatar|head-world)")
    origin, m = np.asarray(origin, np.float64), np.asarray(m, np.float64)
    tp, tr = decode_trackers(x, origin, m)
    o2, m2 = head_world_frame(tp)
    x2 = encode_x(tp, tr, o2, m2)
    y = np.asarray(y, np.float64)
    pel_p, pel_r = to_world(y[:, None, 0:3], g.sixd_decode(y[:, None, 3:9]), origin, m)
    y2 = y.copy()
    y2[:, 0:3] = pel_p[:, 0] - o2
    y2[:, 3:9] = g.sixd_encode(pel_r[:, 0])
    return x2.astype(np.float32), y2.astype(np.float32)
