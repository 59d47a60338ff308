"""Checkpoint -> geopose-weights.bytes: the same network as the ONNX graphs, as plain float32
tensors for the managed C# backend (Runtime/Core/Model/Managed). Format (little-endian), written
down in Documentation~/conventions.md ("Managed weights file"):

  "GPW1"  int32 version
  int32 x_dim, y_dim, lstm_hidden, unit_fc, final_fc, n_units
  n_units x (int32 out_dim, int32 n_cues, int32 cue unit indices...)
  int32 n_tensors, then per tensor: int32 name length, UTF-8 name, int32 rank, int32 dims..., float32 data
Tensors keep PyTorch's names and layouts ([out, in] for weights; LSTM gates in i, f, g, o order),
then x_mean, x_std, y_mean, y_std. A reader checks every name and shape, so a file from another
network fails with the tensor's name rather than producing a wrong pose.
"""
from __future__ import annotations

import struct
from pathlib import Path

import numpy as np

from .model import cue_sources

MAGIC = b"GPW1"
FORMAT_VERSION = 1


def tensor_order(n_units: int) -> list[str]:
    names = []
    for k in range(n_units):
        p = f"units.{k}."
        names += [p + "lstm.weight_ih_l0", p + "lstm.weight_hh_l0", p + "lstm.bias_ih_l0", p + "lstm.bias_hh_l0",
                  p + "fc.0.weight", p + "fc.0.bias", p + "fc.2.weight", p + "fc.2.bias"]
    names += ["final.0.weight", "final.0.bias", "final.2.weight", "final.2.bias", "x_mean", "x_std", "y_mean", "y_std"]
    return names


def write_weights(net, path: Path) -> Path:
    cfg = net.cfg
    state = {k: v.detach().cpu().numpy() for k, v in net.state_dict().items()}
    out = bytearray(MAGIC)
    out += struct.pack("<i", FORMAT_VERSION)
    out += struct.pack("<6i", cfg.x_dim, cfg.y_dim, cfg.lstm_hidden, cfg.unit_fc, cfg.final_fc, net.n_units)
    for k in range(net.n_units):
        cues = cue_sources(k)
        out += struct.pack(f"<2i{len(cues)}i", net.out_dims[k], len(cues), *cues)
    names = tensor_order(net.n_units)
    out += struct.pack("<i", len(names))
    for name in names:
        a = np.ascontiguousarray(state[name], dtype="<f4")
        b = name.encode("utf-8")
        out += struct.pack(f"<i{len(b)}si", len(b), b, a.ndim) + struct.pack(f"<{a.ndim}i", *a.shape) + a.tobytes()
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(bytes(out))
    return path


def read_weights(path: Path) -> tuple[dict, dict[str, np.ndarray]]:
    """The inverse, for tests and tools: (header, tensors by name)."""
    data = Path(path).read_bytes()
    if data[:4] != MAGIC:
        raise ValueError(f"{path}: not a GeoPose weights file (magic {data[:4]!r})")
    pos = 4

    def ints(n):
        nonlocal pos
        v = struct.unpack_from(f"<{n}i", data, pos)
        pos += 4 * n
        return v

    (version,) = ints(1)
    x_dim, y_dim, hidden, unit_fc, final_fc, n_units = ints(6)
    units = []
    for _ in range(n_units):
        out_dim, n_cues = ints(2)
        units.append({"out_dim": out_dim, "cues": list(ints(n_cues))})
    tensors = {}
    (n_tensors,) = ints(1)
    for _ in range(n_tensors):
        (n,) = ints(1)
        name = data[pos:pos + n].decode("utf-8")
        pos += n
        (rank,) = ints(1)
        shape = ints(rank)
        count = int(np.prod(shape)) if rank else 1
        tensors[name] = np.frombuffer(data, "<f4", count, pos).reshape(shape)
        pos += 4 * count
    header = {"version": version, "x_dim": x_dim, "y_dim": y_dim, "lstm_hidden": hidden, "unit_fc": unit_fc,
              "final_fc": final_fc, "units": units}
    return header, tensors
