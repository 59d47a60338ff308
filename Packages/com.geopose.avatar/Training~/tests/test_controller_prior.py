"""The controller prior (geopose-controller-prior.csv) and the auto estimate it serves."""
from pathlib import Path

import numpy as np

from geopose import controller_prior as cp
from geopose import geometry as g

PACKAGE = Path(__file__).resolve().parents[2]
SHIPPED = PACKAGE / "Runtime" / "Models" / cp.FILE_NAME


def _random_rotations(rng, n, spread_deg):
    axis = g.normalize(rng.normal(size=(n, 3)))
    return g.axis_angle(axis, np.radians(spread_deg) * rng.random(n))


def _inputs(rng, n=6000):
    """Tracker inputs X (n, 27) in the avatar frame: a still head, hands moving over a few cubes,
    hand rotations scattered 25 deg about a mean that depends on where the hand is."""
    x = np.zeros((n, 27))
    x[:, 0:3] = [0.0, 1.6, 0.0]
    x[:, 3:9] = g.sixd_encode(np.eye(3))[None]
    for k in (1, 2):
        p = np.array([0.3 * (2 * k - 3), 1.1, 0.3]) + rng.uniform(-0.3, 0.3, size=(n, 3))
        base = g.axis_angle(np.array([0.0, 0.0, 1.0]), np.full(n, np.radians(40.0) * (p[:, 1] - 1.1) / 0.3))
        r = base @ _random_rotations(rng, n, 25.0)
        x[:, 9 * k:9 * k + 3] = p
        x[:, 9 * k + 3:9 * k + 9] = g.sixd_encode(r)
    return x


def test_mean_rotation_of_one_rotation_is_itself_with_full_weight_and_ignores_the_sign():
    q = g.mat_to_quat(g.axis_angle(np.array([0.0, 1.0, 0.0]), np.radians(70.0)))
    qs = np.stack([q, -q, q])
    mean, w = cp.mean_rotation(qs)
    assert abs(abs(mean @ q) - 1.0) < 1e-9
    assert w > 0.999


def test_mean_rotation_of_scattered_rotations_has_little_weight():
    rng = np.random.default_rng(0)
    q = g.normalize(rng.normal(size=(20000, 4)))
    assert cp.mean_rotation(q)[1] < 0.05


def test_estimate_is_exactly_equivariant_and_finds_no_offset_where_there_is_none(monkeypatch):
    monkeypatch.setattr(cp, "MIN_FRAMES", 20)
    rng = np.random.default_rng(1)
    x = _inputs(rng)
    prior = cp.build(x)
    none = cp.estimate(prior, x)
    o = g.axis_angle(g.normalize(np.array([0.3, -1.0, 0.5])), np.radians(65.0))
    turned = x.copy()
    for k in (1, 2):
        r = g.sixd_decode(x[:, 9 * k + 3:9 * k + 9]) @ o.T          # R_device = R_tracker O^-1
        turned[:, 9 * k + 3:9 * k + 9] = g.sixd_encode(r)
    est = cp.estimate(prior, turned)
    qo = g.mat_to_quat(o)
    for a, b in zip(none, est):
        assert 2 * np.degrees(np.arccos(min(1.0, abs(a[3])))) < 2.0      # its own data: (almost) no bias
        x1, y1, z1, w1 = qo
        x2, y2, z2, w2 = a
        expect = np.array([w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2, w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                           w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2, w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2])
        assert abs(abs(expect @ b) - 1.0) < 1e-9                          # estimate(T O^-1) = O estimate(T)


def test_written_file_reads_back(tmp_path, monkeypatch):
    monkeypatch.setattr(cp, "MIN_FRAMES", 20)
    rng = np.random.default_rng(2)
    x = _inputs(rng)
    prior = cp.build(x)
    out = cp.write(prior, tmp_path, "a test")
    assert out.name == cp.FILE_NAME
    lines = out.read_text().splitlines()
    assert lines[1] == f"# cell_m: {cp.CELL:g}" and lines[3] == "hand,ix,iy,iz,frames,qx,qy,qz,qw,weight"
    assert len(lines) - 4 == sum(len(c) for c in prior.values())


def test_too_little_data_is_refused(tmp_path):
    import pytest
    with pytest.raises(SystemExit, match="too little data"):
        cp.write(cp.build(_inputs(np.random.default_rng(3), n=50)), tmp_path, "a test")


def test_shipped_prior_is_well_formed():
    lines = SHIPPED.read_text().splitlines()
    assert lines[1] == f"# cell_m: {cp.CELL:g}"
    lo = np.array([int(v) for v in lines[2].split()[2:5]])
    n = np.array([int(v) for v in lines[2].split()[5:8]])
    assert lines[3] == "hand,ix,iy,iz,frames,qx,qy,qz,qw,weight"
    hands = set()
    for line in lines[4:]:
        f = line.split(",")
        hands.add(f[0])
        idx = np.array([int(v) for v in f[1:4]])
        assert (idx >= lo).all() and (idx < lo + n).all(), line
        assert int(f[4]) >= cp.MIN_FRAMES
        assert abs(np.linalg.norm([float(v) for v in f[5:9]]) - 1.0) < 1e-4, line
        assert 0.0 <= float(f[9]) <= 1.0
    assert hands == {"left", "right"}


def test_swing_twist_splits_an_offset_about_the_forearm_axis():
    for hand, axis in (("left", np.array([-1.0, 0.0, 0.0])), ("right", np.array([1.0, 0.0, 0.0]))):
        for swing, twist in ((0.0, 35.0), (25.0, 0.0), (30.0, 50.0), (70.0, 120.0)):
            # a turn about the forearm axis, then one about an axis across it
            across = g.normalize(np.array([0.0, 0.6, -0.8]))
            r = g.axis_angle(across, np.radians(swing)) @ g.axis_angle(axis, np.radians(twist))
            q = g.mat_to_quat(r)
            for sign in (1.0, -1.0):
                s, t = cp.swing_twist_deg(sign * q, hand)
                assert abs(s - swing) < 1e-6 and abs(t - twist) < 1e-6, (hand, swing, twist, s, t)


class _Clips:
    """The parts of a prepared dataset heldout_bias reads: one test-side clip."""
    def __init__(self, x):
        self.x, self.starts, self.clips = x, np.array([0, len(x)]), [{"clip": "twisted"}]

    def segments(self, split, side):
        return [[0, 0, len(self.x)]] if side == "test" else []


def test_heldout_report_puts_a_forearm_twist_in_the_twist(monkeypatch):
    monkeypatch.setattr(cp, "MIN_FRAMES", 20)
    rng = np.random.default_rng(4)
    x = _inputs(rng)
    prior = cp.build(x)
    # the test clip's hands are the training ones turned 30 deg about the forearm (more pronation)
    twisted = x.copy()
    for k, axis in ((1, [-1.0, 0.0, 0.0]), (2, [1.0, 0.0, 0.0])):
        r = g.sixd_decode(x[:, 9 * k + 3:9 * k + 9]) @ g.axis_angle(np.array(axis), np.radians(30.0))
        twisted[:, 9 * k + 3:9 * k + 9] = g.sixd_encode(r)
    (clip, n, left, right, (ls, lt), (rs, rt)), = cp.heldout_bias(_Clips(twisted), prior, "heldout")
    for total, swing, twist in ((left, ls, lt), (right, rs, rt)):
        assert abs(total - 30.0) < 3.0 and abs(twist - 30.0) < 3.0 and swing < 3.0, (total, swing, twist)
