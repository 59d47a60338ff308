"""The runtime's one-euro smoothing in Python (smoothing.py): hand-derived steps, rest, and its effect
on jerk, of the output filter and of the input filter on the trackers. The C# filters are held to the
same numbers by golden-frame.json's smoothing_cases and input_smoothing_cases."""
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
    out = S.filter_positions(x, DT, S.Smoothing(4.0, 0.7, 1.0))
    np.testing.assert_allclose(out[0], 0.0)
    np.testing.assert_allclose(out[1], [0.0315336, 0.0, 0.0], atol=1e-7)


def test_first_step_of_a_rotation_turns_by_the_blend_about_the_same_axis():
    # 0.5 rad in one frame: speed 0.094793 * 0.5 * 60 = 2.843792 rad/s; cutoff 5.990654 Hz; blend 0.385500
    axis = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
    q = g.mat_to_quat(np.stack([np.eye(3), g.axis_angle(axis, 0.5)]))
    q[1] *= -1.0                                                  # the other sign of the same rotation
    out = g.quat_to_mat(S.filter_rotations(q, DT, S.Smoothing(4.0, 0.7, 1.0))[1])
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


def test_input_filter_steps_each_tracker_on_its_own_by_the_hand_derived_blend():
    # Smoothing(2, 3, 1): speed 0.1 m / dt * 0.094793 = 0.568758 m/s; cutoff 2 + 3 * 0.568758 = 3.706275 Hz;
    # blend 1 / (1 + 60 / (2pi 3.706275)) = 0.279601. A 0.5 rad turn: 2.843792 rad/s, 10.531375 Hz, 0.524453.
    s = S.Smoothing(2.0, 3.0, 1.0)
    p = np.zeros((2, 3, 3))
    p[:, 0] = [0.0, 1.6, 0.0]
    p[1, 2, 0] = 0.1                                              # only the right hand moves
    axis = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
    r = np.broadcast_to(np.eye(3), (2, 3, 3, 3)).copy()
    r[1, 1] = g.axis_angle(axis, 0.5)                             # only the left hand turns
    fp, fr = S.smooth_trackers(p, r, DT, s)
    np.testing.assert_allclose(fp[0], p[0], atol=1e-12)
    np.testing.assert_allclose(fp[1, 2], [0.0279601, 0.0, 0.0], atol=1e-7)
    np.testing.assert_allclose(fp[1, :2], p[1, :2], atol=1e-12)
    np.testing.assert_allclose(fr[1, 1], g.axis_angle(axis, 0.5 * 0.5244533), atol=1e-6)
    np.testing.assert_allclose(fr[1, [0, 2]], r[1, [0, 2]], atol=1e-12)


def test_input_filter_takes_most_of_the_jerk_out_of_noisy_trackers_and_follows_a_fast_swing():
    rng = np.random.default_rng(1)
    t = np.arange(600) * DT
    p = np.zeros((600, 3, 3))
    p[:, 0] = [0.0, 1.6, 0.0]
    p[:, 2] = np.stack([0.4 * np.sin(6.0 * t), 1.2 + 0.4 * np.cos(6.0 * t), np.full_like(t, 0.3)], -1)   # 2.4 m/s
    noisy = p + rng.normal(0.0, 0.005, p.shape)
    fp, _ = S.smooth_trackers(noisy, np.broadcast_to(np.eye(3), (600, 3, 3, 3)), DT)
    jerk = lambda x: np.linalg.norm(np.diff(x, 3, axis=0), axis=-1).mean() / DT ** 3
    assert jerk(fp[:, 0]) < 0.3 * jerk(noisy[:, 0])               # at rest: most of the noise is gone
    assert jerk(fp[:, 2]) < 0.6 * jerk(noisy[:, 2])
    # speed raises the cutoff: the swinging hand lags its path by about v * tau at the adapted cutoff
    # (2.4 m/s, about 9 Hz with the defaults: 4 cm), not by the 19 cm of the minimum cutoff alone
    assert np.linalg.norm(fp[60:, 2] - p[60:, 2], axis=-1).mean() < 0.04


@pytest.mark.parametrize("i", [0, 1])
def test_input_golden_cases_are_the_input_defaults_and_pass_their_first_frame(i):
    c = S.input_golden_cases(np.random.default_rng(5))[i]
    assert (c["min_cutoff_hz"], c["beta"], c["derivative_cutoff_hz"]) == (
        S.INPUT.min_cutoff_hz, S.INPUT.beta, S.INPUT.derivative_cutoff_hz)
    assert np.array(c["positions"]).shape == (90, 3, 3) and np.array(c["rotations"]).shape == (90, 3, 4)
    np.testing.assert_array_equal(np.array(c["filtered_positions"])[0], np.array(c["positions"])[0])
    np.testing.assert_allclose(np.linalg.norm(np.array(c["filtered_rotations"]), axis=-1), 1.0, atol=1e-12)
