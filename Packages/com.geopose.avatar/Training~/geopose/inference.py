"""Running a trained network over clips in the two deployment modes, exactly as the runtime does:
windowed (each frame sees the last `net.window` frames, the checkpoint's training window, from a zero
state; before that many frames exist the window is padded at the front with the first frame, as
Runtime/Core's WindowedHistory does) and streaming
(one step per frame, state carried from a zero state at the clip's start)."""
from __future__ import annotations

import numpy as np
import torch


def windows(x: np.ndarray, frames: np.ndarray, window: int) -> np.ndarray:
    """(T, 27) clip, frame indices -> (N, window, 27) windows ending at those frames."""
    padded = np.concatenate([np.repeat(x[:1], window - 1, axis=0), x], axis=0)
    idx = frames[:, None] + np.arange(window)[None]
    return padded[idx]


@torch.no_grad()
def run_windowed(net, x: np.ndarray, frames: np.ndarray | None = None, batch: int = 512) -> np.ndarray:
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
