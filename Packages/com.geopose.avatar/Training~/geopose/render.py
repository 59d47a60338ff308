"""`render`: PNGs of one clip frame — canonical skeleton, the three imaginary trackers and the
avatar frame's axes, from the front and from the side — to see that the conversion is right."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from . import features as F
from . import skeleton as sk
from .outputs import check_folder
from .readers import load_motion

BONE_COLORS = {"left": "#d9534f", "right": "#3a7bd5", "centre": "#444444"}


def _side(name: str) -> str:
    return "left" if name.startswith("left") else "right" if name.startswith("right") else "centre"


def render_clip(file: Path, out: Path, frame: int = 60) -> list[Path]:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    check_folder(out, "render: --out")
    clip = F.canonicalize(load_motion(str(file)))
    if not 0 <= frame < clip.frames:
        raise SystemExit(f"render: --frame {frame} is out of range: {file} has {clip.frames} frames at "
                         f"{clip.fps:g} Hz, so --frame must be 0-{clip.frames - 1}")
    tp, tr = F.trackers(clip)
    origin, m = F.avatar_frame(tp, tr)
    _, y, _, _ = F.features(clip)
    pos, _ = F.decode_y(y[frame:frame + 1], origin[frame:frame + 1], m[frame:frame + 1], clip.offsets)
    pos = pos[0]
    out.mkdir(parents=True, exist_ok=True)
    # Views in the avatar frame (x right, y up, z forward): front looks along -z_a, side along +x_a.
    rel = (pos - origin[frame]) @ m[frame].T
    trk = (tp[frame] - origin[frame]) @ m[frame].T
    rots = m[frame] @ tr[frame]
    views = {"front": (0, 1, "x_a (right, m)", 1.0), "side": (2, 1, "z_a (forward, m)", 1.0)}
    fig, axes = plt.subplots(1, 2, figsize=(9, 5.5), dpi=110)
    for ax, (view, (h, v, label, _)) in zip(axes, views.items()):
        sign = -1.0 if view == "front" else 1.0      # front view: the subject's right on the viewer's left
        for j in range(1, sk.N_POINTS):
            p = sk.PARENTS[j]
            ax.plot([sign * rel[p, h], sign * rel[j, h]], [rel[p, v], rel[j, v]], color=BONE_COLORS[_side(sk.POINTS[j])], lw=2.5)
        ax.scatter(sign * rel[:, h], rel[:, v], s=10, color="k", zorder=3)
        for s, name in enumerate(sk.TRACKERS):
            ax.scatter(sign * trk[s, h], trk[s, v], s=60, marker="s", color="#f0ad4e", edgecolor="k", zorder=4)
            for axis, col in zip(range(3), ("#d9534f", "#5cb85c", "#3a7bd5")):
                d = rots[s][:, axis] * 0.12
                ax.plot([sign * trk[s, h], sign * (trk[s, h] + d[h])], [trk[s, v], trk[s, v] + d[v]], color=col, lw=1.5)
            ax.annotate(name, (sign * trk[s, h], trk[s, v]), textcoords="offset points", xytext=(6, 6), fontsize=7)
        for axis, col, nm in ((0, "#d9534f", "x_a"), (1, "#5cb85c", "y_a"), (2, "#3a7bd5", "z_a")):
            d = np.eye(3)[axis] * 0.3
            ax.annotate("", xy=(sign * d[h], d[v]), xytext=(0, 0), arrowprops=dict(arrowstyle="->", color=col, lw=2))
            ax.annotate(nm, (sign * d[h], d[v]), fontsize=8, color=col)
        ax.axhline(0, color="#999", lw=0.8)
        ax.set_aspect("equal")
        ax.set_xlim(-1.0, 1.0)
        ax.set_ylim(-0.1, 2.0)
        ax.set_xlabel(("-" if sign < 0 else "") + label)
        ax.set_ylabel("y_a (up, m)")
        ax.set_title(f"{view} view", fontsize=9)
    fig.suptitle(f"{Path(file).name} frame {frame}: skeleton (left red, right blue), trackers (squares, "
                 "axes x red / y green / z blue), avatar frame on the floor", fontsize=8)
    fig.tight_layout()
    path = out / f"{Path(file).name.split('.')[0]}-frame{frame}.png"
    fig.savefig(path)
    plt.close(fig)
    return [path]
