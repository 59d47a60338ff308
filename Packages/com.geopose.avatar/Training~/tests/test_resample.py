"""The 60 Hz resampler against hand-derived cases: a constant-rate spin, linear motion, the
duration rule, and the shortest arc."""
import numpy as np
import pytest

from geopose.readers.resample import matrix_to_quat, quat_to_matrix, resample, sample_times


def rot_y(deg):
    t = np.radians(deg)
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def spin(frames, deg_per_frame, j=2):
    r = np.stack([rot_y(k * deg_per_frame) for k in range(frames)])
    return np.repeat(r[:, None], j, axis=1)


def angle_y(r):
    return np.degrees(np.arctan2(r[..., 0, 2], r[..., 0, 0]))


@pytest.mark.parametrize("src, frames", [(120.0, 277), (30.0, 322), (120.0, 2), (30.0, 2)])
def test_duration_kept(src, frames):
    s = sample_times(frames, src, 60.0)
    assert s[0] == 0
    assert s[-1] <= frames - 1 + 1e-9
    assert (frames - 1) / src - (len(s) - 1) / 60.0 < 1 / 60.0


def test_120_to_60_takes_every_other_frame():
    pos = np.random.default_rng(0).normal(size=(9, 3, 3))
    rot = spin(9, 10.0, 3)
    p, r = resample(pos, rot, 120.0, 60.0)
    assert len(p) == 5
    np.testing.assert_allclose(p, pos[::2])
    np.testing.assert_allclose(r, rot[::2], atol=1e-12)


def test_30_to_60_interpolates_halfway():
    pos = np.zeros((4, 2, 3))
    pos[:, :, 0] = np.arange(4)[:, None] * 0.3  # 0.3 m per 30 Hz frame
    rot = spin(4, 40.0)                          # 40 degrees per 30 Hz frame
    p, r = resample(pos, rot, 30.0, 60.0)
    assert len(p) == 7                           # 0.1 s -> 0.1 s
    np.testing.assert_allclose(p[:, 0, 0], np.arange(7) * 0.15, atol=1e-12)
    np.testing.assert_allclose(angle_y(r[:, 0]), np.arange(7) * 20.0, atol=1e-9)
    np.testing.assert_allclose(np.einsum("tjab,tjac->tjbc", r, r), np.broadcast_to(np.eye(3), r.shape), atol=1e-12)
    assert np.all(np.abs(np.linalg.det(r) - 1) < 1e-12)


def test_shortest_arc_across_the_half_turn():
    # 170 -> 190 degrees: the quaternions land on opposite hemispheres (w >= 0 canonical form),
    # the slerp must still pass through 180, not swing back through 0
    rot = np.stack([rot_y(170.0), rot_y(190.0)])[:, None]
    _, r = resample(np.zeros((2, 1, 3)), rot, 30.0, 60.0)
    assert abs(abs(angle_y(r[1, 0])) - 180.0) < 1e-9


def test_quaternions_round_trip_and_are_unit():
    rng = np.random.default_rng(1)
    q = rng.normal(size=(500, 4))
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    r = quat_to_matrix(q)
    q2 = matrix_to_quat(r)
    np.testing.assert_allclose(np.linalg.norm(q2, axis=-1), 1.0, atol=1e-12)
    np.testing.assert_allclose(np.abs(np.sum(q * q2, -1)), 1.0, atol=1e-12)  # q or -q
    # (x, y, z, w): a 90 degree turn about +Y is (0, sin 45, 0, cos 45)
    np.testing.assert_allclose(matrix_to_quat(rot_y(90.0)), [0, np.sqrt(0.5), 0, np.sqrt(0.5)], atol=1e-12)


def test_real_30hz_clip_resamples_cleanly(mocap_dir):
    from geopose.readers import load_motion
    m = load_motion(mocap_dir / "cmu/bvh-daz/16_01.bvh.gz")
    assert m.source_fps == 30.0 and m.source_frames == 322
    assert len(m.positions) == 643                     # 321 / 30 s at 60 Hz, plus frame 0
    r = m.rotations
    np.testing.assert_allclose(np.einsum("tjab,tjac->tjbc", r, r), np.broadcast_to(np.eye(3), r.shape), atol=1e-9)
    # no flips: neighbouring 60 Hz frames differ by a small turn
    rel = np.einsum("tjab,tjac->tjbc", r[:-1], r[1:])
    ang = np.degrees(np.arccos(np.clip((np.trace(rel, axis1=-2, axis2=-1) - 1) / 2, -1, 1)))
    assert ang.max() < 30
