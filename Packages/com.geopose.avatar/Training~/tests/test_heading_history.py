"""The heading history (features.heading_history): hand-derived lags, streaming, invariance,
mirroring, and the networks that read it."""
import json

import numpy as np
import pytest
import torch

from geopose import augment
from geopose import features as F
from geopose import geometry as g
from geopose import skeleton as sk
from geopose.inference import network_x, run_streaming
from geopose.model import GeoPoseNet, ModelConfig
from geopose.train import TrainConfig

RATE = 60.0


def frames_facing(psi):
    """Avatar frames (T, 3, 3) whose heading is rot_y(psi_t) applied to +Z (rows x_a, y_a, z_a)."""
    return np.stack([g.rot_y(a).T for a in np.asarray(psi, np.float64)])


def angle(h, k=0):
    """The signed angle (rad) that column pair k of the history holds."""
    return np.arctan2(h[:, 2 * k], h[:, 2 * k + 1])


def test_a_constant_heading_has_no_history():
    h, _ = F.heading_history(frames_facing(np.full(50, 0.7)), RATE, (0.5, 2.0))
    np.testing.assert_allclose(h, np.tile([0.0, 1.0], (50, 2)), atol=1e-12)


def test_a_steady_turn_leaves_the_average_one_time_constant_behind():
    # An exponential average of a signal that moves at a steady rate w lags it by w * tau once the
    # start has faded: here 0.2 rad/s over tau = 0.5 s -> 0.1 rad, 2.0 s -> 0.4 rad.
    w, t = 0.2, np.arange(int(30 * RATE)) / RATE
    h, _ = F.heading_history(frames_facing(w * t), RATE, (0.5, 2.0))
    lag_short, lag_long = np.abs(angle(h, 0)[-1]), np.abs(angle(h, 1)[-1])
    assert lag_short == pytest.approx(w * 0.5, rel=0.02)
    assert lag_long == pytest.approx(w * 2.0, rel=0.03)


def test_after_a_sudden_turn_the_average_catches_up_in_time_constants():
    # A 40 degree turn at once: after tau seconds about exp(-1) of it is left (for a small angle the
    # normalised average of unit vectors is nearly the average of the angles).
    psi = np.r_[np.zeros(60), np.full(240, np.radians(40.0))]
    h, _ = F.heading_history(frames_facing(psi), RATE, (1.0,))
    left = np.degrees(np.abs(angle(h)))
    assert left[60] == pytest.approx(40.0, abs=1.0)
    assert left[60 + 60] == pytest.approx(40.0 * np.exp(-1.0), rel=0.1)
    assert left[-1] == pytest.approx(40.0 * np.exp(-239 / 60), rel=0.1)    # 4 time constants on


def test_the_stream_can_be_cut_anywhere():
    rng = np.random.default_rng(3)
    m = frames_facing(np.cumsum(rng.normal(0, 0.05, 400)))
    whole, end = F.heading_history(m, RATE, (0.5, 2.0))
    a, state = F.heading_history(m[:137], RATE, (0.5, 2.0))
    b, end2 = F.heading_history(m[137:], RATE, (0.5, 2.0), previous=state)
    np.testing.assert_allclose(np.concatenate([a, b]), whole, atol=1e-12)
    np.testing.assert_allclose(end2, end, atol=1e-12)


def test_a_turned_tracking_space_leaves_it_as_it_is():
    rng = np.random.default_rng(4)
    m = frames_facing(np.cumsum(rng.normal(0, 0.05, 300)))
    turn = g.rot_y(2.1)
    # The avatar frame of a world turned by `turn`: its axes are turn @ (the rows of m).
    np.testing.assert_allclose(F.heading_history(m @ turn.T, RATE, (0.5,))[0], F.heading_history(m, RATE, (0.5,))[0],
                               atol=1e-12)


def test_a_mirror_turns_the_history_the_other_way():
    psi = np.cumsum(np.random.default_rng(5).normal(0, 0.05, 200))
    h, _ = F.heading_history(frames_facing(psi), RATE, (0.5, 2.0))
    hm, _ = F.heading_history(frames_facing(-psi), RATE, (0.5, 2.0))
    np.testing.assert_allclose(h * F.history_mirror_signs(4), hm, atol=1e-12)


def test_concatenated_clips_start_their_history_afresh():
    m = np.concatenate([frames_facing(np.full(30, 0.0)), frames_facing(np.full(30, 1.5))])
    h = F.history_columns(m, [0, 30, 60], RATE, (2.0,))
    np.testing.assert_allclose(h, np.tile([0.0, 1.0], (60, 1)), atol=1e-12)


def test_a_network_with_a_history_reads_31_columns():
    cfg = ModelConfig.for_history((0.5, 2.0))
    assert cfg.x_dim == sk.X_DIM + 4
    with pytest.raises(ValueError, match="x_dim 27 with heading_history_s"):
        ModelConfig(x_dim=sk.X_DIM, heading_history_s=(0.5,))
    net = GeoPoseNet(cfg).eval()
    x = np.zeros((20, sk.X_DIM), np.float32)
    m = frames_facing(np.linspace(0, 1, 20))
    with pytest.raises(ValueError, match="reads 31 input columns, got 27"):
        run_streaming(net, [x])
    assert run_streaming(net, [network_x(net, x, m)])[0].shape == (20, sk.Y_DIM)
    plain = GeoPoseNet(ModelConfig()).eval()
    assert network_x(plain, x, m) is x


def test_train_config_names_a_bad_history():
    with pytest.raises(ValueError, match="heading_history_s"):
        TrainConfig(heading_history_s=[0.0])
    with pytest.raises(ValueError, match="avatar frame"):
        TrainConfig(heading_history_s=[1.0], frame="head-world")


def test_the_augmenter_keeps_the_history_and_mirrors_it():
    cfg = augment.AugmentConfig(mirror=True, noise_m=0.01, noise_deg=2.0)
    aug = augment.SequenceAugmenter(cfg, 4, torch.Generator().manual_seed(0))
    aug.flip[:] = torch.tensor([True, False, True, False])
    x = torch.zeros(4, 5, sk.X_DIM + 2)
    x[..., 3:9] = torch.tensor([1.0, 0, 0, 0, 1, 0])
    x[..., 12:18] = torch.tensor([1.0, 0, 0, 0, 1, 0])
    x[..., 21:27] = torch.tensor([1.0, 0, 0, 0, 1, 0])
    x[..., sk.X_DIM:] = torch.tensor([0.3, 0.9])
    out, _ = aug(x, torch.zeros(4, 5, sk.Y_DIM))
    np.testing.assert_allclose(out[[1, 3], :, sk.X_DIM:].numpy(), np.tile([0.3, 0.9], (2, 5, 1)), atol=1e-7)
    np.testing.assert_allclose(out[[0, 2], :, sk.X_DIM:].numpy(), np.tile([-0.3, 0.9], (2, 5, 1)), atol=1e-7)


def test_export_writes_the_history_with_the_model(tmp_path):
    """The time constants travel in both graphs' metadata and the weights file, and the graphs read
    the wider X; a network without a history writes no such constant."""
    import onnx
    from geopose.export import export_models
    from geopose.weights import read_weights
    for taus in ((1.0, 2.5), ()):
        net = GeoPoseNet(ModelConfig.for_history(taus))
        ckpt = tmp_path / f"history{len(taus)}.pt"
        torch.save({"model": net.state_dict(), "model_config": net.cfg.to_dict(), "step": 1,
                    "config": {"window": 35, "heading_history_s": list(taus)},
                    "data": {"standing_hmd_height": 1.6}}, ckpt)
        out = tmp_path / f"out{len(taus)}"
        export_models(ckpt, out, golden=out)
        header, _ = read_weights(out / "geopose-weights.bytes")
        assert header["x_dim"] == sk.X_DIM + 2 * len(taus)
        for name in ("geopose-windowed.onnx", "geopose-streaming.onnx"):
            m = onnx.load(str(out / name))
            meta = {q.key: q.value for q in m.metadata_props}
            dims = [d.dim_value for d in m.graph.input[0].type.tensor_type.shape.dim]
            assert dims[-1] == sk.X_DIM + 2 * len(taus), name
            if taus:
                assert meta["geopose.heading_history_s"] == "1,2.5"
                assert header["constants"]["heading_history_s"] == [1.0, 2.5]
            else:
                assert "geopose.heading_history_s" not in meta and "heading_history_s" not in header["constants"]
        g_ = json.loads((out / "golden-model.json").read_text())
        assert len(g_["windowed"][0]["x"][0]) == sk.X_DIM + 2 * len(taus)
