"""A small, valid mocap clip written by hand, as BVH (cgspeed joint names) and as ASF + AMC (CMU
bone names), from one rest skeleton: the seed the hostile-input tests mutate. Needs no mocap
data, so those tests run on any machine.

The rest skeleton stands 1.75 m (head joint at 1.55 m plus the readers' 0.20 m head margin,
toes on the floor), in the CMU file unit (1/0.45 inch); the motion walks forward at 1 m/s with
small joint swings, 2 s at 120 Hz.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

UNIT = 0.0254 / 0.45     # metres per file unit (CMU, cgspeed)
RATE = 120
FRAMES = 241             # 2 s at 120 Hz, plus the cgspeed T-pose frame the BVH reader drops

# canonical rest points (metres, y up, +x the subject's left, +z forward)
P = {
    "pelvis": (0, 0.95, 0), "spine1": (0, 1.05, 0), "spine2": (0, 1.20, 0), "spine3": (0, 1.35, 0),
    "neck": (0, 1.45, 0), "head": (0, 1.55, 0), "head_end": (0, 1.72, 0),
}
for side, s in (("left", 1.0), ("right", -1.0)):
    P.update({
        f"{side}_hip": (0.09 * s, 0.90, 0), f"{side}_knee": (0.10 * s, 0.50, 0),
        f"{side}_ankle": (0.10 * s, 0.08, 0), f"{side}_toe": (0.10 * s, 0.02, 0.12),
        f"{side}_toe_end": (0.10 * s, 0.0, 0.18), f"{side}_collar": (0.02 * s, 1.38, 0),
        f"{side}_shoulder": (0.18 * s, 1.40, 0), f"{side}_elbow": (0.45 * s, 1.40, 0),
        f"{side}_wrist": (0.70 * s, 1.40, 0), f"{side}_hand_end": (0.78 * s, 1.40, 0),
    })
P = {k: np.array(v, dtype=float) for k, v in P.items()}

# BVH: (joint, canonical point, parent joint, end-site point or None)
_BVH = [("Hips", "pelvis", None, None), ("Spine", "spine1", "Hips", None), ("Spine1", "spine2", "Spine", None),
        ("Neck", "spine3", "Spine1", None), ("Neck1", "neck", "Neck", None), ("Head", "head", "Neck1", "head_end")]
for side, L in (("left", "Left"), ("right", "Right")):
    _BVH += [(f"{L}UpLeg", f"{side}_hip", "Hips", None), (f"{L}Leg", f"{side}_knee", f"{L}UpLeg", None),
             (f"{L}Foot", f"{side}_ankle", f"{L}Leg", None), (f"{L}ToeBase", f"{side}_toe", f"{L}Foot", f"{side}_toe_end"),
             (f"{L}Shoulder", f"{side}_collar", "Spine1", None), (f"{L}Arm", f"{side}_shoulder", f"{L}Shoulder", None),
             (f"{L}ForeArm", f"{side}_elbow", f"{L}Arm", None), (f"{L}Hand", f"{side}_wrist", f"{L}ForeArm", f"{side}_hand_end")]

# ASF: (bone, parent bone, start point, end point); a bone starts where its parent ends
_ASF = [("lowerback", "root", "pelvis", "spine1"), ("upperback", "lowerback", "spine1", "spine2"),
        ("thorax", "upperback", "spine2", "spine3"), ("lowerneck", "thorax", "spine3", "neck"),
        ("upperneck", "lowerneck", "neck", "head"), ("head", "upperneck", "head", "head_end")]
for side, s in (("left", "l"), ("right", "r")):
    _ASF += [(f"{s}hipjoint", "root", "pelvis", f"{side}_hip"), (f"{s}femur", f"{s}hipjoint", f"{side}_hip", f"{side}_knee"),
             (f"{s}tibia", f"{s}femur", f"{side}_knee", f"{side}_ankle"), (f"{s}foot", f"{s}tibia", f"{side}_ankle", f"{side}_toe"),
             (f"{s}toes", f"{s}foot", f"{side}_toe", f"{side}_toe_end"),
             (f"{s}clavicle", "thorax", "spine3", f"{side}_shoulder"),
             (f"{s}humerus", f"{s}clavicle", f"{side}_shoulder", f"{side}_elbow"),
             (f"{s}radius", f"{s}humerus", f"{side}_elbow", f"{side}_wrist"),
             (f"{s}wrist", f"{s}radius", f"{side}_wrist", f"{side}_hand_end")]


def _motion(frames: int, joints: int):
    """Root translation (frames, 3) in file units and joint angles (frames, joints, 3) in degrees."""
    t = np.arange(frames) / RATE
    root = np.stack([0.02 * np.sin(2 * t), 0.95 + 0.02 * np.sin(4 * np.pi * t), 1.0 * t], -1) / UNIT
    k = np.arange(joints)[None, :, None]
    ang = 8.0 * np.sin(2 * np.pi * t[:, None, None] * (0.5 + 0.1 * k) + np.arange(3)[None, None, :])
    return root, ang


def bvh_lines(frames: int = FRAMES) -> list[str]:
    """The clip as BVH lines; the frame values start at index ``first_frame_index``."""
    out = ["HIERARCHY"]
    children = {}
    for name, _, parent, _ in _BVH:
        children.setdefault(parent, []).append(name)
    info = {name: (pt, parent, end) for name, pt, parent, end in _BVH}

    def emit(name, depth):
        pt, parent, end = info[name]
        ind = "\t" * depth
        off = P[pt] - (P[info[parent][0]] if parent else P[pt])
        out.append(f"{ind}{'ROOT' if parent is None else 'JOINT'} {name}")
        out.append(f"{ind}{{")
        out.append(f"{ind}\tOFFSET " + " ".join(f"{v / UNIT:.5f}" for v in off))
        chans = "Zrotation Yrotation Xrotation"
        out.append(f"{ind}\tCHANNELS " + (f"6 Xposition Yposition Zposition {chans}" if parent is None else f"3 {chans}"))
        for c in children.get(name, []):
            emit(c, depth + 1)
        if end is not None:
            out.extend([f"{ind}\tEnd Site", f"{ind}\t{{",
                        f"{ind}\t\tOFFSET " + " ".join(f"{v / UNIT:.5f}" for v in P[end] - P[pt]), f"{ind}\t}}"])
        out.append(f"{ind}}}")

    emit("Hips", 0)
    out += ["MOTION", f"Frames: {frames}", f"Frame Time: {1 / RATE:.7f}"]
    root, ang = _motion(frames, len(_BVH))
    ang[0] = 0.0                                   # the cgspeed T-pose frame
    for f in range(frames):
        vals = list(root[f]) + list(ang[f].reshape(-1))
        out.append(" ".join(f"{v:.4f}" for v in vals))
    return out


def first_frame_index(lines: list[str]) -> int:
    return next(i for i, l in enumerate(lines) if l.startswith("Frame Time")) + 1


def asf_lines() -> list[str]:
    out = [":version 1.10", ":name SYNTHETIC", ":units", "  mass 1.0", "  length 0.45", "  angle deg",
           ":root", "   order TX TY TZ RX RY RZ", "   axis XYZ", "   position 0 0 0", "   orientation 0 0 0",
           ":bonedata"]
    for k, (name, _, a, b) in enumerate(_ASF, start=1):
        d = P[b] - P[a]
        length = np.linalg.norm(d)
        out += ["  begin", f"     id {k}", f"     name {name}",
                "     direction " + " ".join(f"{v:.6f}" for v in d / length),
                f"     length {length / UNIT:.6f}", "     axis 0 0 0  XYZ", "    dof rx ry rz", "  end"]
    out += [":hierarchy", "  begin"]
    kids = {}
    for name, parent, _, _ in _ASF:
        kids.setdefault(parent, []).append(name)
    out += [f"    {p} {' '.join(c)}" for p, c in kids.items()]
    out.append("  end")
    return out


def amc_lines(frames: int = FRAMES - 1) -> list[str]:
    out = ["#!synthetic", ":FULLY-SPECIFIED", ":DEGREES"]
    root, ang = _motion(frames, len(_ASF))
    for f in range(frames):
        out.append(str(f + 1))
        out.append("root " + " ".join(f"{v:.4f}" for v in list(root[f]) + [0.0, 0.0, 0.0]))
        for k, (name, _, _, _) in enumerate(_ASF):
            out.append(f"{name} " + " ".join(f"{v:.4f}" for v in ang[f, k]))
    return out


def write(path: Path, lines: list[str]) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n")
    return path


def write_clips(folder: Path) -> dict:
    """One clip in both formats under folder: {"bvh": path, "amc": path, "asf": path}."""
    return {"bvh": write(folder / "bvh" / "90_01.bvh", bvh_lines()),
            "asf": write(folder / "asf-amc" / "90" / "90.asf", asf_lines()),
            "amc": write(folder / "asf-amc" / "90" / "90_01.amc", amc_lines())}
