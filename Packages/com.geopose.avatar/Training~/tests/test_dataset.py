"""prepare: dedup of trials across formats, skipped bad files, splits, cache."""
import json
import shutil
import subprocess
import sys

import numpy as np
import pytest

from geopose.dataset import Dataset, prepare

@pytest.fixture(scope="module")
def small_data(small_mocap):
    return small_mocap


@pytest.fixture(scope="module")
def prepared(small_dataset):
    return small_dataset


def test_each_trial_counted_once_and_bad_file_skipped_and_named(prepared):
    out, s = prepared
    # 08_01 exists as AMC, cgspeed BVH and Daz BVH: one clip; 08_02, 02_01, one HDM05 clip: one each
    assert s["files"] == 7 and s["clips"] == 4 and s["duplicates"] == 2
    ds = Dataset.load(out)
    names = {c["trial"]: c for c in ds.clips}
    assert set(names) == {"08_01", "08_02", "02_01", "HDM_bd_depositFloorR_001_120"}
    assert names["08_01"]["source_file"].endswith(".amc.gz")            # the original format wins
    assert len(s["skipped"]) == 1 and "02_02.bvh" in s["skipped"][0]["reason"]
    assert ":" in s["skipped"][0]["reason"].split("02_02.bvh")[1]        # file:line: reason
    assert names["08_01"]["category"] == "walk"


def test_frames_in_order_and_arrays_consistent(prepared):
    ds = Dataset.load(prepared[0])
    assert ds.x.shape[1] == 27 and ds.y.shape[1] == 111
    assert ds.starts[-1] == len(ds.x) == len(ds.y) == len(ds.origin)
    for c, info in enumerate(ds.clips):
        assert ds.starts[c + 1] - ds.starts[c] == int(info["frames"])
        assert 1.4 <= float(info["standing_height"]) <= 2.0
    # consecutive frames of a clip are close (frames kept in order, 60 Hz)
    head = ds.x[ds.starts[0]:ds.starts[1], 0:3]
    assert np.abs(np.diff(head, axis=0)).max() < 0.1


def test_splits_cover_every_frame_once_and_heldout_never_shares_a_trial(prepared):
    ds = Dataset.load(prepared[0])
    for split in ("paper", "heldout"):
        cover = np.zeros(len(ds.x), int)
        for side in ("train", "test"):
            for c, s, e in ds.splits[split][side]:
                cover[ds.starts[c] + s: ds.starts[c] + e] += 1
        assert (cover == 1).all(), split
    test_trials = {ds.clips[c]["trial"] for c, _, _ in ds.splits["heldout"]["test"]}
    train_trials = {ds.clips[c]["trial"] for c, _, _ in ds.splits["heldout"]["train"]}
    assert not test_trials & train_trials


def test_splits_reproducible_from_the_seed_and_cached(small_data, prepared, tmp_path):
    out, s = prepared
    again = prepare(small_data, out, workers=1, progress=False)
    assert again["cached"] and again["fingerprint"] == s["fingerprint"]
    other = prepare(small_data, tmp_path / "d", workers=1, progress=False)
    assert json.loads((tmp_path / "d" / "splits.json").read_text()) == json.loads((out / "splits.json").read_text())
    assert not other["cached"]


def test_cli_exits_non_zero_only_when_nothing_was_read(tmp_path, small_data):
    bad = tmp_path / "bad"
    bad.mkdir()
    (bad / "x.bvh").write_text("HIERARCHY\nROOT Hips\n{\n")
    cmd = [sys.executable, "-m", "geopose", "prepare", "--data", str(bad), "--out", str(tmp_path / "o"), "--workers", "1"]
    r = subprocess.run(cmd, capture_output=True, text=True, cwd=str(small_data.parent.parent), env=_env())
    assert r.returncode == 2 and "x.bvh" in r.stdout + r.stderr       # EXIT_REFUSED
    shutil.copy(small_data / "cmu/bvh-cgspeed/02/02_01.bvh.gz", bad / "02_01.bvh.gz")
    r = subprocess.run(cmd + ["--force"], capture_output=True, text=True, env=_env())
    assert r.returncode == 0, r.stderr
    assert "1 clips" in r.stdout and "skipped 1" in r.stdout


def _env():
    import os
    from pathlib import Path
    env = dict(os.environ)
    env["PYTHONPATH"] = str(Path(__file__).resolve().parents[1])
    return env
