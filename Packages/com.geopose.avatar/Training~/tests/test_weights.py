"""geopose-weights.bytes (the managed C# backend's model file): complete, exact, and the shipped one
is the shipped checkpoint. The network is recomputed here in plain numpy from the file alone, an
independent path from PyTorch's LSTM kernels."""
from pathlib import Path

import numpy as np
import pytest
import torch

from geopose import skeleton as sk
from geopose.model import GeoPoseNet, cue_sources
from geopose.train import model_from_checkpoint
from geopose.weights import read_weights, write_weights

PACKAGE = Path(__file__).resolve().parents[2]
SHIPPED = PACKAGE / "Runtime" / "Models" / "geopose-weights.bytes"
CHECKPOINT = PACKAGE / "Training~" / "checkpoints" / "paper.pt"


def _sig(v):
    return 1.0 / (1.0 + np.exp(-v))


def numpy_step(header, t, x, h, c):
    """One streaming step from the file's tensors: x [B, 27], h/c [9, B, 100] -> y, h', c'."""
    xn = (x - t["x_mean"]) / t["x_std"]
    n = header["lstm_hidden"]
    outs, h2, c2 = [], np.empty_like(h), np.empty_like(c)
    for k, unit in enumerate(header["units"]):
        p = f"units.{k}."
        inp = np.concatenate([xn] + [outs[j] for j in unit["cues"]], axis=-1)
        g = inp @ t[p + "lstm.weight_ih_l0"].T + t[p + "lstm.bias_ih_l0"] + h[k] @ t[p + "lstm.weight_hh_l0"].T \
            + t[p + "lstm.bias_hh_l0"]
        i, f, gg, o = _sig(g[:, :n]), _sig(g[:, n:2 * n]), np.tanh(g[:, 2 * n:3 * n]), _sig(g[:, 3 * n:])
        c2[k] = f * c[k] + i * gg
        h2[k] = o * np.tanh(c2[k])
        hid = np.maximum(h2[k] @ t[p + "fc.0.weight"].T + t[p + "fc.0.bias"], 0)
        outs.append(hid @ t[p + "fc.2.weight"].T + t[p + "fc.2.bias"])
    hid = np.maximum(np.concatenate([xn] + outs, -1) @ t["final.0.weight"].T + t["final.0.bias"], 0)
    yn = hid @ t["final.2.weight"].T + t["final.2.bias"]
    return yn * t["y_std"] + t["y_mean"], h2, c2


@pytest.fixture(scope="module")
def net():
    torch.manual_seed(3)
    m = GeoPoseNet().eval()
    with torch.no_grad():               # non-trivial normalisation so a missing x_std/y_mean shows
        m.x_mean.uniform_(-1, 1)
        m.x_std.uniform_(0.5, 2)
        m.y_mean.uniform_(-1, 1)
        m.y_std.uniform_(0.5, 2)
    return m


def test_file_alone_reproduces_the_network(net, tmp_path):
    header, t = read_weights(write_weights(net, tmp_path / "w.bytes"))
    assert header["x_dim"] == sk.X_DIM and header["y_dim"] == sk.Y_DIM and len(header["units"]) == net.n_units
    assert [u["cues"] for u in header["units"]] == [cue_sources(k) for k in range(net.n_units)]
    rng = np.random.default_rng(0)
    x = rng.standard_normal((3, 12, sk.X_DIM)).astype(np.float32)
    with torch.no_grad():
        y_ref, _ = net(torch.from_numpy(x))
    h = np.zeros((net.n_units, 3, 100), np.float32)
    c = h.copy()
    for step in range(12):
        y, h, c = numpy_step(header, t, x[:, step].astype(np.float64), h, c)
        np.testing.assert_allclose(y, y_ref[:, step].numpy(), atol=2e-5)


def test_reader_rejects_a_foreign_file(tmp_path):
    bad = tmp_path / "bad.bytes"
    bad.write_bytes(b"ONNX....")
    with pytest.raises(ValueError, match="bad.bytes: not a GeoPose weights file"):
        read_weights(bad)


def test_shipped_weights_are_the_shipped_checkpoint():
    if not SHIPPED.exists():
        pytest.skip("no shipped weights yet")
    _, t = read_weights(SHIPPED)
    state = model_from_checkpoint(CHECKPOINT).state_dict()
    assert set(t) <= set(state)
    for name, a in t.items():
        np.testing.assert_array_equal(a, state[name].numpy(), err_msg=name)
