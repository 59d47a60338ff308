"""Mocap readers on a handful of real clips. Expected values come from MANIFEST.tsv, from the
same trial in another format, and from anatomy (left is left, the T-pose is level)."""
import csv

import numpy as np
import pytest

from geopose.readers import CANONICAL, load_motion
from geopose.readers.resample import sample_times

J = {n: i for i, n in enumerate(CANONICAL)}

CLIPS = [  # one or two per format / naming
    "cmu/bvh-cgspeed/08/08_01.bvh.gz",
    "cmu/bvh-cgspeed-3dsmax/131_01.bvh.gz",
    "cmu/bvh-daz/08_01.bvh.gz",
    "cmu/bvh-daz/16_01.bvh.gz",  # 30 Hz, ASF bone names in a BVH
    "cmu/asf-amc/08/08_01.amc.gz",
    "hdm05/amc/HDM_bd_depositFloorR_001_120.amc.gz",
]


@pytest.fixture(scope="module")
def manifest(mocap_dir):
    with open(mocap_dir / "MANIFEST.tsv", newline="") as f:
        return {r["path"]: r for r in csv.DictReader(f, delimiter="\t")}


@pytest.fixture(scope="module")
def clips(mocap_dir):
    return {p: load_motion(mocap_dir / p) for p in CLIPS}


@pytest.mark.parametrize("path", CLIPS)
def test_frames_and_rate_match_manifest(path, clips, manifest):
    m, row = clips[path], manifest[path]
    assert m.source_frames == int(row["frames"])
    assert m.source_fps == pytest.approx(float(row["fps"]))
    assert m.fps == 60.0
    kept = m.source_frames - (1 if m.naming in ("cgspeed", "daz") else 0)  # the T-pose frame
    assert len(m.positions) == len(sample_times(kept, m.source_fps, 60.0))
    assert abs((len(m.positions) - 1) / 60.0 - (kept - 1) / m.source_fps) < 1 / 60.0
    assert m.positions.shape == (len(m.positions), 22, 3)
    assert m.rotations.shape == (len(m.positions), 22, 3, 3)
    assert m.rest_positions.shape == (22, 3)
    assert np.all(np.isfinite(m.positions)) and np.all(np.isfinite(m.rotations))


def test_naming_and_units(clips):
    expect = {"cmu/bvh-cgspeed/08/08_01.bvh.gz": ("cgspeed", 0.0254 / 0.45),
              "cmu/bvh-cgspeed-3dsmax/131_01.bvh.gz": ("cgspeed-3dsmax", 0.0254 / 0.45),
              "cmu/bvh-daz/08_01.bvh.gz": ("daz", 0.01),
              "cmu/bvh-daz/16_01.bvh.gz": ("asf", 0.0254 / 0.45),
              "cmu/asf-amc/08/08_01.amc.gz": ("asf", 0.0254 / 0.45),
              "hdm05/amc/HDM_bd_depositFloorR_001_120.amc.gz": ("asf", 0.0254 / 0.45)}
    for p, (naming, unit) in expect.items():
        assert clips[p].naming == naming, p
        assert clips[p].unit_scale == pytest.approx(unit), p


@pytest.mark.parametrize("path", CLIPS)
def test_standing_height_plausible(path, clips):
    assert 1.4 <= clips[path].standing_height <= 2.0
    # the feet stand near the floor while walking/standing (the clips start upright)
    first = clips[path].positions[0]
    assert first[:, 1].min() < 0.15
    assert first[J["head"], 1] > 1.2


def _frame_axes(p):
    """right (horizontal, from the hips) and forward = cross(right, up), per frame, Unity."""
    right = p[..., J["right_hip"], :] - p[..., J["left_hip"], :]
    right[..., 1] = 0
    right /= np.linalg.norm(right, axis=-1, keepdims=True)
    return right, np.cross(right, [0.0, 1.0, 0.0])


@pytest.mark.parametrize("path", CLIPS)
def test_left_is_left_and_toes_point_forward(path, clips):
    m = clips[path]
    right, fwd = _frame_axes(m.positions)
    pel = m.positions[:, J["pelvis"]]
    lw = np.einsum("ta,ta->t", m.positions[:, J["left_wrist"]] - pel, right)
    rw = np.einsum("ta,ta->t", m.positions[:, J["right_wrist"]] - pel, right)
    assert np.all(lw < 0) and np.all(rw > 0)
    # rest pose: forward from the hips (left-handed cross product) agrees with the toes; this
    # fails if the loader forgot the handedness change
    r, f = _frame_axes(m.rest_positions[None].copy())
    for side in ("left", "right"):
        toe = m.rest_positions[J[side + "_toe"]] - m.rest_positions[J[side + "_ankle"]]
        assert toe @ f[0] > 0.03
    # every clip here is a CMU/HDM05 skeleton whose rest pose faces -Z in Unity (+Z right-handed)
    assert f[0] @ [0, 0, -1] > 0.99


@pytest.mark.parametrize("path", ["cmu/bvh-cgspeed/08/08_01.bvh.gz", "cmu/bvh-daz/08_01.bvh.gz"])
def test_first_cgspeed_frame_is_a_tpose(path, mocap_dir):
    m = load_motion(mocap_dir / path, keep_tpose=True)
    def elevation(frame, side):
        v = m.positions[frame, J[side + "_wrist"]] - m.positions[frame, J[side + "_shoulder"]]
        return np.degrees(np.arcsin(v[1] / np.linalg.norm(v)))
    for side in ("left", "right"):
        # cgspeed's own T-pose frame holds the arms 8 degrees below level (LeftArm Z = -8)
        assert abs(elevation(0, side)) < 10
        assert elevation(len(m.positions) // 2, side) < -25  # walking: arms hang
    dropped = load_motion(mocap_dir / path)
    # keep_tpose=False starts at file frame 1: its first 60 Hz frame is frame 1 of the file
    full = load_motion(mocap_dir / path, keep_tpose=True, target_fps=120.0)
    np.testing.assert_allclose(dropped.positions[0], full.positions[1], atol=1e-12)


def _yaw_align(a, b):
    """Best-fit rotation about +Y taking a onto b (both (T, J, 3))."""
    ax, bx = a[..., [0, 2]].reshape(-1, 2), b[..., [0, 2]].reshape(-1, 2)
    h = ax.T @ bx
    th = np.arctan2(h[0, 1] - h[1, 0], h[0, 0] + h[1, 1])
    c, s = np.cos(th), np.sin(th)
    return a @ np.array([[c, 0, -s], [0, 1, 0], [s, 0, c]]).T


def test_0801_cgspeed_bvh_agrees_with_amc(clips):
    amc = clips["cmu/asf-amc/08/08_01.amc.gz"]
    bvh = clips["cmu/bvh-cgspeed/08/08_01.bvh.gz"]
    n = min(len(amc.positions), len(bvh.positions))
    a, b = amc.positions[:n], bvh.positions[:n]
    lower = [J[k] for k in ("spine1", "spine2", "left_hip", "left_knee", "left_ankle", "left_toe",
                            "right_hip", "right_knee", "right_ankle", "right_toe")]
    upper = [J[k] for k in ("neck", "head", "left_shoulder", "left_elbow", "left_wrist",
                            "right_shoulder", "right_elbow", "right_wrist")]
    ar = _yaw_align(b - b[:, :1], a - a[:, :1])
    err = np.linalg.norm(ar - (a - a[:, :1]), axis=-1)
    assert err[:, lower].mean() < 0.03 and err[:, lower].max() < 0.06
    # cgspeed gave the thorax zero length: above the chest, compare relative to spine3
    s3 = J["spine3"]
    ar = _yaw_align(b - b[:, s3:s3 + 1], a - a[:, s3:s3 + 1])
    err = np.linalg.norm(ar - (a - a[:, s3:s3 + 1]), axis=-1)
    assert err[:, upper].mean() < 0.03 and err[:, upper].max() < 0.06
    # global rotations: same skeleton, same rest pose, so the same matrices
    rel = np.einsum("tjab,tjac->tjbc", amc.rotations[:n, :18], bvh.rotations[:n, :18])
    ang = np.degrees(np.arccos(np.clip((np.trace(rel, axis1=-2, axis2=-1) - 1) / 2, -1, 1)))
    assert ang.mean() < 2.0


def test_0801_daz_bone_directions_agree_with_amc(clips):
    amc = clips["cmu/asf-amc/08/08_01.amc.gz"]
    daz = clips["cmu/bvh-daz/08_01.bvh.gz"]
    n = min(len(amc.positions), len(daz.positions))
    # Daz has other proportions and joint placement: compare limb directions, not positions
    for a_name, b_name in [("left_hip", "left_knee"), ("left_knee", "left_ankle"),
                           ("right_hip", "right_knee"), ("right_knee", "right_ankle"),
                           ("spine1", "neck"), ("left_shoulder", "left_elbow")]:
        u = amc.positions[:n, J[b_name]] - amc.positions[:n, J[a_name]]
        v = daz.positions[:n, J[b_name]] - daz.positions[:n, J[a_name]]
        cos = np.sum(u * v, -1) / np.linalg.norm(u, axis=-1) / np.linalg.norm(v, axis=-1)
        assert np.degrees(np.arccos(np.clip(cos, -1, 1))).mean() < 12, (a_name, b_name)
    # pelvis trajectories: same capture, so within ~10 cm (Daz puts its hip joint lower)
    d = np.linalg.norm(amc.positions[:n, 0] - daz.positions[:n, 0], axis=-1)
    assert d.mean() < 0.12


def test_daz_virtual_spine3_is_the_midpoint(clips):
    m = clips["cmu/bvh-daz/08_01.bvh.gz"]
    mid = 0.5 * (m.positions[:, J["spine2"]] + m.positions[:, J["neck"]])
    np.testing.assert_allclose(m.positions[:, J["spine3"]], mid, atol=1e-9)
    np.testing.assert_allclose(m.rotations[:, J["spine3"]], m.rotations[:, J["spine2"]], atol=1e-12)


@pytest.mark.parametrize("path", CLIPS)
def test_rotations_are_rotations(path, clips):
    r = clips[path].rotations
    np.testing.assert_allclose(np.einsum("tjab,tjac->tjbc", r, r), np.broadcast_to(np.eye(3), r.shape), atol=1e-9)
    assert np.all(np.linalg.det(r) > 0.999)
