"""Re-rig a BVH without changing its motion: every joint's local frame turned by a constant
rotation A_j, its rotations written in another channel order, position channels added. The
world positions of every joint stay those of the original file; only the numbers that describe
them change (the way another exporter or rig would write the same capture).

Its own rotation algebra (axis matrices, Euler decomposition), independent of geopose's.
"""
from __future__ import annotations

import numpy as np


def axis(a: str, rad):
    c, s = np.cos(rad), np.sin(rad)
    o, z = np.ones_like(c), np.zeros_like(c)
    m = {"x": [[o, z, z], [z, c, -s], [z, s, c]],
         "y": [[c, z, s], [z, o, z], [-s, z, c]],
         "z": [[c, -s, z], [s, c, z], [z, z, o]]}[a]
    return np.moveaxis(np.array(m, dtype=np.float64), (0, 1), (-2, -1))


def compose(order: str, deg):
    """R = R_order[0] R_order[1] R_order[2] of angles (..., 3) in degrees."""
    r = np.deg2rad(deg)
    return axis(order[0], r[..., 0]) @ axis(order[1], r[..., 1]) @ axis(order[2], r[..., 2])


def decompose(order: str, m):
    """Angles (..., 3) in degrees with compose(order, angles) == m (Tait-Bryan orders)."""
    i, j, k = ("xyz".index(c) for c in order)
    s = 1.0 if (j - i) % 3 == 1 else -1.0
    b = np.arcsin(np.clip(s * m[..., i, k], -1, 1))
    a = np.arctan2(-s * m[..., j, k], m[..., k, k])
    c = np.arctan2(-s * m[..., i, j], m[..., i, i])
    out = np.degrees(np.stack([a, b, c], axis=-1))
    assert np.abs(compose(order, out) - m).max() < 1e-9
    return out


def read(text: str):
    """(joints, frame time, values): joints as dicts name, parent, offset, channels, end."""
    lines = text.splitlines()
    toks = []
    m = next(n for n, l in enumerate(lines) if l.strip().upper() == "MOTION")
    for l in lines[:m]:
        toks += l.split()
    joints, stack, i, end_next = [], [], 0, False
    while i < len(toks):
        t = toks[i]
        if t in ("ROOT", "JOINT"):
            joints.append({"name": toks[i + 1], "parent": stack[-1] if stack else -1, "end": None})
            i += 2
        elif t == "End":
            end_next = True
            i += 2
        elif t == "{":
            stack.append("end" if end_next else len(joints) - 1)
            end_next = False
            i += 1
        elif t == "}":
            stack.pop()
            i += 1
        elif t == "OFFSET":
            v = np.array([float(x) for x in toks[i + 1:i + 4]])
            if stack[-1] == "end":
                joints[stack[-2]]["end"] = v
            else:
                joints[stack[-1]]["offset"] = v
            i += 4
        elif t == "CHANNELS":
            n = int(toks[i + 1])
            joints[stack[-1]]["channels"] = toks[i + 2:i + 2 + n]
            i += 2 + n
        else:
            i += 1
    dt = float(lines[m + 2].split(":")[1])
    values = np.array([[float(x) for x in l.split()] for l in lines[m + 3:] if l.strip()])
    return joints, dt, values


def locals_of(joints, values):
    """Per joint: (T, 3, 3) local rotation and (T, 3) local translation."""
    col, out = 0, []
    for j in joints:
        t = np.broadcast_to(j["offset"], (len(values), 3)).copy()
        r = np.broadcast_to(np.eye(3), (len(values), 3, 3)).copy()
        for c in j["channels"]:
            a = c[0].lower()
            if c.lower().endswith("position"):
                t[:, "xyz".index(a)] = values[:, col]
            else:
                r = r @ axis(a, np.deg2rad(values[:, col]))
            col += 1
        out.append((r, t))
    return out


def rerig(text: str, frames_of, order_of, positions_of=lambda name: False) -> str:
    """The same motion with joint frames A_j = frames_of(index, joints) (3x3), rotation channel
    order order_of(name) ("zxy"...), and position channels on the joints positions_of(name) says."""
    joints, dt, values = read(text)
    loc = locals_of(joints, values)
    a = [frames_of(k, joints) for k in range(len(joints))]
    cols, heads = [], []
    for k, j in enumerate(joints):
        ap = a[j["parent"]] if j["parent"] >= 0 else np.eye(3)
        r, t = loc[k]
        r2 = ap.T @ r @ a[k]
        t2 = np.einsum("ab,tb->ta", ap.T, t)
        order = order_of(j["name"])
        ch = []
        if j["parent"] < 0 or positions_of(j["name"]):
            ch += ["Xposition", "Yposition", "Zposition"]
            cols.append(t2)
        cols.append(decompose(order, r2))
        ch += [c.upper() + "rotation" for c in order]
        heads.append((ap.T @ j["offset"], ch, None if j["end"] is None else a[k].T @ j["end"]))
    out = ["HIERARCHY"]
    depth = []
    for k, j in enumerate(joints):
        while depth and depth[-1] != j["parent"]:
            depth.pop()
            out.append("  " * len(depth) + "}")
        pad = "  " * len(depth)
        out.append(pad + ("ROOT " if j["parent"] < 0 else "JOINT ") + j["name"])
        out.append(pad + "{")
        off, ch, end = heads[k]
        out.append(pad + "  OFFSET " + " ".join(f"{v:.9f}" for v in off))
        out.append(pad + f"  CHANNELS {len(ch)} " + " ".join(ch))
        if end is not None:
            out += [pad + "  End Site", pad + "  {", pad + "    OFFSET " + " ".join(f"{v:.9f}" for v in end),
                    pad + "  }"]
        depth.append(k)
    while depth:
        depth.pop()
        out.append("  " * len(depth) + "}")
    data = np.concatenate(cols, axis=1)
    out += ["MOTION", f"Frames: {len(data)}", f"Frame Time: {dt:.9f}"]
    out += [" ".join(f"{v:.9f}" for v in row) for row in data]
    return "\n".join(out) + "\n"
