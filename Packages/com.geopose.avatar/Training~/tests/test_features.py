"""The representation: hand-derived avatar frames, invariance, round trips, 6D."""
import numpy as np
import pytest

from geopose import features as F
from geopose import geometry as g
from geopose import skeleton as sk
from geopose.readers import load_motion


def frame_of(head_rot, positions=None, previous=None):
    pos = np.array([[0.2, 1.6, -0.3], [-0.5, 1.2, 0.1], [0.6, 0.9, 0.4]]) if positions is None else positions
    rots = np.stack([head_rot, np.eye(3), np.eye(3)])[None]
    return F.avatar_frame(pos[None], rots, previous_heading=previous)


def test_identity_head_gives_world_axes_and_aabb_centre_on_floor():
    origin, m = frame_of(np.eye(3))
    np.testing.assert_allclose(m[0], np.eye(3), atol=1e-12)
    # AABB of the three positions: x in [-0.5, 0.6], z in [-0.3, 0.4] -> centre (0.05, 0, 0.05)
    np.testing.assert_allclose(origin[0], [0.05, 0.0, 0.05], atol=1e-12)


def test_head_yawed_90_degrees_turns_the_frame():
    # rot_y(+90 deg) maps +Z onto +X: the avatar faces +X, its right is -Z.
    origin, m = frame_of(g.rot_y(np.pi / 2))
    np.testing.assert_allclose(m[0, 2], [1, 0, 0], atol=1e-12)   # z_a forward
    np.testing.assert_allclose(m[0, 0], [0, 0, -1], atol=1e-12)  # x_a right = cross(up, forward)
    np.testing.assert_allclose(m[0, 1], [0, 1, 0], atol=1e-12)


@pytest.mark.parametrize("deg", [89.9999, 90.0])
def test_head_pitched_straight_down_takes_heading_from_the_head_up_axis(deg):
    # Pitch down about +X (forward tips to -Y); then yaw by 30 deg: the top of the head points along
    # the yawed forward, so the heading is that yaw.
    yaw = np.radians(30)
    head = g.rot_y(yaw) @ g.axis_angle([1, 0, 0], np.radians(deg))
    assert (head @ [0, 0, 1])[1] < -0.99
    _, m = frame_of(head)
    assert np.isfinite(m).all()
    np.testing.assert_allclose(m[0, 2], [np.sin(yaw), 0, np.cos(yaw)], atol=1e-6)


def test_head_pitched_straight_up_heading_is_minus_the_up_axis():
    yaw = np.radians(-120)
    head = g.rot_y(yaw) @ g.axis_angle([1, 0, 0], np.radians(-90))
    _, m = frame_of(head)
    np.testing.assert_allclose(m[0, 2], [np.sin(yaw), 0, np.cos(yaw)], atol=1e-9)


def test_degenerate_and_nan_head_fall_back_to_previous_heading():
    prev = g.normalize(np.array([1.0, 0.0, -1.0]))
    bad = np.full((3, 3), np.nan)
    _, m = frame_of(bad, previous=prev)
    np.testing.assert_allclose(m[0, 2], prev, atol=1e-12)
    # a head rotation whose forward and up are both vertical cannot exist, but a zero matrix can
    _, m = frame_of(np.zeros((3, 3)), previous=prev)
    np.testing.assert_allclose(m[0, 2], prev, atol=1e-12)
    # over a sequence, a bad frame takes the last good frame's heading
    rots = np.stack([g.rot_y(0.5), bad, bad, g.rot_y(-1.0)])
    h = F.heading(rots)
    np.testing.assert_allclose(h[1], h[0], atol=1e-12)
    np.testing.assert_allclose(h[2], h[0], atol=1e-12)
    np.testing.assert_allclose(h[3], [np.sin(-1.0), 0, np.cos(-1.0)], atol=1e-12)


def test_m_is_always_a_rotation():
    rng = np.random.default_rng(1)
    rots = g.axis_angle(rng.normal(size=(500, 3)), rng.uniform(0, np.pi, 500))
    pos = rng.normal(size=(500, 3, 3))
    tr = np.repeat(rots[:, None], 3, axis=1)
    _, m = F.avatar_frame(pos, tr)
    np.testing.assert_allclose(m @ np.swapaxes(m, 1, 2), np.broadcast_to(np.eye(3), m.shape), atol=1e-9)
    np.testing.assert_allclose(np.linalg.det(m), 1.0, atol=1e-9)


def test_sixd_round_trip_and_noisy_decode():
    rng = np.random.default_rng(2)
    r = g.axis_angle(rng.normal(size=(200, 3)), rng.uniform(0, np.pi, 200))
    six = g.sixd_encode(r)
    np.testing.assert_allclose(six[:, :3], r[:, :, 0])          # columns, named once
    np.testing.assert_allclose(g.sixd_decode(six), r, atol=1e-12)
    noisy = g.sixd_decode(six + rng.normal(scale=0.3, size=six.shape))
    np.testing.assert_allclose(noisy @ np.swapaxes(noisy, 1, 2), np.broadcast_to(np.eye(3), noisy.shape), atol=1e-9)
    np.testing.assert_allclose(np.linalg.det(noisy), 1.0, atol=1e-9)
    # degenerate and non-finite 6D (a network's NaN included) still decode to a rotation
    nan = np.nan
    cases = ([0, 0, 0, 0, 0, 0], [1, 0, 0, 3, 0, 0], [0, 0, 0, 0, 1, 0],
             [nan] * 6, [nan, 0, 0, 0, 1, 0], [1, 0, 0, nan, 0, 0], [np.inf, 0, 0, 0, 1, 0])
    for d in cases:
        rr = g.sixd_decode(np.array(d, float))
        assert np.isfinite(rr).all(), d
        assert abs(np.linalg.det(rr) - 1) < 1e-9, d
        np.testing.assert_allclose(rr @ rr.T, np.eye(3), atol=1e-9, err_msg=str(d))
    assert len(cases) == 7  # every case above is run (a list product once dropped one silently)


def test_quaternion_matrix_round_trip():
    rng = np.random.default_rng(3)
    q = g.normalize(rng.normal(size=(100, 4)))
    q = np.where(q[:, 3:] < 0, -q, q)
    np.testing.assert_allclose(g.mat_to_quat(g.quat_to_mat(q)), q, atol=1e-9)
    # a hand value: +90 deg about +Y is (0, sin45, 0, cos45) and maps +Z to +X
    np.testing.assert_allclose(g.quat_to_mat([0, np.sqrt(0.5), 0, np.sqrt(0.5)]) @ [0, 0, 1], [1, 0, 0], atol=1e-12)


@pytest.fixture(scope="module")
def clip(mocap_dir):
    return F.canonicalize(load_motion(str(mocap_dir / "cmu/asf-amc/08/08_01.amc.gz")))


def moved(clip, yaw, shift):
    r = g.rot_y(yaw)
    return F.Clip(clip.name, clip.fps, r @ clip.rotations, clip.positions @ r.T + shift, clip.offsets)


def test_x_and_y_are_invariant_to_yaw_and_floor_translation(clip):
    x, y, _, _ = F.features(clip)
    for yaw, shift in ((0.7, [3.0, 0.0, -2.0]), (-2.5, [-10.0, 0.0, 4.0]), (np.pi, [0.0, 0.0, 0.0])):
        x2, y2, _, _ = F.features(moved(clip, yaw, np.array(shift)))
        np.testing.assert_allclose(x2, x, atol=1e-5)
        np.testing.assert_allclose(y2, y, atol=1e-5)


def test_world_avatar_world_round_trip(clip):
    tp, tr = F.trackers(clip)
    x, y, origin, m = F.features(clip)
    tp2, tr2 = F.decode_trackers(x, origin, m)
    np.testing.assert_allclose(tp2, tp, atol=1e-9)
    np.testing.assert_allclose(tr2, tr, atol=1e-9)
    pos, glob = F.decode_y(y, origin, m, clip.offsets)
    np.testing.assert_allclose(glob, clip.rotations[:, :sk.N_ROT], atol=1e-9)
    np.testing.assert_allclose(pos[:, 0], clip.positions[:, 0], atol=1e-9)
    # FK over the clip's own mean offsets reproduces the mocap joints to within a centimetre or two
    err = np.linalg.norm(pos - clip.positions, axis=-1)
    assert np.median(err) < 0.01 and err.max() < 0.05


def test_canonical_rest_pose_gives_identity_trackers_in_the_avatar_frame(mocap_dir):
    # The canonical rest (every R_canon = the clip's rest facing O) is the T-pose facing the avatar
    # frame's +Z: all three trackers are the identity there, whatever the clip's facing.
    for f in ("cmu/asf-amc/08/08_01.amc.gz", "cmu/bvh-cgspeed-3dsmax/131_01.bvh.gz"):
        m = load_motion(str(mocap_dir / f))
        o = F.rest_facing(m.rest_positions)
        rest = F.Clip(f, 60.0, np.broadcast_to(o, (1, sk.N_POINTS, 3, 3)), m.rest_positions[None],
                      np.zeros((sk.N_POINTS, 3)))
        tp, tr = F.trackers(rest)
        _, mm = F.avatar_frame(tp, tr)
        np.testing.assert_allclose(mm[:, None] @ tr, np.broadcast_to(np.eye(3), (1, 3, 3, 3)), atol=1e-9)


def test_source_t_pose_rests_are_near_identity_and_3dsmax_arms_down_is_corrected(mocap_dir):
    # Sources whose own rest is a T-pose need only the facing: their hand trackers at rest are
    # within a few degrees of identity. The 3ds Max rest has the arms down: its wrist correction
    # is the 90-degree swing that makes the canonical T-pose mean the same thing.
    for f in ("cmu/asf-amc/08/08_01.amc.gz", "cmu/bvh-cgspeed/08/08_01.bvh.gz"):
        m = load_motion(str(mocap_dir / f))
        q = F.rest_corrections(m.rest_positions)
        o = F.rest_facing(m.rest_positions)
        ang = np.degrees(g.angle_between(q[[sk.INDEX["left_wrist"], sk.INDEX["right_wrist"]]], o[None]))
        assert ang.max() < 12.0, (f, ang)
    m = load_motion(str(mocap_dir / "cmu/bvh-cgspeed-3dsmax/131_01.bvh.gz"))
    q = F.rest_corrections(m.rest_positions)
    o = F.rest_facing(m.rest_positions)
    ang = np.degrees(g.angle_between(q[[sk.INDEX["left_wrist"], sk.INDEX["right_wrist"]]], o[None]))
    np.testing.assert_allclose(ang, 90.0, atol=10.0)


def test_left_hand_is_on_the_left_of_the_avatar(clip):
    x, _, _, _ = F.features(clip)
    assert np.mean(x[:, 9] < x[:, 18]) > 0.95       # left controller x_a < right controller x_a


def test_an_automapped_body_goes_onto_the_reference_proportions():
    # A ReActIdle-like rig: hip joints level with the pelvis, legs 10 cm shorter, trunk 10 cm longer,
    # standing in the T-pose (identity rotations) with its pelvis at (0.3, 0.8, -0.2).
    ref = sk.REFERENCE_OFFSETS
    src = ref.copy()
    for side in ("left", "right"):
        src[sk.INDEX[f"{side}_hip"], 1] = 0.0
        src[sk.INDEX[f"{side}_knee"], 1] += 0.05
        src[sk.INDEX[f"{side}_ankle"], 1] += 0.05
    src[sk.INDEX["spine2"], 1] += 0.10
    t = 3
    rot = np.broadcast_to(np.eye(3), (t, sk.N_POINTS, 3, 3)).copy()
    pelvis = np.tile([0.3, 0.8, -0.2], (t, 1))
    pos, _ = F.forward_kinematics(pelvis, F.local_rotations(rot), src)
    out = F.retarget_to_reference(F.Clip(name="x", fps=60.0, rotations=rot, positions=pos, offsets=src))
    # the sizes by hand: ankle to head, the hip's drop included (0 in the source)
    size_ref = np.hypot(0.123, 0.027) + 0.132 + 0.112 + 0.093 + 0.091 + np.linalg.norm([0.086, 0.100, 0.041]) \
        + 0.405 + 0.434
    size_src = np.hypot(0.123, 0.027) + 0.232 + 0.112 + 0.093 + 0.091 + np.linalg.norm([0.086, 0.0, 0.041]) \
        + 0.355 + 0.384
    assert np.allclose(out.offsets, ref * size_src / size_ref, atol=1e-9)
    ankle_y = 0.8 - 0.355 - 0.384                      # the source's ankles, kept on their floor
    assert np.allclose(out.positions[:, sk.INDEX["left_ankle"], 1], ankle_y, atol=1e-9)
    assert np.allclose(out.positions[:, 0, [0, 2]], [0.3, -0.2], atol=1e-12)
    # the pelvis now sits above its hip joints, by the reference's share of the size
    drop = out.positions[:, 0, 1] - out.positions[:, sk.INDEX["left_hip"], 1]
    assert np.allclose(drop, 0.100 * size_src / size_ref, atol=1e-9)
    assert out.rotations is rot


def test_the_reference_ankle_height_is_where_standing_mocap_ankles_are(small_dataset):
    # the runtime stands its default rig on this height; the toe point (2.7 cm below the ankle) is not
    # the sole, so a rig stood on its toes is 5-6 cm short of the legs the network learned
    from geopose.dataset import Dataset
    ds = Dataset.load(small_dataset[0])
    heights = []
    for c in range(len(ds.clips)):
        sl = slice(ds.starts[c], ds.starts[c + 1])
        p, _ = F.decode_y(ds.y[sl], ds.origin[sl], ds.m[sl], ds.offsets[c])
        tp, _ = F.decode_trackers(ds.x[sl], ds.origin[sl], ds.m[sl])
        up = tp[:, 0, 1] > 0.9 * ds.standing_hmd_height()
        heights.append(np.minimum(p[:, sk.INDEX["left_ankle"], 1], p[:, sk.INDEX["right_ankle"], 1])[up])
    assert np.median(np.concatenate(heights)) == pytest.approx(sk.REFERENCE_ANKLE_HEIGHT, abs=0.015)


def test_the_standing_eye_share_is_how_tall_mocap_people_stand_against_their_rest_pose(small_dataset):
    # the runtime matches a user's measured standing eye height to this share of its rig's rest eye
    # height; a rig matched at its rest pose is a few percent smaller than the user, legs included
    from geopose.dataset import Dataset
    from geopose.recording import standing_eye_height
    ds = Dataset.load(small_dataset[0])
    ref_legs = sum(np.linalg.norm(sk.REFERENCE_OFFSETS[j]) for j in (13, 15, 16, 17))
    shares = []
    for c in range(len(ds.clips)):
        sl = slice(ds.starts[c], ds.starts[c + 1])
        off = ds.offsets[c]
        rest = np.zeros((sk.N_POINTS, 3))
        for j in range(1, sk.N_POINTS):
            rest[j] = rest[sk.PARENTS[j]] + off[j]
        ankle = sk.REFERENCE_ANKLE_HEIGHT * sum(np.linalg.norm(off[j]) for j in (13, 15, 16, 17)) / ref_legs
        rest_hmd = rest[sk.INDEX["head"], 1] + sk.HMD_OFFSET[1] + ankle - rest[[sk.INDEX["left_ankle"], sk.INDEX["right_ankle"]], 1].mean()
        tp, tr = F.decode_trackers(ds.x[sl], ds.origin[sl], ds.m[sl])
        eye, _ = standing_eye_height(tp, tr, 60)
        shares.append(eye / rest_hmd)
    assert np.median(shares) == pytest.approx(sk.STANDING_EYE_SHARE, abs=0.015)
    assert sk.STANDING_EYE_SHARE < 0.985      # and it is not 1: people stand below their rest pose
