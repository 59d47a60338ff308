"""Checkpoint -> the two ONNX graphs Runtime/ loads (and geopose-weights.bytes, the same network for the
managed C# backend) (Documentation~/conventions.md, "ONNX models").

windowed : x [B, 35, X]                        -> y [B, 111]  (the last frame; zero initial state)
streaming: x [B, X], h [9, B, 100], c [9, B, 100] -> y [B, 111], h_out, c_out
X: the 27 tracker columns, then the heading history's 2 per time constant when the network reads one
(geopose.heading_history_s in the metadata).
Normalisation is baked into both graphs; metadata names joints, the 6D convention and the model's
constants (constants.py: training eye height, window, rate, tracker and rest offsets), which the weights
file carries too.
"""
from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
import torch
from torch import nn

from . import jsonio
from . import skeleton as sk
from .constants import ModelConstants
from .outputs import AtomicFiles, check_folder
from .train import data_record, load_checkpoint, model_from_checkpoint
from .weights import write_weights

OPSET = 15
VERSION = "1"


class Windowed(nn.Module):
    def __init__(self, net):
        super().__init__()
        self.net = net

    def forward(self, x):
        y, _ = self.net(x, None)
        return y[:, -1]


class Streaming(nn.Module):
    """One 60 Hz step. Written in 2-D with sequence-first LSTM copies so the graph has no
    batch-first Transposes and its FC layers become single Gemm nodes: fewer, cheaper nodes for a
    batch-1 call (the runtime's per-node cost dominates at this size). Same weights, same maths
    (tests/test_model.py compares it with the network's own forward)."""

    def __init__(self, net):
        super().__init__()
        self.net = net
        self.cells = nn.ModuleList()
        for unit in net.units:
            lstm = nn.LSTM(unit.lstm.input_size, unit.lstm.hidden_size)   # sequence-first copy
            lstm.load_state_dict(unit.lstm.state_dict())
            self.cells.append(lstm)

    def forward(self, x, h, c):
        from .model import cue_sources
        net = self.net
        xn = (x - net.x_mean) / net.x_std
        outs, hs, cs = [], [], []
        h_in, c_in = h.split(1, 0), c.split(1, 0)          # one Split node each
        for k, (unit, lstm) in enumerate(zip(net.units, self.cells)):
            inp = torch.cat([xn] + [outs[j] for j in cue_sources(k)], dim=-1)
            _, (h2, c2) = lstm(inp.unsqueeze(0), (h_in[k], c_in[k]))
            outs.append(unit.fc(h2[0]))
            hs.append(h2)
            cs.append(c2)
        y = net.final(torch.cat([xn] + outs, dim=-1)) * net.y_std + net.y_mean
        return y, torch.cat(hs, 0), torch.cat(cs, 0)


def metadata(mode: str, constants: ModelConstants) -> dict:
    return {"geopose.version": VERSION, "geopose.mode": mode, "geopose.joints": ",".join(sk.JOINTS),
            "geopose.points": ",".join(sk.POINTS), "geopose.sixd": "columns",
            "geopose.space": "unity-left-handed-y-up-metres",
            "geopose.x": "3 trackers (head, left, right) x [p_a(3), 6D(R_a)(6)]" + (
                ", then (sin, cos) of the angle from the heading to its exponential average per heading_history_s"
                if constants.heading_history_s else ""),
            "geopose.y": "pelvis p_a(3), 6D(R_a pelvis)(6), 6D(local R) x 17 in joint order",
            **constants.metadata()}


def _export(module, args, path: Path, inputs, outputs, dynamic, mode, constants):
    import onnx
    torch.onnx.export(module, args, str(path), opset_version=OPSET, input_names=inputs, output_names=outputs,
                      dynamic_axes=dynamic, do_constant_folding=True)
    m = onnx.load(str(path))
    for k, v in metadata(mode, constants).items():
        p = m.metadata_props.add()
        p.key, p.value = k, v
    m.producer_name = "geopose-avatar"
    onnx.checker.check_model(m)
    onnx.save(m, str(path))
    return path


@torch.no_grad()
def require_finite_output(net, x, source) -> None:
    """SystemExit unless the network's output on x is finite: finite weights can still overflow
    (a weight of 3e38) into inf / NaN, which no graph or weights file may carry."""
    y, _ = net(x, None)
    if not bool(torch.isfinite(y).all()):
        raise SystemExit(f"{source}: the network's output is not finite on its mean input "
                         f"(weights too large?): refusing to export")


def export_models(checkpoint: Path, out: Path, golden: Path | None = None, seed: int = 0,
                  dataset: Path | None = None) -> list[Path]:
    """Both graphs, the weights file and their checksums into ``out`` (golden-model.json into
    ``golden``), all or nothing: every check runs before anything is written, the files are written
    under temporary names and renamed together at the end, so a failed export leaves the previous
    model files, which the checksum file must match, as they were. ``dataset``: the prepared
    dataset a checkpoint without a data record was trained on (train.data_record)."""
    net = model_from_checkpoint(checkpoint)      # refuses NaN / inf / absurd parameters and buffers by name
    n, hdim = net.n_units, net.cfg.lstm_hidden
    win, stream = Windowed(net).eval(), Streaming(net).eval()
    x = torch.zeros(2, net.window, net.cfg.x_dim) + net.x_mean
    require_finite_output(net, x, f"checkpoint {checkpoint}")
    state = load_checkpoint(checkpoint)
    if not state.get("data") and dataset is not None:
        state["data"] = data_record(dataset)
    constants = ModelConstants.of_checkpoint(state, net.window, checkpoint)
    check_folder(out, "export: --out")
    if golden is not None:
        check_folder(golden, "export: --golden")
    names = ["geopose-windowed.onnx", "geopose-streaming.onnx", "geopose-weights.bytes"]
    with AtomicFiles() as files:
        tmp = [files.tmp(out / name) for name in names]
        _export(win, (x,), tmp[0], ["x"], ["y"], {"x": {0: "batch"}, "y": {0: "batch"}}, "windowed", constants)
        _export(stream, (x[:, 0], torch.zeros(n, 2, hdim), torch.zeros(n, 2, hdim)), tmp[1],
                ["x", "h", "c"], ["y", "h_out", "c_out"],
                {"x": {0: "batch"}, "h": {1: "batch"}, "c": {1: "batch"}, "y": {0: "batch"},
                 "h_out": {1: "batch"}, "c_out": {1: "batch"}}, "streaming", constants)
        try:
            write_weights(net, constants, tmp[2])
        except ValueError as e:                  # a value check of the weights file
            raise SystemExit(f"export: {e}") from None
        files.tmp(out / CHECKSUM_FILE).write_bytes(checksum_text(dict(zip(names, tmp))))
        if golden is not None:
            write_model_golden(net, golden, seed, target=files.tmp(golden / GOLDEN_FILE))
        return files.commit()


CHECKSUM_FILE = "geopose-models.sha256"
GOLDEN_FILE = "golden-model.json"


def checksum_text(files: dict) -> bytes:
    """The checksum file's bytes for {name in the folder: file holding its bytes}."""
    return "".join(f"{hashlib.sha256(Path(p).read_bytes()).hexdigest()}  {name}\n"
                   for name, p in files.items()).encode("ascii")


def write_checksums(paths: list[Path]) -> Path:
    """geopose-models.sha256 next to the model files, in `sha256sum` format ("<hex>  <name>" a
    line): the runtimes check each model file against it on load, so a damaged or swapped graph
    (a NaN in an initializer, a truncated copy) is refused by name instead of loading silently.
    `sha256sum -c geopose-models.sha256` checks the folder by hand."""
    folder = paths[0].parent
    for p in paths:
        if p.parent != folder:
            raise ValueError(f"{p}: not in {folder}; the checksum file lists one folder")
    out = folder / CHECKSUM_FILE
    out.write_bytes(checksum_text({p.name: p for p in paths}))
    return out


@torch.no_grad()
def write_model_golden(net, folder: Path, seed: int = 0, inputs: np.ndarray | None = None,
                       target: Path | None = None) -> Path:
    """Input/output pairs from PyTorch for both graphs (ONNX Runtime must match within 1e-4).
    Inputs are plausible X: the normalisation mean plus noise, unless real X are given. Written to
    ``target`` when given (export's temporary name), else to folder/golden-model.json."""
    rng = np.random.default_rng(seed)
    mean, std = net.x_mean.numpy(), net.x_std.numpy()
    if inputs is None:
        inputs = (mean + 0.5 * std * rng.standard_normal((3, 60, net.cfg.x_dim))).astype(np.float32)
    win_cases = []
    for i in range(len(inputs)):
        xw = torch.from_numpy(inputs[i:i + 1, -net.window:])
        win_cases.append({"x": _r(xw[0].numpy()), "y": _r(Windowed(net)(xw)[0].numpy())})
    seq = torch.from_numpy(inputs[:2])          # batch of 2 sequences, stepped one frame at a time
    h = torch.zeros(net.n_units, 2, net.cfg.lstm_hidden)
    c = torch.zeros_like(h)
    ys, step = [], Streaming(net).eval()
    for t in range(seq.shape[1]):
        y, h, c = step(seq[:, t], h, c)
        ys.append(y.numpy())
    stream = {"batch": 2, "frames": int(seq.shape[1]), "x": _r(seq.numpy()), "y": _r(np.stack(ys, 1)),
              "h_final": _r(h.numpy()), "c_final": _r(c.numpy())}
    doc = {"schema": "windowed: list of {x [35][X] oldest first, y [111]} (batch 1; X the network's input width). streaming: x [batch][frames][X] "
                     "stepped from zero h/c one frame at a time; y [batch][frames][111]; h_final/c_final [9][batch][100]. "
                     "Model files: Runtime/Models/geopose-{windowed,streaming}.onnx. Tolerance 1e-4.",
           "windowed": win_cases, "streaming": stream}
    folder.mkdir(parents=True, exist_ok=True)
    path = target or folder / GOLDEN_FILE
    path.write_text(jsonio.dumps(doc))          # strict: a non-finite golden value is refused
    return path


def _r(a):
    return np.round(np.asarray(a, dtype=np.float64), 7).tolist()
