"""`geopose recording`: any rate works, and the headset options do what they say (read back from the CSV)."""
import json

import numpy as np
import pytest

CLIP = "cmu/bvh-cgspeed/02/02_01.bvh.gz"


def _read(csv):
    rows = [l for l in csv.read_text().splitlines() if l and not l.startswith("#")]
    header = rows[0].split(",")
    data = np.array([[float(v) for v in r.split(",")] for r in rows[1:]])
    return header, data


@pytest.fixture(scope="module")
def clip(mocap_dir):
    return mocap_dir / CLIP


@pytest.mark.parametrize("rate", [72.0, 90.0, 120.0])
def test_any_rate_writes_that_rate(clip, tmp_path, rate):
    from geopose.recording import write_recording
    csv, truth = write_recording(clip, tmp_path, seconds=1.5, rate=rate, name=f"r{rate:g}")
    header, d = _read(csv)
    assert len(header) == 25
    steps = np.diff(d[:, 0])
    assert np.allclose(steps, 1.0 / rate, atol=1e-6)
    q = d[:, [4, 5, 6, 7]]
    assert np.allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-5)
    assert json.loads(truth.read_text())["recording"]["rate_hz"] == rate


def test_headset_options(clip, tmp_path):
    from geopose.recording import HeadsetOptions, write_recording
    base_csv, base_truth = write_recording(clip, tmp_path, seconds=2.0, rate=90, name="base")
    o = HeadsetOptions(eye_height=1.9, floor_offset=0.1, time_jitter=0.002, zero_first_frame=True,
                       time_step_back=(1.0, 0.05), lost=(0.5, 0.4, "left"), seed=3)
    csv, truth = write_recording(clip, tmp_path, seconds=2.0, rate=90, name="headset", headset=o)
    facts = json.loads(truth.read_text())["recording"]
    assert facts["eye_height_m"] == pytest.approx(1.9, abs=1e-3)
    assert facts["tracking_eye_height_m"] == pytest.approx(2.0, abs=1e-3)
    _, d = _read(csv)
    _, b = _read(base_csv)
    t = d[:, 0]
    # zero first frame: every device at the origin, identity rotation
    assert np.allclose(d[0, 1:22].reshape(3, 7), [[0, 0, 0, 0, 0, 0, 1]] * 3)
    # jitter: steps are irregular but never far from 1/90 (outside the step back)
    steps = np.diff(t)
    back = np.argmin(steps)
    assert steps[back] < -0.03
    rest = np.delete(steps, back)
    assert rest.std() > 1e-4 and np.all(np.abs(rest - 1 / 90) < 0.0045)
    # the step back: the clock reads 50 ms early from 1.0 s of motion on
    assert t[back] > 0.99 and t[back + 1] == pytest.approx(t[back] + rest.mean() - 0.05, abs=0.006)
    # lost: left tracked = 0 for 0.4 s, its pose frozen; head and right tracked
    lost = d[:, 23] == 0
    assert 0.35 < lost.sum() / 90 < 0.45
    assert np.all(d[:, 22] == 1) and np.all(d[:, 24] == 1)
    assert np.allclose(d[lost, 8:15], d[lost][0, 8:15])
    # the player is taller and the floor reads 10 cm high: the HMD's height follows both
    ratio = np.median(d[5:, 2] - 0.1) / np.median(b[5:, 2])
    assert ratio == pytest.approx(1.9 / json.loads(base_truth.read_text())["recording"]["eye_height_m"], rel=0.02)


def test_grip_offset_moves_and_tilts_the_controllers(clip, tmp_path):
    from geopose.recording import HeadsetOptions, write_recording
    a, _ = write_recording(clip, tmp_path, seconds=1.0, rate=60, name="a")
    b, _ = write_recording(clip, tmp_path, seconds=1.0, rate=60, name="b", headset=HeadsetOptions(grip_offset=(3.0, 10.0)))
    _, da = _read(a)
    _, db = _read(b)
    for s in (8, 15):   # left, right position columns
        moved = np.linalg.norm(db[:, s:s + 3] - da[:, s:s + 3], axis=1)
        assert np.allclose(moved, 0.03, atol=1e-4)
        dot = np.abs(np.sum(db[:, s + 3:s + 7] * da[:, s + 3:s + 7], axis=1)).clip(max=1)
        assert np.allclose(np.degrees(2 * np.arccos(dot)), 10.0, atol=0.05)
    assert np.allclose(db[:, 1:8], da[:, 1:8])   # the HMD is untouched


def test_bad_options_are_named():
    from geopose.recording import HeadsetOptions
    with pytest.raises(SystemExit, match="--eye-height"):
        HeadsetOptions(eye_height=3.0)
    with pytest.raises(SystemExit, match="--lost tracker 'nose'"):
        HeadsetOptions(lost=(0.0, 1.0, "nose"))


def test_the_variants_are_the_same_session_turned_scaled_noisier_and_resampled(tmp_path):
    from geopose import geometry as g
    from geopose.recording import read_csv, write_csv
    from geopose.variants import MOVE_M, TURN_DEG, write_variants
    t = np.array([0.0, 0.0, 0.011, 0.022, 0.034, 0.045])       # a repeated first stamp, 90 Hz-ish
    p = np.array([[[0.1, 1.7, 0.2], [-0.3, 1.2, 0.4], [0.3, 1.2, 0.4]]]) + 0.01 * np.arange(6)[:, None, None]
    q = g.mat_to_quat(g.axis_angle(np.broadcast_to(np.array([0.2, 1.0, 0.1]), (6, 3, 3)),
                                   np.linspace(0.0, 0.5, 6)[:, None] + np.array([0.0, 1.0, 2.0])))
    src = tmp_path / "session.csv"
    write_csv(src, t, p, q, "a session")
    comments, t2, p2, q2 = read_csv(src)
    assert comments == ["a session"] and np.allclose(t2, t) and np.allclose(p2, p, atol=1e-6) and np.allclose(q2, q, atol=1e-6)
    v = write_variants(src, tmp_path / "v")
    assert list(v) == ["turned", "shorter", "taller", "noisier", "72hz"]
    read = {k: read_csv(path) for k, path in v.items()}
    # turned: every distance between trackers kept, the head turned by the angle about +Y and moved
    _, _, pt, qt = read["turned"]
    assert np.allclose(np.linalg.norm(pt[:, 1] - pt[:, 0], axis=-1), np.linalg.norm(p[:, 1] - p[:, 0], axis=-1), atol=1e-5)
    r = g.rot_y(np.radians(TURN_DEG))
    assert np.allclose(pt[:, 0], p[:, 0] @ r.T + np.array(MOVE_M), atol=1e-5)
    assert np.allclose(np.degrees(g.angle_between(g.quat_to_mat(qt), r @ g.quat_to_mat(q))), 0.0, atol=1e-3)
    assert read["turned"][0][-1].startswith("variant: the tracking space turned")
    # shorter: about the floor point under the first HMD pose, heights scaled
    _, _, ps, _ = read["shorter"]
    assert np.allclose(ps[:, :, 1], 0.85 * p[:, :, 1], atol=1e-5)
    assert np.allclose(ps[0, 0] * [1, 0, 1], p[0, 0] * [1, 0, 1], atol=1e-6)
    # noisier: about 1 mm per axis
    _, _, pn, _ = read["noisier"]
    assert 0.0002 < np.std(pn - p) < 0.003
    # 72hz: uniform stamps from the first to the last, the start pose kept
    _, t72, p72, _ = read["72hz"]
    assert np.allclose(np.diff(t72), 1.0 / 72.0, atol=2e-6) and t72[-1] <= t[-1]
    assert np.allclose(p72[0], p[0], atol=1e-6)
