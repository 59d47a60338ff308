"""Metrics on hand-made poses whose errors are known in advance."""
import numpy as np

from geopose import geometry as g
from geopose import metrics as MX
from geopose import skeleton as sk
from geopose.evaluate import baseline_hung
from geopose import features as F


def pose(t=10, seed=0):
    rng = np.random.default_rng(seed)
    pos = rng.normal(size=(t, sk.N_POINTS, 3)) * 0.3 + np.array([0, 1.0, 0])
    rot = g.axis_angle(rng.normal(size=(t, sk.N_ROT, 3)), rng.uniform(0, 2, (t, sk.N_ROT)))
    return pos, rot


def test_translation_only_moves_root_error_not_mpjpe():
    pos, rot = pose()
    s = MX.summarize(MX.per_frame(pos + [0.03, 0.0, 0.04], rot, pos, rot))
    assert abs(s["mpjpe"]) < 1e-9 and abs(s["root_pe"] - 5.0) < 1e-9 and abs(s["mpjre"]) < 1e-4


def test_known_rotation_error_and_joint_offset():
    pos, rot = pose()
    turned = g.axis_angle([0, 1, 0], np.radians(10)) @ rot
    moved = pos.copy()
    moved[:, sk.INDEX["left_wrist"]] += [0.0, 0.11, 0.0]
    s = MX.summarize(MX.per_frame(moved, turned, pos, rot))
    np.testing.assert_allclose(s["mpjre"], 10.0, atol=1e-6)
    np.testing.assert_allclose(s["root_re"], 10.0, atol=1e-6)
    np.testing.assert_allclose(s["mpjpe"], 11.0 / sk.N_POINTS, atol=1e-9)
    np.testing.assert_allclose(s["hand_pe"], 5.5, atol=1e-9)


def test_velocity_jitter_sliding_and_floor_from_a_sliding_foot():
    t = 30
    pos = np.zeros((t, sk.N_POINTS, 3)) + [0, 1.0, 0]
    rot = np.broadcast_to(np.eye(3), (t, sk.N_ROT, 3, 3)).copy()
    pred = pos.copy()
    for j in sk.FOOT_POINTS:
        pred[:, j] = [0.0, -0.02, 0.0]
        pred[:, j, 0] = np.arange(t) * 0.01           # 1 cm per frame while on the floor
    s = MX.summarize(MX.per_frame(pred, rot, pos, rot))
    np.testing.assert_allclose(s["foot_sliding"], 1.0, atol=1e-9)
    np.testing.assert_allclose(s["floor_penetration"], 2.0, atol=1e-9)
    np.testing.assert_allclose(s["jitter"], 0.0, atol=1e-6)  # constant velocity: no jerk


def test_hung_pelvis_baseline_sits_below_the_head_in_the_rest_pose():
    x = np.zeros((2, 27), np.float32)
    x[:, 0:3] = [0.1, 1.6, 0.05]
    y = baseline_hung(x, 0.6)
    np.testing.assert_allclose(y[:, 0:3], [[0.1, 0.96, 0.05]] * 2, atol=1e-6)
    pos, glob = F.decode_y(y, np.zeros((2, 3)), np.broadcast_to(np.eye(3), (2, 3, 3)), sk.REFERENCE_OFFSETS)
    np.testing.assert_allclose(glob, np.broadcast_to(np.eye(3), glob.shape), atol=1e-6)
    assert pos[0, sk.INDEX["left_ankle"], 1] < pos[0, 0, 1] - 0.7


def test_avatarposer_style_rotation_errors_by_hand():
    # every joint at rest in the truth; in the prediction the left elbow alone turns 30 deg about +X
    t = 4
    rot = np.broadcast_to(np.eye(3), (t, sk.N_ROT, 3, 3)).copy()
    pos = np.zeros((t, sk.N_POINTS, 3))
    pred = rot.copy()
    e = sk.INDEX["left_elbow"]
    pred[:, e] = g.axis_angle([1, 0, 0], np.radians(30))
    s = MX.summarize(MX.per_frame(pos, pred, pos, rot))
    # local axis-angle (30, 0, 0) deg against (0, 0, 0): 30 deg over 17 joints x 3 components
    np.testing.assert_allclose(s["mpjre_aa"], 30.0 / (17 * 3), atol=1e-9)
    # Eq. 16 counts the elbow's global error once over 18 joints (the wrist has no rotation joint)
    np.testing.assert_allclose(s["mpjre"], 30.0 / 18, atol=1e-6)
    assert abs(s["root_re_xyz"]) < 1e-9
    # the pelvis turned 90 deg about +Y and moved (3, 4, 0) cm
    pred2 = rot.copy()
    pred2[:, 0] = g.axis_angle([0, 1, 0], np.radians(90))
    pos2 = pos.copy()
    pos2[:, 0] = [0.03, 0.04, 0.0]
    s = MX.summarize(MX.per_frame(pos2, pred2, pos, rot))
    np.testing.assert_allclose(s["root_re_xyz"], 90.0 / 3, atol=1e-6)      # all of it about +Y
    np.testing.assert_allclose(s["root_re"], 90.0, atol=1e-6)
    np.testing.assert_allclose(s["root_pe_xyz"], 7.0 / 3, atol=1e-9)
    np.testing.assert_allclose(s["root_pe"], 5.0, atol=1e-9)
    # the pelvis's three children (spine1, both hips) kept their global rotation, so their local
    # rotations turned -90 deg about +Y: 3 x 90 deg over 17 joints x 3 components
    np.testing.assert_allclose(s["mpjre_aa"], 90.0 * 3 / (17 * 3), atol=1e-6)


def test_rotation_vector_near_pi_and_zero():
    for ang in (0.0, 1e-7, 1.0, np.pi - 1e-6):
        v = g.rotation_vector(g.axis_angle([0, 0, 1], ang))
        np.testing.assert_allclose(v, [0, 0, ang], atol=1e-6)
