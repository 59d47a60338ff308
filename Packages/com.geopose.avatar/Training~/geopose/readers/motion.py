"""SourceMotion: one mocap clip on the canonical 22 points, in Unity space, before any
avatar-frame or local-rotation step (those live in the representation code)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..geometry import axis_angle


@dataclass
class SourceMotion:
    path: str             # the source file
    naming: str           # "cgspeed", "cgspeed-3dsmax", "daz", "asf"
    fps: float            # after resampling (60.0)
    source_fps: float     # from the file (AMC: 120 unless told)
    positions: np.ndarray  # (T, 22, 3) float64, world, Unity space, metres
    rotations: np.ndarray  # (T, 22, 3, 3) float64 global rotations, Unity space (S R S);
    #                        identity = the source's own rest pose (zero channels / zero dofs)
    rest_positions: np.ndarray  # (22, 3) rest pose (zero rotations, root at the origin), Unity, m
    standing_height: float      # metres, from the rest pose (see namings.HEAD_TOP)
    unit_scale: float           # metres per file unit used
    source_frames: int = 0      # frames in the file, before dropping the T-pose and resampling


# --- shared by the readers: rotations, the Unity conversion, the table lookup ----------------

_UNIT = {"x": np.array([1.0, 0.0, 0.0]), "y": np.array([0.0, 1.0, 0.0]), "z": np.array([0.0, 0.0, 1.0])}


def axis_rotation(axis: str, radians: np.ndarray) -> np.ndarray:
    """(..., 3, 3) right-handed rotations about one axis ('x', 'y' or 'z')."""
    return axis_angle(_UNIT[axis.lower()], radians)


def euler_matrix(axes: str, radians: np.ndarray) -> np.ndarray:
    """R = R_axes[0] @ R_axes[1] @ ...: the BVH reading of a CHANNELS list ("ZYX" means
    Rz Ry Rx, i.e. X is applied to a vector first). ``radians`` is (..., len(axes))."""
    radians = np.asarray(radians, dtype=np.float64)
    out = None
    for n, a in enumerate(axes):
        r = axis_rotation(a, radians[..., n])
        out = r if out is None else out @ r
    if out is None:
        out = np.broadcast_to(np.eye(3), radians.shape[:-1] + (3, 3)).copy()
    return out


_S = np.array([1.0, 1.0, -1.0])

HEIGHT_RANGE_M = (1.4, 2.0)  # a plausible standing height; outside it the units are wrong
CHECK_HEIGHT = True


def to_unity_points(p: np.ndarray, scale: float) -> np.ndarray:
    """Right-handed y-up mocap -> Unity (left-handed): p_unity = S p, S = diag(1, 1, -1)."""
    return p * (scale * _S)


def to_unity_rotations(r: np.ndarray) -> np.ndarray:
    """R_unity = S R S."""
    return r * (_S[:, None] * _S[None, :])


def build_motion(path, naming, source_fps, source_frames, names, pos, rot, end, rest_pos,
                 rest_end, unit_scale, target_fps, keep_tpose, height_line=None,
                 height_file=None, table=None, head_top=None):
    """Pick the 22 canonical points from source FK results and finish a SourceMotion.

    pos, end: (T, J, 3), rot: (T, J, 3, 3) in file units, right-handed; end[:, j] is the end of
    joint j's bone (NaN where it has none); rest_*: the same for the rest pose, (J, 3).
    A failed height check names height_file (default: path) at height_line, the file that sets
    the skeleton and units. ``table`` / ``head_top`` replace the naming's own (the automatic
    mapping, readers.automap).
    """
    from . import namings
    from .resample import resample
    from ..errors import MocapError

    index = {n: i for i, n in enumerate(names)}
    table = namings.TABLES[naming] if table is None else table

    def point(entry, P, E, R):
        if isinstance(entry, namings.End):
            i = index[entry.joint]
            return E[..., i, :], (None if R is None else R[..., i, :, :])
        if isinstance(entry, namings.Mid):
            a, b = index[entry.a], index[entry.b]
            return 0.5 * (P[..., a, :] + P[..., b, :]), (None if R is None else R[..., a, :, :])
        if isinstance(entry, namings.Lerp):
            a, b = index[entry.a], index[entry.b]
            return ((1.0 - entry.t) * P[..., a, :] + entry.t * P[..., b, :],
                    None if R is None else R[..., a, :, :])
        i = index[entry]
        return P[..., i, :], (None if R is None else R[..., i, :, :])

    cp, cr, rp = [], [], []
    for c in namings.CANONICAL:
        p, r = point(table[c], pos, end, rot)
        cp.append(p)
        cr.append(r)
        rp.append(point(table[c], rest_pos, rest_end, None)[0])
    positions = to_unity_points(np.stack(cp, axis=1), unit_scale)
    rotations = to_unity_rotations(np.stack(cr, axis=1))
    rest = to_unity_points(np.stack(rp, axis=0), unit_scale)

    top_entry = namings.HEAD_TOP[naming] if head_top is None else head_top
    top, _ = point(top_entry, rest_pos, rest_end, None)
    top_y = top[1] * unit_scale + (0.0 if isinstance(top_entry, namings.End) else namings.HEAD_MARGIN_M)
    pts = np.concatenate([rest_pos, rest_end[np.isfinite(rest_end[:, 1])]], axis=0)
    height = float(top_y - pts[:, 1].min() * unit_scale)
    if CHECK_HEIGHT and not (HEIGHT_RANGE_M[0] <= height <= HEIGHT_RANGE_M[1]):
        raise MocapError(height_file or path, height_line,
                         f"standing height {height:.3f} m with {unit_scale:.6g} m per unit is not "
                         f"in 1.4-2.0 m: wrong units or a broken skeleton")

    if not keep_tpose and naming in namings.TPOSE_FIRST_FRAME and len(positions) > 1:
        positions, rotations = positions[1:], rotations[1:]
    positions, rotations = resample(positions, rotations, source_fps, target_fps)
    return SourceMotion(path=str(path), naming=naming, fps=float(target_fps),
                        source_fps=float(source_fps), positions=positions, rotations=rotations,
                        rest_positions=rest, standing_height=height, unit_scale=float(unit_scale),
                        source_frames=int(source_frames))


# Bounds on what one clip may make the reader allocate. Real clips are at most a few MB of text
# and under a minute; these leave room for long takes while keeping a hostile or mislabelled
# file (a gzip bomb, a Frame Time in milliseconds read as seconds) from exhausting memory.
MAX_TEXT_BYTES = 64 << 20        # decompressed text of one file
MAX_SECONDS = 900.0              # duration of one clip (frames x frame time)
FPS_RANGE = (1.0, 1000.0)        # a plausible capture rate (frame time 1 ms .. 1 s)
MAX_ABS_VALUE = 1e7              # |channel value| in file units (cm, inches, degrees)


def check_rate(path, line, fps, what="rate"):
    """Raise MocapError unless fps is a finite rate in FPS_RANGE."""
    from ..errors import MocapError
    lo, hi = FPS_RANGE
    if not (lo <= fps <= hi):  # also false for NaN
        raise MocapError(path, line, f"{what} {fps:g} Hz is outside {lo:g}-{hi:g} Hz "
                                     f"(frame time {1 / hi:g}-{1 / lo:g} s)")


def check_duration(path, line, frames, fps, target_fps):
    """Raise MocapError when a clip is longer than MAX_SECONDS (bounds the resampled frames)."""
    from ..errors import MocapError
    seconds = (frames - 1) / fps
    if seconds > MAX_SECONDS:
        raise MocapError(path, line, f"{frames:g} frames at {fps:g} Hz last {seconds:.0f} s, longer than "
                                     f"{MAX_SECONDS:.0f} s ({int(MAX_SECONDS * target_fps)} frames at "
                                     f"{target_fps:g} Hz): split the take or check the frame time")


def split_lines(text: str) -> list:
    """Lines as an editor numbers them: broken at LF, CRLF and a lone CR only. str.splitlines also
    breaks at form feeds, vertical tabs and the Latin-1 byte 0x85, which would shift the line
    numbers of every error after one."""
    lines = text.replace("\r\n", "\n").replace("\r", "\n").split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    return lines


def read_text(path) -> str:
    """A text file, plain or gzip-compressed (told apart by its magic bytes), of at most
    MAX_TEXT_BYTES after decompression (a gzip bomb stops there, never in memory). A UTF-8
    byte-order mark is dropped and a UTF-16 file (with its mark, as Windows tools write it) is
    decoded; any other byte is read as Latin-1, so that an error can quote it."""
    import gzip
    import zlib
    from ..errors import MocapError
    import os
    import stat
    packed = False
    try:
        if not stat.S_ISREG(os.stat(path).st_mode):      # a FIFO or a device would block or never end
            raise MocapError(path, None, "cannot read: not a regular file (a folder, FIFO or device)")
        with open(path, "rb") as f:
            packed = f.read(2) == b"\x1f\x8b"
            f.seek(0)
            if packed:
                with gzip.GzipFile(fileobj=f) as g:
                    data = g.read(MAX_TEXT_BYTES + 1)
            else:
                data = f.read(MAX_TEXT_BYTES + 1)
    except (OSError, EOFError, zlib.error) as e:  # EOFError: a truncated .gz; zlib.error: damaged
        raise MocapError(path, None, f"cannot read: {e}") from None
    if len(data) > MAX_TEXT_BYTES:
        raise MocapError(path, None, f"more than {MAX_TEXT_BYTES / 2 ** 20:g} MiB of text"
                                     f"{' after decompression' if packed else ''}: too large for one "
                                     f"clip (split the take)")
    if data.startswith(b"\xef\xbb\xbf"):
        data = data[3:]
    elif data[:2] in (b"\xff\xfe", b"\xfe\xff"):
        try:
            return data.decode("utf-16")
        except UnicodeDecodeError as e:
            raise MocapError(path, None, f"UTF-16 text (it starts with the UTF-16 byte-order mark) that does "
                                         f"not decode: {e.reason} at byte {e.start}") from None
    return data.decode("latin-1")
