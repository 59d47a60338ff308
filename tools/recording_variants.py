#!/usr/bin/env python3
"""The same headset session as other setups would record it, to check that the avatar's targets hold
beyond the one real recording they were measured on: `recording_variants.py RECORDING OUT_DIR`
writes OUT_DIR/NAME.csv for each variant below and prints their names.

- turned: the tracking space turned 137 deg about the vertical and moved 3 m (a headset started
  facing elsewhere, somewhere else in the room); the body must not change.
- shorter, taller: the player and every motion scaled about the floor point under the start of the
  session by 0.85 and 1.1 (HMD heights of 1.68 and 2.17 m on the Beat Saber recording).
- noisier: white noise of 1 mm per axis and 0.5 deg on every tracker in every frame (seeded), more
  than current inside-out tracking shows at rest.
- 72hz: resampled to a 72 Hz display clock (positions interpolated, rotations slerped), the
  time stamps uniform.

Reads and writes the geopose-trackers CSV (tracker-formats.md): comment lines are kept, the
columns are written as read; a gzip input is read as such. Uses numpy only."""
import gzip
import sys
from pathlib import Path

import numpy as np

POSE = 22          # t + 3 trackers x (position 3, quaternion 4)


def read(path: Path):
    opener = gzip.open if path.suffix == ".gz" else open
    with opener(path, "rt") as f:
        lines = f.read().splitlines()
    comments = [ln for ln in lines if ln.startswith("#")]
    rows = [ln for ln in lines if ln and not ln.startswith("#")]
    header, body = rows[0], rows[1:]
    data = np.array([[float(v) for v in r.split(",")] for r in body])
    if data.shape[1] < POSE:
        sys.exit(f"{path}: {data.shape[1]} columns, expected at least {POSE}")
    return comments, header, data


def write(path: Path, comments, header, data, note: str):
    with open(path, "w") as f:
        for c in comments:
            f.write(c + "\n")
        f.write(f"# variant: {note}\n")
        f.write(header + "\n")
        for r in data:
            f.write(",".join(f"{v:.6f}" for v in r) + "\n")


def poses(data):
    p = np.stack([data[:, 1 + 7 * s: 4 + 7 * s] for s in range(3)], 1)
    q = np.stack([data[:, 4 + 7 * s: 8 + 7 * s] for s in range(3)], 1)
    return p, q


def with_poses(data, p, q):
    out = data.copy()
    for s in range(3):
        out[:, 1 + 7 * s: 4 + 7 * s] = p[:, s]
        out[:, 4 + 7 * s: 8 + 7 * s] = q[:, s]
    return out


def qmul(a, b):
    ax, ay, az, aw = np.moveaxis(a, -1, 0)
    bx, by, bz, bw = np.moveaxis(b, -1, 0)
    return np.stack([aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz], -1)


def yaw(deg):
    """Quaternion (x, y, z, w) and matrix of a turn about +Y."""
    a = np.radians(deg)
    m = np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]])
    return np.array([0.0, np.sin(a / 2), 0.0, np.cos(a / 2)]), m


def turned(data):
    q0, m = yaw(137.0)
    p, q = poses(data)
    return with_poses(data, p @ m.T + np.array([3.0, 0.0, -2.0]), qmul(np.broadcast_to(q0, q.shape), q))


def scaled(k):
    def f(data):
        p, q = poses(data)
        c = p[0, 0] * np.array([1.0, 0.0, 1.0])          # the floor point under the first HMD pose
        return with_poses(data, c + k * (p - c), q)
    return f


def noisier(data):
    rng = np.random.default_rng(0)
    p, q = poses(data)
    p = p + rng.normal(0.0, 0.001, p.shape)
    axis = rng.normal(size=p.shape)
    axis /= np.linalg.norm(axis, axis=-1, keepdims=True)
    ang = np.radians(rng.normal(0.0, 0.5, p.shape[:-1]))[..., None]
    dq = np.concatenate([axis * np.sin(ang / 2), np.cos(ang / 2)], -1)
    return with_poses(data, p, qmul(dq, q))


def slerp(a, b, u):
    d = np.sum(a * b, -1, keepdims=True)
    b = np.where(d < 0, -b, b)
    d = np.abs(d)
    th = np.arccos(np.clip(d, -1, 1))
    s = np.sin(th)
    wa = np.where(s > 1e-6, np.sin((1 - u) * th) / np.where(s > 1e-6, s, 1), 1 - u)
    wb = np.where(s > 1e-6, np.sin(u * th) / np.where(s > 1e-6, s, 1), u)
    r = wa * a + wb * b
    return r / np.linalg.norm(r, axis=-1, keepdims=True)


def resampled(rate):
    def f(data):
        t = data[:, 0]
        keep = np.concatenate([[True], np.diff(t) > 0])      # repeated time stamps: the first of each
        data, t = data[keep], t[keep]
        tt = np.arange(t[0], t[-1], 1.0 / rate)
        i = np.clip(np.searchsorted(t, tt, side="right") - 1, 0, len(t) - 2)
        u = ((tt - t[i]) / (t[i + 1] - t[i]))[:, None]
        out = data[i] + u * (data[i + 1] - data[i])           # positions (and any tracked flags, rounded below)
        out[:, 0] = tt
        p0, q0 = poses(data[i])
        p1, q1 = poses(data[i + 1])
        out = with_poses(out, p0 + u[:, None] * (p1 - p0), slerp(q0, q1, u[:, None]))
        if out.shape[1] > POSE:
            out[:, POSE:] = np.round(out[:, POSE:])
        return out
    return f


VARIANTS = {
    "turned": (turned, "the tracking space turned 137 deg about the vertical and moved 3 m"),
    "shorter": (scaled(0.85), "the player and the motion scaled by 0.85 about the floor"),
    "taller": (scaled(1.1), "the player and the motion scaled by 1.1 about the floor"),
    "noisier": (noisier, "white tracker noise of 1 mm and 0.5 deg per frame"),
    "72hz": (resampled(72.0), "resampled to 72 Hz"),
}


def write_all(src: Path, out: Path) -> dict:
    """Each variant of the recording src as out/NAME.csv: {name: path}."""
    comments, header, data = read(Path(src))
    out.mkdir(parents=True, exist_ok=True)
    paths = {}
    for name, (f, note) in VARIANTS.items():
        paths[name] = out / f"{name}.csv"
        write(paths[name], comments, header, f(data), note)
    return paths


def main(argv):
    if len(argv) != 3:
        sys.exit(__doc__)
    for name in write_all(Path(argv[1]), Path(argv[2])):
        print(name)


if __name__ == "__main__":
    main(sys.argv)
