"""The automatic skeleton mapping (readers/automap.py) against the hand-written tables, on the
shared clips, the ReActIdle files, the replay CLI's own BVH, re-rigged copies and broken hierarchies.
The tables (readers/namings.py) are the independent path: they were written by hand per naming."""
from __future__ import annotations

import gzip
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import rerig
from geopose import geometry as g
from geopose import skeleton as sk
from geopose.errors import MocapError
from geopose.features import canonicalize
from geopose.readers import load_motion, namings
from geopose.readers.automap import UnmappableSkeleton, load_auto, side_of_pair

DATA = Path(__file__).parent / "data"
TRAINING = Path(__file__).resolve().parents[1]
# Two clips per naming (the shortest ones; the 3ds Max and ASF-named BVH have only three and two).
TWO_PER_NAMING = {
    "cgspeed": ["cmu/bvh-cgspeed/09/09_03.bvh.gz", "cmu/bvh-cgspeed/09/09_08.bvh.gz"],
    "cgspeed-3dsmax": ["cmu/bvh-cgspeed-3dsmax/131_01.bvh.gz", "cmu/bvh-cgspeed-3dsmax/131_03.bvh.gz"],
    "daz": ["cmu/bvh-daz/09_03.bvh.gz", "cmu/bvh-daz/09_08.bvh.gz"],
    "asf": ["cmu/bvh-daz/16_01.bvh.gz", "cmu/bvh-daz/16_02.bvh.gz"],
}
POINT_TOL_M = 1e-3
ROTATION_TOL_DEG = 1.0


def _table_of(mapping, naming):
    """The automatic table in the hand table's spelling (the BVH reader calls an ASF-named root 'root')."""
    t = dict(mapping.table)
    if naming == "asf":
        root = t["pelvis"]
        t = {k: ("root" if v == root else v) for k, v in t.items()}
    return t


def compare(path):
    """(same joints, same head, same unit, max point difference m, max rotation difference deg)."""
    a = load_motion(str(path))
    b, mapping = load_auto(str(path))
    ca, cb = canonicalize(a), canonicalize(b)
    head = "root" if a.naming == "asf" and mapping.head_top == mapping.table["pelvis"] else mapping.head_top
    return (a.naming, _table_of(mapping, a.naming) == namings.TABLES[a.naming], head == namings.HEAD_TOP[a.naming],
            mapping.unit == namings.DEFAULT_UNIT[a.naming] and b.unit_scale == a.unit_scale,
            float(np.abs(ca.positions - cb.positions).max()),
            float(np.degrees(g.angle_between(ca.rotations, cb.rotations)).max()))


@pytest.mark.parametrize("naming,rel", [(n, r) for n, rels in TWO_PER_NAMING.items() for r in rels])
def test_automatic_mapping_agrees_with_the_hand_table(naming, rel, mocap_dir):
    got, joints, head, unit, dp, dr = compare(mocap_dir / rel)
    assert got == naming
    assert joints and head and unit
    assert dp <= POINT_TOL_M, f"points differ by {dp * 1000:.3f} mm"
    assert dr <= ROTATION_TOL_DEG, f"rotations differ by {dr:.3f} deg"


@pytest.mark.slow
def test_every_shared_bvh_maps_like_its_table(mocap_dir):
    """All BVH clips of the four namings (about 160; `pytest --slow`)."""
    import csv
    with open(mocap_dir / "MANIFEST.tsv", newline="") as fh:
        rows = [r for r in csv.DictReader(fh, delimiter="\t") if r["format"] == "bvh" and r["dataset"] == "CMU"]
    assert len(rows) >= 150
    bad, worst_p, worst_r, exact = [], 0.0, 0.0, {}
    for r in rows:
        naming, joints, head, unit, dp, dr = compare(mocap_dir / r["path"])
        worst_p, worst_r = max(worst_p, dp), max(worst_r, dr)
        ok = joints and head and unit and dp <= POINT_TOL_M and dr <= ROTATION_TOL_DEG
        exact.setdefault(naming, [0, 0])[0] += int(ok)
        exact[naming][1] += 1
        if not ok:
            bad.append((r["path"], naming, joints, head, unit, dp, dr))
    print(f"{len(rows)} files; mapped like the table, per naming: "
          + ", ".join(f"{n} {k}/{t}" for n, (k, t) in sorted(exact.items()))
          + f"; max point difference {worst_p * 1000:.4f} mm, rotation {worst_r:.5f} deg")
    assert not bad, bad[:5]


REACTIDLE = ["reactidle/genuine/003_genuine.bvh.gz", "reactidle/genuine/002_genuine.bvh.gz"]


def _reactidle_checks(path):
    motion, mapping = load_auto(str(path))
    clip = canonicalize(motion)
    assert mapping.naming == "auto" and mapping.unit == 1.0 and motion.source_fps == 24.0
    assert 1.4 <= motion.standing_height <= 2.0
    assert mapping.table["left_wrist"] == namings.End("forearm.L")
    assert mapping.table["left_toe"] == namings.End("foot.L")
    assert mapping.table["head"] == "face" and mapping.table["left_hip"] == "thigh.L"
    assert any("OFFSET is added" in n for n in mapping.notes)
    lowest = clip.positions[:, list(sk.FOOT_POINTS), 1].min(axis=1)
    assert abs(float(np.median(lowest))) < 0.03, "the feet should stand on the floor"
    assert len(motion.positions) == int(np.floor((motion.source_frames - 1) / 24.0 * 60.0 + 1e-6)) + 1
    assert np.isfinite(clip.rotations).all() and np.isfinite(clip.positions).all()


@pytest.mark.parametrize("rel", REACTIDLE)
def test_reactidle_loads_through_the_automatic_mapping(rel, mocap_dir):
    _reactidle_checks(mocap_dir / rel)


@pytest.mark.slow
def test_every_reactidle_file_loads(mocap_dir):
    files = sorted((mocap_dir / "reactidle").rglob("*.bvh.gz"))
    assert len(files) == 22
    for f in files:
        _reactidle_checks(f)


def test_the_replay_clis_own_bvh_reads_back():
    """A few frames of `GeoPose.Demo replay` output: canonical names, metres, its OFFSETs as the
    canonical offsets (z turned into Unity's left-handed space)."""
    path = DATA / "replay-rig.bvh"
    motion, mapping = load_auto(str(path))
    assert mapping.table == {c: c for c in namings.CANONICAL}
    assert mapping.unit == 1.0 and motion.source_fps == 60.0 and motion.source_frames == 6
    assert mapping.invented == []
    clip = canonicalize(motion)
    joints, _, _ = rerig.read(path.read_text())
    off = {j["name"]: j["offset"] * np.array([1.0, 1.0, -1.0]) for j in joints}
    for name in sk.JOINTS[1:]:
        np.testing.assert_allclose(clip.offsets[sk.INDEX[name]], off[name], atol=1e-5, err_msg=name)


def test_side_words():
    assert side_of_pair("LeftUpLeg", "RightUpLeg") == 0
    assert side_of_pair("thigh.R", "thigh.L") == 1
    assert side_of_pair("lfemur", "rfemur") == 0
    assert side_of_pair("LHipJoint", "RHipJoint") == 0
    assert side_of_pair("spine", "spine.001") is None
    assert side_of_pair("leftEye", "rightEye") == 0


# --- re-rigged copies of one clip: the same motion written another way ---------------------

SOURCE = "cmu/bvh-cgspeed/09/09_03.bvh.gz"
ORDERS = ("xyz", "zxy", "yzx", "xzy", "yxz", "zyx")


def _rerigged(mocap_dir, tmp_path, frames_of, positions_of=lambda n: False, rename=None, name="rig.bvh"):
    text = gzip.open(mocap_dir / SOURCE, "rt").read()
    names = [l.split()[1] for l in text.splitlines() if l.strip().startswith(("ROOT", "JOINT"))]
    order = {n: ORDERS[k % len(ORDERS)] for k, n in enumerate(names)}
    out = rerig.rerig(text, frames_of, lambda n: order[n], positions_of)
    if rename:
        out = rename(out)
    p = tmp_path / name
    p.write_text(out)
    return p


def _random_frame(k, _joints, seed=0):
    q = np.random.default_rng(seed + k).normal(size=4)
    x, y, z, w = q / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def _arms_down(k, joints):
    """An A-pose rig: the joints from each upper arm down turned 40 degrees about z."""
    p = k
    while p >= 0:
        if joints[p]["name"] in ("LeftArm", "RightArm"):
            return rerig.axis("z", np.deg2rad(-40.0 if joints[p]["name"] == "LeftArm" else 40.0))
        p = joints[p]["parent"]
    return np.eye(3)


def _diff(a, b):
    return (float(np.abs(a.positions - b.positions).max()),
            float(np.degrees(g.angle_between(a.rotations, b.rotations)).max()))


def test_any_rotation_order_position_channels_and_an_a_pose_rest(mocap_dir, tmp_path):
    ref = canonicalize(load_motion(str(mocap_dir / SOURCE)))
    p = _rerigged(mocap_dir, tmp_path, _arms_down, positions_of=lambda n: "Leg" in n or "Arm" in n)
    motion, mapping = load_auto(str(p))
    assert mapping.tpose is None                         # an A-pose still stands
    assert any("position channels on" in n for n in mapping.notes)
    dp, dr = _diff(canonicalize(motion), ref)
    assert dp <= POINT_TOL_M and dr <= ROTATION_TOL_DEG, (dp, dr)


def test_a_zero_pose_that_is_no_pose_gets_a_tpose_built_from_the_hierarchy(mocap_dir, tmp_path):
    """Every joint's local axes turned at random (Maya-style: the zero-rotation pose is a tangle).
    The built T-pose turns with the axes: two such rigs give the same canonical clip, and the
    points are the original's."""
    ref = canonicalize(load_motion(str(mocap_dir / SOURCE)))
    a = _rerigged(mocap_dir, tmp_path, lambda k, j: _random_frame(k, j, 0), name="a.bvh")
    b = _rerigged(mocap_dir, tmp_path, lambda k, j: _random_frame(k, j, 100), name="b.bvh")
    (ma, mpa), (mb, _) = load_auto(str(a)), load_auto(str(b))
    assert mpa.tpose is not None and any("not a standing pose" in n for n in mpa.notes)
    assert abs(ma.standing_height - load_motion(str(mocap_dir / SOURCE)).standing_height) < 0.1
    ca, cb = canonicalize(ma), canonicalize(mb)
    dp, dr = _diff(ca, cb)
    assert dp < 1e-5 and dr < 1e-3, (dp, dr)
    dp, dr = _diff(ca, ref)
    print(f"built T-pose against the table's rest: points {dp * 1000:.4f} mm, rotations up to {dr:.1f} deg")
    assert dp <= POINT_TOL_M


def test_sides_from_the_rest_pose_when_the_names_do_not_say(mocap_dir, tmp_path):
    """Every joint renamed J0, J1, ...: the same joints by position in the file."""
    text = gzip.open(mocap_dir / SOURCE, "rt").read()
    names = [l.split()[1] for l in text.splitlines() if l.strip().startswith(("ROOT", "JOINT"))]

    def rename(t):
        lines = []
        k = 0
        for l in t.splitlines():
            s = l.split()
            if s and s[0] in ("ROOT", "JOINT"):
                l = l.replace(s[1], f"J{k}")
                k += 1
            lines.append(l)
        return "\n".join(lines) + "\n"
    p = _rerigged(mocap_dir, tmp_path, lambda k, j: np.eye(3), rename=rename)
    _, named = load_auto(str(mocap_dir / SOURCE))
    _, anon = load_auto(str(p))
    assert anon.sides_from == "rest pose"
    index = {n: f"J{k}" for k, n in enumerate(names)}
    assert anon.table == {c: index[v] if isinstance(v, str) else v for c, v in named.table.items()}


# --- hierarchies it cannot map --------------------------------------------------------------

def _bvh(hierarchy: str, channels: int, frame_time: str = "0.0333333") -> str:
    return "HIERARCHY\n" + hierarchy + f"MOTION\nFrames: 1\nFrame Time: {frame_time}\n{' '.join(['0'] * channels)}\n"


def _joint(name, offset, inner="", end=None):
    e = f"End Site {{ OFFSET {end} }}\n" if end else ""
    return f"JOINT {name} {{\nOFFSET {offset}\nCHANNELS 3 Zrotation Xrotation Yrotation\n{inner}{e}}}\n"


def _leg(side, x):
    return _joint(f"{side}Thigh", f"{x} -5 0", _joint(f"{side}Shin", "0 -40 0", _joint(f"{side}Foot", "0 -40 0",
                                                                                        end="0 -5 12")))


def _arm(side, x):
    return _joint(f"{side}Collar", f"{x * 0.2} 20 0", _joint(f"{side}Shoulder", f"{x} 0 0", _joint(
        f"{side}Elbow", f"{x * 1.6} 0 0", _joint(f"{side}Hand", f"{x * 1.4} 0 0", end=f"{x * 0.5} 0 0"))))


def _body(legs=True, arms=True, head=True, frame_time="0.0333333"):
    upper = _joint("Chest", "0 20 0", (_arm("Left", 10) + _arm("Right", -10) if arms else "")
                   + (_joint("Neck", "0 22 0", _joint("Head", "0 8 0", end="0 12 0")) if head else ""))
    spine = _joint("Spine", "0 10 0", upper)
    kids = spine + (_leg("Left", 9) + _leg("Right", -9) if legs else "")
    n = kids.count("CHANNELS 3") * 3 + 6
    return _bvh("ROOT Hips {\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                + kids + "}\n", n, frame_time)


@pytest.mark.parametrize("frame_time,hz", [("0.0416667", 24.0), ("0.00416667", 240.0)])
def test_a_plain_synthetic_body_maps(frame_time, hz, tmp_path):
    """The builder below is a valid body: the error cases differ from it by one chain only."""
    p = tmp_path / "body.bvh"
    p.write_text(_body(frame_time=frame_time))
    motion, mapping = load_auto(str(p))
    assert motion.source_fps == hz
    assert mapping.unit == 0.01 and mapping.table["left_elbow"] == "LeftElbow"
    assert mapping.table["spine1"] == "Spine" and mapping.table["spine3"] == namings.Mid("Chest", "Neck")


def _mixamo(legs=True):
    """A Mixamo-style rig: prefixed names, fingers, a twist joint in the upper arm, a head-top
    joint and toe-end joints, centimetres."""
    pre = "mixamorig:"

    def arm(s, x):
        fingers = "".join(_joint(f"{pre}{s}Hand{f}1", f"{x * 0.3} 0 {k - 2}",
                                 _joint(f"{pre}{s}Hand{f}2", f"{x * 0.3} 0 0", end=f"{x * 0.2} 0 0"))
                          for k, f in enumerate(["Thumb", "Index", "Middle", "Ring", "Pinky"]))
        return _joint(f"{pre}{s}Shoulder", f"{x * 0.6} 10 0", _joint(f"{pre}{s}Arm", f"{x * 1.2} 0 0", _joint(
            f"{pre}{s}ArmRoll", f"{x * 1.3} 0 0", _joint(f"{pre}{s}ForeArm", f"{x * 1.3} 0 0",
                                                        _joint(f"{pre}{s}Hand", f"{x * 2.5} 0 0", fingers)))))

    def leg(s, x):
        return _joint(f"{pre}{s}UpLeg", f"{x} -6 0", _joint(f"{pre}{s}Leg", "0 -42 0", _joint(
            f"{pre}{s}Foot", "0 -42 0", _joint(f"{pre}{s}ToeBase", "0 -8 12",
                                               _joint(f"{pre}{s}Toe_End", "0 0 6", end="0 0 1")))))
    head = _joint(f"{pre}Neck", "0 12 0", _joint(f"{pre}Head", "0 10 2", _joint(f"{pre}HeadTop_End", "0 18 0",
                                                                                end="0 1 0")))
    spine = _joint(f"{pre}Spine", "0 10 0", _joint(f"{pre}Spine1", "0 12 0", _joint(
        f"{pre}Spine2", "0 12 0", arm("Left", 10) + arm("Right", -10) + head)))
    kids = spine + (leg("Left", 9) + leg("Right", -9) if legs else "")
    return _bvh(f"ROOT {pre}Hips {{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation "
                f"Yrotation\n" + kids + "}\n", kids.count("CHANNELS 3") * 3 + 6)


def test_a_mixamo_style_rig_maps_by_its_common_words(tmp_path):
    p = tmp_path / "mixamo.bvh"
    p.write_text(_mixamo())
    _, mapping = load_auto(str(p))
    want = dict(pelvis="Hips", spine1="Spine", spine2="Spine1", spine3="Spine2", neck="Neck", head="Head",
                left_collar="LeftShoulder", left_shoulder="LeftArm", left_elbow="LeftForeArm", left_wrist="LeftHand",
                right_collar="RightShoulder", right_shoulder="RightArm", right_elbow="RightForeArm",
                right_wrist="RightHand", left_hip="LeftUpLeg", left_knee="LeftLeg", left_ankle="LeftFoot",
                left_toe="LeftToeBase", right_hip="RightUpLeg", right_knee="RightLeg", right_ankle="RightFoot",
                right_toe="RightToeBase")
    assert mapping.table == {c: "mixamorig:" + v for c, v in want.items()}
    assert mapping.unit == 0.01 and mapping.invented == [] and mapping.sides_from == "names"


@pytest.mark.parametrize("kw,chain", [({"arms": False}, "arm chains"), ({"legs": False}, "leg chains"),
                                      ({"head": False}, "head chain"),
                                      ({"mixamo": True, "legs": False}, "leg chains")])
def test_an_unmappable_file_names_the_chain(kw, chain, tmp_path):
    p = tmp_path / "broken.bvh"
    kw = dict(kw)
    p.write_text(_mixamo(legs=False) if kw.pop("mixamo", False) else _body(**kw))
    with pytest.raises(UnmappableSkeleton) as e:
        load_auto(str(p))
    assert e.value.chain == chain and chain in str(e.value) and str(p) in str(e.value)


@pytest.mark.parametrize("depth", [5_000, 100_000])
def test_a_very_deep_hierarchy_is_a_named_error_not_a_recursion_error(depth, tmp_path):
    lines = ["HIERARCHY", "ROOT j0", "{", "OFFSET 0 0 0", "CHANNELS 3 Zrotation Xrotation Yrotation"]
    for k in range(1, depth):
        lines += [f"JOINT j{k}", "{", "OFFSET 0 1 0", "CHANNELS 3 Zrotation Xrotation Yrotation"]
    lines += ["End Site", "{", "OFFSET 0 1 0", "}"] + ["}"] * depth
    lines += ["MOTION", "Frames: 1", "Frame Time: 0.0333333", " ".join(["0"] * (3 * depth))]
    p = tmp_path / "deep.bvh"
    p.write_text("\n".join(lines) + "\n")
    with pytest.raises(MocapError) as e:
        load_auto(str(p))
    assert str(p) in str(e.value)


# --- the command and the dataset -------------------------------------------------------------

def test_inspect_prints_the_mapping_and_what_it_invented(mocap_dir):
    r = subprocess.run([sys.executable, "-m", "geopose", "inspect", str(mocap_dir / REACTIDLE[0])],
                       cwd=TRAINING, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    for s in ("rate: 24 Hz", "unit: m", "standing height: 1.", "left_wrist      <- end of 'forearm.L'",
              "spine1 halfway from 'spine' to 'spine.001'", "OFFSET is added"):
        assert s in r.stdout, s


def test_inspect_of_an_unmappable_file_is_a_named_error(tmp_path):
    p = tmp_path / "noarms.bvh"
    p.write_text(_body(arms=False))
    r = subprocess.run([sys.executable, "-m", "geopose", "inspect", str(p)], cwd=TRAINING,
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "no arm chains found" in r.stderr


def test_prepare_with_automap_adds_reactidle_and_leaves_the_other_clips_alone(small_mocap, small_dataset,
                                                                              mocap_dir, tmp_path):
    import shutil
    from geopose.dataset import Dataset, prepare
    root = tmp_path / "mocap"
    shutil.copytree(small_mocap, root)
    (root / "reactidle/genuine").mkdir(parents=True)
    shutil.copy(mocap_dir / REACTIDLE[0], root / REACTIDLE[0])
    plain_out = tmp_path / "plain"
    plain = prepare(root, plain_out, workers=1, progress=False)
    auto = prepare(root, tmp_path / "auto", workers=1, progress=False, automap=True)
    assert any(s["clip"] == REACTIDLE[0] for s in plain["skipped"])
    assert not any(s["clip"] == REACTIDLE[0] for s in auto["skipped"])
    assert auto["clips"] == plain["clips"] + 1 and auto["per_dataset"]["ReActIdle"] > 0
    a, b = Dataset.load(plain_out), Dataset.load(tmp_path / "auto")
    c = Dataset.load(small_dataset[0])
    for ds in (a, b):
        for k, clip in enumerate(c.clips):      # every clip of the dataset without ReActIdle, as it was
            i = next(i for i, x in enumerate(ds.clips) if x["clip"] == clip["clip"])
            s0, e0 = c.starts[k], c.starts[k + 1]
            s1, e1 = ds.starts[i], ds.starts[i + 1]
            for name in ("x", "y", "origin", "m"):   # two runs of prepare differ by ~1e-14 already
                np.testing.assert_allclose(getattr(ds, name)[s1:e1], getattr(c, name)[s0:e0], rtol=0, atol=1e-9)
            np.testing.assert_allclose(ds.offsets[i], c.offsets[k], rtol=0, atol=1e-9)
