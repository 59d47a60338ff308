"""Augmentation: mirroring as a map on (X, Y) equals mirroring the motion itself; scaling; sampler coverage."""
import numpy as np
import pytest
import torch

from geopose import features as F
from geopose import skeleton as sk
from geopose.augment import AugmentConfig, SequenceAugmenter, mirror_arrays, mirror_points
from geopose.sampler import SequenceSampler, window_coverage

S = np.diag([-1.0, 1.0, 1.0])


def _clip(seed=0, t=50):
    """A random but smooth canonical clip: random local rotations, the reference skeleton, FK."""
    rng = np.random.default_rng(seed)
    from geopose import geometry as g
    axes = rng.normal(size=(sk.N_ROT, 3))
    ang = rng.uniform(-0.6, 0.6, size=(sk.N_ROT,))
    phase = np.linspace(0, 2, t)[:, None]
    local = g.axis_angle(np.broadcast_to(axes, (t, sk.N_ROT, 3)), ang * np.sin(phase + np.arange(sk.N_ROT)))
    local[:, 0] = g.rot_y(0.7 + 0.3 * phase[:, 0]) @ local[:, 0]
    pelvis = np.stack([0.3 * phase[:, 0], np.full(t, 0.95), -0.2 * phase[:, 0]], -1)
    pos, glob = F.forward_kinematics(pelvis, local, sk.REFERENCE_OFFSETS)
    rot = np.concatenate([glob, glob[:, [sk.PARENTS[j] for j in range(sk.N_ROT, sk.N_POINTS)]]], 1)
    return F.Clip("synthetic", 60.0, rot, pos, sk.REFERENCE_OFFSETS.copy())


def _mirror_clip(c):
    idx = mirror_points()
    return F.Clip(c.name, c.fps, (S @ c.rotations @ S)[:, idx], (c.positions @ S)[:, idx], (c.offsets @ S)[idx])


def test_mirror_map_equals_mirroring_the_motion():
    clip = _clip()
    x, y, _, _ = F.features(clip)
    xm, ym, _, _ = F.features(_mirror_clip(clip))
    mx, my = mirror_arrays(x, y)
    np.testing.assert_allclose(mx, xm, atol=1e-9)
    np.testing.assert_allclose(my, ym, atol=1e-9)
    # and the map is an involution that really changes the data
    bx, by = mirror_arrays(mx, my)
    np.testing.assert_allclose(bx, x, atol=1e-12)
    np.testing.assert_allclose(by, y, atol=1e-12)
    assert np.abs(mx - x).max() > 0.05


def test_augmenter_mirror_and_scale_match_numpy():
    clip = _clip(1)
    x, y, _, _ = F.features(clip)
    xt = torch.from_numpy(np.stack([x, x]).astype(np.float32))
    yt = torch.from_numpy(np.stack([y, y]).astype(np.float32))
    aug = SequenceAugmenter(AugmentConfig(mirror=True, scale=(1.1, 1.1)), 2, torch.Generator().manual_seed(0))
    aug.flip[:] = torch.tensor([True, False])
    xa, ya = aug(xt, yt)
    mx, my = mirror_arrays(x, y)
    pos = np.r_[0:3, 9:12, 18:21]
    for row, (ex, ey) in enumerate([(mx, my), (x, y)]):
        ex, ey = ex.copy(), ey.copy()
        ex[:, pos] *= 1.1
        ey[:, 0:3] *= 1.1
        np.testing.assert_allclose(xa[row].numpy(), ex, atol=2e-5)
        np.testing.assert_allclose(ya[row].numpy(), ey, atol=2e-5)


def test_grip_offset_moves_controllers_only_by_the_offset():
    clip = _clip(2)
    x, y, _, _ = F.features(clip)
    aug = SequenceAugmenter(AugmentConfig(grip_m=0.03, grip_deg=8), 1, torch.Generator().manual_seed(3))
    xa, ya = aug(torch.from_numpy(x[None].astype(np.float32)), torch.from_numpy(y[None].astype(np.float32)))
    d = (xa[0].numpy() - x).reshape(-1, 3, 9)
    assert np.abs(d[:, 0]).max() < 1e-5                      # the HMD is untouched
    moved = np.linalg.norm(d[:, 1:, 0:3], axis=-1)
    expect = np.linalg.norm(aug.grip_p[0].numpy(), axis=-1)   # |R dp| = |dp| for a rotation R
    np.testing.assert_allclose(moved, np.broadcast_to(expect, moved.shape), atol=1e-5)
    np.testing.assert_allclose(ya[0].numpy(), y, atol=1e-6)  # the body is the same


def test_training_noise_is_the_evaluations_tracker_noise():
    # the -noisy evaluation rows claim the same noise as training: the augmenter's draw equals
    # tracker_noise with the same generator, and its size is what the config says
    from geopose.augment import _sixd_to_mat, tracker_noise
    x, y, _, _ = F.features(_clip(3, t=400))
    xt = torch.from_numpy(x[None].astype(np.float32))
    aug = SequenceAugmenter(AugmentConfig(noise_m=0.005, noise_deg=1.0), 1, torch.Generator().manual_seed(4))
    xa, ya = aug(xt, torch.from_numpy(y[None].astype(np.float32)))
    gen = torch.Generator().manual_seed(4)
    SequenceAugmenter(AugmentConfig(), 1, gen)                 # the same draws at the start of a sequence
    tr = xt.reshape(1, -1, 3, 9)
    p, r = tracker_noise(tr[..., 0:3], _sixd_to_mat(tr[..., 3:9]), 0.005, 1.0, gen)
    np.testing.assert_allclose(xa.reshape(1, -1, 3, 9)[..., 0:3].numpy(), p.numpy(), atol=1e-6)
    np.testing.assert_allclose(xa.reshape(1, -1, 3, 9)[..., 3:6].numpy(), r[..., :, 0].numpy(), atol=1e-6)
    d = (xa - xt).reshape(-1, 3, 9)[..., 0:3].numpy()
    assert d.std() == pytest.approx(0.005, rel=0.1)
    np.testing.assert_allclose(ya[0].numpy(), y, atol=1e-6)   # the body is the same


def test_every_training_frame_is_covered_and_no_window_leaves_its_run():
    runs = [(0, 28), (28, 64), (64, 203), (203, 345), (345, 900)]   # 28 frames < one window
    assert window_coverage(runs, 35) == 1.0
    # the first recipe's sampler (only runs of 4 x 35 frames) never saw runs 0-2
    full = SequenceSampler(runs, 35, 4, 64, np.random.default_rng(0), min_length=140)
    assert set(full.run_of) == {3, 4}
    for warp in ((1.0, 1.0), (0.8, 1.25)):
        s = SequenceSampler(runs, 35, 4, 64, np.random.default_rng(1), warp)
        seen = np.zeros(900, dtype=int)
        for _ in range(400):
            fresh, i0, i1, u = s.next()
            run = np.searchsorted([b for _, b in runs], i0[:, :1], side="right")[:, 0]
            lo = np.array([runs[r][0] for r in run])[:, None]
            hi = np.array([runs[r][1] for r in run])[:, None]
            assert (i0 >= lo).all() and (i1 < hi).all() and (i0 <= i1).all()
            assert ((u >= 0) & (u < 1)).all()
            if warp == (1.0, 1.0):
                assert (u == 0).all()
            seen[i0.ravel()] += 1
        assert (seen > 0).all(), np.flatnonzero(seen == 0)


def test_sequences_continue_their_window_until_the_run_ends():
    s = SequenceSampler([(0, 100)], 10, 50, 1, np.random.default_rng(0))
    s.pos[:], s.left[:], s.rate[:], s.lo[:], s.hi[:] = 0, 50, 1.0, 0, 100
    firsts = []
    for _ in range(12):
        fresh, i0, _, _ = s.next()
        firsts.append((bool(fresh[0]), int(i0[0, 0])))
    assert [f for _, f in firsts[:10]] == list(range(0, 100, 10))
    assert all(not f for f, _ in firsts[1:10]) and firsts[10][0]      # restarted after the run's end


def test_every_frame_of_real_clips_is_covered(small_dataset):
    """The first recipe sampled only runs of 4 x 35 frames; the cover sampler reaches every frame."""
    from geopose.dataset import Dataset
    from geopose.train import TrainConfig, train_runs
    ds = Dataset.load(small_dataset[0])
    runs, _ = train_runs(ds, TrainConfig(split="heldout", val_fraction=0.0))
    lengths = np.array([b - a for a, b in runs])
    assert (lengths < 140).any(), "the fixture must hold a run shorter than one 4 x 35 sequence"
    assert window_coverage(runs, 35) == 1.0
    old = sum(b - a for a, b in runs if b - a >= 140) / lengths.sum()
    assert old < 1.0
    s = SequenceSampler(runs, 35, 4, 256, np.random.default_rng(0), (0.8, 1.25))
    seen = np.zeros(int(ds.starts[-1]), dtype=bool)
    for _ in range(300):
        _, i0, i1, _ = s.next()
        seen[i0.ravel()] = True
        seen[i1.ravel()] = True
    train_frames = np.concatenate([np.arange(a, b) for a, b in runs])
    assert seen[train_frames].mean() > 0.99


def test_dataset_shares_set_how_many_sequences_each_dataset_starts():
    runs = [(0, 2000), (2000, 2300), (2300, 2600)]
    groups = ["CMU", "ReActIdle", "ReActIdle"]
    def share_of_reactidle(shares):
        s = SequenceSampler(runs, 35, 1, 512, np.random.default_rng(2), groups=groups, shares=shares)
        firsts = np.concatenate([s.next()[1][:, 0] for _ in range(40)])
        return np.mean(firsts >= 2000)
    # by frames ReActIdle holds about a quarter of the starts; asked for, it gets the share it is given
    assert share_of_reactidle(None) == pytest.approx((2 * 266) / (1966 + 2 * 266), abs=0.02)
    assert share_of_reactidle({"ReActIdle": 0.6}) == pytest.approx(0.6, abs=0.02)
    assert share_of_reactidle({"ReActIdle": 0.6, "CMU": 0.4}) == pytest.approx(0.6, abs=0.02)
    with pytest.raises(ValueError, match="'HDM05'"):
        SequenceSampler(runs, 35, 1, 8, np.random.default_rng(0), groups=groups, shares={"HDM05": 0.2})
    with pytest.raises(ValueError, match="sum to 0.5"):
        SequenceSampler(runs, 35, 1, 8, np.random.default_rng(0), groups=groups, shares={"ReActIdle": 0.3, "CMU": 0.2})


def test_a_config_refuses_dataset_shares_that_are_not_shares():
    from geopose.train import TrainConfig
    TrainConfig(dataset_shares={"ReActIdle": 0.2})
    for bad in ({"ReActIdle": 0.0}, {"ReActIdle": 1.5}, {"ReActIdle": 0.7, "CMU": 0.6}, {"ReActIdle": True}):
        with pytest.raises(ValueError, match="dataset_shares"):
            TrainConfig(dataset_shares=bad)
