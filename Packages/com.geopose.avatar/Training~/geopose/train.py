"""Training: windowed (35-frame windows, zero state) or streaming (truncated BPTT over longer
sequences with the LSTM state carried). Single process, or data-parallel under `torchrun`
(DistributedDataParallel; gloo on CPU, nccl on GPU). Checkpoints hold model, optimizer, step and
config; a run resumes from its checkpoint after a stop."""
from __future__ import annotations

import copy
import hashlib
import json
import os
import pickle
import shutil
import time
import types
from dataclasses import asdict, dataclass, field, fields
from pathlib import Path

import numpy as np
import torch

from . import features as F
from . import jsonio
from . import metrics as MX
from . import skeleton as sk
from .constants import RATE_HZ
from .augment import ArmComposer, ArmConfig, AugmentConfig, SequenceAugmenter, mirror_arrays
from .dataset import Dataset
from .inference import run_streaming
from .loss import LossWeights, geopose_loss
from .model import GeoPoseNet, ModelConfig
from .outputs import check_folder
from .progress import bar as progress_bar
from .sampler import SequenceSampler
from .splits import split_names

# Checkpoint selection: the validation score is the sum of the four headline metrics (streaming,
# validation runs of the train side), each divided by its target on held-out trials, so that one
# centimetre of MPJPE and two degrees of MPJRE weigh alike.
SELECT_SCALE = {"mpjpe": 7.0, "mpjre": 14.0, "root_pe": 6.0, "root_re": 9.0}


@dataclass
class TrainConfig:
    mode: str = "windowed"        # windowed | streaming
    frame: str = "avatar"         # avatar | head-world (baseline: the same net on head-relative world inputs)
    split: str = "paper"          # paper | heldout (drawn by prepare) | a list of splits/ (splits.py)
    iterations: int = 3100
    batch: int = 256              # global batch (split across data-parallel ranks)
    window: int = 35
    chunks: int = 4               # streaming: sequences of window*chunks frames, BPTT per window
    lr: float = 1e-3
    lr_decay: float = 0.99
    lr_every: int = 300
    seed: int = 0
    val_fraction: float = 0.05
    val_every: int = 100
    ckpt_every: int = 100
    threads: int = 0              # 0: all cores
    init: str = ""                # checkpoint to start from (e.g. streaming fine-tuned from windowed)
    max_clips: int = 0            # >0: only the first N clips (smoke runs)
    snapshots: list = field(default_factory=list)   # steps at which a copy checkpoint-STEP.pt is kept
    # Loss (Eqs. 14-15): the paper's lambdas are l1 = l2 = 1, l3 = 0.1, l4 = 0.01.
    l1: float = 1.0
    l2: float = 1.0
    l3: float = 0.1
    l4: float = 0.01
    sampler: str = "cover"        # cover: sequences start at any window and stop at their run's end
                                  # full: only runs of window*chunks frames (the first recipe; for comparison)
    warp: list = field(default_factory=lambda: [1.0, 1.0])   # time-warp rate range (log-uniform per sequence)
    mirror: bool = False          # mirror half the sequences left/right
    scale: list = field(default_factory=lambda: [1.0, 1.0])  # uniform body scale range
    grip_m: float = 0.0           # controller grip offset std, position (m)
    grip_deg: float = 0.0         # ... and rotation (deg), per sequence
    noise_m: float = 0.0          # tracker noise std per frame, position (m)
    noise_deg: float = 0.0        # ... and rotation (deg)
    weight_decay: float = 0.0     # Adam weight decay (L2)
    dropout: float = 0.0          # dropout on each unit's LSTM output while training (a regulariser: the
                                  # validation, evaluation and exported networks run without it)
    arms: dict = field(default_factory=dict)   # arm composition (augment.ArmConfig): {"p", "still_m_per_s"}
    heading_history_s: list = field(default_factory=list)   # time constants (s): X also carries the
                                  # heading's history over each (features.heading_history)
    dataset_shares: dict = field(default_factory=dict)   # {dataset: share of the training sequences}; the
                                  # datasets not named share the rest in proportion to their frames
    average_from: int = 0         # >0: from this step on, every validation step also scores the mean of the
                                  # weights of every validation step since (weight averaging); best.pt is
                                  # whichever of the raw and the averaged networks validates best

    def __post_init__(self):
        if self.mode not in ("windowed", "streaming"):
            raise ValueError(f"TrainConfig.mode: '{self.mode}' is not windowed|streaming")
        if self.frame not in ("avatar", "head-world"):
            raise ValueError(f"TrainConfig.frame: '{self.frame}' is not avatar|head-world")
        names = split_names()
        if self.split not in names:
            raise ValueError(f"TrainConfig.split: '{self.split}' is not {'|'.join(names)}")
        for f, hi in (("iterations", 10 ** 9), ("batch", 65536), ("window", 1000), ("chunks", 100),
                      ("lr_every", 10 ** 9), ("val_every", 10 ** 9), ("ckpt_every", 10 ** 9)):
            if not 0 < getattr(self, f) <= hi:
                raise ValueError(f"TrainConfig.{f} must be 1-{hi}, got {getattr(self, f)}")
        for f, hi in (("seed", 2 ** 32), ("threads", 1024), ("max_clips", 10 ** 9), ("average_from", 10 ** 9)):
            if not 0 <= getattr(self, f) <= hi:
                raise ValueError(f"TrainConfig.{f} must be 0-{hi}, got {getattr(self, f)}")
        if not 0 < self.lr <= 1:                                   # also NaN
            raise ValueError(f"TrainConfig.lr must be in (0, 1], got {self.lr}")
        if not 0 < self.lr_decay <= 1:
            raise ValueError(f"TrainConfig.lr_decay must be in (0, 1], got {self.lr_decay}")
        if not 0 <= self.dropout < 1:                             # also NaN
            raise ValueError(f"TrainConfig.dropout must be in [0, 1), got {self.dropout}")
        if not 0 <= self.val_fraction < 1:        # 0 only for looking at the runs: train() refuses it
            raise ValueError(f"TrainConfig.val_fraction must be in [0, 1), got {self.val_fraction}")
        if self.sampler not in ("cover", "full"):
            raise ValueError(f"TrainConfig.sampler: '{self.sampler}' is not cover|full")
        for f in ("warp", "scale"):
            v = getattr(self, f)
            if len(v) != 2 or not 0.1 <= v[0] <= v[1] <= 10:
                raise ValueError(f"TrainConfig.{f} must be [low, high] with 0.1 <= low <= high <= 10, got {v}")
        for f, hi in (("l1", 1e6), ("l2", 1e6), ("l3", 1e6), ("l4", 1e6), ("grip_m", 1.0), ("grip_deg", 180.0),
                      ("noise_m", 1.0), ("noise_deg", 180.0), ("weight_decay", 1.0)):
            if not 0 <= getattr(self, f) <= hi:                    # also NaN
                raise ValueError(f"TrainConfig.{f} must be in [0, {hi:g}], got {getattr(self, f)}")
        if not all(isinstance(k, int) and not isinstance(k, bool) and k > 0 for k in self.snapshots):
            raise ValueError(f"TrainConfig.snapshots must be a list of positive steps, got {self.snapshots}")
        ArmConfig.from_dict(self.arms)
        if not (isinstance(self.heading_history_s, list) and len(self.heading_history_s) <= 4 and all(
                isinstance(t, (int, float)) and not isinstance(t, bool) and 0.05 <= t <= 60 for t in self.heading_history_s)):
            raise ValueError(f"TrainConfig.heading_history_s must be a list of up to 4 time constants in "
                             f"[0.05, 60] s, got {self.heading_history_s}")
        if self.heading_history_s and self.frame != "avatar":
            raise ValueError("TrainConfig.heading_history_s is a feature of the avatar frame (frame 'avatar')")
        sh = self.dataset_shares
        if not (all(isinstance(k, str) for k in sh) and all(isinstance(v, (int, float)) and not isinstance(v, bool)
                                                            and 0 < v <= 1 for v in sh.values())
                and sum(sh.values()) <= 1 + 1e-9):
            raise ValueError(f"TrainConfig.dataset_shares must map dataset names to shares in (0, 1] "
                             f"that sum to at most 1, got {sh}")

    @property
    def loss_weights(self) -> LossWeights:
        return LossWeights(self.l1, self.l2, self.l3, self.l4)

    @property
    def augment(self) -> AugmentConfig:
        return AugmentConfig(mirror=self.mirror, scale=tuple(self.scale), grip_m=self.grip_m,
                             grip_deg=self.grip_deg, noise_m=self.noise_m, noise_deg=self.noise_deg)

    @property
    def arm_config(self) -> ArmConfig:
        return ArmConfig.from_dict(self.arms)

    @classmethod
    def from_dict(cls, d: dict) -> "TrainConfig":
        """A config from JSON: every field checked for its type (an int where a float is
        expected is accepted; a string or a bool where a number is expected is not)."""
        if not isinstance(d, dict):
            raise ValueError(f"TrainConfig: a JSON object of fields is expected, got {type(d).__name__}")
        known = {f.name for f in fields(cls)}
        unknown = set(d) - known
        if unknown:
            raise ValueError(f"TrainConfig: unknown fields {sorted(unknown)}")
        defaults = cls()
        for k, v in d.items():
            if getattr(defaults, k) is None:          # an optional field: no type to hold it to
                continue
            want = type(getattr(defaults, k))
            ok = isinstance(v, want) and not (isinstance(v, bool) and want is not bool)
            if want is float and isinstance(v, int) and not isinstance(v, bool):
                ok = True
            if want is list and ok:
                ok = all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v)
            if not ok:
                raise ValueError(f"TrainConfig.{k}: {v!r} is a {type(v).__name__}, expected a {want.__name__}"
                                 + (" of numbers" if want is list else ""))
        return cls(**d)


def _no_repeated_keys(pairs):
    keys = [k for k, _ in pairs]
    repeated = sorted({k for k in keys if keys.count(k) > 1})
    if repeated:                     # json keeps the last silently: which one was meant?
        raise ValueError(f"field(s) {repeated} given twice")
    return dict(pairs)


def read_config(path: Path) -> TrainConfig:
    """The TrainConfig of a JSON file (UTF-8, a byte-order mark allowed); SystemExit naming the
    file, and the line and column or the field, on anything else."""
    try:
        if not Path(path).is_file():          # a FIFO or /dev/zero would block or never end
            raise SystemExit(f"train: --config {path} is not a file")
        if Path(path).stat().st_size > 1 << 20:
            raise SystemExit(f"train: --config {path} is over 1 MiB: not a config")
        text = Path(path).read_bytes().decode("utf-8-sig")
    except OSError as e:
        raise SystemExit(f"train: --config {path}: cannot read: {e.strerror or e}") from None
    except UnicodeDecodeError as e:
        raise SystemExit(f"train: --config {path}: not UTF-8 text (byte {e.start})") from None
    try:
        d = json.loads(text, parse_constant=lambda t: float(t), object_pairs_hook=_no_repeated_keys)
    except json.JSONDecodeError as e:
        raise SystemExit(f"train: --config {path}:{e.lineno}:{e.colno}: not JSON: {e.msg}") from None
    except ValueError as e:
        raise SystemExit(f"train: --config {path}: {e}") from None
    try:
        return TrainConfig.from_dict(d)
    except (TypeError, ValueError) as e:
        raise SystemExit(f"train: --config {path}: {e}") from None


def train_runs(ds: Dataset, cfg: TrainConfig, with_clip: bool = False):
    """Train and validation runs: [global start, global end) of contiguous frames of the train side
    (with the clip index as a third element when with_clip). Validation takes a seeded
    val_fraction of the train segments (never the test side)."""
    rng = np.random.default_rng(cfg.seed + 12345)
    segs = [s for s in ds.segments(cfg.split, "train") if cfg.max_clips <= 0 or s[0] < cfg.max_clips]
    is_val = rng.random(len(segs)) < cfg.val_fraction
    runs = {False: [], True: []}
    for (c, s, e), v in zip(segs, is_val):
        g0 = int(ds.starts[c]) + s
        r = runs[bool(v)]
        if r and r[-1][1] == g0 and r[-1][2] == c:
            r[-1][1] = g0 + (e - s)
        else:
            r.append([g0, g0 + (e - s), c])
    if with_clip:
        return [tuple(r) for r in runs[False]], [tuple(r) for r in runs[True]]
    return [(a, b) for a, b, _ in runs[False]], [(a, b) for a, b, _ in runs[True]]


def window_starts(runs, length):
    starts = [np.arange(a, b - length + 1) for a, b in runs if b - a >= length]
    return np.concatenate(starts) if starts else np.zeros(0, dtype=np.int64)


def load_arrays(ds: Dataset, cfg: TrainConfig):
    """X, Y and the reference frame (origin, M) the network sees them in."""
    x, y, origin, m = ds.x, ds.y, ds.origin, ds.m
    if cfg.frame == "head-world":
        x, y = F.reframe(ds.x, ds.y, ds.origin, ds.m, "head-world")
        tp, _ = F.decode_trackers(ds.x, ds.origin, ds.m)
        origin, m = F.head_world_frame(tp)
    if cfg.heading_history_s:
        x = np.concatenate([x, F.history_columns(m, ds.starts, RATE_HZ, cfg.heading_history_s)], axis=-1)
    return x.astype(np.float32), y.astype(np.float32), origin, m


def _dist():
    world = int(os.environ.get("WORLD_SIZE", "1"))
    rank = int(os.environ.get("RANK", "0"))
    return world, rank


def train(dataset: Path, out: Path, cfg: TrainConfig, progress: bool = True, log=print) -> dict:
    world, rank = _dist()
    device = torch.device(f"cuda:{int(os.environ.get('LOCAL_RANK', 0))}" if torch.cuda.is_available() else "cpu")
    if world > 1:
        import torch.distributed as dist
        dist.init_process_group("nccl" if device.type == "cuda" else "gloo")
    if cfg.threads > 0:
        torch.set_num_threads(cfg.threads)
    elif device.type == "cpu":
        torch.set_num_threads(max(1, (os.cpu_count() or 1) // world))
    torch.manual_seed(cfg.seed)
    ds = Dataset.load(dataset)
    out = check_folder(Path(out), "train: --out")
    fingerprint = run_fingerprint(cfg, Path(dataset))
    ckpt = out / "checkpoint.pt"
    resume = resumable(ckpt, fingerprint) if ckpt.exists() else None   # before any long work
    init = model_from_checkpoint(Path(cfg.init)) if cfg.init and resume is None else None
    model_cfg = ModelConfig.for_history(cfg.heading_history_s)
    if init is not None and init.cfg != model_cfg:
        raise SystemExit(f"train: --init {cfg.init} is a network of another shape ({init.cfg.to_dict()}); this run "
                         f"trains {model_cfg.to_dict()}")
    x_all, y_all, frame_o, frame_m = load_arrays(ds, cfg)
    train_r, val_r = train_runs(ds, cfg, with_clip=True)
    seq = cfg.window * (cfg.chunks if cfg.mode == "streaming" else 1)
    chunks = cfg.chunks if cfg.mode == "streaming" else 1
    sampled = [r for r in train_r if cfg.sampler != "full" or r[1] - r[0] >= seq]
    train_r2 = [(a, b) for a, b, _ in sampled]
    if cfg.sampler == "full":
        if not train_r2:
            raise SystemExit(f"train: no training sequence of {seq} frames in split '{cfg.split}'")
    if not train_r2:
        raise SystemExit(f"train: split '{cfg.split}' of {dataset} leaves no training frames "
                         f"(max_clips {cfg.max_clips}, val_fraction {cfg.val_fraction})")
    train_idx = np.concatenate([np.arange(a, b) for a, b in train_r2])
    val = Validation(ds, x_all, y_all, frame_o, frame_m, val_r, cfg.window)
    if len(val.starts) == 0:
        raise SystemExit(f"train: the validation share (val_fraction {cfg.val_fraction} of the {len(train_r)} "
                         f"training runs of split '{cfg.split}') holds no run of {cfg.window} frames, so no "
                         f"checkpoint could be selected: raise val_fraction or train on more clips")

    data = data_record(dataset)
    model = GeoPoseNet(model_cfg)
    model.window = cfg.window
    model.dropout = cfg.dropout
    with torch.no_grad():
        xs, ys = x_all[train_idx], y_all[train_idx]
        if cfg.mirror:
            mx, my = mirror_arrays(xs, ys)
            xs, ys = np.concatenate([xs, mx]), np.concatenate([ys, my])
        model.x_mean.copy_(torch.from_numpy(xs.mean(0)))
        model.x_std.copy_(torch.from_numpy(np.maximum(xs.std(0), 1e-2)))
        model.y_mean.copy_(torch.from_numpy(ys.mean(0)))
        model.y_std.copy_(torch.from_numpy(np.maximum(ys.std(0), 1e-2)))
        del xs, ys
    opt = torch.optim.Adam(model.parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay)
    step, history, best, best_step = 0, [], None, None   # best_step: the best single step (with averaging)
    if resume is not None:
        state = resume
        model.load_state_dict(state["model"])
        opt.load_state_dict(state["optimizer"])
        step, history = state["step"], state.get("history", [])
        best, best_step = state.get("best"), state.get("best_step")
        log(f"resumed {ckpt} at step {step}")
    elif init is not None:
        model.load_state_dict(init.state_dict())
        log(f"initialised from {cfg.init}")
    model.to(device)
    average = WeightAverage(model) if cfg.average_from else None
    if average is not None and resume is not None and resume.get("average"):
        average.load(resume["average"])
    net = model
    if world > 1:
        from torch.nn.parallel import DistributedDataParallel
        net = DistributedDataParallel(model)
    sched = torch.optim.lr_scheduler.StepLR(opt, cfg.lr_every, gamma=cfg.lr_decay)
    for g in opt.param_groups:
        g["lr"] = cfg.lr * cfg.lr_decay ** (step // cfg.lr_every)
    rng = np.random.default_rng(cfg.seed * 1000 + rank + step)
    gen = torch.Generator().manual_seed(cfg.seed * 1000 + rank + step)
    local_batch = max(1, cfg.batch // world)
    xt, yt = torch.from_numpy(x_all), torch.from_numpy(y_all)
    w = cfg.loss_weights
    bar = progress_bar(cfg.iterations, "training", "it", progress and rank == 0, initial=step)
    t0, it0 = time.time(), step
    mean_x, std_x = model.x_mean.to(device), model.x_std.to(device)
    mean_y, std_y = model.y_mean.to(device), model.y_std.to(device)
    recent = []
    if rank == 0 and step == 0:
        history.append({"step": 0, "train": float("nan"), "lr": cfg.lr, "it_per_s": 0.0, **val(model, device, w)})
    # Truncated BPTT (sampler.py): each batch row walks through up to `chunks` windows of one run,
    # carrying its LSTM state from one iteration to the next, then restarts with a zero state.
    # chunks=1 is the windowed mode (always a zero state); with chunks>1 a share of the windows
    # still starts from zero, so the one network serves both the windowed and the streaming export.
    try:
        sampler = SequenceSampler(train_r2, cfg.window, chunks, local_batch, rng, tuple(cfg.warp),
                                  min_length=seq if cfg.sampler == "full" else 0,
                                  groups=[ds.clips[c]["dataset"] for *_, c in sampled], shares=cfg.dataset_shares)
    except ValueError as e:
        raise SystemExit(f"train: TrainConfig.dataset_shares of {dataset}: {e}") from None
    augment = SequenceAugmenter(cfg.augment, local_batch, gen)
    clip_of_frame = np.searchsorted(ds.starts, np.arange(len(x_all)), side="right") - 1
    # Its own generator, so that composing leaves the sampler's sequences as they are without it.
    arms = ArmComposer(cfg.arm_config, y_all, frame_o, frame_m, ds.offsets, clip_of_frame, train_r, seq,
                       local_batch, np.random.default_rng([cfg.seed * 1000 + rank + step, 1]), cfg.frame,
                       history=x_all[:, sk.X_DIM:])
    state = model.zero_state(local_batch, device)
    while step < cfg.iterations:
        net.train()
        fresh, i0, i1, u = sampler.next()
        if fresh.any():
            augment.renew(torch.from_numpy(fresh))
            arms.renew(fresh)
            keep = torch.from_numpy(~fresh).to(device=device, dtype=torch.float32)[None, :, None]
            state = (state[0] * keep, state[1] * keep)
        i0, i1 = torch.from_numpy(i0), torch.from_numpy(i1)
        uu = torch.from_numpy(u).float()[..., None]
        xb = xt[i0] + (xt[i1] - xt[i0]) * uu
        yb = yt[i0] + (yt[i1] - yt[i0]) * uu
        xb, yb = arms(xb, yb)
        xb, yb = augment(xb, yb)
        xb = (xb.to(device) - mean_x) / std_x
        yb = (yb.to(device) - mean_y) / std_y
        outs, yn, state = _fwd(net, xb, state)
        loss = geopose_loss(model, outs, yn, yb, w)
        opt.zero_grad(set_to_none=True)
        loss.backward()
        opt.step()
        state = (state[0].detach(), state[1].detach())
        recent.append(float(loss))
        sched.step()
        step += 1
        bar.update(1)
        is_best = is_best_step = False
        if rank == 0 and (step % cfg.val_every == 0 or step == cfg.iterations):
            v = val(model, device, w)
            its = (step - it0) / max(time.time() - t0, 1e-9)
            history.append({"step": step, "train": float(np.mean(recent)), **v,
                            "lr": opt.param_groups[0]["lr"], "it_per_s": its})
            recent = []
            if np.isfinite(v["val_score"]) and (best is None or v["val_score"] < best["val_score"]):
                best, is_best = {"step": step, "val_score": v["val_score"]}, True
            if average is not None and np.isfinite(v["val_score"]) and (
                    best_step is None or v["val_score"] < best_step["val_score"]):
                best_step, is_best_step = {"step": step, "val_score": v["val_score"]}, True
            if average is not None and step >= cfg.average_from:
                average.add(model, step)
                va = val(average.net, device, w)
                history[-1]["average"] = {**va, "from": average.first, "count": average.count}
                log(f"step {step}: weights averaged over steps {average.first}-{step} ({average.count} validation "
                    f"steps): score {va['val_score']:.3f}")
                if np.isfinite(va["val_score"]) and (best is None or va["val_score"] < best["val_score"]):
                    best, is_best = {"step": step, "val_score": va["val_score"], "average_from": average.first,
                                     "average_count": average.count}, True
            log(f"step {step}: train {history[-1]['train']:.5f} val {v['val']:.5f} score {v['val_score']:.3f} "
                f"(MPJPE {v['val_mpjpe']:.2f} cm, MPJRE {v['val_mpjre']:.2f}, rootPE {v['val_root_pe']:.2f}, "
                f"rootRE {v['val_root_re']:.2f}) lr {history[-1]['lr']:.2e} ({its:.2f} it/s)")
        if rank == 0 and (step % cfg.ckpt_every == 0 or step == cfg.iterations or step in cfg.snapshots or is_best
                          or is_best_step):
            save_checkpoint(ckpt, model, opt, step, cfg, history, best, fingerprint, data,
                            average.state() if average is not None else None, best_step=best_step)
            if step in cfg.snapshots:
                shutil.copy(ckpt, out / f"checkpoint-{step}.pt")
            if is_best_step:              # the single step averaging competes with, kept to compare
                shutil.copy(ckpt, out / "best-step.pt")
            if is_best and "average_from" in best:
                save_checkpoint(out / "best.pt", average.net, opt, step, cfg, history, best, fingerprint, data,
                                averaged={"from": average.first, "count": average.count}, best_step=best_step)
            elif is_best:
                shutil.copy(ckpt, out / "best.pt")
    bar.close()
    if world > 1:
        import torch.distributed as dist
        dist.barrier()
        dist.destroy_process_group()
    result = {"step": step, "best": best, "history": history, "seconds": time.time() - t0,
              "it_per_s": (step - it0) / max(time.time() - t0, 1e-9), "world_size": world}
    if rank == 0:
        (out / "train-log.json").write_text(jsonio.dumps_report({"config": asdict(cfg), **result}, indent=1))
        plot_curves(history, out / "loss.png", f"GeoPose {cfg.mode} ({cfg.frame} frame, {cfg.split} split)")
    return result


def _fwd(net, xb, state):
    """Works for the bare model and for DDP (whose forward is the raw-space forward)."""
    module = net.module if hasattr(net, "module") else net
    if net is module:
        return module.forward_normalized(xb, state)
    # DDP must see its own forward call to synchronise gradients.
    return net(xb, state, normalized=True)


class Validation:
    """The validation runs (a seeded share of the train side): the loss on their 35-frame windows,
    and the headline metrics of the streaming network over each whole run, from a zero state."""

    def __init__(self, ds, x_all, y_all, origin, m, runs, window, max_windows=2048):
        self.x, self.y, self.window = x_all, y_all, window
        self.runs = [(a, b, c) for a, b, c in runs if b - a >= 4]
        starts = window_starts([(a, b) for a, b, _ in runs], window)
        if len(starts) > max_windows:
            starts = starts[np.linspace(0, len(starts) - 1, max_windows).astype(int)]
        self.starts = starts
        self.truth = [F.decode_y(y_all[a:b], origin[a:b], m[a:b], ds.offsets[c]) for a, b, c in self.runs]
        self.frames = [(origin[a:b], m[a:b], ds.offsets[c]) for a, b, c in self.runs]

    @torch.no_grad()
    def __call__(self, model, device, w) -> dict:
        if len(self.runs) == 0:
            return {"val": float("nan"), "val_score": float("nan"),
                    **{f"val_{k}": float("nan") for k in SELECT_SCALE}}
        model.eval()
        idx = torch.from_numpy(self.starts)[:, None] + torch.arange(self.window)
        total, n = 0.0, 0
        for i in range(0, len(idx), 1024):
            b = idx[i:i + 1024]
            xb = (torch.from_numpy(self.x)[b].to(device) - model.x_mean) / model.x_std
            yb = (torch.from_numpy(self.y)[b].to(device) - model.y_mean) / model.y_std
            outs, yn, _ = model.forward_normalized(xb)
            total += float(geopose_loss(model, outs, yn, yb, w)) * len(b)
            n += len(b)
        cpu = model.to("cpu")
        preds = run_streaming(cpu, [self.x[a:b] for a, b, _ in self.runs])
        model.to(device)
        series = []
        for yp, (tp, tr), (o, mm, off) in zip(preds, self.truth, self.frames):
            pp, pr = F.decode_y(yp, o, mm, off)
            series.append(MX.per_frame(pp, pr, tp, tr))
        summ = MX.summarize({k: np.concatenate([s[k] for s in series]) for k in SELECT_SCALE})
        out = {"val": total / max(n, 1), **{f"val_{k}": v for k, v in summ.items()}}
        out["val_score"] = float(sum(summ[k] / SELECT_SCALE[k] for k in SELECT_SCALE))
        return out


def data_record(dataset: Path) -> dict:
    """What a checkpoint keeps of the dataset it was trained on: the standing HMD height the
    runtime scales users to (constants.py) and the dataset's fingerprint."""
    f = Path(dataset) / "summary.json"
    s = json.loads(f.read_text()) if f.exists() else {}
    if not isinstance(s.get("standing_hmd_height"), (int, float)):
        raise SystemExit(f"{f}: no standing_hmd_height: run `prepare` again")
    return {"standing_hmd_height": float(s["standing_hmd_height"]), "fingerprint": s.get("fingerprint")}


def save_checkpoint(path: Path, model, opt, step, cfg, history, best=None, fingerprint=None, data=None,
                    average=None, averaged=None, best_step=None):
    """`average`: the run's WeightAverage state (to resume it); `averaged`: {from, count} when `model`
    is itself that average (a best.pt chosen as the mean of the weights from step `from` to `step`);
    `best_step`: with averaging, the best single step's record (its checkpoint is best-step.pt)."""
    tmp = Path(str(path) + ".tmp")
    torch.save({"model": model.state_dict(), "optimizer": opt.state_dict(), "step": step,
                "config": asdict(cfg), "model_config": model.cfg.to_dict(), "history": history,
                "best": best, "fingerprint": fingerprint, "data": data, "average": average,
                "averaged": averaged, "best_step": best_step}, tmp)
    os.replace(tmp, path)


class WeightAverage:
    """The running mean of a network's weights over the validation steps it is given (stochastic
    weight averaging with an equal weight per step): one network the runtime runs at the cost of
    one, in place of the noisy pick of one step among many that validate alike."""

    def __init__(self, model):
        self.net = copy.deepcopy(model)
        self.first, self.count = 0, 0

    def add(self, model, step: int) -> None:
        self.count += 1
        if self.count == 1:
            self.first = step
            self.net.load_state_dict(model.state_dict())
            return
        with torch.no_grad():
            for mine, theirs in zip(self.net.state_dict().values(), model.state_dict().values()):
                if mine.is_floating_point():
                    mine += (theirs - mine) / self.count     # buffers (the normalisation) are equal: unchanged

    def state(self) -> dict:
        return {"model": self.net.state_dict(), "first": self.first, "count": self.count}

    def load(self, state: dict) -> None:
        self.net.load_state_dict(state["model"])
        self.first, self.count = int(state["first"]), int(state["count"])


# Config fields a resumed run may change: they decide how long and how often, not what is learnt.
RESUME_FREE = ("iterations", "threads", "val_every", "ckpt_every", "snapshots")


def dataset_fingerprint(folder: Path) -> str:
    """SHA-256 over the prepared dataset's files (arrays, clip list, splits): the very frames trained on."""
    h = hashlib.sha256()
    for name in ("data.npz", "manifest.tsv", "splits.json"):
        with open(Path(folder) / name, "rb") as f:
            for block in iter(lambda: f.read(1 << 20), b""):
                h.update(block)
    return h.hexdigest()


def run_fingerprint(cfg: TrainConfig, dataset: Path) -> dict:
    """What a checkpoint must have been trained with for a run to resume from it."""
    learnt = {k: v for k, v in asdict(cfg).items() if k not in RESUME_FREE}
    return {"config": learnt, "dataset": dataset_fingerprint(dataset)}


def resumable(ckpt: Path, fingerprint: dict) -> dict:
    """The checkpoint's state, if this run may resume from it; SystemExit naming what differs
    (the config fields, or the dataset) otherwise: resuming another run's checkpoint silently
    trains a mixture of both."""
    state = load_checkpoint(ckpt)
    theirs = state.get("fingerprint")
    if not isinstance(theirs, dict) or not isinstance(theirs.get("config"), dict):
        raise SystemExit(f"train: {ckpt} records no config and dataset fingerprint (written before they were "
                         f"recorded), so resuming it cannot be checked: use another --out, or delete it to start over")
    diff = sorted(k for k in set(theirs["config"]) | set(fingerprint["config"])
                  if theirs["config"].get(k) != fingerprint["config"].get(k))
    if diff:
        shown = ", ".join(f"{k} {theirs['config'].get(k)!r} -> {fingerprint['config'].get(k)!r}" for k in diff[:6])
        raise SystemExit(f"train: {ckpt} was trained with another config ({shown}): refusing to resume it; "
                         f"use another --out, or the run's own config")
    if theirs.get("dataset") != fingerprint["dataset"]:
        raise SystemExit(f"train: {ckpt} was trained on another dataset (fingerprint {str(theirs.get('dataset'))[:16]}, "
                         f"this one {fingerprint['dataset'][:16]}): refusing to resume it; use another --out")
    return state


class _Refused(pickle.UnpicklingError):
    """A checkpoint that names a Python object other than tensors and plain values."""


# What a checkpoint may name: torch.load's own weights-only allowlist (tensors, storages, dtypes,
# OrderedDict). Used where torch's weights-only unpickler lacks an opcode (torch 1.13 has no
# BINFLOAT, so it cannot read the plain floats of config and history): the same rule on Python's
# unpickler, through torch's own zip reader (torch 1.13's torch.load cannot be given it: without
# weights_only it swaps any pickle_module for the stock, unrestricted one).
_ALLOWED = {"collections.OrderedDict", "torch._utils._rebuild_tensor_v2", "torch._utils._rebuild_parameter",
            "torch.Size", "torch.nn.parameter.Parameter", "torch.Tensor"}


class _AllowlistUnpickler(pickle.Unpickler):
    def find_class(self, module, name):
        full = f"{module}.{name}"
        try:
            from torch._weights_only_unpickler import _get_allowed_globals
            allowed = _get_allowed_globals()
        except ImportError:
            allowed = {}
        if full in allowed:
            return allowed[full]
        if full in _ALLOWED:
            return super().find_class(module, name)
        raise _Refused(f"it names {full}")


_allowlist_pickle = types.ModuleType("geopose_allowlist_pickle")
_allowlist_pickle.Unpickler = _AllowlistUnpickler
_allowlist_pickle.load = lambda f, **kw: _AllowlistUnpickler(f, **kw).load()


def _torch_load_tensors_only(path: Path):
    """torch.load that builds tensors and plain values only: never runs code from the pickle."""
    try:
        return torch.load(path, map_location="cpu", weights_only=True)
    except pickle.UnpicklingError as e:
        msg = str(e)
        if "Unsupported operand" in msg:          # an opcode this torch's weights-only reader lacks:
            pass                                  # the same allowlist on the full unpickler, below
        elif "Weights only load failed" in msg:   # it names a global outside the allowlist
            raise _Refused(msg.split("error:", 1)[-1].strip().splitlines()[0][:200]) from None
        else:
            raise
    from torch import serialization as ts
    with open(path, "rb") as f:
        if not ts._is_zipfile(f):
            raise pickle.UnpicklingError("not a zip-format torch checkpoint")
        with ts._open_zipfile_reader(f) as z:
            return ts._load(z, "cpu", _allowlist_pickle, encoding="utf-8")


def load_checkpoint(path: Path) -> dict:
    """A checkpoint's dict (model, step, config, model_config, ...). Loads tensors and plain values
    only (a pickle naming any other object is refused, never run); SystemExit with the reason on
    a missing, corrupt, unsafe or malformed file."""
    path = Path(path)
    if not path.exists():
        raise SystemExit(f"checkpoint not found: {path}")
    if not path.is_file():
        raise SystemExit(f"checkpoint {path} is not a file")
    try:
        state = _torch_load_tensors_only(path)
    except _Refused as e:
        raise SystemExit(f"checkpoint {path} refused: it holds objects other than tensors and plain values, "
                         f"and loading them could run code ({e})") from None
    except Exception as e:
        raise SystemExit(f"checkpoint {path} is unreadable or corrupt: {type(e).__name__}: {e}") from None
    if not isinstance(state, dict):
        raise SystemExit(f"checkpoint {path} holds a {type(state).__name__}, not a GeoPose checkpoint "
                         f"(a dict of model, step, config, model_config)")
    for k in ("model", "step", "config", "model_config"):
        if k not in state:
            raise SystemExit(f"checkpoint {path} lacks '{k}': not a GeoPose checkpoint")
    if not isinstance(state["model"], dict) or not all(isinstance(v, torch.Tensor) for v in state["model"].values()):
        raise SystemExit(f"checkpoint {path}: 'model' is not a state dict of tensors")
    for k in ("config", "model_config"):
        if not isinstance(state[k], dict):
            raise SystemExit(f"checkpoint {path}: '{k}' is a {type(state[k]).__name__}, not a dict")
    if not isinstance(state["step"], int) or isinstance(state["step"], bool) or state["step"] < 0:
        raise SystemExit(f"checkpoint {path}: 'step' is {state['step']!r}, not a step count")
    return state


def require_finite(net: torch.nn.Module, source) -> None:
    """SystemExit naming the first parameter or buffer that holds a NaN, an infinity or a value
    beyond weights.MAX_ABS_WEIGHT (one flipped exponent bit makes a trained 1.4 into 1.4e37: finite,
    and every output it touches is then garbage)."""
    from .weights import MAX_ABS_WEIGHT
    for name, t in list(net.named_parameters()) + list(net.named_buffers()):
        bad = ~torch.isfinite(t)
        if bool(bad.any()):
            raise SystemExit(f"{source}: tensor '{name}' has {int(bad.sum())} non-finite value(s) (NaN or inf) "
                             f"of {t.numel()}: refusing to use this network")
        huge = t.abs() > MAX_ABS_WEIGHT
        if bool(huge.any()):
            i = int(torch.nonzero(huge.reshape(-1))[0])
            raise SystemExit(f"{source}: tensor '{name}' has {int(huge.sum())} value(s) beyond +-{MAX_ABS_WEIGHT:g} "
                             f"(first: [{i}] = {float(t.reshape(-1)[i]):.4g}), which no trained network holds "
                             f"(a damaged file or a diverged run): refusing to use this network")


def strip_checkpoint(src: Path, dst: Path, dataset: Path | None = None) -> Path:
    """A model-only copy (no optimizer state) of a finished run, small enough to commit; it still
    holds step, config, the loss history and the data record, and loads with model_from_checkpoint.
    `dataset` records (or checks) the dataset it was trained on: a checkpoint from before the data
    record is stamped with it; one that has a record must agree with it."""
    model_from_checkpoint(src)                  # a network no command would load is not shipped
    state = load_checkpoint(src)
    state.pop("optimizer", None)
    state.pop("average", None)           # the running average a resumed run would go on with
    if dataset is not None:
        rec = data_record(dataset)
        old = state.get("data")
        if old and old.get("fingerprint") and rec["fingerprint"] and old["fingerprint"] != rec["fingerprint"]:
            raise SystemExit(f"checkpoint {src} was trained on dataset {old['fingerprint']}, not {dataset} "
                             f"({rec['fingerprint']})")
        state["data"] = {**rec, **(old or {})}
        # the trials it trained on (validation included), by name: evaluate then knows which
        # frames are held out from it whatever split another dataset's draw gives that name
        ds = Dataset.load(dataset)
        state["data"]["train_trials"] = sorted({f"{ds.clips[c]['dataset']}/{ds.clips[c]['trial']}"
                                                for c, _, _ in ds.segments(state["config"].get("split", "paper"), "train")})
    dst.parent.mkdir(parents=True, exist_ok=True)
    torch.save(state, dst)
    return dst


def require_config_matches_tensors(path, cfg: ModelConfig, tensors: dict) -> None:
    """SystemExit unless model_config agrees with the stored tensors, checked before the network
    is built: a config of absurd sizes (lstm_hidden 10^6) would allocate terabytes first."""
    expect = {"x_mean": (cfg.x_dim,), "y_mean": (cfg.y_dim,), "units.0.lstm.weight_hh_l0": (4 * cfg.lstm_hidden, cfg.lstm_hidden),
              "units.0.fc.0.weight": (cfg.unit_fc, cfg.lstm_hidden), "final.0.weight": (cfg.final_fc, None)}
    if cfg.y_dim != sk.Y_DIM:      # x_dim is checked by ModelConfig against its heading_history_s
        raise SystemExit(f"checkpoint {path}: model_config y_dim {cfg.y_dim}: the runtime's is {sk.Y_DIM}")
    for name, shape in expect.items():
        t = tensors.get(name)
        if t is None or len(t.shape) != len(shape) or any(w is not None and w != d for w, d in zip(shape, t.shape)):
            raise SystemExit(f"checkpoint {path}: model_config {cfg.to_dict()} does not match tensor {name!r} "
                             f"({'missing' if t is None else list(t.shape)})")


def model_from_checkpoint(path: Path) -> GeoPoseNet:
    """The network of a checkpoint, in eval mode; SystemExit if it is unusable (see load_checkpoint)
    or any of its tensors is not finite."""
    state = load_checkpoint(path)
    try:
        cfg = ModelConfig(**state["model_config"])
    except (TypeError, ValueError) as e:
        raise SystemExit(f"checkpoint {path}: bad model_config: {e}") from None
    require_config_matches_tensors(path, cfg, state["model"])
    model = GeoPoseNet(cfg)
    try:
        model.load_state_dict(state["model"])
    except RuntimeError as e:
        raise SystemExit(f"checkpoint {path} does not match the model: {e}")
    require_finite(model, f"checkpoint {path}")
    model.window = int(state["config"].get("window", TrainConfig.window))
    model.eval()
    return model


def plot_curves(history, path: Path, title: str):
    if not history:
        return
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    s = [h["step"] for h in history]
    fig, ax = plt.subplots(figsize=(6, 3.5), dpi=110)
    ax.plot(s, [h["train"] for h in history], label="train")
    ax.plot(s, [h["val"] for h in history], label="validation")
    avg = [h for h in history if "average" in h]
    if avg:
        ax.plot([h["step"] for h in avg], [h["average"]["val"] for h in avg], label="validation, weight average")
    ax.set_xlabel("iteration")
    ax.set_ylabel("loss (Eq. 15, normalised Y)")
    ax.set_yscale("log")
    ax.set_title(title, fontsize=9)
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
