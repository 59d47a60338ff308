"""The constants that belong to a trained network and travel with it (Documentation~/conventions.md,
"Model constants"): export writes them into both ONNX graphs' metadata and the weights file, and
every runtime reads them from there instead of keeping its own copy.

- training_eye_height: the standing HMD height of the training subjects (metres, the dataset's
  `standing_hmd_height`); the runtime scales every user to it.
- window: frames in a windowed input (the training config's `window`).
- rate_hz: the model's clock (the rate `prepare` resamples every clip to).
- hmd_offset, controller_offsets: where the imaginary trackers sit in their joint's canonical frame.
- rest_offsets: the reference adult's rest offsets, the skeleton a runtime poses when it has no rig.
- heading_history_s: the time constants of the heading history the network reads after the 27
  tracker columns (features.heading_history); written only for a network that reads one, so a
  model without it reads as before.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import skeleton as sk

RATE_HZ = 60   # every clip is resampled to this rate (readers.load_motion's target rate)

# Metadata keys of the ONNX graphs; the weights file uses the same names without the prefix.
PREFIX = "geopose."
SCALARS = ("training_eye_height", "window", "rate_hz")
VECTORS = ("hmd_offset", "left_controller_offset", "right_controller_offset", "rest_offsets")
OPTIONAL = ("heading_history_s",)   # vectors written only when not empty


@dataclass(frozen=True)
class ModelConstants:
    training_eye_height: float
    window: int
    rate_hz: int
    hmd_offset: tuple
    left_controller_offset: tuple
    right_controller_offset: tuple
    rest_offsets: tuple          # 22 x 3, flattened
    heading_history_s: tuple = ()

    def __post_init__(self):
        if not 0.9 <= self.training_eye_height <= 2.3:
            raise ValueError(f"training eye height {self.training_eye_height} m is not a standing eye height")
        if self.window <= 0 or self.rate_hz <= 0:
            raise ValueError(f"window {self.window} and rate {self.rate_hz} Hz must be positive")
        if len(self.rest_offsets) != 3 * sk.N_POINTS:
            raise ValueError(f"rest_offsets has {len(self.rest_offsets)} values, not {3 * sk.N_POINTS}")
        if not all(0.0 < t < float("inf") for t in self.heading_history_s):
            raise ValueError(f"heading_history_s {list(self.heading_history_s)}: every time constant must be > 0 s")

    @classmethod
    def of_checkpoint(cls, state: dict, window: int, source) -> "ModelConstants":
        """From a checkpoint dict (the data record train or `ship --dataset` wrote, and its network's
        heading history) and its training window; SystemExit naming what is missing."""
        data = state.get("data") or {}
        eye = data.get("standing_hmd_height")
        if not isinstance(eye, (int, float)):
            raise SystemExit(f"checkpoint {source} does not record its training data's standing HMD height: "
                             f"stamp it with `geopose ship --checkpoint {source} --dataset DIR --out ...`")
        return cls(training_eye_height=round(float(eye), 3), window=int(window),
                   rate_hz=RATE_HZ, hmd_offset=_floats(sk.HMD_OFFSET),
                   left_controller_offset=_floats(sk.CONTROLLER_OFFSET["left"]),
                   right_controller_offset=_floats(sk.CONTROLLER_OFFSET["right"]),
                   rest_offsets=_floats(sk.REFERENCE_OFFSETS),
                   heading_history_s=tuple(float(t) for t in (state.get("model_config") or {}).get("heading_history_s", ())))

    def values(self) -> dict:
        """name -> list of floats, in SCALARS + VECTORS + OPTIONAL order (the weights file's constants
        block), an empty optional one left out."""
        return {k: [float(v)] if k in SCALARS else [float(x) for x in v]
                for k in SCALARS + VECTORS + OPTIONAL for v in [getattr(self, k)]
                if k not in OPTIONAL or len(v)}

    def metadata(self) -> dict:
        """ONNX metadata entries: integers as integers, other numbers with 9 significant digits,
        vectors comma-separated."""
        out = {}
        for k, v in self.values().items():
            out[PREFIX + k] = ",".join(str(int(x)) if k in ("window", "rate_hz") else f"{x:.9g}" for x in v)
        return out


def _floats(a) -> tuple:
    return tuple(float(x) for x in np.asarray(a, dtype=np.float64).reshape(-1))
