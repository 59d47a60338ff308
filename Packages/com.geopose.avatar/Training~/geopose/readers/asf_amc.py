"""ASF skeleton + AMC motion reader (CMU and HDM05).

ASF: `:units length L` means one file unit is 1/L inch (CMU/HDM05: L = 0.45, 0.056444 m);
`angle deg|rad`; each bone has a direction (in the global rest frame), a length, an `axis a b c
ORDER` giving its local frame C, and a `dof` list. An order string "XYZ" means X is applied
first: C = Rz(c) Ry(b) Rx(a); a bone's motion M applies its rotational dofs in the listed order
(rx ry rz -> Rz Ry Rx), the root's in its `order` line. Global rotation of bone b:
G_b = G_parent C_b M_b C_b^T (all dofs zero -> identity, the ASF rest pose); the bone starts at
its parent's end (the root's children at the root position) and ends at
start + G_b (direction * length).
AMC: `:FULLY-SPECIFIED`, `:DEGREES`/`:RADIANS`, then per frame its number and one line per bone.
The rate is not in the file: 120 Hz unless told (``amc_fps``).
"""
from __future__ import annotations

import re
from pathlib import Path
from typing import Dict, List, Optional

import numpy as np

from ..errors import MocapError
from . import namings
from .motion import (MAX_ABS_VALUE, axis_rotation, build_motion, check_duration, check_rate,
                     read_text, split_lines)

_ROT = {"rx": "x", "ry": "y", "rz": "z"}


class _Bone:
    def __init__(self, name, line):
        self.name = name
        self.line = line
        self.direction = np.zeros(3)
        self.length = 0.0
        self.axis = np.zeros(3)
        self.axis_order = "XYZ"
        self.dof: List[str] = []
        self.parent: Optional[str] = None


class Skeleton:
    def __init__(self):
        self.unit = 0.0254  # metres per file unit (length 1 = inches)
        self.degrees = True
        self.root_order: List[str] = []
        self.root_axis = "XYZ"
        self.root_orientation = np.zeros(3)
        self.root_line = 1
        self.units_line = None
        self.bones: Dict[str, _Bone] = {}
        self.order: List[str] = []  # root first, parents before children


def _ordered_rotation(order: str, angles_rad: np.ndarray) -> np.ndarray:
    """Rotations in ``order`` applied first-to-last: "XYZ" -> Rz Ry Rx. angles (..., n)."""
    out = None
    for n, a in enumerate(order):
        r = axis_rotation(a, angles_rad[..., n])
        out = r if out is None else r @ out
    return out


def parse_asf(path) -> Skeleton:
    lines = split_lines(read_text(path))
    sk = Skeleton()
    section = None
    bone: Optional[_Bone] = None

    def floats(tokens, ln, n):
        if len(tokens) < n:
            raise MocapError(path, ln, f"expected {n} numbers, got {len(tokens)}")
        try:
            v = [float(t) for t in tokens[:n]]
        except ValueError:
            bad = next(t for t in tokens[:n] if not _isnum(t))
            raise MocapError(path, ln, f"not a number: {bad!r}") from None
        for t, x in zip(tokens, v):
            if not abs(x) <= MAX_ABS_VALUE:  # also NaN
                raise MocapError(path, ln, f"{t!r} is not a finite number within {MAX_ABS_VALUE:g}")
        return v

    def axis_order(t, ln):
        if sorted(t.upper()) != ["X", "Y", "Z"]:
            raise MocapError(path, ln, f"axis order {t!r} is not an order of X, Y and Z")
        return t.upper()

    def dofs(tokens, ln, allowed):
        out = [t.lower() for t in tokens]
        for t in out:
            if t not in allowed:
                raise MocapError(path, ln, f"unknown dof {t!r} (expected {' '.join(allowed)})")
        if len(set(out)) != len(out):
            raise MocapError(path, ln, f"repeated dof in {' '.join(tokens)}")
        return out

    hier_seen = False
    for n, raw in enumerate(lines, start=1):
        s = raw.split("#", 1)[0].split()
        if not s:
            continue
        key = s[0].lower()
        if key.startswith(":"):
            section = key
            bone = None
            if section == ":root":
                sk.root_line = n
            if section == ":units":
                sk.units_line = n
            if section == ":hierarchy":
                hier_seen = True
            if section == ":units" and len(s) > 1:  # ":units length 0.45" on one line
                s = s[1:]
                key = s[0].lower()
            else:
                continue
        if section == ":units":
            if key == "length":
                length = floats(s[1:], n, 1)[0]
                if not length > 0:
                    raise MocapError(path, n, f"units length {length:g} must be positive "
                                              f"(one file unit is 1/length inch)")
                sk.unit = 0.0254 / length
            elif key == "angle":
                sk.degrees = s[1].lower().startswith("deg") if len(s) > 1 else True
        elif section == ":root":
            if key == "order":
                sk.root_order = dofs(s[1:], n, ("tx", "ty", "tz", "rx", "ry", "rz"))
            elif key == "axis":
                sk.root_axis = axis_order(s[1] if len(s) > 1 else "XYZ", n)
            elif key == "orientation":
                sk.root_orientation = np.array(floats(s[1:], n, 3))
        elif section == ":bonedata":
            if key == "begin":
                bone = _Bone("", n)
            elif key == "end":
                if bone is None or not bone.name:
                    raise MocapError(path, n, "bone without a name")
                sk.bones[bone.name] = bone
                bone = None
            elif bone is not None:
                if key == "name":
                    if len(s) < 2:
                        raise MocapError(path, n, "empty bone name")
                    bone.name, bone.line = s[1], n
                elif key == "direction":
                    bone.direction = np.array(floats(s[1:], n, 3))
                elif key == "length":
                    bone.length = floats(s[1:], n, 1)[0]
                elif key == "axis":
                    bone.axis = np.array(floats(s[1:], n, 3))
                    bone.axis_order = axis_order(s[4] if len(s) > 4 else "XYZ", n)
                elif key == "dof":
                    bone.dof = dofs(s[1:], n, ("rx", "ry", "rz", "tx", "ty", "tz", "l"))
        elif section == ":hierarchy":
            if key in ("begin", "end"):
                continue
            parent = s[0]
            if parent != "root" and parent not in sk.bones:
                raise MocapError(path, n, f"unknown bone {parent!r} in the hierarchy")
            for c in s[1:]:
                if c not in sk.bones:
                    raise MocapError(path, n, f"unknown bone {c!r} in the hierarchy")
                sk.bones[c].parent = parent
    if bone is not None:
        raise MocapError(path, len(lines), "bone not closed with 'end' (file truncated?)")
    if not hier_seen:
        raise MocapError(path, len(lines), "no :hierarchy section (file truncated?)")
    if not sk.root_order:
        sk.root_order = ["tx", "ty", "tz", "rx", "ry", "rz"]
    # parents before children
    sk.order = ["root"]
    placed = {"root"}
    pending = [b for b in sk.bones if sk.bones[b].parent is not None]
    while pending:
        nxt = [b for b in pending if sk.bones[b].parent in placed]
        if not nxt:
            raise MocapError(path, sk.bones[pending[0]].line, f"bone {pending[0]!r} is not "
                                                               f"connected to the root")
        for b in nxt:
            sk.order.append(b)
            placed.add(b)
        pending = [b for b in pending if b not in placed]
    return sk


def _isnum(t):
    try:
        float(t)
        return True
    except ValueError:
        return False


def parse_amc(path, sk: Skeleton):
    """Returns {bone: (F, ndof) values}, frames, degrees flag."""
    text = read_text(path)
    lines = split_lines(text)
    degrees = sk.degrees
    start = None
    for n, l in enumerate(lines):
        s = l.strip()
        if not s or s.startswith("#"):
            continue
        if s.startswith(":"):
            if s.upper().startswith(":RADIANS"):
                degrees = False
            elif s.upper().startswith(":DEGREES"):
                degrees = True
            continue
        start = n
        break
    if start is None:
        raise MocapError(path, len(lines), "no frames")
    # the first frame defines the bone order and value counts
    bones, counts = [], []
    k = start + 1
    while k < len(lines) and lines[k].split() and not lines[k].split()[0].isdigit():
        s = lines[k].split()
        bones.append(s[0])
        counts.append(len(s) - 1)
        k += 1
    for b, c, ln in zip(bones, counts, range(start + 2, k + 1)):
        need = len(sk.root_order) if b == "root" else (len(sk.bones[b].dof) if b in sk.bones else None)
        if need is None:
            raise MocapError(path, ln, f"unknown bone {b!r} (not in the ASF)")
        if c != need:
            raise MocapError(path, ln, f"{c} values for {b!r}, the ASF gives it {need} dofs")
    # A bone the ASF moves but the frames never mention would stand still in its rest pose (a
    # missing root: the pelvis never leaves the origin), a silently wrong clip.
    moving = (["root"] if sk.root_order else []) + [b for b in sk.order[1:] if sk.bones[b].dof]
    absent = [b for b in moving if b not in bones]
    if absent:
        raise MocapError(path, start + 1, f"frame {lines[start].strip()!r} has no line for bone(s) {absent}, which "
                                          f"the ASF gives dofs (an AMC lists every moving bone in each frame; "
                                          f"is this the skeleton the clip was captured with?)")
    body = "\n".join(lines[start:])
    tokens = body.split()
    per = 1 + sum(1 + c for c in counts)
    ok = len(tokens) % per == 0 and len(tokens) > 0
    if ok:
        a = np.array(tokens, dtype=object).reshape(-1, per)
        name_cols, val_cols, col = [], [], 1
        for c in counts:
            name_cols.append(col)
            val_cols.extend(range(col + 1, col + 1 + c))
            col += 1 + c
        ok = bool(np.all(a[:, name_cols] == np.array(bones, dtype=object)))
        if ok:
            try:
                vals = a[:, val_cols].astype(np.float64)
                ok = bool(np.all(np.abs(vals) <= MAX_ABS_VALUE))  # finite and within range
            except ValueError:
                ok = False
    if not ok:
        _locate_amc_error(path, lines, start, bones, counts)
        raise MocapError(path, start + 1, "cannot parse the frames (bone lines vary per frame?)")
    frames = a.shape[0]
    out, col = {}, 0
    for b, c in zip(bones, counts):
        out[b] = vals[:, col:col + c]
        col += c
    return out, frames, degrees


def _locate_amc_error(path, lines, start, bones, counts):
    """Slow path, only for a broken file: the first line that breaks the frame layout."""
    expect = dict(zip(bones, counts))
    k, last_frame_line = 0, None
    for n in range(start, len(lines)):
        s = lines[n].split()
        if not s:
            continue
        ln = n + 1
        if len(s) == 1 and s[0].isdigit():
            if last_frame_line is not None and k != len(bones):
                raise MocapError(path, ln, f"frame before has {k} of {len(bones)} bone lines")
            k, last_frame_line = 0, ln
            continue
        if s[0] not in expect:
            raise MocapError(path, ln, f"unknown bone {s[0]!r} (not in the ASF / first frame)")
        if k >= len(bones) or bones[k] != s[0]:
            raise MocapError(path, ln, f"bone line {s[0]!r} out of order or repeated")
        if len(s) - 1 != expect[s[0]]:
            raise MocapError(path, ln, f"{len(s) - 1} values for {s[0]!r}, expected {expect[s[0]]}")
        for t in s[1:]:
            try:
                if not np.isfinite(float(t)):
                    raise ValueError
            except ValueError:
                raise MocapError(path, ln, f"not a finite number: {t!r}") from None
            if not abs(float(t)) <= MAX_ABS_VALUE:
                raise MocapError(path, ln, f"value {t!r} is beyond {MAX_ABS_VALUE:g}")
        k += 1
    if k != len(bones):
        raise MocapError(path, len(lines), f"last frame has {k} of {len(bones)} bone lines "
                                           f"(file truncated?)")


def _fk(sk: Skeleton, motion, frames, degrees):
    names = sk.order
    idx = {b: i for i, b in enumerate(names)}
    nb = len(names)
    pos = np.empty((frames, nb, 3))
    end = np.empty((frames, nb, 3))
    rot = np.empty((frames, nb, 3, 3))
    to_rad = np.pi / 180.0 if degrees else 1.0
    asf_rad = np.pi / 180.0 if sk.degrees else 1.0
    # root
    rv = motion.get("root")
    trans = np.zeros((frames, 3))
    rot_axes, rot_vals = "", []
    for k, ch in enumerate(sk.root_order):
        v = rv[:, k] if rv is not None else np.zeros(frames)
        if ch in ("tx", "ty", "tz"):
            trans[:, "xyz".index(ch[1])] = v
        elif ch in _ROT:
            rot_axes += _ROT[ch]
            rot_vals.append(v * to_rad)
    c = _ordered_rotation(sk.root_axis, sk.root_orientation * asf_rad)
    m = _ordered_rotation(rot_axes, np.stack(rot_vals, -1)) if rot_axes else np.eye(3)
    rot[:, 0] = c @ m @ c.T
    pos[:, 0] = trans
    end[:, 0] = trans
    for b in names[1:]:
        bone = sk.bones[b]
        i, p = idx[b], idx[bone.parent]
        c = _ordered_rotation(bone.axis_order, bone.axis * asf_rad)
        vals = motion.get(b)
        axes = "".join(_ROT[d] for d in bone.dof if d in _ROT)
        if vals is not None and axes:
            cols = [k for k, d in enumerate(bone.dof) if d in _ROT]
            m = _ordered_rotation(axes, vals[:, cols] * to_rad)
            rot[:, i] = rot[:, p] @ (c @ m @ c.T)
        else:
            rot[:, i] = rot[:, p]
        pos[:, i] = end[:, p]
        end[:, i] = pos[:, i] + np.einsum("tab,b->ta", rot[:, i], bone.direction * bone.length)
    return names, pos, rot, end


def find_asf(amc_path) -> Path:
    """The skeleton beside an AMC: SS/SS.asf for SS_TT.amc (CMU), ../asf/HDM_xx.asf for
    amc/HDM_xx_*.amc (HDM05), else the only .asf in the folder."""
    p = Path(amc_path)
    stem = p.name.split(".")[0]
    parts = stem.split("_")
    cands = [p.parent / f"{parts[0]}.asf"]
    if len(parts) > 1:
        cands += [p.parent / f"{parts[0]}_{parts[1]}.asf",
                  p.parent.parent / "asf" / f"{parts[0]}_{parts[1]}.asf"]
    cands.append(p.parent.parent / "asf" / f"{parts[0]}.asf")
    for c in cands:
        if c.is_file():
            return c
    here = sorted(p.parent.glob("*.asf"))
    # A CMU (SS_TT) or HDM05 (HDM_xx_...) name says whose skeleton it needs; another subject's
    # ASF beside it has the same bone names and loads, with the wrong bone lengths.
    named = re.match(r"^\d+_\d+$", stem) or re.match(r"^HDM_[a-z]{2}_", stem)
    if len(here) == 1 and not named:
        return here[0]
    raise MocapError(str(amc_path), None, "no ASF skeleton found; looked for " +
                     ", ".join(str(c) for c in cands) +
                     (f" (the {here[0].name} beside it is another subject's skeleton)" if len(here) == 1 else "") +
                     " (pass asf_path)")


def load_asf_amc(path, asf_path=None, target_fps=60.0, keep_tpose=False, amc_fps=120.0):
    check_rate(str(path), None, amc_fps, "AMC rate")
    asf = Path(asf_path) if asf_path is not None else find_asf(path)
    if not asf.is_file():
        raise MocapError(str(path), None, f"ASF skeleton {asf} not found")
    sk = parse_asf(asf)
    missing = sorted(namings.needed_names("asf") - set(sk.bones) - {"root"})
    if missing:
        unknown = [b for b in sk.bones.values() if b.name not in namings.JOINTS["asf"]]
        raise MocapError(str(asf), unknown[0].line if unknown else sk.root_line,
                         f"naming 'asf' needs bone(s) {missing}" +
                         (f"; unknown bone {unknown[0].name!r}" if unknown else ""))
    unconnected = [b for b in namings.needed_names("asf") if b != "root" and b not in sk.order]
    if unconnected:
        raise MocapError(str(asf), sk.bones[unconnected[0]].line,
                         f"bone {unconnected[0]!r} is not in the hierarchy")
    motion, frames, degrees = parse_amc(path, sk)
    check_duration(str(path), None, frames, amc_fps, target_fps)
    names, pos, rot, end = _fk(sk, motion, frames, degrees)
    zero = {b: np.zeros((1, v.shape[1])) for b, v in motion.items()}
    _, rpos, _, rend = _fk(sk, zero, 1, degrees)
    return build_motion(path, "asf", amc_fps, frames, names, pos, rot, end, rpos[0], rend[0],
                        sk.unit, target_fps, keep_tpose, height_line=sk.units_line,
                        height_file=str(asf))
