"""BVH reader: per-joint CHANNELS (any rotation order, position channels anywhere), frame time
from the file, plain or .gz. Forward kinematics is vectorised over frames (one loop over joints).

A joint's local transform: translation = OFFSET, with any position channels replacing their
component (the root's are the world position); rotation = product of the rotation channels in
the order listed (CHANNELS ... Zrotation Yrotation Xrotation -> Rz Ry Rx).
The rate is 1 / Frame Time, rounded to a whole number of Hz when within 0.01 Hz of one
(".0083333" is 120 Hz). The naming comes from the joint names (namings.detect_naming), the unit
from the naming (namings.DEFAULT_UNIT), checked by the standing height. A frame time outside
1 ms .. 1 s, a clip longer than motion.MAX_SECONDS or a value beyond motion.MAX_ABS_VALUE is
refused with the line that says so.
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from typing import List, Optional

import numpy as np

from ..errors import MocapError
from . import namings
from .motion import (FPS_RANGE, MAX_ABS_VALUE, build_motion, check_duration, euler_matrix,
                     read_text, split_lines)

_CHANNELS = {"xposition", "yposition", "zposition", "xrotation", "yrotation", "zrotation"}
_KEYWORDS = {"ROOT", "JOINT", "END", "OFFSET", "CHANNELS", "MOTION"}
MAX_HIERARCHY_TOKENS = 100_000   # a real skeleton has a few thousand; bounds a hostile hierarchy


@dataclass
class _Joint:
    name: str
    parent: int
    line: int
    offset: np.ndarray = field(default_factory=lambda: np.zeros(3))
    channels: List[str] = field(default_factory=list)
    end: Optional[np.ndarray] = None   # End Site offset
    children: int = 0
    last_child_offset: Optional[np.ndarray] = None


def _parse_hierarchy(path, lines):
    toks = []  # (token, line number)
    motion_line = None
    for n, l in enumerate(lines):
        s = l.split()
        if s and s[0].upper() == "MOTION":
            motion_line = n
            break
        toks.extend((t, n + 1) for t in s)
        if len(toks) > MAX_HIERARCHY_TOKENS:
            raise MocapError(path, n + 1, f"hierarchy longer than {MAX_HIERARCHY_TOKENS} tokens")
    if motion_line is None:
        raise MocapError(path, len(lines), "no MOTION section (file truncated?)")
    joints: List[_Joint] = []
    stack: List[Optional[int]] = []  # joint index per open brace; ("end", joint index) for an End Site
    pending = None  # ("joint", idx) or ("end", parent idx) awaiting "{"
    i = 0

    def number(k):
        t, ln = toks[k]
        try:
            v = float(t)
        except ValueError:
            raise MocapError(path, ln, f"not a number: {t!r}") from None
        if not abs(v) <= MAX_ABS_VALUE:  # also NaN
            raise MocapError(path, ln, f"offset {t!r} is not a finite number within {MAX_ABS_VALUE:g}")
        return v

    def need(k, what):
        if k >= len(toks):
            raise MocapError(path, motion_line + 1, f"hierarchy ends early, expected {what}")

    if not toks or toks[0][0].upper() != "HIERARCHY":
        raise MocapError(path, toks[0][1] if toks else 1, "expected HIERARCHY")
    i = 1
    while i < len(toks):
        t, ln = toks[i]
        u = t.upper()
        if u in ("ROOT", "JOINT"):
            need(i + 1, "a joint name")
            if toks[i + 1][0] in ("{", "}") or toks[i + 1][0].upper() in _KEYWORDS:
                raise MocapError(path, ln, f"{t} without a name (found {toks[i + 1][0]!r})")
            if u == "ROOT" and joints:
                raise MocapError(path, ln, "only one ROOT is supported")
            parent = stack[-1] if stack else -1
            if isinstance(parent, tuple):
                raise MocapError(path, ln, f"{t} {toks[i + 1][0]!r} inside an End Site (an End Site holds "
                                           f"only its OFFSET; a joint below it needs the End Site turned into a JOINT)")
            if u == "JOINT" and (parent is None or parent == -1):
                raise MocapError(path, ln, "JOINT outside a joint")
            joints.append(_Joint(toks[i + 1][0], parent, ln))
            pending = ("joint", len(joints) - 1)
            i += 2
        elif u == "END":
            need(i + 1, "Site")
            if not stack:
                raise MocapError(path, ln, "End Site outside a joint")
            if isinstance(stack[-1], tuple):
                raise MocapError(path, ln, "End Site inside an End Site")
            pending = ("end", stack[-1])
            i += 2
        elif t == "{":
            if pending is None:
                raise MocapError(path, ln, "unexpected '{'")
            stack.append(pending[1] if pending[0] == "joint" else None)
            if pending[0] == "end":
                stack[-1] = ("end", pending[1])
            pending = None
            i += 1
        elif t == "}":
            if not stack:
                raise MocapError(path, ln, "unbalanced '}'")
            stack.pop()
            i += 1
        elif u == "OFFSET":
            need(i + 3, "three OFFSET values")
            v = np.array([number(i + 1), number(i + 2), number(i + 3)])
            top = stack[-1] if stack else None
            if isinstance(top, tuple):
                joints[top[1]].end = v
            elif top is not None:
                j = joints[top]
                j.offset = v
                if j.parent >= 0:
                    joints[j.parent].children += 1
                    joints[j.parent].last_child_offset = v
            else:
                raise MocapError(path, ln, "OFFSET outside a joint")
            i += 4
        elif u == "CHANNELS":
            need(i + 1, "a channel count")
            try:
                n = int(toks[i + 1][0])
            except ValueError:
                raise MocapError(path, ln, f"bad channel count {toks[i + 1][0]!r}") from None
            if not 0 <= n <= len(_CHANNELS):
                raise MocapError(path, ln, f"channel count {n} is not 0-{len(_CHANNELS)}")
            need(i + 1 + n, f"{n} channel names")
            names = [toks[i + 2 + k][0] for k in range(n)]
            for c in names:
                if c.lower() not in _CHANNELS:
                    raise MocapError(path, ln, f"unknown channel {c!r}")
            if len({c.lower() for c in names}) != n:
                raise MocapError(path, ln, f"repeated channel in {' '.join(names)}")
            top = stack[-1] if stack else None
            if top is None or isinstance(top, tuple):
                raise MocapError(path, ln, "CHANNELS outside a joint")
            joints[top].channels = [c.lower() for c in names]
            i += 2 + n
        else:
            raise MocapError(path, ln, f"unexpected {t!r} in the hierarchy")
    if stack or pending is not None:
        raise MocapError(path, motion_line + 1, "hierarchy not closed (missing '}')")
    if not joints:
        raise MocapError(path, motion_line + 1, "no joints")
    return joints, motion_line


def _parse_motion(path, lines, motion_line, n_channels, target_fps=60.0):
    def header(k, key):
        if k >= len(lines):
            raise MocapError(path, len(lines), f"file ends before '{key}'")
        l = lines[k].strip()
        if not l.lower().startswith(key.lower()):
            raise MocapError(path, k + 1, f"expected '{key}', got {l[:40]!r}")
        v = l.split(":", 1)[1].strip()
        try:
            return float(v)
        except ValueError:
            raise MocapError(path, k + 1, f"not a number: {v!r}") from None

    frames = header(motion_line + 1, "Frames:")
    dt = header(motion_line + 2, "Frame Time:")
    if not (np.isfinite(frames) and frames == int(frames) and frames >= 1):
        raise MocapError(path, motion_line + 2, f"bad frame count {frames:g}")
    lo, hi = FPS_RANGE
    if not (1 / hi <= dt <= 1 / lo):  # also NaN; 1/dt then never divides by zero
        raise MocapError(path, motion_line + 3, f"frame time {dt:g} s is outside {1 / hi:g}-{1 / lo:g} s "
                                                f"({lo:g}-{hi:g} Hz)")
    frames = int(frames)
    check_duration(path, motion_line + 3, frames, 1.0 / dt, target_fps)
    first = motion_line + 3  # 0-based index of the first frame line
    body = lines[first:]
    while body and not body[-1].strip():
        body.pop()
    counts = [len(l.split()) for l in body]
    for k, c in enumerate(counts):
        if c != n_channels:
            if c == 0:
                raise MocapError(path, first + k + 1, "empty line inside the frames")
            why = f"{c} values, expected {n_channels} channels"
            if k == len(body) - 1 and c < n_channels:
                why += " (file truncated?)"
            raise MocapError(path, first + k + 1, why)
    if len(body) < frames:
        raise MocapError(path, first + len(body), f"{len(body)} frames, header says {frames} "
                                                  f"(file truncated?)")
    if len(body) > frames:
        raise MocapError(path, first + frames + 1, f"more frame lines than the {frames} declared")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        values = np.fromstring(" ".join(body), dtype=np.float64, sep=" ")
    if values.size == frames * n_channels and np.all(np.abs(values) <= MAX_ABS_VALUE):  # not NaN
        fps = 1.0 / dt
        if abs(fps - round(fps)) < 0.01:  # "Frame Time: .0083333" means 120 Hz
            fps = float(round(fps))
        return values.reshape(frames, n_channels), fps, frames
    for k, l in enumerate(body):  # slow path: find the bad value
        for t in l.split():
            try:
                if not np.isfinite(float(t)):
                    raise ValueError
            except ValueError:
                raise MocapError(path, first + k + 1, f"not a finite number: {t!r}") from None
            if not abs(float(t)) <= MAX_ABS_VALUE:
                raise MocapError(path, first + k + 1, f"value {t!r} is beyond {MAX_ABS_VALUE:g}")
    raise MocapError(path, first + 1, "cannot parse the frames")


def _fk(joints, values):
    """Global positions (T, J, 3), rotations (T, J, 3, 3), bone ends (T, J, 3) (NaN if none)."""
    t = values.shape[0]
    nj = len(joints)
    pos = np.empty((t, nj, 3))
    rot = np.empty((t, nj, 3, 3))
    end = np.full((t, nj, 3), np.nan)
    col = 0
    for j, jt in enumerate(joints):
        trans = np.broadcast_to(jt.offset, (t, 3)).copy()
        axes, cols = "", []
        for c in jt.channels:
            if c.endswith("position"):
                trans[:, "xyz".index(c[0])] = values[:, col]
            else:
                axes += c[0]
                cols.append(col)
            col += 1
        local = euler_matrix(axes, np.deg2rad(values[:, cols]))
        if jt.parent < 0:
            rot[:, j] = local
            pos[:, j] = trans
        else:
            gp = rot[:, jt.parent]
            rot[:, j] = gp @ local
            pos[:, j] = pos[:, jt.parent] + np.einsum("tab,tb->ta", gp, trans)
        tip = jt.end if jt.end is not None else (jt.last_child_offset if jt.children == 1 else None)
        if tip is not None:
            end[:, j] = pos[:, j] + np.einsum("tab,b->ta", rot[:, j], tip)
    return pos, rot, end


def load_bvh(path, target_fps=60.0, keep_tpose=False, naming=None):
    text = read_text(path)
    lines = split_lines(text)
    joints, motion_line = _parse_hierarchy(path, lines)
    names = [j.name for j in joints]
    if naming is None:
        try:
            naming = namings.detect_naming(names)
        except ValueError:
            naming = namings.best_naming(names)  # then report what it lacks
    if naming == "asf":  # a BVH with ASF bone names: its root (here "hip") is the ASF root
        joints[0].name = names[0] = "root"
    missing = sorted(namings.needed_names(naming) - set(names))
    if missing:
        unknown = [j for j in joints if j.name not in namings.JOINTS[naming]]
        raise MocapError(path, unknown[0].line if unknown else joints[0].line,
                         f"naming {naming!r} needs joint(s) {missing}" +
                         (f"; unknown joint {unknown[0].name!r}" if unknown else ""))
    if len(set(names)) != len(names):
        dup = next(j for k, j in enumerate(joints) if j.name in names[:k])
        raise MocapError(path, dup.line, f"duplicate joint name {dup.name!r}")
    n_channels = sum(len(j.channels) for j in joints)
    values, fps, frames = _parse_motion(path, lines, motion_line, n_channels, target_fps)
    pos, rot, end = _fk(joints, values)
    rpos, _, rend = _fk(joints, np.zeros((1, n_channels)))
    unit = namings.DEFAULT_UNIT[naming]
    return build_motion(path, naming, fps, frames, names, pos, rot, end, rpos[0], rend[0], unit,
                        target_fps, keep_tpose, height_line=joints[0].line)
