"""geopose-weights.bytes (the managed C# backend's model file): complete, exact, and the shipped one
is the shipped checkpoint. The network is recomputed here in plain numpy from the file alone, an
independent path from PyTorch's LSTM kernels."""
import re
from pathlib import Path

import numpy as np
import pytest
import torch

from geopose import skeleton as sk
from geopose.constants import ModelConstants
from geopose.model import GeoPoseNet, cue_sources
from geopose.train import model_from_checkpoint
from geopose.weights import read_weights, write_weights

PACKAGE = Path(__file__).resolve().parents[2]
SHIPPED = PACKAGE / "Runtime" / "Models" / "geopose-weights.bytes"
CHECKPOINT = PACKAGE.parents[1] / "checkpoints" / "geopose.pt"   # outside the package: installs carry none
CONSTANTS = ModelConstants.of_checkpoint({"data": {"standing_hmd_height": 1.61}}, 35, "test")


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
    header, t = read_weights(write_weights(net, CONSTANTS, tmp_path / "w.bytes"))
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


def test_checksum_is_written_and_any_damage_is_refused(net, tmp_path):
    import hashlib
    path = write_weights(net, CONSTANTS, tmp_path / "w.bytes")
    data = path.read_bytes()
    assert data[4:8] == (3).to_bytes(4, "little")
    assert data[-32:] == hashlib.sha256(data[:-32]).digest()
    for at in (10, len(data) // 2, len(data) - 40, len(data) - 1):
        bad = bytearray(data)
        bad[at] ^= 0x40
        (tmp_path / "bad.bytes").write_bytes(bytes(bad))
        # both digests in full: a flip in the trailer's last byte leaves their first 16 digits equal
        actual, recorded = hashlib.sha256(bytes(bad[:-32])).hexdigest(), bytes(bad[-32:]).hex()
        with pytest.raises(ValueError, match=re.escape(f"bad.bytes: checksum mismatch: the SHA-256 of bytes "
                                                       f"0-{len(data) - 33} is {actual}, the file records {recorded}:")):
            read_weights(tmp_path / "bad.bytes")
    (tmp_path / "cut.bytes").write_bytes(data[:-100])
    with pytest.raises(ValueError, match="cut.bytes: checksum mismatch"):
        read_weights(tmp_path / "cut.bytes")


def test_constants_travel_in_the_file(net, tmp_path):
    header, _ = read_weights(write_weights(net, CONSTANTS, tmp_path / "w.bytes"))
    c = header["constants"]
    assert list(c) == ["training_eye_height", "window", "rate_hz", "hmd_offset", "left_controller_offset",
                       "right_controller_offset", "rest_offsets"]
    np.testing.assert_allclose(c["training_eye_height"], [1.61], rtol=1e-7)
    assert c["window"] == [35.0] and c["rate_hz"] == [60.0]
    np.testing.assert_allclose(c["hmd_offset"], sk.HMD_OFFSET, rtol=1e-7)
    np.testing.assert_allclose(np.reshape(c["rest_offsets"], (22, 3)), sk.REFERENCE_OFFSETS, rtol=1e-7)


@pytest.mark.parametrize("version", [1, 2])
def test_files_without_constants_are_refused(net, tmp_path, version):
    import struct
    data = bytearray(write_weights(net, CONSTANTS, tmp_path / "w.bytes").read_bytes())
    data[4:8] = struct.pack("<i", version)
    (tmp_path / "old.bytes").write_bytes(bytes(data))
    with pytest.raises(ValueError, match=f"old.bytes: format version {version}, this reader reads 3 "
                                         r"\(older files carry no model constants"):
        read_weights(tmp_path / "old.bytes")


def test_shipped_weights_carry_the_checkpoints_constants():
    if not SHIPPED.exists():
        pytest.skip("no shipped weights yet")
    from geopose.train import load_checkpoint
    header, _ = read_weights(SHIPPED)
    expected = ModelConstants.of_checkpoint(load_checkpoint(CHECKPOINT), model_from_checkpoint(CHECKPOINT).window,
                                            CHECKPOINT).values()
    assert header["constants"].keys() == expected.keys()
    for k, v in expected.items():
        np.testing.assert_allclose(header["constants"][k], v, rtol=1e-7, err_msg=k)


@pytest.mark.parametrize("value, message", [(float("nan"), r"is nan: not finite"), (-3.5e37, r"is -3\.5e\+37: beyond \+-10000"),
                                            (3e38, r"is 3e\+38: beyond \+-10000")])
def test_writer_refuses_damaged_weights_by_name(tmp_path, value, message):
    m = GeoPoseNet().eval()
    with torch.no_grad():
        m.units[2].fc[0].weight[1, 3] = value
    with pytest.raises(ValueError, match=r"w.bytes: units\.2\.fc\.0\.weight\[" + str(1 * m.units[2].fc[0].weight.shape[1] + 3) + r"\] " + message):
        write_weights(m, CONSTANTS, tmp_path / "w.bytes")
    assert not (tmp_path / "w.bytes").exists()


def test_export_checksum_file_lists_every_model_file(tmp_path):
    import hashlib
    from geopose.export import CHECKSUM_FILE, write_checksums
    files = []
    for name, content in (("geopose-windowed.onnx", b"graph one"), ("geopose-weights.bytes", b"weights")):
        (tmp_path / name).write_bytes(content)
        files.append(tmp_path / name)
    out = write_checksums(files)
    assert out.name == CHECKSUM_FILE
    assert out.read_text() == "".join(f"{hashlib.sha256(f.read_bytes()).hexdigest()}  {f.name}\n" for f in files)


def test_shipped_checksum_file_matches_the_shipped_models():
    import hashlib
    sums = PACKAGE / "Runtime" / "Models" / "geopose-models.sha256"
    if not sums.exists():
        pytest.skip("no shipped checksum file yet")
    lines = sums.read_text().splitlines()
    assert {line.split("  ")[1] for line in lines} == {"geopose-windowed.onnx", "geopose-streaming.onnx", "geopose-weights.bytes"}
    for line in lines:
        digest, name = line.split("  ")
        assert hashlib.sha256((sums.parent / name).read_bytes()).hexdigest() == digest, name
