"""The GeoPose network: nine propagating LSTM units (p-LSTM chain) and a final regressor.

Unit k (the GeoPose paper's p-LSTM chain; Documentation~/conventions.md for the joint grouping):
  input  = X (normalised) ++ pose cue from earlier units
  LSTM(100) -> FC(150) -> ReLU -> Linear -> the unit's joints (in normalised Y units)
  (while training, TrainConfig.dropout may drop LSTM outputs before the FC; never at inference)
Pose cue: concatenation along units 1-5 and 6-9; elimination between 5 and 6 drops the upper-body
rotations (units 2-5), so the legs see the trackers and the pelvis only. The final FC (256) sees
X and every unit's output (the last cue plus the upper body the elimination dropped, because it
regresses the whole Y).

The recurrent state is explicit: `forward(x, state) -> (y, state)` with `state = (h, c)`, each
`[9, B, 100]`; `None` means zeros (the windowed mode).
"""
from __future__ import annotations

from dataclasses import asdict, dataclass

import torch
from torch import nn

from . import features as F
from . import skeleton as sk


@dataclass
class ModelConfig:
    x_dim: int = sk.X_DIM
    y_dim: int = sk.Y_DIM
    lstm_hidden: int = 100
    unit_fc: int = 150
    final_fc: int = 256
    # Time constants (s) of features.heading_history, whose columns follow X's 27 tracker columns.
    heading_history_s: tuple = ()

    def __post_init__(self):
        self.heading_history_s = tuple(float(t) for t in self.heading_history_s)
        want = sk.X_DIM + F.HISTORY_DIM * len(self.heading_history_s)
        if self.x_dim != want:
            raise ValueError(f"ModelConfig: x_dim {self.x_dim} with heading_history_s {self.heading_history_s} "
                             f"(expected {want})")

    @classmethod
    def for_history(cls, heading_history_s) -> "ModelConfig":
        return cls(x_dim=sk.X_DIM + F.HISTORY_DIM * len(heading_history_s), heading_history_s=tuple(heading_history_s))

    def to_dict(self) -> dict:
        return asdict(self)


def cue_sources(k: int) -> list[int]:
    """Earlier units whose outputs enter unit k's pose cue (0-based units)."""
    if k <= 4:
        return list(range(k))
    return [0] + list(range(5, k))          # elimination: drop units 1-4 (spine, head, arms)


class Unit(nn.Module):
    def __init__(self, n_in: int, n_out: int, cfg: ModelConfig):
        super().__init__()
        self.lstm = nn.LSTM(n_in, cfg.lstm_hidden, batch_first=True)
        self.fc = nn.Sequential(nn.Linear(cfg.lstm_hidden, cfg.unit_fc), nn.ReLU(), nn.Linear(cfg.unit_fc, n_out))

    def forward(self, x, h, c, dropout: float = 0.0):
        out, (h, c) = self.lstm(x, (h, c))
        return self.fc(nn.functional.dropout(out, dropout, self.training)), h, c


class GeoPoseNet(nn.Module):
    def __init__(self, cfg: ModelConfig | None = None):
        super().__init__()
        self.cfg = cfg or ModelConfig()
        self.window = None   # frames of a windowed input: the training window, set by train / model_from_checkpoint
        self.dropout = 0.0   # on each unit's LSTM output in train() mode only (TrainConfig.dropout)
        slices = sk.unit_slices()
        self.out_dims = [len(s) for s in slices]
        for k, s in enumerate(slices):
            self.register_buffer(f"slice{k}", torch.as_tensor(s, dtype=torch.long), persistent=False)
        units = []
        for k in range(len(slices)):
            n_in = self.cfg.x_dim + sum(self.out_dims[j] for j in cue_sources(k))
            units.append(Unit(n_in, self.out_dims[k], self.cfg))
        self.units = nn.ModuleList(units)
        self.final = nn.Sequential(nn.Linear(self.cfg.x_dim + self.cfg.y_dim, self.cfg.final_fc), nn.ReLU(),
                                   nn.Linear(self.cfg.final_fc, self.cfg.y_dim))
        # Normalisation statistics (training split only); baked into the exported graphs.
        self.register_buffer("x_mean", torch.zeros(self.cfg.x_dim))
        self.register_buffer("x_std", torch.ones(self.cfg.x_dim))
        self.register_buffer("y_mean", torch.zeros(self.cfg.y_dim))
        self.register_buffer("y_std", torch.ones(self.cfg.y_dim))

    @property
    def n_units(self) -> int:
        return len(self.units)

    def zero_state(self, batch: int, device=None):
        z = torch.zeros(self.n_units, batch, self.cfg.lstm_hidden, device=device)
        return z, z.clone()

    def forward_normalized(self, xn, state=None):
        """xn [B, T, 27] normalised -> (per-unit outputs, final Yn [B, T, 111], new state)."""
        b = xn.shape[0]
        h0, c0 = state if state is not None else self.zero_state(b, xn.device)
        outs, hs, cs = [], [], []
        for k, unit in enumerate(self.units):
            inp = torch.cat([xn] + [outs[j] for j in cue_sources(k)], dim=-1)
            o, h, c = unit(inp, h0[k:k + 1], c0[k:k + 1], self.dropout)
            outs.append(o)
            hs.append(h)
            cs.append(c)
        y = self.final(torch.cat([xn] + outs, dim=-1))
        return outs, y, (torch.cat(hs, 0), torch.cat(cs, 0))

    def forward(self, x, state=None, normalized: bool = False):
        """Raw X [B, T, 27] -> (raw Y [B, T, 111], state). `(y, h) = f(x, h)`.
        With normalized=True: forward_normalized (the training path, and what DDP wraps)."""
        if normalized:
            return self.forward_normalized(x, state)
        _, yn, state = self.forward_normalized((x - self.x_mean) / self.x_std, state)
        return yn * self.y_std + self.y_mean, state

    def unit_targets(self, yn):
        """Split a normalised Y [B, T, 111] into the per-unit targets."""
        return [yn[..., getattr(self, f"slice{k}")] for k in range(self.n_units)]
