"""One meaning of the canonical pose across sources: the same trial read from three conversions
agrees in rotation (not only position), and the imaginary trackers sit on the body the targets
describe, for every source."""
import json

import numpy as np
import pytest

from geopose import features as F
from geopose import geometry as g
from geopose import skeleton as sk
from geopose import source_calibration as SC
from geopose.readers import load_motion

TRIAL = {"asf": "cmu/asf-amc/08/08_01.amc.gz", "cgspeed": "cmu/bvh-cgspeed/08/08_01.bvh.gz",
         "daz": "cmu/bvh-daz/08_01.bvh.gz"}


@pytest.fixture(scope="module")
def trial(mocap_dir):
    return {k: load_motion(str(mocap_dir / f)) for k, f in TRIAL.items()}


def _agreement(ref, other, to=("head",)):
    """Mean rotation difference per point (deg) and of the pelvis point relative to the mean of `to`."""
    ia, ib = SC.align(ref, other)
    rot = np.degrees(g.angle_between(other.rotations[ib], ref.rotations[ia])).mean(0)
    k = [sk.INDEX[n] for n in to]
    rel = (ref.positions[ia, 0] - ref.positions[ia][:, k].mean(1)) - (other.positions[ib, 0] - other.positions[ib][:, k].mean(1))
    return rot, float(np.linalg.norm(rel, axis=-1).mean())


def test_three_conversions_of_one_trial_agree_in_rotation(trial):
    ref = F.canonicalize(trial["asf"])
    rot, pel = _agreement(ref, F.canonicalize(trial["cgspeed"]), to=("left_hip", "right_hip"))
    # cgspeed is ASF's own skeleton with a zero-length thorax: spine2 differs, and everything above
    # the chest is lower (so the pelvis is compared with the hips, not the head)
    assert rot[sk.INDEX["spine2"]] < 4.0 and np.delete(rot, sk.INDEX["spine2"]).max() < 1.0, rot.round(1)
    assert pel < 0.005
    rot, pel = _agreement(ref, F.canonicalize(trial["daz"]))
    # the 18 rotation joints and the wrists (the controllers' orientation); Daz has no toe joint
    used = list(range(sk.N_ROT)) + [sk.INDEX["left_wrist"], sk.INDEX["right_wrist"]]
    rot = rot[used]
    assert rot.mean() < 5.0 and rot.max() < 9.0, dict(zip([sk.POINTS[j] for j in used], rot.round(1)))
    assert pel < 0.035     # the head-relative pelvis also varies with posture (sd 2-3 cm across the trials)
    # without the source calibration the Daz conversion is far off: the test can fail
    rot0, pel0 = _agreement(ref, F.canonicalize(trial["daz"], calibrate=False))
    assert rot0[used].max() > 25.0 and pel0 > 0.06


def test_trackers_sit_on_the_body_the_targets_describe(mocap_dir):
    """Tracker-to-truth distance per source: the trackers from the clip against the trackers of the
    body rebuilt from Y alone (decode + forward kinematics over the clip's offsets)."""
    files = list(TRIAL.values()) + ["hdm05/amc/HDM_bd_depositFloorR_001_120.amc.gz"]
    for f in files:
        clip = F.canonicalize(load_motion(str(mocap_dir / f)))
        x, y, o, m = F.features(clip)
        tp, _ = F.decode_trackers(x, o, m)
        pos, glob = F.decode_y(y, o, m, clip.offsets)
        rot = clip.rotations.copy()
        rot[:, : sk.N_ROT] = glob
        rebuilt, _ = F.trackers(F.Clip("rebuilt", 60.0, rot, pos, clip.offsets))
        d = np.linalg.norm(tp - rebuilt, axis=-1)
        assert d.max() < 1e-3, (f, d.max())


def test_committed_calibration_is_what_the_data_gives(mocap_dir):
    pairs = SC.paired_trials(mocap_dir)
    assert len(pairs) >= 20
    fresh = SC.derive(pairs)
    stored = json.loads(SC.TABLE.read_text())["namings"]["daz"]
    assert fresh["trials"] == stored["trials"]
    for p in sk.POINTS:
        qa, qb = np.array(fresh["rotations"][p]), np.array(stored["rotations"][p])
        assert np.degrees(g.angle_between(g.quat_to_mat(qa), g.quat_to_mat(qb))) < 0.1, p
    np.testing.assert_allclose(fresh["pelvis_offset"], stored["pelvis_offset"], atol=1e-3)
    # the corrections are constant: what they leave is small against what they remove
    for p in sk.JOINTS:
        assert fresh["residual_mean_deg"][p] < 8.0, (p, fresh["residual_mean_deg"][p])
    assert max(fresh["correction_deg"].values()) > 25.0


def test_apply_is_identity_for_the_reference_naming():
    r = g.axis_angle(np.random.default_rng(0).normal(size=(5, sk.N_POINTS, 3)), 0.4)
    p = np.random.default_rng(1).normal(size=(5, sk.N_POINTS, 3))
    r2, p2 = SC.apply("asf", r, p)
    assert r2 is r and p2 is p
    r3, p3 = SC.apply("daz", r, p)
    assert not np.allclose(r3, r) and not np.allclose(p3[:, 0], p[:, 0])
    np.testing.assert_array_equal(p3[:, 1:], p[:, 1:])


def test_pelvis_pitch_reads_a_known_tilt_on_upright_frames_only():
    t = 40
    yaw = g.axis_angle(np.array([0.0, 1.0, 0.0]), 0.7)
    tilt = np.where(np.arange(t) < 30, np.radians(12.0), np.radians(-50.0))   # last 10: bent over
    rot = np.broadcast_to(np.eye(3), (t, sk.N_POINTS, 3, 3)).copy()
    rot[:, 0] = yaw @ np.stack([g.axis_angle(np.array([1.0, 0.0, 0.0]), a) for a in tilt])
    pos = np.zeros((t, sk.N_POINTS, 3))
    pos[:, sk.INDEX["head"], 1] = np.where(np.arange(t) < 30, 0.6, 0.3)
    clip = F.Clip("synthetic", 60.0, rot, pos, np.zeros((sk.N_POINTS, 3)))
    assert SC.pelvis_pitch(clip) == pytest.approx(12.0, abs=1e-6)
    rot[:, 0] = yaw @ np.stack([g.axis_angle(np.array([1.0, 0.0, 0.0]), -a) for a in tilt])
    assert SC.pelvis_pitch(F.Clip("back", 60.0, rot, pos, np.zeros((sk.N_POINTS, 3)))) == pytest.approx(-12.0, abs=1e-6)
