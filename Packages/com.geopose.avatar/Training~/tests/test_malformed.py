"""Broken mocap made from real clips in tmp_path: every reader failure is a MocapError naming
the file and the line (found here by searching the broken text, not by the reader)."""
import gzip
import re
import shutil

import pytest

from geopose.errors import MocapError
from geopose.readers import load_motion

BVH = "cmu/bvh-cgspeed/08/08_01.bvh.gz"
AMC = "cmu/asf-amc/08/08_01.amc.gz"


@pytest.fixture(scope="module")
def bvh_lines(mocap_dir):
    return gzip.decompress((mocap_dir / BVH).read_bytes()).decode().splitlines()


@pytest.fixture(scope="module")
def amc_lines(mocap_dir):
    return gzip.decompress((mocap_dir / AMC).read_bytes()).decode().splitlines()


def first_frame_line(lines):
    return next(i for i, l in enumerate(lines) if l.startswith("Frame Time")) + 1  # 0-based


def write(tmp_path, name, lines):
    p = tmp_path / name
    p.write_text("\n".join(lines) + "\n")
    return p


def expect_error(path, line, *words, **kw):
    with pytest.raises(MocapError) as e:
        load_motion(path, **kw)
    err = e.value
    assert err.file == str(path)
    assert err.line == line
    assert str(err).startswith(f"{path}:{line}: " if line is not None else f"{path}: ")
    for w in words:
        assert w in err.reason, err.reason
    return err


def test_the_unbroken_copy_loads(tmp_path, bvh_lines):
    assert load_motion(write(tmp_path, "ok.bvh", bvh_lines)).source_frames == 278


def test_bvh_truncated_mid_line(tmp_path, bvh_lines):
    k = first_frame_line(bvh_lines) + 100
    cut = bvh_lines[:k] + [" ".join(bvh_lines[k].split()[:20])]
    expect_error(write(tmp_path, "cut.bvh", cut), k + 1, "truncated")


def test_bvh_truncated_at_a_line_end(tmp_path, bvh_lines):
    k = first_frame_line(bvh_lines) + 100
    expect_error(write(tmp_path, "short.bvh", bvh_lines[:k]), k, "truncated")


def test_bvh_truncated_in_the_hierarchy(tmp_path, bvh_lines):
    cut = bvh_lines[:60]
    with pytest.raises(MocapError) as e:
        load_motion(write(tmp_path, "h.bvh", cut))
    assert e.value.line is not None and "MOTION" in e.value.reason


def test_bvh_truncated_gzip(tmp_path, mocap_dir):
    data = (mocap_dir / BVH).read_bytes()
    p = tmp_path / "cut.bvh.gz"
    p.write_bytes(data[: len(data) // 2])
    expect_error(p, None, "cannot read")


def test_bvh_garbled_number(tmp_path, bvh_lines):
    k = first_frame_line(bvh_lines) + 7
    bad = list(bvh_lines)
    toks = bad[k].split()
    toks[12] = "1.2.3e"
    bad[k] = " ".join(toks)
    expect_error(write(tmp_path, "nan.bvh", bad), k + 1, "1.2.3e")


def test_bvh_wrong_channel_count(tmp_path, bvh_lines):
    k = first_frame_line(bvh_lines) + 33
    bad = list(bvh_lines)
    bad[k] = " ".join(bad[k].split()[:-1])
    err = expect_error(write(tmp_path, "chan.bvh", bad), k + 1, "expected")
    assert "channels" in err.reason


def test_bvh_unknown_joint(tmp_path, bvh_lines):
    bad = [l.replace("JOINT LeftUpLeg", "JOINT LeftThighBone") for l in bvh_lines]
    k = next(i for i, l in enumerate(bad) if "LeftThighBone" in l)
    expect_error(write(tmp_path, "joint.bvh", bad), k + 1, "LeftThighBone")


def test_bvh_wrong_units_fail_the_height_check(tmp_path, bvh_lines):
    def grow(m):
        return "OFFSET " + " ".join(str(float(v) * 10) for v in m.group(1).split())
    bad = [re.sub(r"OFFSET\s+(.*)$", grow, l) for l in bvh_lines]
    err = expect_error(write(tmp_path, "big.bvh", bad), 2, "standing height")
    assert "1.4-2.0" in err.reason


def test_amc_without_asf(tmp_path, mocap_dir):
    p = tmp_path / "08_01.amc.gz"
    shutil.copy(mocap_dir / AMC, p)
    expect_error(p, None, "ASF")


def test_amc_with_its_asf_beside_it(tmp_path, mocap_dir):
    shutil.copy(mocap_dir / AMC, tmp_path / "08_01.amc.gz")
    shutil.copy(mocap_dir / "cmu/asf-amc/08/08.asf", tmp_path / "08.asf")
    assert load_motion(tmp_path / "08_01.amc.gz").source_frames == 277


def _amc(tmp_path, mocap_dir, name, lines):
    shutil.copy(mocap_dir / "cmu/asf-amc/08/08.asf", tmp_path / "08.asf")
    return write(tmp_path, name, lines)


def test_amc_garbled_number(tmp_path, mocap_dir, amc_lines):
    bad = list(amc_lines)
    k = [i for i, l in enumerate(bad) if l.startswith("lfemur ")][50]
    bad[k] = "lfemur -10.958 x1.25 -27.2304"
    expect_error(_amc(tmp_path, mocap_dir, "08_01.amc", bad), k + 1, "x1.25")


def test_amc_wrong_value_count(tmp_path, mocap_dir, amc_lines):
    bad = list(amc_lines)
    k = [i for i, l in enumerate(bad) if l.startswith("ltibia ")][20]
    bad[k] = bad[k] + " 3.0"
    expect_error(_amc(tmp_path, mocap_dir, "08_01.amc", bad), k + 1, "ltibia")


def test_amc_unknown_bone(tmp_path, mocap_dir, amc_lines):
    bad = list(amc_lines)
    k = [i for i, l in enumerate(bad) if l.startswith("rtibia ")][30]
    bad[k] = bad[k].replace("rtibia", "rshin")
    expect_error(_amc(tmp_path, mocap_dir, "08_01.amc", bad), k + 1, "rshin")


def test_amc_truncated(tmp_path, mocap_dir, amc_lines):
    k = [i for i, l in enumerate(amc_lines) if l.startswith("lhumerus ")][100]
    p = _amc(tmp_path, mocap_dir, "08_01.amc", amc_lines[:k + 1])
    with pytest.raises(MocapError) as e:
        load_motion(p)
    assert e.value.file == str(p) and "truncated" in e.value.reason
    assert e.value.line in (k + 1, k + 2)


def test_asf_missing_a_needed_bone(tmp_path, mocap_dir, amc_lines):
    asf = (mocap_dir / "cmu/asf-amc/08/08.asf").read_text().splitlines()
    asf = [l.replace("lfemur", "lthigh") for l in asf]
    k = next(i for i, l in enumerate(asf) if "name lthigh" in l)
    (tmp_path / "08.asf").write_text("\n".join(asf) + "\n")
    p = write(tmp_path, "08_01.amc", amc_lines)
    with pytest.raises(MocapError) as e:
        load_motion(p)
    assert e.value.file == str(tmp_path / "08.asf") and e.value.line == k + 1
    assert "lfemur" in e.value.reason and "lthigh" in e.value.reason


def test_not_a_mocap_file(tmp_path):
    p = tmp_path / "x.fbx"
    p.write_text("nothing")
    expect_error(p, None, "format")


def test_asf_in_wrong_units_names_the_asf(tmp_path, mocap_dir, amc_lines):
    asf = (mocap_dir / "cmu/asf-amc/08/08.asf").read_text().splitlines()
    asf = [l.replace("length 0.45", "length 0.045") for l in asf]
    k = next(i for i, l in enumerate(asf) if l.strip() == ":units")
    (tmp_path / "08.asf").write_text("\n".join(asf) + "\n")
    p = write(tmp_path, "08_01.amc", amc_lines)
    with pytest.raises(MocapError) as e:
        load_motion(p)
    assert e.value.file == str(tmp_path / "08.asf") and e.value.line == k + 1
    assert "standing height" in e.value.reason
