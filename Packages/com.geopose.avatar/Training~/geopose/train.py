"""Training: windowed (35-frame windows, zero state) or streaming (truncated BPTT over longer
sequences with the LSTM state carried). Single process, or data-parallel under `torchrun`
(DistributedDataParallel; gloo on CPU, nccl on GPU). Checkpoints hold model, optimizer, step and
config; a run resumes from its checkpoint after a stop."""
from __future__ import annotations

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

from . import jsonio
from .dataset import Dataset
from .features import reframe
from .loss import LossWeights, geopose_loss
from .model import GeoPoseNet, ModelConfig
from .progress import bar as progress_bar


@dataclass
class TrainConfig:
    mode: str = "windowed"        # windowed | streaming
    frame: str = "avatar"         # avatar | head-world (baseline: the same net on head-relative world inputs)
    split: str = "paper"          # paper | heldout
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

    def __post_init__(self):
        if self.mode not in ("windowed", "streaming"):
            raise ValueError(f"TrainConfig.mode: '{self.mode}' is not windowed|streaming")
        if self.frame not in ("avatar", "head-world"):
            raise ValueError(f"TrainConfig.frame: '{self.frame}' is not avatar|head-world")
        if self.split not in ("paper", "heldout"):
            raise ValueError(f"TrainConfig.split: '{self.split}' is not paper|heldout")
        for f in ("iterations", "batch", "window", "chunks", "lr_every"):
            if getattr(self, f) <= 0:
                raise ValueError(f"TrainConfig.{f} must be positive, got {getattr(self, f)}")

    @classmethod
    def from_dict(cls, d: dict) -> "TrainConfig":
        known = {f.name for f in fields(cls)}
        unknown = set(d) - known
        if unknown:
            raise ValueError(f"TrainConfig: unknown fields {sorted(unknown)}")
        return cls(**d)


def train_runs(ds: Dataset, cfg: TrainConfig):
    """Train and validation runs: [global start, global end) of contiguous frames of the train side.
    Validation takes a seeded val_fraction of the train segments (never the test side)."""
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
    return [(a, b) for a, b, _ in runs[False]], [(a, b) for a, b, _ in runs[True]]


def window_starts(runs, length):
    starts = [np.arange(a, b - length + 1) for a, b in runs if b - a >= length]
    return np.concatenate(starts) if starts else np.zeros(0, dtype=np.int64)


def load_arrays(ds: Dataset, cfg: TrainConfig):
    x, y = ds.x, ds.y
    if cfg.frame == "head-world":
        x, y = reframe(ds.x, ds.y, ds.origin, ds.m, "head-world")
    return x.astype(np.float32), y.astype(np.float32)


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
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    ds = Dataset.load(dataset)
    x_all, y_all = load_arrays(ds, cfg)
    train_r, val_r = train_runs(ds, cfg)
    seq = cfg.window * (cfg.chunks if cfg.mode == "streaming" else 1)
    starts = window_starts(train_r, seq)
    val_starts = window_starts(val_r, cfg.window)
    if len(starts) == 0:
        raise SystemExit(f"train: no training sequence of {seq} frames in split '{cfg.split}'")
    train_idx = np.concatenate([np.arange(a, b) for a, b in train_r])

    model = GeoPoseNet(ModelConfig())
    with torch.no_grad():
        model.x_mean.copy_(torch.from_numpy(x_all[train_idx].mean(0)))
        model.x_std.copy_(torch.from_numpy(np.maximum(x_all[train_idx].std(0), 1e-2)))
        model.y_mean.copy_(torch.from_numpy(y_all[train_idx].mean(0)))
        model.y_std.copy_(torch.from_numpy(np.maximum(y_all[train_idx].std(0), 1e-2)))
    opt = torch.optim.Adam(model.parameters(), lr=cfg.lr)
    step, history = 0, []
    ckpt = out / "checkpoint.pt"
    if ckpt.exists():
        state = load_checkpoint(ckpt)
        model.load_state_dict(state["model"])
        opt.load_state_dict(state["optimizer"])
        step, history = state["step"], state.get("history", [])
        log(f"resumed {ckpt} at step {step}")
    elif cfg.init:
        state = load_checkpoint(Path(cfg.init))
        model.load_state_dict(state["model"])
        log(f"initialised from {cfg.init} (step {state['step']})")
    model.to(device)
    net = model
    if world > 1:
        from torch.nn.parallel import DistributedDataParallel
        net = DistributedDataParallel(model)
    sched = torch.optim.lr_scheduler.StepLR(opt, cfg.lr_every, gamma=cfg.lr_decay)
    for g in opt.param_groups:
        g["lr"] = cfg.lr * cfg.lr_decay ** (step // cfg.lr_every)
    rng = np.random.default_rng(cfg.seed * 1000 + rank + step)
    local_batch = max(1, cfg.batch // world)
    xt, yt = torch.from_numpy(x_all), torch.from_numpy(y_all)
    offs = torch.arange(cfg.window)
    w = LossWeights()
    bar = progress_bar(cfg.iterations, "training", "it", progress and rank == 0, initial=step)
    t0, it0 = time.time(), step
    mean_x, std_x = model.x_mean.to(device), model.x_std.to(device)
    mean_y, std_y = model.y_mean.to(device), model.y_std.to(device)
    recent = []
    if rank == 0 and step == 0:
        history.append({"step": 0, "train": float("nan"), "lr": cfg.lr, "it_per_s": 0.0,
                        "val": validate(model, x_all, y_all, val_starts, cfg.window, device, w)})
    # Truncated BPTT with persistent cursors: each batch row walks through a sequence of
    # `chunks` windows, carrying its LSTM state from one iteration to the next, then restarts
    # at a random place with a zero state. chunks=1 is the windowed mode (always a zero state);
    # with chunks>1 a 1/chunks share of the windows still starts from zero, so the one network
    # serves both the windowed and the streaming export.
    chunks = cfg.chunks if cfg.mode == "streaming" else 1
    pos = rng.choice(starts, local_batch)
    left = rng.integers(1, chunks + 1, local_batch)
    state = model.zero_state(local_batch, device)
    while step < cfg.iterations:
        net.train()
        fresh = left <= 0
        if fresh.any():
            pos[fresh] = rng.choice(starts, int(fresh.sum()))
            left[fresh] = chunks
            keep = torch.from_numpy(~fresh).to(device=device, dtype=torch.float32)[None, :, None]
            state = (state[0] * keep, state[1] * keep)
        idx = torch.from_numpy(pos)[:, None] + offs
        xb = (xt[idx].to(device) - mean_x) / std_x
        yb = (yt[idx].to(device) - mean_y) / std_y
        outs, yn, state = _fwd(net, xb, state)
        loss = geopose_loss(model, outs, yn, yb, w)
        opt.zero_grad(set_to_none=True)
        loss.backward()
        opt.step()
        state = (state[0].detach(), state[1].detach())
        pos += cfg.window
        left -= 1
        recent.append(float(loss))
        sched.step()
        step += 1
        bar.update(1)
        if rank == 0 and (step % cfg.val_every == 0 or step == cfg.iterations):
            val = validate(model, x_all, y_all, val_starts, cfg.window, device, w)
            its = (step - it0) / max(time.time() - t0, 1e-9)
            history.append({"step": step, "train": float(np.mean(recent)), "val": val,
                            "lr": opt.param_groups[0]["lr"], "it_per_s": its})
            recent = []
            log(f"step {step}: train {history[-1]['train']:.5f} val {val:.5f} lr {history[-1]['lr']:.2e} "
                f"({its:.2f} it/s)")
        if rank == 0 and (step % cfg.ckpt_every == 0 or step == cfg.iterations or step in cfg.snapshots):
            save_checkpoint(ckpt, model, opt, step, cfg, history)
            if step in cfg.snapshots:
                shutil.copy(ckpt, out / f"checkpoint-{step}.pt")
    bar.close()
    if world > 1:
        import torch.distributed as dist
        dist.barrier()
        dist.destroy_process_group()
    result = {"step": step, "history": history, "seconds": time.time() - t0,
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


@torch.no_grad()
def validate(model, x_all, y_all, starts, window, device, w, max_windows=2048):
    if len(starts) == 0:
        return float("nan")
    model.eval()
    sel = starts if len(starts) <= max_windows else starts[np.linspace(0, len(starts) - 1, max_windows).astype(int)]
    idx = torch.from_numpy(sel)[:, None] + torch.arange(window)
    total, n = 0.0, 0
    for i in range(0, len(idx), 1024):
        b = idx[i:i + 1024]
        xb = (torch.from_numpy(x_all)[b].to(device) - model.x_mean) / model.x_std
        yb = (torch.from_numpy(y_all)[b].to(device) - model.y_mean) / model.y_std
        outs, yn, _ = model.forward_normalized(xb)
        total += float(geopose_loss(model, outs, yn, yb, w)) * len(b)
        n += len(b)
    return total / n


def save_checkpoint(path: Path, model, opt, step, cfg, history):
    tmp = Path(str(path) + ".tmp")
    torch.save({"model": model.state_dict(), "optimizer": opt.state_dict(), "step": step,
                "config": asdict(cfg), "model_config": model.cfg.to_dict(), "history": history}, tmp)
    os.replace(tmp, path)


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
    """SystemExit naming the first parameter or buffer that holds a NaN or an infinity."""
    for name, t in list(net.named_parameters()) + list(net.named_buffers()):
        bad = ~torch.isfinite(t)
        if bool(bad.any()):
            raise SystemExit(f"{source}: tensor '{name}' has {int(bad.sum())} non-finite value(s) (NaN or inf) "
                             f"of {t.numel()}: refusing to use this network")


def strip_checkpoint(src: Path, dst: Path) -> Path:
    """A model-only copy (no optimizer state) of a finished run, small enough to commit; it still
    holds step, config and the loss history, and loads with model_from_checkpoint."""
    state = load_checkpoint(src)
    state.pop("optimizer", None)
    dst.parent.mkdir(parents=True, exist_ok=True)
    torch.save(state, dst)
    return dst


def model_from_checkpoint(path: Path) -> GeoPoseNet:
    """The network of a checkpoint, in eval mode; SystemExit if it is unusable (see load_checkpoint)
    or any of its tensors is not finite."""
    state = load_checkpoint(path)
    try:
        model = GeoPoseNet(ModelConfig(**state["model_config"]))
    except (TypeError, ValueError) as e:
        raise SystemExit(f"checkpoint {path}: bad model_config: {e}") from None
    try:
        model.load_state_dict(state["model"])
    except RuntimeError as e:
        raise SystemExit(f"checkpoint {path} does not match the model: {e}")
    require_finite(model, f"checkpoint {path}")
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
    ax.set_xlabel("iteration")
    ax.set_ylabel("loss (Eq. 15, normalised Y)")
    ax.set_yscale("log")
    ax.set_title(title, fontsize=9)
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
