"""`evaluate`: metrics of the trained network against two baselines, in both run modes.

Methods scored on the same frames:
  geopose-streaming  one LSTM step per frame, state carried (the runtime default)
  geopose-windowed   the last 35 frames rerun from a zero state every frame
  baseline-head-world (b)  the same network and training recipe fed head-relative world inputs
  baseline-hung-pelvis (a) no learning: pelvis hung below the HMD at a fixed ratio of its height,
                     facing the avatar frame's heading, every joint in the rest pose
  ...-noisy          the streaming networks fed trackers with white noise and a lag (NOISE), the
                     frame computed from those trackers as the runtime does; scored against the truth
  ...-smoothed       the streaming networks as the runtime's defaults smooth them: the input filter on
                     the trackers they read (INPUT), the output filter on the decoded pose (Smoothing())
  ...-output-smoothed the output filter alone (input smoothing off)
  ...-turned         each clip in a tracking space turned about the vertical (world_turn)
"""
from __future__ import annotations

import json
import sys
from collections import Counter
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import torch

from . import features as F
from . import geometry as g
from . import jsonio
from . import metrics as MX
from . import skeleton as sk
from .augment import tracker_noise
from .dataset import Dataset, prepare
from .constants import RATE_HZ
from .inference import network_x, run_streaming, run_windowed
from .outputs import check_folder, plain_name
from .smoothing import INPUT, INPUT_ON, Smoothing, smooth_pose, smooth_trackers

PAPER = {  # the GeoPose paper's results table (GeoPose, AvatarPoser; CMU and HDM05 test sets)
    "GeoPose (paper)": {"CMU": [7.20, 5.44, 2.47, 3.71], "HDM05": [8.16, 6.92, 2.36, 6.38]},
    "AvatarPoser (paper)": {"CMU": [8.37, 5.93, 2.88, 4.91], "HDM05": [8.05, 6.39, 3.87, 7.58]},
}
HEADLINE = ("mpjpe", "mpjre", "root_pe", "root_re")
AVATARPOSER = ("mpjpe", "mpjre_aa", "root_pe_xyz", "root_re_xyz")
# Targets of the shipped network per test protocol (the streaming network's headline numbers); on
# every protocol the four headline numbers must also beat both baselines.
HELDOUT_TARGETS = {"mpjpe": 7.0, "mpjre": 14.0, "root_pe": 6.0, "root_re": 9.0}
TARGETS = {"heldout": HELDOUT_TARGETS,
           "trials-strict": {"mpjpe": 7.0, "root_pe": 6.0},
           "people": {"mpjpe": 8.0, "mpjre": 15.0, "root_pe": 7.0, "root_re": 12.0},
           "cross-dataset": {}}
PROTOCOL_TITLES = {"people": "held-out people", "trials-strict": "held-out trials (strict)",
                   "cross-dataset": "cross-dataset (HDM05 never trained on)", "heldout": "held-out trials",
                   "paper": "the paper's random chunks"}
# Posture of a frame by the truth's head height over the training subjects' standing eye height:
# upright above the first share, near the floor below the second, crouched between.
POSTURES = (("upright", 0.75), ("crouched", 0.40), ("near the floor", 0.0))
COLUMNS = {
    "mpjpe": "mean joint position error over the 22 points, pelvis subtracted from both (cm)",
    "mpjre": "Eq. 16: mean geodesic angle of the 18 rotation joints' global rotations (deg)",
    "root_pe": "pelvis world position error, Euclidean (cm)",
    "root_re": "pelvis world rotation error, geodesic (deg)",
    "mpjre_aa": "AvatarPoser's evaluation code until early 2023: mean absolute difference of the axis-angle "
                "components of the 17 joints' local rotations (deg)",
    "root_pe_xyz": "pelvis position error per component: the mean of |dx|, |dy|, |dz| (cm)",
    "root_re_xyz": "pelvis rotation error per component: the mean absolute x, y, z component of the axis-angle "
                   "vector of the error rotation R^ R^T (deg)",
    "hand_pe": "wrists, root-aligned (cm)", "upper_pe": "spine, neck, head, arms, root-aligned (cm)",
    "lower_pe": "legs and feet, root-aligned (cm)", "mpjve": "joint velocity error (cm/s)",
    "jitter": "mean jerk of the predicted joints (m/s^3)", "jitter_truth": "the same of the truth (m/s^3)",
    "foot_sliding": "horizontal foot motion while within 5 cm of the floor (cm/frame)",
    "floor_penetration": "depth of the lowest foot point below the floor (cm)",
}


def add_arguments(s):
    s.add_argument("--data", help="mocap folder (prepared into --dataset when that is missing or stale)")
    s.add_argument("--dataset", help="prepared dataset folder (default: <report>/../dataset cache)")
    s.add_argument("--model", required=True, help="GeoPose checkpoint (.pt)")
    s.add_argument("--head-world", help="checkpoint of baseline (b), trained on head-relative world inputs")
    from .splits import split_names
    s.add_argument("--split", default="paper", choices=split_names() + ["all"])
    s.add_argument("--report", required=True, help="folder for report.json, report.md and plots")
    s.add_argument("--plot-clip", help="clip (manifest name) for the error-over-time plot")
    s.add_argument("--command", help="the command line to print in the report (default: this one)")
    s.add_argument("--tag", default="", help="suffix of the report's file names (report-<split>-<tag>.md)")
    s.add_argument("--note", default="", help="a paragraph printed under the report's title")
    s.add_argument("--streaming-only", action="store_true", help="skip the windowed runs (quick comparisons)")


def hung_pelvis_ratio(ds: Dataset, segs) -> float:
    """Pelvis height / HMD height on the training side (the only 'fitted' number of baseline a)."""
    idx = np.concatenate([np.arange(ds.starts[c] + s, ds.starts[c] + e) for c, s, e in segs])
    return float(np.median(ds.y[idx, 1] / np.maximum(ds.x[idx, 1], 1e-3)))


def baseline_hung(x, ratio):
    """Y of baseline (a) from X alone: pelvis below the HMD at ratio x HMD height, all rest pose."""
    y = np.zeros((len(x), sk.Y_DIM), dtype=np.float32)
    y[:, 0] = x[:, 0]
    y[:, 1] = ratio * x[:, 1]
    y[:, 2] = x[:, 2]
    ident = g.sixd_encode(np.eye(3))
    y[:, 3:9] = ident
    y[:, 9:] = np.tile(ident, sk.N_ROT - 1)
    return y


# The streaming networks once more as the runtime shows them (the -smoothed rows): with the
# pipeline's defaults, its input filter on the trackers the network reads (INPUT, when INPUT_ON) and
# its output filter on the decoded pose, before the rig solve (which these metrics leave out); the
# -output-smoothed rows with the output filter alone. Row -> its output filter.
SMOOTHED = {k: Smoothing() for k in (
    "geopose-streaming-smoothed", "geopose-streaming-output-smoothed", "baseline-head-world-streaming-smoothed",
    "geopose-streaming-noisy-smoothed", "geopose-streaming-noisy-output-smoothed",
    "baseline-head-world-streaming-noisy-smoothed")}
ORDER = ("geopose-streaming", "geopose-windowed", "geopose-streaming-smoothed", "geopose-streaming-output-smoothed",
         "geopose-streaming-noisy", "geopose-streaming-noisy-smoothed", "geopose-streaming-noisy-output-smoothed",
         "baseline-head-world-streaming", "baseline-head-world-windowed",
         "baseline-head-world-streaming-smoothed", "baseline-head-world-streaming-noisy",
         "baseline-head-world-streaming-noisy-smoothed", "geopose-streaming-turned",
         "baseline-head-world-streaming-turned", "baseline-hung-pelvis")


@dataclass(frozen=True)
class Noise:
    """Tracker error of the -noisy rows: per-frame white noise of 5 mm per axis and 1 deg on every
    tracker, more than the shipped network's training augmentation (3 mm, 1 deg), and inputs that
    arrive 2 frames (33 ms at 60 Hz) after the truth they are scored against, a tracking-to-display
    delay that no pose prediction hides. The same draw (seeded per clip) feeds both networks."""
    m: float = 0.005
    deg: float = 1.0
    lag_frames: int = 2
    seed: int = 0


def noisy_trackers(x, origin, m, clip: int, noise: Noise = Noise()):
    """World tracker positions (T, 3, 3) and rotations (T, 3, 3, 3) of a clip's stored X as noisy,
    lagged trackers report them: frame t shows the trackers of frame t - lag (the first frame held)."""
    tp, tr = F.decode_trackers(x, origin, m)
    gen = torch.Generator().manual_seed(noise.seed * 100003 + clip)
    p, r = tracker_noise(torch.from_numpy(tp).float(), torch.from_numpy(tr).float(), noise.m, noise.deg, gen)
    idx = np.maximum(np.arange(len(tp)) - noise.lag_frames, 0)
    return p.numpy()[idx], r.numpy()[idx]


def tracker_inputs(p, r, head_world: bool, presmooth: Smoothing | None = None):
    """(X, origin, M) that the runtime computes from world trackers (T, 3, 3) and (T, 3, 3, 3):
    through the input filter when presmooth is given, then the avatar frame (or baseline b's
    head-world frame) taken from those trackers."""
    if presmooth is not None:
        p, r = smooth_trackers(p, r, 1.0 / RATE_HZ, presmooth)
    o2, m2 = F.head_world_frame(p) if head_world else F.avatar_frame(p, r)
    return F.encode_x(p, r, o2, m2).astype(np.float32), o2, m2


def noisy_inputs(x, origin, m, clip: int, head_world: bool, noise: Noise = Noise(),
                 presmooth: Smoothing | None = None):
    """tracker_inputs of noisy_trackers: the frame is taken from the noisy trackers too."""
    p, r = noisy_trackers(x, origin, m, clip, noise)
    return tracker_inputs(p, r, head_world, presmooth)


def clean_inputs(x, origin, m, head_world: bool, presmooth: Smoothing | None = None):
    """tracker_inputs of a clip's stored trackers."""
    return tracker_inputs(*F.decode_trackers(x, origin, m), head_world, presmooth)


def world_turn(clip: int, seed: int = 0) -> np.ndarray:
    """The -turned rows' turn about the vertical (3, 3), drawn per clip. A mocap room has a front
    (most CMU subjects face -Z, every ReActIdle person faces the camera); a headset's tracking space
    has none: its axes face wherever the headset was started or recentred. The avatar frame cannot
    see such a turn, head-relative world inputs can, and a network trained on them learns the room."""
    angle = np.random.default_rng([seed, clip]).uniform(-np.pi, np.pi)
    return g.rot_y(angle)


def turned_inputs(x, origin, m, turn: np.ndarray, head_world: bool):
    """(X, origin, M) of a clip's stored trackers in a world turned by turn, with origin and M
    carried back so that decoding lands in the clip's own world: decode gives turn^T (M^T y + a)."""
    tp, tr = F.decode_trackers(x, origin, m)
    xt, o, mt = tracker_inputs(tp @ turn.T, turn @ tr, head_world)
    return xt, o @ turn, mt @ turn


def evaluate(ds: Dataset, model_path: Path, split: str, head_world: Path | None = None, log=print,
             windowed: bool = True, noisy: bool = True) -> dict:
    from .train import model_from_checkpoint
    net = model_from_checkpoint(model_path)
    net_b = model_from_checkpoint(head_world) if head_world else None
    segs = ds.segments(split, "test") if split != "all" else ds.segments("all", "")
    require_test_frames(ds, split, segs)
    train_side = ds.segments(split, "train") if split != "all" else segs
    ratio = hung_pelvis_ratio(ds, train_side)
    by_clip: dict = {}
    for c, s, e in segs:
        by_clip.setdefault(c, []).append((s, e))
    clips = sorted(by_clip)
    t0 = time.time()
    sl_of = [slice(ds.starts[c], ds.starts[c + 1]) for c in clips]
    stream = run_streaming(net, [network_x(net, ds.x[sl], ds.m[sl]) for sl in sl_of])
    require_finite_predictions(str(model_path), stream, clips, ds)

    def run(network, name, inputs):
        y = run_streaming(network, [network_x(network, x, m) for x, _, m in inputs])
        require_finite_predictions(name, y, clips, ds)
        return y
    # The runtime's defaults: its input filter (when on by default) on the trackers the network and
    # its frame read, then the output filter on the decoded pose (SMOOTHED).
    pre = INPUT if INPUT_ON else None
    sm = [clean_inputs(ds.x[sl], ds.origin[sl], ds.m[sl], False, pre) for sl in sl_of]
    stream_s = run(net, str(model_path), sm)
    turned_a = [turned_inputs(ds.x[sl], ds.origin[sl], ds.m[sl], world_turn(c), False) for c, sl in zip(clips, sl_of)]
    stream_t = run(net, str(model_path), turned_a)
    if noisy:
        nz = [noisy_inputs(ds.x[sl], ds.origin[sl], ds.m[sl], c, False) for c, sl in zip(clips, sl_of)]
        stream_n = run(net, str(model_path), nz)
        nzs = [noisy_inputs(ds.x[sl], ds.origin[sl], ds.m[sl], c, False, presmooth=pre) for c, sl in zip(clips, sl_of)]
        stream_ns = run(net, str(model_path), nzs)
    if net_b is not None:
        xb = [clean_inputs(ds.x[sl], ds.origin[sl], ds.m[sl], True) for sl in sl_of]
        stream_b = run(net_b, str(head_world), xb)
        smb = [clean_inputs(ds.x[sl], ds.origin[sl], ds.m[sl], True, pre) for sl in sl_of]
        stream_bs = run(net_b, str(head_world), smb)
        if noisy:
            nzb = [noisy_inputs(ds.x[sl], ds.origin[sl], ds.m[sl], c, True) for c, sl in zip(clips, sl_of)]
            stream_bn = run(net_b, str(head_world), nzb)
            nzbs = [noisy_inputs(ds.x[sl], ds.origin[sl], ds.m[sl], c, True, presmooth=pre) for c, sl in zip(clips, sl_of)]
            stream_bns = run(net_b, str(head_world), nzbs)
        turned = [turned_inputs(ds.x[sl], ds.origin[sl], ds.m[sl], world_turn(c), True) for c, sl in zip(clips, sl_of)]
        stream_bt = run(net_b, str(head_world), turned)
    series = {k: [] for k in ORDER}
    meta = {"dataset": [], "category": [], "clip": [], "posture": []}
    standing = ds.standing_hmd_height()
    for i, c in enumerate(clips):
        frames = np.concatenate([np.arange(s, e) for s, e in by_clip[c]])
        sl = slice(ds.starts[c], ds.starts[c + 1])
        x, y, origin, m, off = ds.x[sl], ds.y[sl], ds.origin[sl], ds.m[sl], ds.offsets[c]
        o, mm = origin[frames], m[frames]
        true_p, true_r = F.decode_y(y[frames], o, mm, off)
        def at(y, inputs):
            return y[i][frames], inputs[i][1][frames], inputs[i][2][frames]
        preds = {"geopose-streaming": (stream[i][frames], o, mm),
                 "geopose-streaming-smoothed": at(stream_s, sm),
                 "geopose-streaming-turned": at(stream_t, turned_a),
                 "baseline-hung-pelvis": (baseline_hung(x[frames], ratio), o, mm)}
        preds["geopose-streaming-output-smoothed"] = preds["geopose-streaming"]
        if windowed:
            preds["geopose-windowed"] = (run_windowed(net, network_x(net, x, m), frames), o, mm)
        if noisy:
            preds["geopose-streaming-noisy"] = preds["geopose-streaming-noisy-output-smoothed"] = at(stream_n, nz)
            preds["geopose-streaming-noisy-smoothed"] = at(stream_ns, nzs)
        if net_b is not None:
            preds["baseline-head-world-streaming"] = at(stream_b, xb)
            preds["baseline-head-world-streaming-smoothed"] = at(stream_bs, smb)
            if windowed:
                preds["baseline-head-world-windowed"] = (run_windowed(net_b, xb[i][0], frames), xb[i][1][frames],
                                                         xb[i][2][frames])
            preds["baseline-head-world-streaming-turned"] = at(stream_bt, turned)
            if noisy:
                preds["baseline-head-world-streaming-noisy"] = at(stream_bn, nzb)
                preds["baseline-head-world-streaming-noisy-smoothed"] = at(stream_bns, nzbs)
        # Score each contiguous test segment on its own: the paper split's test chunks of a clip are
        # separated by training frames, and velocity, jerk and sliding must not difference across them.
        bounds = np.cumsum([0] + [e - s for s, e in by_clip[c]])
        for k, (yp, oo, mmm) in preds.items():
            pp, pr = F.decode_y(yp, oo, mmm, off)
            for a, b in zip(bounds[:-1], bounds[1:]):
                sp, sr = (smooth_pose(pp[a:b], pr[a:b], off, 1.0 / RATE_HZ, SMOOTHED[k]) if k in SMOOTHED
                          else (pp[a:b], pr[a:b]))
                series[k].append(MX.per_frame(sp, sr, true_p[a:b], true_r[a:b]))
        info = ds.clips[c]
        meta["dataset"] += [info["dataset"]] * len(frames)
        meta["category"] += [info["category"]] * len(frames)
        meta["clip"] += [info["clip"]] * len(frames)
        meta["posture"] += list(posture_of(true_p[:, sk.INDEX["head"], 1] / standing))
    log(f"evaluated {sum(len(v) for v in by_clip.values())} segments of {len(clips)} clips in {time.time() - t0:.0f} s")
    joined = {k: {m: np.concatenate([d[m] for d in series[k]]) for m in series[k][0]} for k in ORDER if series[k]}
    ds_arr, cat_arr, pos_arr = np.array(meta["dataset"]), np.array(meta["category"]), np.array(meta["posture"])
    result = {"split": split, "frames": int(len(ds_arr)), "clips": len(clips), "hung_pelvis_ratio": ratio,
              "methods": {}}
    for k, ser in joined.items():
        r = {"all": MX.summarize(ser)}
        r["per_dataset"] = {d: MX.summarize(ser, ds_arr == d) for d in sorted(set(ds_arr))}
        r["per_category"] = {cat: MX.summarize(ser, cat_arr == cat) for cat in sorted(set(cat_arr))}
        r["per_posture"] = {p: MX.summarize(ser, pos_arr == p) for p, _ in POSTURES if (pos_arr == p).any()}
        result["methods"][k] = r
    result["_series"] = joined
    result["_meta"] = meta
    return result


def posture_of(height_share: np.ndarray) -> np.ndarray:
    """POSTURES' name of each frame from its head height as a share of the standing eye height."""
    out = np.full(len(height_share), POSTURES[-1][0], dtype=object)
    for name, above in reversed(POSTURES[:-1]):
        out[height_share >= above] = name
    return out


def check_held_out(ds: Dataset, model_path: Path, split: str) -> None:
    """SystemExit when a test frame of `split` lies on the training side of the split the network was
    trained on: a report may only call frames held out that the network never saw."""
    if split == "all":
        return
    from .train import load_checkpoint
    state = load_checkpoint(model_path)
    trained = state["config"].get("split", "paper")
    names = (state.get("data") or {}).get("train_trials")
    if names:      # shipped with the trials it trained on (`geopose ship --dataset`)
        names = set(names)
        seen = {c for c, info in enumerate(ds.clips) if f"{info['dataset']}/{info['trial']}" in names}
    elif trained == split:
        return
    else:
        seen = {c for c, _, _ in ds.segments(trained, "train")}
    overlap = sorted({ds.clips[c]["clip"] for c, _, _ in ds.segments(split, "test") if c in seen})
    if overlap:
        raise SystemExit(f"evaluate: {model_path} was trained on split '{trained}', whose training side holds "
                         f"{len(overlap)} test clip(s) of split '{split}' (e.g. {overlap[0]}): not held out")


def per_joint_errors(ds: Dataset, model_path: Path, split: str) -> dict:
    """The streaming network's error per joint on the split, over all test frames and per dataset:
    {"all" | dataset: {"position": root-aligned position error per point (22,) cm (the pelvis NaN),
    "rotation": geodesic angle of each of the 18 global rotations (18,) deg}}. Their means over the
    joints are the headline MPJPE and MPJRE, the pelvis rotation the rootRE."""
    from .train import model_from_checkpoint
    net = model_from_checkpoint(model_path)
    segs = ds.segments(split, "test") if split != "all" else ds.segments("all", "")
    by_clip: dict = {}
    for c, s, e in segs:
        by_clip.setdefault(c, []).append((s, e))
    clips = sorted(by_clip)
    sl_of = [slice(ds.starts[c], ds.starts[c + 1]) for c in clips]
    stream = run_streaming(net, [network_x(net, ds.x[sl], ds.m[sl]) for sl in sl_of])
    pos, rot = {}, {}
    for i, (c, sl) in enumerate(zip(clips, sl_of)):
        frames = np.concatenate([np.arange(s, e) for s, e in by_clip[c]])
        o, mm = ds.origin[sl][frames], ds.m[sl][frames]
        tp, tr = F.decode_y(ds.y[sl][frames], o, mm, ds.offsets[c])
        pp, pr = F.decode_y(stream[i][frames], o, mm, ds.offsets[c])
        for key in ("all", ds.clips[c]["dataset"]):
            pos.setdefault(key, []).append(np.linalg.norm((pp - pp[:, :1]) - (tp - tp[:, :1]), axis=-1) * 100)
            rot.setdefault(key, []).append(np.degrees(g.angle_between(pr, tr)))
    out = {}
    for key in pos:
        e = np.concatenate(pos[key]).mean(axis=0)
        e[0] = np.nan          # root-aligned: the pelvis error is zero by construction
        out[key] = {"position": e, "rotation": np.concatenate(rot[key]).mean(axis=0)}
    return out


def write_report(result: dict, folder: Path, command: str, ds: Dataset, model_path: Path, plot_clip=None,
                 tag: str = "", note: str = ""):
    folder.mkdir(parents=True, exist_ok=True)
    name = result["split"] + (f"-{tag}" if tag else "")
    series, meta = result.pop("_series"), result.pop("_meta")
    result["command"] = command
    pj = per_joint_errors(ds, model_path, result["split"])
    result["methods"]["geopose-streaming"]["per_joint"] = {
        d: {"position_cm": dict(zip(sk.POINTS, v["position"].tolist())),
            "rotation_deg": dict(zip(sk.JOINTS, v["rotation"].tolist()))} for d, v in pj.items()}
    (folder / f"report-{name}.json").write_text(jsonio.dumps_report(result, indent=1))  # undefined -> null
    plots = _plots(result, series, meta, folder, pj["all"], plot_clip, name)
    md = [f"# GeoPose evaluation — split `{result['split']}`" + (f" ({tag})" if tag else ""), "", note, "",
          "Produced by:", "", "```", command, "```", "",
          f"{result['frames']} test frames from {result['clips']} clips (60 Hz). Columns:", ""]
    md += [f"- `{k}`: {v}" for k, v in COLUMNS.items()] + [""]
    md += ["## Headline (the paper's definitions, Eq. 16)", "",
           "| method | data | MPJPE cm | MPJRE deg | rootPE cm | rootRE deg |", "|---|---|---|---|---|---|"]
    for k, r in result["methods"].items():
        for d, v in [("all", r["all"])] + list(r["per_dataset"].items()):
            md.append(f"| {k} | {d} | " + " | ".join(f"{v[m]:.2f}" for m in HEADLINE) + " |")
    md += ["", "## MPJRE as AvatarPoser's code computed it, root errors per component", "",
           "| method | data | MPJPE cm | MPJRE (axis-angle components) deg | rootPE per component cm | rootRE per component deg |",
           "|---|---|---|---|---|---|"]
    for k, r in result["methods"].items():
        for d, v in [("all", r["all"])] + list(r["per_dataset"].items()):
            md.append(f"| {k} | {d} | " + " | ".join(f"{v[m]:.2f}" for m in AVATARPOSER) + " |")
    if result["split"] == "paper":
        md += ["", "The paper's own numbers (its Table; which MPJRE definition its AvatarPoser run used is "
               "not stated, see the targets below):", "",
               "| method | data | MPJPE cm | MPJRE deg | rootPE cm | rootRE deg |", "|---|---|---|---|---|---|"]
        for k, rows in PAPER.items():
            for d, v in rows.items():
                md.append(f"| {k} | {d} | " + " | ".join(f"{x:.2f}" for x in v) + " |")
    main = "geopose-streaming"
    if result["split"] == "paper" and "CMU" in result["methods"][main]["per_dataset"]:
        ours = result["methods"][main]["per_dataset"]["CMU"]
        md += ["", "## Targets: the paper's CMU numbers", "",
               "| metric | target | ours, Eq. 16 | met | ours, AvatarPoser's MPJRE; root errors per component | met |", "|---|---|---|---|---|---|"]
        for m, m2, t in zip(HEADLINE, AVATARPOSER, PAPER["GeoPose (paper)"]["CMU"]):
            md.append(f"| {m} | <= {t:.2f} | {ours[m]:.2f} | {'yes' if ours[m] <= t else 'no'} | "
                      f"{ours[m2]:.2f} | {'yes' if ours[m2] <= t else 'no'} |")
    if result["split"] in TARGETS:
        ours = result["methods"][main]["all"]
        targets = TARGETS[result["split"]]
        if targets:
            md += ["", f"## Targets on {PROTOCOL_TITLES[result['split']]}", "",
                   "| metric | target | geopose-streaming | met |", "|---|---|---|---|"]
        for m, t in targets.items():
            md.append(f"| {m} | <= {t:.2f} | {ours[m]:.2f} | {'yes' if ours[m] <= t else 'no'} |")
        for title, mine, base in [
                ("Better than both baselines, raw network output (lower is better; `jitter_truth` is not a "
                 "method's property):", main, ("baseline-head-world-streaming", "baseline-hung-pelvis")),
                ("The same as the runtime shows it: both networks through the pipeline's one-euro smoothing "
                 "(its defaults), the no-learning baseline as it is:", "geopose-streaming-smoothed",
                 ("baseline-head-world-streaming-smoothed", "baseline-hung-pelvis")),
                ("Each clip in a tracking space turned about the vertical (`evaluate.world_turn`, the -turned "
                 "rows): the avatar frame does not see the turn, head-relative world inputs lose the "
                 "capture room's front:", "geopose-streaming-turned",
                 ("baseline-head-world-streaming-turned", "baseline-hung-pelvis"))]:
            if mine not in result["methods"]:
                continue
            ours = result["methods"][mine]["all"]
            base = [k for k in base if k in result["methods"]]
            md += ["", title, "", f"| metric | {mine} | " + " | ".join(base) + " | better than all |",
                   "|---|---|" + "---|" * len(base) + "---|"]
            for m in MX.UNITS:
                if m == "jitter_truth":
                    continue
                vals = [result["methods"][b]["all"][m] for b in base]
                md.append(f"| {m} | {ours[m]:.2f} | " + " | ".join(f"{v:.2f}" for v in vals) + " | "
                          f"{'yes' if all(ours[m] < v for v in vals) else 'no'} |")
    md += ["", "## All metrics (all test frames)", "",
           "| method | " + " | ".join(f"{m} ({MX.UNITS[m]})" for m in MX.UNITS) + " |",
           "|---|" + "---|" * len(MX.UNITS)]
    for k, r in result["methods"].items():
        md.append(f"| {k} | " + " | ".join(f"{r['all'][m]:.2f}" for m in MX.UNITS) + " |")
    main = "geopose-streaming"
    md += ["", f"## Per category ({main})", "", "| category | frames | MPJPE cm | MPJRE deg | rootPE cm | rootRE deg | lower PE cm |",
           "|---|---|---|---|---|---|---|"]
    cats = np.array(meta["category"])
    for cat, v in result["methods"][main]["per_category"].items():
        md.append(f"| {cat} | {int((cats == cat).sum())} | " + " | ".join(f"{v[m]:.2f}" for m in HEADLINE + ("lower_pe",)) + " |")
    md += ["", f"## Per posture ({main} and the baselines; head height over the standing eye height: upright "
           f">= {POSTURES[0][1]:.2f}, crouched >= {POSTURES[1][1]:.2f}, near the floor below)", "",
           "| posture | method | frames | MPJPE cm | MPJRE deg | rootPE cm | rootRE deg | lower PE cm |",
           "|---|---|---|---|---|---|---|---|"]
    postures = np.array(meta["posture"])
    for p, _ in POSTURES:
        for k in (main, "baseline-head-world-streaming", "baseline-hung-pelvis"):
            v = result["methods"].get(k, {}).get("per_posture", {}).get(p)
            if v:
                md.append(f"| {p} | {k} | {int((postures == p).sum())} | "
                          + " | ".join(f"{v[m]:.2f}" for m in HEADLINE + ("lower_pe",)) + " |")
    per_joint = result["methods"][main]["per_joint"]
    data = ["all"] + [d for d in per_joint if d != "all"]
    md += ["", f"## Per joint ({main}: global rotation error deg, its mean over the {sk.N_ROT} joints is MPJRE; "
           "root-aligned position error cm)", "",
           "| joint | " + " | ".join(f"rotation {d}" for d in data) + " | position all |",
           "|---|" + "---|" * (len(data) + 1)]
    for j in sk.JOINTS:
        pe = per_joint["all"]["position_cm"][j]
        md.append(f"| {j} | " + " | ".join(f"{per_joint[d]['rotation_deg'][j]:.2f}" for d in data)
                  + (" | - |" if j == "pelvis" else f" | {pe:.2f} |"))
    md += ["", "## Plots", ""] + [f"![{p.stem}]({p.name})" for p in plots]
    (folder / f"report-{name}.md").write_text("\n".join(md) + "\n")
    return folder / f"report-{name}.md"


def _plots(result, series, meta, folder: Path, pj: dict, plot_clip, name):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    out = []
    split = result["split"]
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11, 3.4), dpi=110, gridspec_kw={"width_ratios": [22, 18]})
    ax.bar(range(sk.N_POINTS), np.nan_to_num(pj["position"]), color="#3a7bd5")
    ax.set_xticks(range(sk.N_POINTS))
    ax.set_xticklabels(sk.POINTS, rotation=70, fontsize=7)
    ax.set_ylabel("root-aligned position error (cm)")
    ax.set_title(f"GeoPose streaming: position error per point ({split} split)", fontsize=9)
    ax2.bar(range(sk.N_ROT), pj["rotation"], color="#d5823a")
    ax2.set_xticks(range(sk.N_ROT))
    ax2.set_xticklabels(sk.JOINTS, rotation=70, fontsize=7)
    ax2.set_ylabel("global rotation error (deg)")
    ax2.set_title("rotation error per joint (its mean is MPJRE)", fontsize=9)
    fig.tight_layout()
    p = folder / f"per-joint-{name}.png"
    fig.savefig(p)
    plt.close(fig)
    out.append(p)
    clips = np.array(meta["clip"])
    clip_name = plot_clip if plot_clip in set(clips) else max(set(clips), key=lambda c: (clips == c).sum())
    sel = clips == clip_name
    fig, ax = plt.subplots(figsize=(8, 3.2), dpi=110)
    for k in ("geopose-streaming", "geopose-windowed", "baseline-head-world-streaming", "baseline-hung-pelvis"):
        if k in series:
            ax.plot(series[k]["mpjpe"][sel], label=k, lw=1)
    ax.set_xlabel("test frame of the clip (60 Hz)")
    ax.set_ylabel("MPJPE (cm)")
    ax.set_title(f"Error over time: {clip_name}", fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    p = folder / f"over-time-{name}.png"
    fig.savefig(p)
    plt.close(fig)
    out.append(p)
    return out


def require_test_frames(ds: Dataset, split: str, segs) -> None:
    """SystemExit when the split's test side holds no frame: there is nothing to score, and a
    report of no methods must not be written."""
    if sum(e - s for _, s, e in segs) <= 0:
        raise SystemExit(f"evaluate: split '{split}' of the dataset {ds.folder} has no test frames "
                         f"({len(ds.clips)} clip(s)): nothing to score (use --split all, or a dataset with more trials)")


def require_finite_predictions(name: str, preds: list, clips: list, ds: Dataset) -> None:
    """SystemExit naming the first clip on which a network's output is not finite: a NaN 6D
    decodes to a fixed, plausible-looking rotation, so it must stop here, not reach a metric."""
    for c, y in zip(clips, preds):
        if not np.isfinite(y).all():
            raise SystemExit(f"evaluate: {name} gives non-finite output on clip {ds.clips[c]['clip']}: "
                             f"refusing to score it")


def main(a) -> int:
    from .train import model_from_checkpoint
    for p in (a.model, a.head_world):   # a missing, unsafe or non-finite network stops before any data is read
        if p:
            model_from_checkpoint(Path(p))
    if a.tag:
        plain_name(a.tag, "evaluate: --tag")
    report = check_folder(Path(a.report), "evaluate: --report")
    dataset = Path(a.dataset) if a.dataset else report.parent / "dataset"
    if a.data:
        s = prepare(Path(a.data), dataset)
        if s["skipped"]:
            print(f"skipped {len(s['skipped'])} clips that failed to load:", file=sys.stderr)
            for r in s["skipped"]:
                print("  " + r["reason"], file=sys.stderr)
    ds = Dataset.load(dataset)
    if a.plot_clip:
        test = sorted({ds.clips[c]["clip"] for c, _, _ in
                       (ds.segments(a.split, "test") if a.split != "all" else ds.segments("all", ""))})
        if a.plot_clip not in test:
            raise SystemExit(f"evaluate: --plot-clip {a.plot_clip!r} is not a test clip of split '{a.split}' in "
                             f"{dataset} (manifest.tsv names the clips; {len(test)} on the test side"
                             + (f", e.g. {test[0]!r})" if test else ")"))
    for p in (a.model, a.head_world):
        if p:
            check_held_out(ds, Path(p), a.split)
    res = evaluate(ds, Path(a.model), a.split, Path(a.head_world) if a.head_world else None,
                   windowed=not a.streaming_only)
    cmd = a.command or "python3 -m geopose " + " ".join(sys.argv[1:])
    path = write_report(res, report, cmd, ds, Path(a.model), a.plot_clip, a.tag, a.note)
    for k, r in res["methods"].items():
        print(f"{k:32s} " + "  ".join(f"{m} {r['all'][m]:.2f}" for m in HEADLINE))
    print(path)
    return 0


def per_dataset_table(rows: list) -> list:
    """Markdown lines of the test side per dataset, [(recipe, {dataset: summary})]: the four headline
    numbers in one cell per dataset; nothing when the test side holds one dataset only."""
    datasets = sorted({d for _, per in rows for d in per})
    if len(datasets) < 2:
        return []
    md = ["", "The test side per dataset (MPJPE cm / MPJRE deg / rootPE cm / rootRE deg):", "",
          "| recipe | " + " | ".join(datasets) + " |", "|---|" + "---|" * len(datasets)]
    for recipe, per in rows:
        md.append(f"| {recipe} | " + " | ".join(
            " / ".join(f"{per[d][k]:.2f}" for k in HEADLINE) if d in per else "-" for d in datasets) + " |")
    return md


def read_train_log(path: Path) -> dict:
    """A run's train-log.json as `train` writes it ({config, step, best, history}), for a row of
    validation only; SystemExit naming the file and what is wrong with it."""
    path = Path(path)
    try:
        log = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise SystemExit(f"train log not found: {path}") from None
    except (UnicodeDecodeError, json.JSONDecodeError) as e:
        raise SystemExit(f"train log {path}: not JSON: {e}") from None
    if not isinstance(log, dict):
        raise SystemExit(f"train log {path}: not an object")
    for k, kind in (("config", dict), ("step", int), ("best", dict), ("history", list)):
        if not isinstance(log.get(k), kind):
            raise SystemExit(f"train log {path}: field '{k}' is missing or not a{'n' if kind is int else ''} "
                             f"{kind.__name__}")
    steps = {h.get("step") for h in log["history"] if isinstance(h, dict)}
    if log["best"].get("step") not in steps:
        raise SystemExit(f"train log {path}: best.step {log['best'].get('step')} is not a step of its history")
    return log


def selected_validation(step: int, history: list, averaged_from=None):
    """(step label, validation record) of the network a run selected: the history entry of its
    step, or that entry's weight average (step shown as `mean FROM-STEP`)."""
    val = {h["step"]: h for h in history}.get(step, {})
    if averaged_from is not None:
        return f"mean {averaged_from}-{step}", val.get("average", {})
    return step, val


def validation_only_rows(path: Path) -> list:
    """Rows (recipe, step label, validation record) of a train log: its `best.pt`, and where the run
    also averaged weights and its best was a single step, the best average beside it. A run stopped
    before its iterations says so in its name."""
    log = read_train_log(path)
    name = Path(path).name.removesuffix(".json")
    total = log["config"].get("iterations")
    if isinstance(total, int) and log["step"] < total:
        name += f" (stopped at {log['step']} of {total})"
    best = log["best"]
    rows = [(name, *selected_validation(best["step"], log["history"], best.get("average_from")))]
    avg = [h for h in log["history"] if isinstance(h.get("average"), dict)]
    if avg and "average_from" not in best:
        b = min(avg, key=lambda h: h["average"]["val_score"])
        rows.append((f"{name}, weight average", *selected_validation(b["step"], avg, b["average"]["from"])))
    return rows


def ablation_report(ds: Dataset, checkpoints: list, split: str, out: Path, command: str, note: str = "",
                    name: str = "", validation_only: list = ()) -> Path:
    """One table: each checkpoint's validation metrics at its selected step (train side only) and its
    streaming test metrics on the split, in the order given (a ladder of recipes at equal budget), written
    to `<name>.md` (default `ablation-<split>`). `validation_only`: train logs (read_train_log) of recipes
    tried and not chosen, listed after them with their validation columns alone: they are never scored
    on the test side."""
    from .train import load_checkpoint
    rows = []
    for ck in checkpoints:
        ck = Path(ck)
        state = load_checkpoint(ck)
        averaged = state.get("averaged")     # best.pt is the mean of the weights from step `from` on
        step, val = selected_validation(state["step"], state.get("history", []),
                                        averaged["from"] if averaged else None)
        cfg = state.get("config", {})
        head_world = cfg.get("frame") == "head-world"
        res = evaluate(ds, ck, split, ck if head_world else None, log=lambda *_: None, windowed=False,
                       noisy=False)
        method = res["methods"]["baseline-head-world-streaming" if head_world else "geopose-streaming"]
        rows.append((ck.stem, step, val, method["all"], method["per_dataset"]))
    for log in validation_only:
        rows += [(recipe, step, val, None, None) for recipe, step, val in validation_only_rows(log)]
    name = name or f"ablation-{split}"
    md = [f"# {name}: recipes on split `{split}` (streaming)", "", note, "", "Produced by:", "", "```", command, "```", "",
          "Validation: the checkpoint-selection runs of the train side (never the test side); test: the split's "
          "test trials. Lower is better." + (" A row with no test columns was tried on validation only and never "
                                             "scored on the test side." if validation_only else ""), "",
          "| recipe | step | val score | val MPJPE | val MPJRE | val rootPE | val rootRE | test MPJPE cm | test MPJRE deg "
          "| test rootPE cm | test rootRE deg | test MPJRE (aa) deg | test jitter m/s^3 | test foot sliding cm/frame |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for recipe, step, v, t, _ in rows:
        md.append(f"| {recipe} | {step} | {v.get('val_score', float('nan')):.3f} | "
                  + " | ".join(f"{v.get('val_' + k, float('nan')):.2f}" for k in HEADLINE) + " | "
                  + " | ".join("-" if t is None else f"{t[k]:.2f}"
                               for k in HEADLINE + ("mpjre_aa", "jitter", "foot_sliding")) + " |")
    md += per_dataset_table([(recipe, per) for recipe, *_, per in rows if per is not None])
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"{name}.md"
    path.write_text("\n".join(md) + "\n")
    return path


def smoothing_sweep(ds: Dataset, model_path: Path, config_path: Path, settings: list, inputs: list = (),
                    noise: Noise = Noise()) -> list:
    """Headline metrics and jitter of the streaming network's validation runs (the seeded share of the
    train side that selects checkpoints, never the test side), with clean and with noisy, lagged
    trackers, each fed raw or through each input setting, and the output raw and through each output
    setting. One row per (input setting or None, noisy, output setting or None)."""
    from .train import model_from_checkpoint, read_config, train_runs
    net = model_from_checkpoint(model_path)
    _, runs = train_runs(ds, read_config(config_path), with_clip=True)
    runs = [(a, b, c) for a, b, c in runs if b - a >= 4]
    if not runs:
        raise SystemExit(f"smoothing-sweep: {config_path} leaves no validation run in {ds.folder}")
    truth = [F.decode_y(ds.y[a:b], ds.origin[a:b], ds.m[a:b], ds.offsets[c]) for a, b, c in runs]
    rows = []
    for pre in [None] + list(inputs):
        for noisy in (False, True):
            if noisy:
                fed = [noisy_inputs(ds.x[a:b], ds.origin[a:b], ds.m[a:b], i, False, noise, pre)
                       for i, (a, b, _) in enumerate(runs)]
            elif pre is not None:
                fed = [clean_inputs(ds.x[a:b], ds.origin[a:b], ds.m[a:b], False, pre) for a, b, _ in runs]
            else:
                fed = [(ds.x[a:b], ds.origin[a:b], ds.m[a:b]) for a, b, _ in runs]
            preds = run_streaming(net, [network_x(net, x, m) for x, _, m in fed])
            decoded = [F.decode_y(y, o, m, ds.offsets[c]) for y, (_, o, m), (_, _, c) in zip(preds, fed, runs)]
            for s in [None] + list(settings):
                series = []
                for (pp, pr), (tp, tr), (_, _, c) in zip(decoded, truth, runs):
                    if s is not None:
                        pp, pr = smooth_pose(pp, pr, ds.offsets[c], 1.0 / RATE_HZ, s)
                    series.append(MX.per_frame(pp, pr, tp, tr))
                joined = {k: np.concatenate([d[k] for d in series]) for k in series[0]}
                rows.append({"input": pre, "smoothing": s, "noisy": noisy, **MX.summarize(joined),
                             "run_jitter": np.array([np.nansum(d["jitter"]) for d in series]),
                             "run_jitter_truth": np.array([np.nansum(d["jitter_truth"]) for d in series]),
                             "run_person": [f"{ds.clips[c]['dataset']}/{ds.clips[c]['subject']}" for _, _, c in runs]})
    return rows


# The aim for the body a user sees under tracker noise: its jitter through the runtime's smoothing
# at most this many times the true motion's.
JITTER_AIM = 1.2


def jitter_ratio_over_people(row: dict, q: float = 0.95, draws: int = 2000, seed: int = 0) -> float:
    """The q-quantile of a sweep row's jitter / truth jitter over validation sets drawn person by
    person: within each dataset its validation people (CMU subject, HDM05 actor, ReActIdle person,
    `run_person` "dataset/subject") drawn again with replacement, as many as it has, each bringing
    all of their runs. The test sides are people the network never saw (or their other trials),
    taken dataset by dataset, and the ratio moves more from one person to the next than from one
    run to the next, so a setting is judged by how the ratio spreads over people."""
    people = sorted(set(row["run_person"]))
    idx = {p: i for i, p in enumerate(people)}
    of = np.array([idx[p] for p in row["run_person"]])
    jit = np.bincount(of, row["run_jitter"], len(people))
    tru = np.bincount(of, row["run_jitter_truth"], len(people))
    rng = np.random.default_rng(seed)
    groups = {}
    for i, p in enumerate(people):
        groups.setdefault(p.split("/")[0], []).append(i)
    pick = np.concatenate([np.asarray(g)[rng.integers(0, len(g), (draws, len(g)))] for g in groups.values()], axis=1)
    return float(np.quantile(jit[pick].sum(1) / np.maximum(tru[pick].sum(1), 1e-12), q))


def _people_count(keys) -> str:
    per = Counter(k.split("/")[0] for k in sorted(set(keys)))
    return ", ".join(f"{d} {n}" for d, n in per.items()) + " people"


def pick_smoothing(rows: list, aim: float = JITTER_AIM):
    """The runtime's default pair: of the noisy rows whose jitter ratio stays within the aim for 95 %
    of the validation sets drawn by person (jitter_ratio_over_people), the least root error
    (rootPE: the pelvis is what smoothing drags). None when no row keeps the aim."""
    ok = [r for r in rows if r["noisy"] and r["smoothing"] is not None and jitter_ratio_over_people(r) <= aim]
    return min(ok, key=lambda r: r["root_pe"]) if ok else None


def sweep_report(rows: list, out: Path, command: str, noise: Noise = Noise()) -> Path:
    md = ["# One-euro smoothing on the validation runs", "", "Produced by:", "", "```", command, "```", "",
          f"The streaming network (--model) on its validation runs (each from a zero state); input: the "
          f"runtime's one-euro filter on the trackers the network reads (raw: none), output: the same filter "
          f"on the decoded pose, with each setting (min cutoff Hz / beta / derivative cutoff Hz); noisy: "
          f"{noise.m * 1000:g} mm / {noise.deg:g} deg white tracker noise and a {noise.lag_frames}-frame lag, "
          "scored against the un-noised truth. Jitter: mean jerk of the joints (m/s^3); over people: the "
          f"95th percentile of jitter / truth over validation sets drawn again person by person within each "
          f"dataset (`jitter_ratio_over_people`; {_people_count(rows[0]['run_person'])}).", ""]
    def name(s):
        return "raw" if s is None else f"{s.min_cutoff_hz:g} / {s.beta:g} / {s.derivative_cutoff_hz:g}"
    best = pick_smoothing(rows)
    md += [f"**The runtime's defaults** (`pick_smoothing`: of the noisy rows whose jitter / truth over "
           f"people stays within {JITTER_AIM:g}, the least rootPE): "
           + (f"input {name(best['input'])}, output {name(best['smoothing'])}: jitter / truth {best['jitter'] / best['jitter_truth']:.2f}, "
              f"over people {jitter_ratio_over_people(best):.2f}, rootPE {best['root_pe']:.3f} cm."
              if best else "none: no row keeps the aim."), "",
           "| input | output | noisy | MPJPE cm | MPJRE deg | rootPE cm | rootRE deg "
           "| jitter | truth jitter | jitter / truth | over people |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        md.append(f"| {name(r['input'])} | {name(r['smoothing'])} | {'yes' if r['noisy'] else 'no'} | "
                  + " | ".join(f"{r[k]:.2f}" for k in HEADLINE)
                  + f" | {r['jitter']:.0f} | {r['jitter_truth']:.0f} | {r['jitter'] / r['jitter_truth']:.2f} | "
                  + (f"{jitter_ratio_over_people(r):.2f} |" if r["noisy"] else "|"))
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("\n".join(md) + "\n")
    # Every row scores the same validation runs, so their people are written once.
    out.with_suffix(".json").write_text(jsonio.dumps_report(
        {"command": command, "aim": JITTER_AIM, "run_person": rows[0]["run_person"], "rows": [
            {**{k: v for k, v in r.items() if k != "run_person"},
             # per-run sums of m/s^3 over hundreds of frames: a tenth is far below what the ratio reads
             "run_jitter": np.round(r["run_jitter"], 1), "run_jitter_truth": np.round(r["run_jitter_truth"], 1),
             "input": None if r["input"] is None else asdict(r["input"]),
             "smoothing": None if r["smoothing"] is None else asdict(r["smoothing"])} for r in rows]}) + "\n")
    return out


def read_sweep(path: Path) -> list:
    """The rows a sweep report's JSON twin holds, as smoothing_sweep returned them."""
    d = json.loads(Path(path).read_text())
    return [{**r, "input": None if r["input"] is None else Smoothing(**r["input"]),
             "smoothing": None if r["smoothing"] is None else Smoothing(**r["smoothing"]),
             "run_person": d["run_person"],
             "run_jitter": np.asarray(r["run_jitter"], float), "run_jitter_truth": np.asarray(r["run_jitter_truth"], float)}
            for r in d["rows"]]


PROTOCOL_METHODS = ("geopose-streaming", "geopose-streaming-smoothed", "baseline-head-world-streaming",
                    "baseline-head-world-streaming-turned", "baseline-hung-pelvis")


def protocols_report(folder: Path, names: list, out: Path, command: str, note: str = "") -> Path:
    """One table of the test protocols side by side from their reports (report-NAME.json in folder):
    the four headline numbers of the streaming network, as the runtime smooths it, and both baselines;
    the protocol's targets and whether the network beats both baselines on each of the four."""
    md = ["# GeoPose evaluation — the test protocols side by side", "", note, "", "Produced by:", "", "```",
          command, "```", "",
          "| protocol | method | frames | clips | MPJPE cm | MPJRE deg | rootPE cm | rootRE deg |",
          "|---|---|---|---|---|---|---|---|"]
    checks = []
    for name in names:
        path = Path(folder) / f"report-{name}.json"
        if not path.is_file():
            raise SystemExit(f"protocols: {path} not found: run `geopose evaluate --split {name}` first")
        r = json.loads(path.read_text())
        methods = r["methods"]
        for k in PROTOCOL_METHODS:
            if k in methods:
                v = methods[k]["all"]
                md.append(f"| {PROTOCOL_TITLES.get(name, name)} | {k} | {r['frames']} | {r['clips']} | "
                          + " | ".join(f"{v[m]:.2f}" for m in HEADLINE) + " |")
        ours = methods["geopose-streaming"]["all"]
        for m, t in TARGETS.get(name, {}).items():
            checks.append((name, f"{m} <= {t:.2f}", ours[m], ours[m] <= t))
        base = [k for k in ("baseline-head-world-streaming", "baseline-hung-pelvis") if k in methods]
        for m in HEADLINE:
            best = min(methods[b]["all"][m] for b in base)
            checks.append((name, f"{m} below both baselines ({best:.2f})", ours[m], ours[m] < best))
        if "baseline-head-world-streaming-turned" in methods:
            for m in HEADLINE:
                b = methods["baseline-head-world-streaming-turned"]["all"][m]
                checks.append((name, f"{m} below baseline b in a turned tracking space ({b:.2f})", ours[m], ours[m] < b))
    md += ["", "## Targets (geopose-streaming)", "", "| protocol | target | value | met |", "|---|---|---|---|"]
    md += [f"| {PROTOCOL_TITLES.get(n, n)} | {what} | {v:.2f} | {'yes' if ok else 'no'} |" for n, what, v, ok in checks]
    out = Path(out)
    out.write_text("\n".join(md) + "\n")
    (out.with_suffix(".json")).write_text(json.dumps(
        {"command": command, "protocols": names,
         "targets": [{"protocol": n, "target": w, "value": round(v, 4), "met": ok} for n, w, v, ok in checks]},
        indent=1) + "\n")
    return out
