"""The runtime's one-euro smoothing in Python (smoothing.py): hand-derived steps, rest, and its effect
on jerk. The C# filter is held to the same numbers by golden-frame.json's smoothing_cases."""
import numpy as np
import pytest

from geopose import features as F
from geopose import geometry as g
from geopose import skeleton as sk
from geopose import smoothing as S

DT = 1.0 / 60.0


def test_first_step_of_a_position_is_the_hand_derived_blend():
    # derivative low-pass at 1 Hz over 1/60 s: 1 / (1 + 60 / 2pi) = 0.094793; speed 0.1 m / dt * that
    # = 0.568758 m/s; cutoff 4 + 0.7 * 0.568758 = 4.398131 Hz; blend 1 / (1 + 60 / (2pi 4.398131)) = 0.315336
    x = np.array([[0.0, 0.0, 0.0], [0.1, 0.0, 0.0]])
    out = S.filter_positions(x, DT)
    np.testing.assert_allclose(out[0], 0.0)
    np.testing.assert_allclose(out[1], [0.0315336, 0.0, 0.0], atol=1e-7)


def test_first_step_of_a_rotation_turns_by_the_blend_about_the_same_axis():
    # 0.5 rad in one frame: speed 0.094793 * 0.5 * 60 = 2.843792 rad/s; cutoff 5.990654 Hz; blend 0.385500
    axis = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
    q = g.mat_to_quat(np.stack([np.eye(3), g.axis_angle(axis, 0.5)]))
    q[1] *= -1.0                                                  # the other sign of the same rotation
    out = g.quat_to_mat(S.filter_rotations(q, DT)[1])
    np.testing.assert_allclose(out, g.axis_angle(axis, 0.5 * 0.3855002), atol=1e-6)


def test_a_pose_at_rest_passes_unchanged():
    t = 30
    rot = np.broadcast_to(g.axis_angle(np.array([0.0, 1.0, 0.0]), 0.4), (t, sk.N_ROT, 3, 3)).copy()
    pelvis = np.broadcast_to(np.array([0.2, 0.95, -1.0]), (t, 3))
    pos, glob = F.forward_kinematics(pelvis, F.local_rotations(np.concatenate([rot, rot[:, :4]], 1)), sk.REFERENCE_OFFSETS)
    sp, sr = S.smooth_pose(pos, glob, sk.REFERENCE_OFFSETS, DT)
    np.testing.assert_allclose(sp, pos, atol=1e-9)
    np.testing.assert_allclose(sr, glob, atol=1e-9)


def test_noise_loses_most_of_its_jerk_and_a_walk_stays_on_its_path():
    rng = np.random.default_rng(0)
    t = np.arange(600) * DT
    path = np.stack([1.2 * t, np.full_like(t, 0.9), np.zeros_like(t)], -1)   # 1.2 m/s
    noisy = path + rng.normal(0.0, 0.005, path.shape)
    out = S.filter_positions(noisy, DT)
    jerk = lambda p: np.linalg.norm(np.diff(p, 3, axis=0), axis=-1).mean() / DT ** 3
    assert jerk(out) < 0.4 * jerk(noisy)        # mild by default: about a quarter is left at walking speed
    # lag of a first-order low-pass at constant speed: about v * tau at the adapted cutoff, a few cm at most
    assert np.abs(out[120:, 0] - path[120:, 0]).mean() < 0.04


@pytest.mark.parametrize("i", [0, 1])
def test_golden_cases_pass_their_first_sample_and_stay_unit(i):
    c = S.golden_cases(np.random.default_rng(5))[i]
    q = np.array(c["filtered_rotations"])
    np.testing.assert_allclose(np.linalg.norm(q, axis=-1), 1.0, atol=1e-12)
    np.testing.assert_array_equal(q[0], np.array(c["rotations"])[0])
    np.testing.assert_array_equal(np.array(c["filtered_positions"])[0], np.array(c["positions"])[0])
