"""Running a trained network over clips in the two deployment modes, exactly as the runtime does:
windowed (each frame sees the last `net.window` frames, the checkpoint's training window, from a zero
state; before that many frames exist the window is padded at the front with the first frame, as
Runtime/Core's WindowedHistory does) and streaming
(one step per frame, state carried from a zero state at the clip's start)."""
from __future__ import annotations

import numpy as np
import torch

from . import features as F
from .constants import RATE_HZ


def network_x(net, x: np.ndarray, m: np.ndarray) -> np.ndarray:
    """X (T, 27) of one stream as `net` reads it: with the heading history of its avatar frames
    m (T, 3, 3), from the stream's first frame, appended when the network was trained with one."""
    taus = net.cfg.heading_history_s
    if not taus:
        return x
    return np.concatenate([x, F.heading_history(m, RATE_HZ, taus)[0].astype(x.dtype)], axis=-1)


def _require_width(net, x: np.ndarray) -> None:
    if x.shape[-1] != net.cfg.x_dim:
        raise ValueError(f"the network reads {net.cfg.x_dim} input columns, got {x.shape[-1]} "
                         f"(inference.network_x appends the heading history)")


def windows(x: np.ndarray, frames: np.ndarray, window: int) -> np.ndarray:
    """(T, 27) clip, frame indices -> (N, window, 27) windows ending at those frames."""
    padded = np.concatenate([np.repeat(x[:1], window - 1, axis=0), x], axis=0)
    idx = frames[:, None] + np.arange(window)[None]
    return padded[idx]


@torch.no_grad()
def run_windowed(net, x: np.ndarray, frames: np.ndarray | None = None, batch: int = 512) -> np.ndarray:
    _require_width(net, x)
    frames = np.arange(len(x)) if frames is None else frames
    out = np.empty((len(frames), net.cfg.y_dim), dtype=np.float32)
    for i in range(0, len(frames), batch):
        w = torch.from_numpy(windows(x, frames[i:i + batch], net.window).astype(np.float32))
        y, _ = net(w, None)
        out[i:i + batch] = y[:, -1].numpy()
    return out


@torch.no_grad()
def run_streaming(net, clips: list, group: int = 16) -> list:
    """Several clips (each (T_i, 27)), each stepped from a zero state. Clips of similar length share
    a batch (padded at the end, which cannot affect earlier outputs of a causal LSTM)."""
    for x in clips:
        _require_width(net, x)
    out = [None] * len(clips)
    order = sorted(range(len(clips)), key=lambda i: len(clips[i]))
    for k in range(0, len(order), group):
        idx = order[k:k + group]
        t_max = max(len(clips[i]) for i in idx)
        xb = np.zeros((len(idx), t_max, clips[idx[0]].shape[1]), dtype=np.float32)
        for r, i in enumerate(idx):
            xb[r, :len(clips[i])] = clips[i]
            xb[r, len(clips[i]):] = clips[i][-1]
        y, _ = net(torch.from_numpy(xb), None)     # the same as stepping frame by frame (LSTM)
        for r, i in enumerate(idx):
            out[i] = y[r, :len(clips[i])].numpy()
    return out
