"""The network, training (single process and torchrun), export and the Sentis operator table."""
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import torch

from geopose import skeleton as sk
from geopose.export import export_models
from geopose.model import GeoPoseNet, cue_sources
from geopose.train import TrainConfig, model_from_checkpoint, train

TRAINING = Path(__file__).resolve().parents[1]
PACKAGE = TRAINING.parent
OPS_TABLE = TRAINING / "tests" / "data" / "sentis-onnx-ops.tsv"   # vendored: see its header for the source


def test_units_follow_the_written_grouping_and_cues():
    net = GeoPoseNet()
    # hand-derived input widths: X (27) plus the outputs of the cue's units
    # outputs per unit: pelvis 9, spine 18, neck+head 12, arms 18+18, hip+knee 12+12, ankles 6+6
    assert net.out_dims == [9, 18, 12, 18, 18, 12, 12, 6, 6] and sum(net.out_dims) == 111
    assert [u.lstm.input_size for u in net.units] == [27, 36, 54, 66, 84, 36, 48, 60, 66]
    assert cue_sources(5) == [0]                      # elimination: the legs see X and the pelvis only
    assert all(u.lstm.hidden_size == 100 for u in net.units)
    assert net.final[0].out_features == 256 and net.units[0].fc[0].out_features == 150


def test_streaming_steps_equal_one_sequence_call():
    torch.manual_seed(0)
    net = GeoPoseNet().eval()
    x = torch.randn(3, 20, 27)
    with torch.no_grad():
        y_seq, (h_seq, c_seq) = net(x)
        state = net.zero_state(3)
        ys = []
        for t in range(20):
            y, state = net(x[:, t:t + 1], state)
            ys.append(y)
    torch.testing.assert_close(torch.cat(ys, 1), y_seq, rtol=1e-5, atol=1e-5)
    torch.testing.assert_close(state[0], h_seq, rtol=1e-5, atol=1e-5)


def test_streaming_export_module_is_the_network_stepped():
    from geopose.export import Streaming, Windowed
    torch.manual_seed(1)
    net = GeoPoseNet().eval()
    with torch.no_grad():
        net.x_mean.uniform_(-1, 1)
        net.x_std.uniform_(0.5, 2)
        net.y_mean.uniform_(-1, 1)
        net.y_std.uniform_(0.5, 2)
        x = torch.randn(2, 12, 27)
        y_seq, (h_seq, c_seq) = net(x)
        step = Streaming(net).eval()
        h = torch.zeros(9, 2, 100)
        c = torch.zeros(9, 2, 100)
        for t in range(12):
            y, h, c = step(x[:, t], h, c)
            torch.testing.assert_close(y, y_seq[:, t], rtol=1e-5, atol=1e-5)
        torch.testing.assert_close(h, h_seq, rtol=1e-5, atol=1e-5)
        torch.testing.assert_close(Windowed(net)(x), y_seq[:, -1], rtol=1e-5, atol=1e-5)


def test_dropout_masks_the_lstm_outputs_in_training_only():
    torch.manual_seed(2)
    net = GeoPoseNet()
    x = torch.randn(4, 30, 27)
    seen = []
    hook = net.units[0].fc.register_forward_pre_hook(lambda _m, a: seen.append(a[0]))   # unit 0 reads X alone
    with torch.no_grad():
        y_plain, _ = net.eval()(x)
        net.dropout = 0.25
        y_eval, _ = net(x)
        net.train()
        y_a, _ = net(x)
        y_b, _ = net(x)
    hook.remove()
    torch.testing.assert_close(y_eval, y_plain, rtol=0, atol=0)   # evaluation and export: no dropout
    assert not torch.allclose(y_a, y_b)                          # a fresh mask per call
    plain, masked = seen[0], seen[2]
    # an LSTM output (o * tanh(c)) is never exactly 0, so the zeros are the mask: about a quarter of them
    drop = masked == 0
    assert not (plain == 0).any() and 0.22 < float(drop.float().mean()) < 0.28
    torch.testing.assert_close(masked[~drop], plain[~drop] / 0.75)   # the rest scaled by 1 / (1 - p)


def test_config_rejects_unknown_or_bad_fields():
    with pytest.raises(ValueError, match="unknown fields"):
        TrainConfig.from_dict({"iterations": 3, "itterations": 4})
    with pytest.raises(ValueError, match="mode"):
        TrainConfig(mode="batched")
    with pytest.raises(ValueError, match="batch"):
        TrainConfig(batch=0)
    with pytest.raises(ValueError, match="dropout"):
        TrainConfig(dropout=1.0)


def _smoke_cfg(**kw):
    base = dict(mode="streaming", chunks=2, iterations=40, batch=32, val_every=20, ckpt_every=20, threads=1,
                val_fraction=0.3, lr=3e-3)
    base.update(kw)
    return TrainConfig(**base)


@pytest.fixture(scope="module")
def trained(small_dataset, tmp_path_factory):
    out = tmp_path_factory.mktemp("train")
    r = train(small_dataset[0], out, _smoke_cfg(), progress=False, log=lambda *_: None)
    return out, r


def test_smoke_training_loss_falls_and_checkpoint_holds_everything(trained):
    out, r = trained
    hist = r["history"]
    assert hist[0]["step"] == 0 and hist[-1]["step"] == 40
    assert hist[-1]["val"] < 0.8 * hist[0]["val"], hist
    state = torch.load(out / "checkpoint.pt", map_location="cpu")
    assert set(state) >= {"model", "optimizer", "step", "config", "model_config", "history"}
    assert state["step"] == 40 and state["config"]["batch"] == 32
    assert (out / "loss.png").stat().st_size > 1000


def test_training_resumes_from_its_checkpoint(small_dataset, trained, tmp_path):
    out, _ = trained
    import shutil
    shutil.copytree(out, tmp_path / "t")
    r = train(small_dataset[0], tmp_path / "t", _smoke_cfg(iterations=45), progress=False, log=lambda *_: None)
    assert r["step"] == 45 and r["history"][0]["step"] == 0       # history carried over, 5 more steps


def test_torchrun_two_processes(small_dataset, tmp_path):
    cfg = tmp_path / "cfg.json"
    cfg.write_text(json.dumps(_smoke_cfg(iterations=4, val_every=2, ckpt_every=2, batch=16).__dict__))
    env = dict(os.environ, OMP_NUM_THREADS="1", PYTHONPATH=str(TRAINING))
    # --redirects/--tee 2: torch 1.13's launcher cannot parse its default "0" on Python 3.11 (its
    # Std flag enum has no iterable zero member); any non-zero value sidesteps it, on 2.x too.
    cmd = [sys.executable, "-m", "torch.distributed.run", "--standalone", "--nproc_per_node", "2",
           "--redirects", "2", "--tee", "2", "-m", "geopose", "train", "--dataset", str(small_dataset[0]), "--out", str(tmp_path / "ddp"),
           "--config", str(cfg)]
    r = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=300)
    assert r.returncode == 0, r.stderr[-3000:]
    log = json.loads((tmp_path / "ddp" / "train-log.json").read_text())
    assert log["world_size"] == 2 and log["step"] == 4


def sentis_ops():
    rows = {}
    for line in OPS_TABLE.read_text().splitlines():
        cols = line.split("\t")
        if line.startswith("#") or len(cols) < 4:      # comments and two deprecated ops in another layout
            continue
        op, cpu, gpu = cols[:3]
        rows[op] = (cpu, gpu)
    return rows


def check_ops(path: Path):
    import onnx
    table = sentis_ops()
    m = onnx.load(str(path))
    assert m.opset_import[0].version == 15
    for op in {n.op_type for n in m.graph.node}:
        assert op in table, f"{path.name}: {op} is not in the Sentis table"
        cpu, gpu = table[op]
        # '-' marks ops the importer resolves without a backend kernel (Constant, Shape)
        for col, name in ((cpu, "CPU"), (gpu, "GPUCompute")):
            assert col == "-" or "float" in col, f"{path.name}: {op} unsupported on {name}"
    return m


def test_export_both_graphs_match_pytorch_and_the_operator_table(trained, tmp_path):
    import onnx
    out, _ = trained
    paths = export_models(out / "checkpoint.pt", tmp_path, golden=tmp_path)
    names = {p.name for p in paths}
    assert names == {"geopose-windowed.onnx", "geopose-streaming.onnx", "geopose-weights.bytes", "geopose-models.sha256",
                     "golden-model.json"}
    for p in paths[:2]:
        m = check_ops(p)
        meta = {q.key: q.value for q in m.metadata_props}
        assert meta["geopose.sixd"] == "columns" and meta["geopose.window"] == "35" and meta["geopose.rate_hz"] == "60"
        assert meta["geopose.joints"].split(",") == list(sk.JOINTS)
        # the graphs carry the same constants as the weights file (what every runtime reads)
        from geopose.weights import read_weights
        consts = read_weights(tmp_path / "geopose-weights.bytes")[0]["constants"]
        for k, v in consts.items():
            np.testing.assert_allclose([float(x) for x in meta["geopose." + k].split(",")], v, rtol=1e-6, err_msg=k)
        assert 1.0 < float(meta["geopose.training_eye_height"]) < 2.0
    win = onnx.load(str(tmp_path / "geopose-windowed.onnx"))
    assert [i.name for i in win.graph.input] == ["x"] and [o.name for o in win.graph.output] == ["y"]
    st = onnx.load(str(tmp_path / "geopose-streaming.onnx"))
    assert [i.name for i in st.graph.input] == ["x", "h", "c"]
    assert [o.name for o in st.graph.output] == ["y", "h_out", "c_out"]
    # the golden pairs are self-consistent: streaming y of the first sequence's frame 35 is not the
    # windowed y of the same frames (state carried vs zero), but both are finite
    g = json.loads((tmp_path / "golden-model.json").read_text())
    assert np.isfinite(np.array(g["streaming"]["y"])).all() and len(g["windowed"]) == 3


def test_shipped_models_use_only_supported_operators():
    models = PACKAGE / "Runtime" / "Models"
    files = sorted(models.glob("*.onnx"))
    if not files:
        pytest.skip("no shipped models yet")
    assert {f.name for f in files} == {"geopose-windowed.onnx", "geopose-streaming.onnx"}
    for f in files:
        check_ops(f)


def test_missing_or_corrupt_checkpoint_gives_a_clear_error(tmp_path):
    with pytest.raises(SystemExit, match="not found"):
        model_from_checkpoint(tmp_path / "nope.pt")
    bad = tmp_path / "bad.pt"
    bad.write_bytes(b"not a checkpoint")
    with pytest.raises(SystemExit, match="corrupt"):
        model_from_checkpoint(bad)
    torch.save({"model": {}}, tmp_path / "partial.pt")
    with pytest.raises(SystemExit, match="lacks"):
        model_from_checkpoint(tmp_path / "partial.pt")
