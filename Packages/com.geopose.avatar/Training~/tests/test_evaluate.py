"""evaluate: the report holds both modes, both baselines, per-dataset and per-category rows."""
import json

import numpy as np
import pytest

from geopose.__main__ import main
from geopose.train import TrainConfig, train


@pytest.fixture(scope="module")
def tiny_model(small_dataset, tmp_path_factory):
    out = tmp_path_factory.mktemp("tiny")
    cfg = TrainConfig(mode="streaming", chunks=2, iterations=6, batch=16, val_every=3, ckpt_every=3, threads=1,
                      split="heldout", val_fraction=0.5)
    train(small_dataset[0], out, cfg, progress=False, log=lambda *_: None)
    return out / "checkpoint.pt"


def test_report_has_every_method_and_breakdown(small_mocap, small_dataset, tiny_model, tmp_path):
    rc = main(["evaluate", "--data", str(small_mocap), "--dataset", str(small_dataset[0]), "--model", str(tiny_model),
               "--head-world", str(tiny_model), "--split", "all", "--report", str(tmp_path)])
    assert rc == 0
    r = json.loads((tmp_path / "report-all.json").read_text())
    assert set(r["methods"]) == {"geopose-streaming", "geopose-windowed", "geopose-streaming-smoothed",
                                 "baseline-head-world-streaming", "baseline-head-world-windowed",
                                 "baseline-head-world-streaming-smoothed", "baseline-hung-pelvis"}
    for m in r["methods"].values():
        assert set(m["per_dataset"]) == {"CMU", "HDM05"}
        assert "walk" in m["per_category"]
        assert all(np.isfinite(m["all"][k]) for k in ("mpjpe", "mpjre", "root_pe", "root_re"))
    md = (tmp_path / "report-all.md").read_text()
    assert "baseline-hung-pelvis" in md and "Per category" in md
    assert (tmp_path / "per-joint-all.png").stat().st_size > 1000
    # the hung-pelvis baseline has its legs in the rest pose: its rotation error is large
    assert r["methods"]["baseline-hung-pelvis"]["all"]["mpjre"] > 10
    # the runtime's smoothing is a low-pass: it lowers the jerk of the same network's output
    m = r["methods"]
    assert m["geopose-streaming-smoothed"]["all"]["jitter"] < m["geopose-streaming"]["all"]["jitter"]


def test_ablation_table_rows_match_the_evaluation_of_each_checkpoint(small_dataset, tiny_model, tmp_path):
    rc = main(["evaluate", "--dataset", str(small_dataset[0]), "--model", str(tiny_model), "--split", "heldout",
               "--report", str(tmp_path / "eval")])
    assert rc == 0
    mpjpe = json.loads((tmp_path / "eval" / "report-heldout.json").read_text())["methods"]["geopose-streaming"]["all"]["mpjpe"]
    rc = main(["ablation", "--dataset", str(small_dataset[0]), "--models", str(tiny_model), str(tiny_model),
               "--split", "heldout", "--report", str(tmp_path), "--name", "recipes-heldout"])
    assert rc == 0
    assert not (tmp_path / "ablation-heldout.md").exists()
    rows = [r for r in (tmp_path / "recipes-heldout.md").read_text().splitlines() if r.startswith("| checkpoint")]
    assert len(rows) == 2
    # column 8 is the test MPJPE: the same number the evaluation report gives for this checkpoint
    assert all(float(r.split("|")[8]) == pytest.approx(mpjpe, abs=0.006) for r in rows)
