"""Checkpoint -> geopose-weights.bytes: the same network as the ONNX graphs, as plain float32
tensors for the managed C# backend (Runtime/Core/Model/Managed). Format (little-endian), written
down in Documentation~/conventions.md ("Managed weights file"):

  "GPW1"  int32 version (2)
  int32 x_dim, y_dim, lstm_hidden, unit_fc, final_fc, n_units
  n_units x (int32 out_dim, int32 n_cues, int32 cue unit indices...)
  int32 n_tensors, then per tensor: int32 name length, UTF-8 name, int32 rank, int32 dims..., float32 data
  32 bytes: SHA-256 of every byte before it (version 2; version 1 ends after the last tensor)
Tensors keep PyTorch's names and layouts ([out, in] for weights; LSTM gates in i, f, g, o order),
then x_mean, x_std, y_mean, y_std. A reader checks every name and shape, so a file from another
network fails with the tensor's name rather than producing a wrong pose.

Why SHA-256 rather than CRC-32: both stdlibs have it (hashlib; .NET's
System.Security.Cryptography, in Unity's profile too), a 3 MB file hashes in milliseconds at load,
and it also tells a deliberately altered file apart, which a CRC does not. Values are checked too,
on both sides: a NaN, an infinity or |w| > MAX_ABS_WEIGHT is refused by name, because a checksum
only proves the file is the one export wrote, not that the checkpoint was sane.
"""
from __future__ import annotations

import hashlib
import struct
from pathlib import Path

import numpy as np

from .model import cue_sources

MAGIC = b"GPW1"
FORMAT_VERSION = 2
CHECKSUM_BYTES = 32
MAX_ABS_WEIGHT = 1e4   # a trained weight stays far below; beyond is a damaged file or a diverged run


def check_values(name: str, a: np.ndarray, source: str = "weights") -> None:
    """Refuses a non-finite or implausibly large value, naming the tensor and the flat index."""
    flat = np.asarray(a, dtype=np.float32).reshape(-1)
    with np.errstate(invalid="ignore"):
        bad = ~np.isfinite(flat) | (np.abs(flat) > MAX_ABS_WEIGHT)
    if bad.any():
        i = int(np.argmax(bad))
        v = flat[i]
        why = "not finite" if not np.isfinite(v) else f"beyond +-{MAX_ABS_WEIGHT:g}: not a trained weight"
        raise ValueError(f"{source}: {name}[{i}] is {v!s}: {why}")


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
        check_values(name, a, str(path))
        b = name.encode("utf-8")
        out += struct.pack(f"<i{len(b)}si", len(b), b, a.ndim) + struct.pack(f"<{a.ndim}i", *a.shape) + a.tobytes()
    out += hashlib.sha256(out).digest()
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(bytes(out))
    return path


def read_weights(path: Path) -> tuple[dict, dict[str, np.ndarray]]:
    """The inverse, for tests and tools: (header, tensors by name). Checks the SHA-256 (version 2;
    version 1 has none and reads as before) and every value; raises ValueError naming the file."""
    data = Path(path).read_bytes()
    if data[:4] != MAGIC:
        raise ValueError(f"{path}: not a GeoPose weights file (magic {data[:4]!r})")
    if len(data) < 8:
        raise ValueError(f"{path}: truncated inside the header")
    pos = 4

    def ints(n):
        nonlocal pos
        if pos + 4 * n > end:
            raise ValueError(f"{path}: byte {pos}: file ends inside a field (truncated)")
        v = struct.unpack_from(f"<{n}i", data, pos)
        pos += 4 * n
        return v

    end = len(data)
    (version,) = ints(1)
    if version not in (1, FORMAT_VERSION):
        raise ValueError(f"{path}: format version {version}, this reader reads 1 to {FORMAT_VERSION}")
    if version >= 2:
        end = len(data) - CHECKSUM_BYTES
        if end < pos:
            raise ValueError(f"{path}: truncated inside the header")
        actual, recorded = hashlib.sha256(data[:end]).hexdigest(), data[end:].hex()
        if actual != recorded:
            raise ValueError(f"{path}: checksum mismatch: the SHA-256 of bytes 0-{end - 1} is {actual}, "
                             f"the file records {recorded}: the file is damaged (truncated or altered)")
    x_dim, y_dim, hidden, unit_fc, final_fc, n_units = ints(6)
    units = []
    for _ in range(n_units):
        out_dim, n_cues = ints(2)
        units.append({"out_dim": out_dim, "cues": list(ints(n_cues))})
    tensors = {}
    (n_tensors,) = ints(1)
    for _ in range(n_tensors):
        (n,) = ints(1)
        if n <= 0 or n > 256 or pos + n > end:
            raise ValueError(f"{path}: byte {pos}: tensor name length {n}")
        name = data[pos:pos + n].decode("utf-8")
        pos += n
        (rank,) = ints(1)
        shape = ints(rank)
        count = int(np.prod(shape)) if rank else 1
        if pos + 4 * count > end:
            raise ValueError(f"{path}: byte {pos}: {name} runs past the end of the file")
        tensors[name] = np.frombuffer(data, "<f4", count, pos).reshape(shape)
        check_values(name, tensors[name], str(path))
        pos += 4 * count
    if pos != end:
        raise ValueError(f"{path}: {end - pos} bytes left after the last tensor")
    header = {"version": version, "x_dim": x_dim, "y_dim": y_dim, "lstm_hidden": hidden, "unit_fc": unit_fc,
              "final_fc": final_fc, "units": units}
    return header, tensors
