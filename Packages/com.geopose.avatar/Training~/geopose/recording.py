"""`recording`: a tracker CSV (the runtime's recording contract, Documentation~/tracker-formats.md) made
from a mocap clip's imaginary trackers, plus its ground truth for the C# replay parity and the demo.

The CSV is in tracking space (Unity axes, metres, seconds, floor y = 0). At rate 60 the timestamps
are exact model ticks; another rate (a headset's 72/90/120 Hz) interpolates the trackers
(positions linearly, rotations by slerp) at that rate.

`HeadsetOptions` turns the clean clip into what a real headset session looks like: a player of
another eye height (the clip scaled), a floor calibrated wrong, irregular frame times, a zero first
frame, a clock stepping backwards, controllers held with a grip offset, tracking lost for a while.
Every choice is written into the truth file's "recording" object so a test can read what to expect.

`arms_from` gives the recording the arms of another clip over the clip's own body (augment.compose_arms,
the training augmentation): fast arm motion over still legs, with its ground truth.
"""
from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

import numpy as np

from . import features as F
from . import geometry as g
from . import metrics as MX
from . import skeleton as sk
from .augment import compose_arms
from .readers import load_motion
from .geometry import slerp
from .outputs import AtomicFiles, check_file, check_folder, plain_name

HEADER = ["t"] + [f"{t}_{c}" for t in sk.TRACKERS for c in ("px", "py", "pz", "qx", "qy", "qz", "qw")] + \
         [f"{t}_tracked" for t in sk.TRACKERS]

# What counts as standing when the eye height of a clip is measured: the HMD moving slower than
# this horizontally (m/s) while the head is within 20 degrees of level (the height calibration's
# condition in the runtime).
STANDING_SPEED = 0.15
LEVEL_SIN = np.sin(np.radians(20.0))
TRACKER_NAMES = {"head": (0,), "left": (1,), "right": (2,), "controllers": (1, 2), "all": (0, 1, 2)}


@dataclass
class HeadsetOptions:
    """How a real headset session differs from the clean clip (all off by default)."""
    eye_height: float | None = None        # scale the clip so its standing eye height is this (m)
    floor_offset: float = 0.0              # the tracking floor lies this far below the real one (m): every y reads this much higher
    time_jitter: float = 0.0               # each stamp moves by up to +- this (s, uniform); poses are sampled at the moved stamp
    zero_first_frame: bool = False         # the first row reports every device at the origin with identity rotation (tracked)
    time_step_back: tuple[float, float] | None = None   # (at s, by s): from time `at` on, the stamps are `by` seconds early
    grip_offset: tuple[float, float] = (0.0, 0.0)       # (cm, deg): controllers held that far off the wrist, tilted that much
    lost: tuple[float, float, str] | None = None        # (at s, for s, head|left|right|controllers|all): tracked = 0, pose frozen
    seed: int = 0
    decimals: int = 6
    truth_positions: bool = True           # False: the truth file holds the recording's facts only (small)

    def __post_init__(self):
        if self.eye_height is not None and not (0.9 <= self.eye_height <= 2.3):
            raise SystemExit(f"recording: --eye-height {self.eye_height} m is outside 0.9-2.3 m")
        if not (0.0 <= self.time_jitter < 0.1):
            raise SystemExit(f"recording: --time-jitter {self.time_jitter} s must be in [0, 0.1)")
        if self.lost is not None and self.lost[2] not in TRACKER_NAMES:
            raise SystemExit(f"recording: --lost tracker '{self.lost[2]}' is not one of {', '.join(TRACKER_NAMES)}")
        if self.seed < 0:
            raise SystemExit(f"recording: --seed {self.seed} must be >= 0")
        if not (3 <= self.decimals <= 9):
            raise SystemExit(f"recording: --decimals {self.decimals} must be 3-9")
        if not abs(self.floor_offset) <= 1.0:                                   # also NaN
            raise SystemExit(f"recording: --floor-offset {self.floor_offset} m must be within +-1 m")
        if self.time_step_back is not None and not (0 <= self.time_step_back[0] < 1e6 and 0 < self.time_step_back[1] <= 60):
            raise SystemExit(f"recording: --time-step-back AT BY {self.time_step_back}: AT must be 0-1e6 s, "
                             f"BY in (0, 60] s")
        cm, deg = self.grip_offset
        if not (abs(cm) <= 30 and abs(deg) <= 180):
            raise SystemExit(f"recording: --grip-offset CM DEG {self.grip_offset}: CM must be within +-30, DEG +-180")
        if self.lost is not None and not (0 <= self.lost[0] < 1e6 and 0 < self.lost[1] < 1e6):
            raise SystemExit(f"recording: --lost AT SECONDS {self.lost[0]} {self.lost[1]}: AT must be 0-1e6 s, "
                             f"SECONDS in (0, 1e6) s")


def _interp(tp, tq, times, fps):
    """Trackers at arbitrary times (s) from per-frame positions (T, 3, 3) and quaternions (T, 3, 4)."""
    u = times * fps
    i0 = np.clip(np.floor(u).astype(int), 0, len(tp) - 1)
    i1 = np.clip(i0 + 1, 0, len(tp) - 1)
    a = np.clip(u - i0, 0.0, 1.0)[:, None, None]
    p = tp[i0] * (1 - a) + tp[i1] * a
    q = slerp(tq[i0], tq[i1], a)   # a (T, 1, 1) broadcasts over the 3 trackers and the 4 components
    return p, q


def standing_eye_height(tp, tr, fps) -> tuple[float, np.ndarray]:
    """The clip's standing eye height and the standing frames: the 90th percentile of the HMD height over
    frames where the player stands still with the head level (upright standing: a slouch later in the
    clip lowers the median, not this). Falls back to the 95th percentile over all frames when the
    clip never stands still for 0.25 s."""
    head = tp[:, 0]
    speed = np.linalg.norm(np.gradient(head[:, [0, 2]], axis=0), axis=1) * fps
    k = max(1, int(round(0.25 * fps)))
    speed = np.convolve(speed, np.ones(k) / k, mode="same")
    level = np.abs(tr[:, 0, 1, 2]) < LEVEL_SIN      # forward (third column) y component
    mask = (speed < STANDING_SPEED) & level
    if mask.sum() < k:
        return float(np.percentile(head[:, 1], 95)), mask
    return float(np.percentile(head[mask, 1], 90)), mask


def _scaled(clip: F.Clip, s: float, floor_offset: float) -> F.Clip:
    """The clip of a player s times as large (about the floor origin), seen through a floor offset."""
    pos = clip.positions * s
    pos[..., 1] += floor_offset
    return replace(clip, positions=pos, offsets=clip.offsets * s)


def scale_for_eye_height(clip: F.Clip, target: float) -> float:
    """The scale that gives the clip this standing eye height (the HMD offset itself does not scale,
    so the relation is affine: solved by a few fixed-point steps to well under a millimetre)."""
    s = 1.0
    for _ in range(6):
        tp, tr = F.trackers(_scaled(clip, s, 0.0))
        e, _ = standing_eye_height(tp, tr, clip.fps)
        if abs(e - target) < 1e-5:
            break
        s *= target / e
    return s


def read_csv(path: Path):
    """A tracker CSV (gzip when it ends in .gz) as (comment lines without their "# ", times (T,),
    positions (T, 3, 3), quaternions (T, 3, 4)); the tracked columns, when present, are not read."""
    import gzip
    with (gzip.open(path, "rt") if path.suffix == ".gz" else open(path)) as fh:
        lines = fh.read().splitlines()
    comments = [ln[1:].strip() for ln in lines if ln.startswith("#")]
    rows = []
    body = [(n, ln) for n, ln in enumerate(lines, 1) if ln and not ln.startswith("#")][1:]   # after the header
    for n, ln in body:
        try:
            rows.append([float(v) for v in ln.split(",")[:22]])
        except ValueError as e:
            raise SystemExit(f"{path}:{n}: {e}") from None
        if len(rows[-1]) != 22:
            raise SystemExit(f"{path}:{n}: {len(rows[-1])} columns, expected at least 22 ({','.join(HEADER[:22])})")
    if not rows:
        raise SystemExit(f"{path}: no tracker rows")
    poses = np.array(rows)[:, 1:].reshape(-1, 3, 7)
    return comments, np.array(rows)[:, 0], poses[..., :3].copy(), poses[..., 3:].copy()


def write_csv(path: Path, times, pos, quat, comment: str, tracked=None, decimals: int = 6):
    n = len(times)
    tracked = np.ones((n, 3)) if tracked is None else tracked
    rows = np.concatenate([times[:, None], np.concatenate([pos, quat], axis=-1).reshape(n, -1), tracked], axis=1)
    fmt = f"{{:.{decimals}f}}"
    with open(path, "w", newline="\n") as fh:
        for line in comment.splitlines():
            fh.write(f"# {line}\n")
        fh.write(",".join(HEADER) + "\n")
        for r in rows:
            vals = [fmt.format(v) for v in r[1:22]]
            vals = [(v[1:] if v.startswith("-") and v.strip("-0.") == "" else v) for v in vals]   # no "-0.0000"
            fh.write(",".join([f"{r[0]:.6f}"] + vals + [str(int(v)) for v in r[22:]]) + "\n")


def headset_session(tp, tq, fps: float, rate: float, o: HeadsetOptions):
    """(stamps, motion times, positions (n, 3, 3), quaternions (n, 3, 4), tracked (n, 3)) of a session at `rate`."""
    rng = np.random.default_rng(o.seed)
    n_src = len(tp)
    if abs(rate - fps) < 1e-6 and o.time_jitter == 0.0:
        times = np.arange(n_src) / fps
        pos, quat = tp.copy(), tq.copy()
    else:
        times = np.arange(0.0, (n_src - 1) / fps, 1.0 / rate)
        if o.time_jitter > 0:
            times[1:] += rng.uniform(-o.time_jitter, o.time_jitter, len(times) - 1)
            times = np.sort(np.clip(times, 0.0, (n_src - 1) / fps))
        pos, quat = _interp(tp, tq, times, fps)
    n = len(times)
    tracked = np.ones((n, 3))
    cm, deg = o.grip_offset
    if cm or deg:
        # The player holds each controller a little off the wrist and tilted: the device pose is the
        # tracker pose moved along its own (0, -1, 1)/sqrt 2 and turned about its own x axis.
        r = g.quat_to_mat(quat[:, 1:])
        d = np.array([0.0, -1.0, 1.0]) / np.sqrt(2.0) * (cm / 100.0)
        pos[:, 1:] += np.einsum("tkij,j->tki", r, d)
        tilt = g.axis_angle(np.array([1.0, 0.0, 0.0]), np.radians(deg))
        quat[:, 1:] = g.mat_to_quat(r @ tilt)
    if o.lost is not None:
        at, dur, which = o.lost
        idx = list(TRACKER_NAMES[which])
        rows = np.nonzero((times >= at) & (times < at + dur))[0]
        if len(rows):
            keep = max(rows[0] - 1, 0)
            pos[rows[:, None], idx] = pos[keep, idx]
            quat[rows[:, None], idx] = quat[keep, idx]
            tracked[rows[:, None], idx] = 0
    stamps = times.copy()
    if o.time_step_back is not None:
        at, by = o.time_step_back
        stamps[times >= at] -= by
    if o.zero_first_frame:
        pos[0] = 0.0
        quat[0] = np.array([0.0, 0.0, 0.0, 1.0])
    return stamps, times, pos, quat, tracked


def write_recording(file: Path, out: Path, seconds: float = 8.0, start: float = 0.0, rate: float = 60.0,
                    model: Path | None = None, name: str = "replay",
                    headset: HeadsetOptions | None = None, warnings: list | None = None,
                    arms_from: Path | None = None, arms_start: float = 0.0) -> list[Path]:
    """The CSV and truth file of ``seconds`` of the clip from ``start`` (with the arms of
    ``arms_from`` from ``arms_start`` s when given). A clip shorter than that gives what it has,
    with a line appended to ``warnings``."""
    o = headset or HeadsetOptions()
    if not (1.0 <= rate <= 1000.0):
        raise SystemExit(f"recording: --rate {rate} Hz must be within 1-1000")
    if not (0 < seconds <= 3600 and 0 <= start < float("inf")):                # also NaN
        raise SystemExit(f"recording: --seconds {seconds} must be in (0, 3600] and --start {start} finite and >= 0")
    plain_name(name, "recording: --name")
    check_folder(out, "recording: --out")
    csv_path, truth_path = check_file(out / f"{name}.csv", "recording:"), check_file(out / f"{name}-truth.json", "recording:")
    if model is not None:
        from .train import model_from_checkpoint
        model_from_checkpoint(model)              # a bad --model stops before the clip is read
    clip = F.canonicalize(load_motion(str(file)))
    f0 = int(round(start * clip.fps))
    last = (clip.frames - 35) / clip.fps          # the latest start that leaves one window
    if f0 > clip.frames - 35:
        raise SystemExit(f"recording: --start {start:g} s is out of range: {file} has {clip.frames} frames at "
                         f"{clip.fps:g} Hz ({clip.frames / clip.fps:.2f} s), so --start must be 0-{max(last, 0):.2f} s "
                         f"(a recording needs at least 35 frames)" if last >= 0 else
                         f"recording: {file} has only {clip.frames} frames at {clip.fps:g} Hz, fewer than the 35 a "
                         f"recording needs")
    n = min(int(round(seconds * clip.fps)), clip.frames - f0)
    if n < 35:
        raise SystemExit(f"recording: --seconds {seconds:g} gives {n} frames at {clip.fps:g} Hz, fewer than the 35 "
                         f"a recording needs")
    if n < int(round(seconds * clip.fps)) and warnings is not None:
        warnings.append(f"recording: --seconds {seconds:g} asked, but {file} has only {n / clip.fps:.2f} s after "
                        f"--start {start:g} s: wrote {n} frames")
    clip = replace(clip, rotations=clip.rotations[f0:f0 + n], positions=clip.positions[f0:f0 + n])
    if arms_from is not None:
        clip = _with_arms_of(clip, Path(arms_from), arms_start)
    tp0, tr0 = F.trackers(clip)
    source_eye, _ = standing_eye_height(tp0, tr0, clip.fps)
    scale = scale_for_eye_height(clip, o.eye_height) if o.eye_height is not None else 1.0
    clip = _scaled(clip, scale, o.floor_offset)
    tp, tr = F.trackers(clip)
    eye, standing = standing_eye_height(tp, tr, clip.fps)
    eye -= o.floor_offset      # above the real floor
    x, y, origin, m = F.features(clip)
    tq = g.mat_to_quat(tr)
    stamps, times, pos, quat, tracked = headset_session(tp, tq, clip.fps, rate, o)
    facts = {"rate_hz": rate, "rows": len(stamps), "eye_height_m": round(eye, 5),
             "floor_offset_m": o.floor_offset, "tracking_eye_height_m": round(eye + o.floor_offset, 5),
             "scale": round(scale, 6), "source_eye_height_m": round(source_eye, 5),
             "standing_seconds": round(float(standing.sum()) / clip.fps, 3),
             "options": {k: v for k, v in asdict(o).items() if k not in ("decimals", "truth_positions")}}
    arms = "" if arms_from is None else (f" with the arms of {Path(arms_from).name} from frame "
                                         f"{int(round(arms_start * clip.fps))}")
    comment = (f"GeoPose tracker recording from {Path(file).name} frames {f0}-{f0 + n} ({n} frames){arms}, {rate:g} Hz, "
               f"Unity tracking space, metres, seconds\n"
               f"player eye height {eye:.3f} m (clip scaled by {scale:.4f}); tracking floor {o.floor_offset:+.3f} m "
               f"below the real one; {json.dumps(facts['options'], separators=(',', ':'))}")
    with AtomicFiles() as files:         # the CSV and its truth file are one pair: both or neither
        write_csv(files.tmp(csv_path), stamps, pos, quat, comment, tracked, o.decimals)
        arms_record = None if arms_from is None else {"source": Path(arms_from).name,
                                                       "start_frame": int(round(arms_start * clip.fps))}
        _write_truth(files.tmp(truth_path), file, f0, n, clip, facts, o, y, origin, m, x, model, arms_record)
        files.commit()
    return [csv_path, truth_path]


def _write_truth(path: Path, file, f0, n, clip, facts, o, y, origin, m, x, model, arms_from=None) -> None:
    truth = {"schema": "offsets [22][3] canonical skeleton of the clip (parent frame, m); positions [frames][22][3] "
                       "ground-truth world positions (tracking space) at the 60 Hz ticks t = i/60 of motion time, which "
                       "is the recording's time unless its clock stepped (recording.options); recording: how the "
                       "session was made (eye_height_m above the real floor, tracking_eye_height_m above the tracking "
                       "floor y = 0); expected: Python's metrics for this recording with the shipped model (windowed: "
                       "first frame repeated to fill the window; streaming: zero state at frame 0; MPJPE and the lower "
                       "body's error root-aligned over 22 and 8 points, all frames; foot sliding as evaluate reports it).",
             "source": Path(file).name, "start_frame": f0, "frames": n,
             "arms_from": arms_from, "rate_hz": clip.fps, "points": list(sk.POINTS),
             "offsets": np.round(clip.offsets, 6).tolist(), "recording": facts}
    if o.truth_positions:
        true_p, _ = F.decode_y(y, origin, m, clip.offsets)
        truth["positions"] = np.round(true_p, 5).tolist()
    if model is not None:
        truth["expected"] = expected_metrics(model, x, y, origin, m, clip.offsets)
    path.write_text(json.dumps(truth))


def _with_arms_of(body: F.Clip, arms_file: Path, start: float) -> F.Clip:
    """The body clip moving the arms of `arms_file` from `start` seconds on, frame for frame."""
    arms = F.canonicalize(load_motion(str(arms_file)))
    a0 = int(round(start * arms.fps))
    if start < 0 or arms.frames - a0 < body.frames:
        raise SystemExit(f"recording: --arms-from {arms_file} has {max(arms.frames - a0, 0)} frames after "
                         f"--arms-start {start} s, the recording needs {body.frames}")
    arms = replace(arms, rotations=arms.rotations[a0:a0 + body.frames], positions=arms.positions[a0:a0 + body.frames])
    xa, ya, _, _ = F.features(arms)
    _, yb, ob, mb = F.features(body)
    return replace(compose_arms(xa, ya, yb, ob, mb, body.offsets), name=body.name, fps=body.fps)


def expected_metrics(model: Path, x, y, origin, m, offsets) -> dict:
    from .inference import network_x, run_streaming, run_windowed
    from .train import model_from_checkpoint
    net = model_from_checkpoint(model)
    x = network_x(net, x, m)
    true_p, true_r = F.decode_y(y, origin, m, offsets)
    res = {}
    for mode, yp in (("windowed", run_windowed(net, x)), ("streaming", run_streaming(net, [x])[0])):
        pp, pr = F.decode_y(yp, origin, m, offsets)
        s = MX.summarize(MX.per_frame(pp, pr, true_p, true_r))
        res[mode] = {"mpjpe_cm": s["mpjpe"], "root_pe_cm": s["root_pe"], "mpjre_deg": s["mpjre"],
                     "lower_pe_cm": s["lower_pe"],
                     # undefined (null) when no foot is ever on the floor
                     "foot_sliding_cm_per_frame": s["foot_sliding"] if np.isfinite(s["foot_sliding"]) else None}
    return res
