"""Rows of validation only in the ablation tables: recipes tried and not chosen, read from their
train logs and never scored on the test side."""
import json
from dataclasses import asdict
from pathlib import Path

import pytest

from geopose.evaluate import read_train_log, validation_only_rows
from geopose.train import TrainConfig, read_config, train

TRAINING = Path(__file__).resolve().parents[1]
REPO = TRAINING.parents[2]


def _entry(step, score, **extra):
    return {"step": step, "val": score / 3, "val_score": score, "val_mpjpe": 7.0, "val_mpjre": 12.0,
            "val_root_pe": 6.0, "val_root_re": 9.0, **extra}


def _write(path, log):
    path.write_text(json.dumps(log))
    return path


def test_a_stopped_run_shows_its_best_step_and_says_where_it_stopped(tmp_path):
    log = {"config": {"iterations": 3100}, "step": 300, "best": {"step": 200, "val_score": 3.5},
           "history": [_entry(100, 4.0), _entry(200, 3.5), _entry(300, 3.75)]}
    rows = validation_only_rows(_write(tmp_path / "geopose-decay.json", log))
    assert [(r, s, v["val_score"]) for r, s, v in rows] == [("geopose-decay (stopped at 300 of 3100)", 200, 3.5)]


def test_a_run_that_averaged_weights_also_shows_its_best_average(tmp_path):
    avg = lambda score: {"val_score": score, "val_mpjpe": 6.5, "val_mpjre": 11.0, "val_root_pe": 5.5,
                         "val_root_re": 8.5, "from": 200, "count": 1}
    log = {"config": {"iterations": 400}, "step": 400, "best": {"step": 300, "val_score": 3.4},
           "history": [_entry(100, 4.0), _entry(200, 3.6, average=avg(3.6)), _entry(300, 3.4, average=avg(3.45)),
                       _entry(400, 3.7, average=avg(3.5))]}
    rows = validation_only_rows(_write(tmp_path / "geopose-average.json", log))
    assert [(r, s, v["val_score"]) for r, s, v in rows] == [
        ("geopose-average", 300, 3.4), ("geopose-average, weight average", "mean 200-300", 3.45)]
    # a run whose best.pt was the average: one row, the average's own validation
    log["best"] = {"step": 300, "val_score": 3.1, "average_from": 200, "average_count": 2}
    log["history"][2]["average"]["val_score"] = 3.1
    rows = validation_only_rows(_write(tmp_path / "averaged.json", log))
    assert [(r, s, v["val_score"]) for r, s, v in rows] == [("averaged", "mean 200-300", 3.1)]


def test_a_malformed_log_is_refused_with_its_file_and_field(tmp_path):
    with pytest.raises(SystemExit, match="not found"):
        read_train_log(tmp_path / "missing.json")
    (tmp_path / "text.json").write_text("step 100")
    with pytest.raises(SystemExit, match=r"text\.json: not JSON"):
        read_train_log(tmp_path / "text.json")
    log = {"config": {}, "step": 100, "best": {"step": 100}}
    with pytest.raises(SystemExit, match=r"no-history\.json: field 'history'"):
        read_train_log(_write(tmp_path / "no-history.json", log))
    log["history"] = [_entry(100, 4.0)]
    log["best"] = {"step": 200}
    with pytest.raises(SystemExit, match=r"bad-best\.json: best\.step 200 is not a step"):
        read_train_log(_write(tmp_path / "bad-best.json", log))


def test_the_table_scores_the_checkpoints_and_leaves_the_test_columns_of_a_log_empty(small_dataset, tmp_path):
    from geopose.dataset import Dataset
    from geopose.evaluate import ablation_report
    cfg = TrainConfig(mode="streaming", chunks=2, iterations=20, batch=32, val_every=10, ckpt_every=10, threads=1,
                      val_fraction=0.3, lr=3e-3)
    out = tmp_path / "run"
    train(small_dataset[0], out, cfg, progress=False, log=lambda *_: None)
    log = {"config": {"iterations": 20}, "step": 20, "best": {"step": 10, "val_score": 2.5},
           "history": [_entry(10, 2.5), _entry(20, 2.75)]}
    md = ablation_report(Dataset.load(small_dataset[0]), [out / "best.pt"], "all", tmp_path / "report", "test",
                         validation_only=[_write(tmp_path / "tried.json", log)]).read_text()
    lines = md.splitlines()
    scored = next(line for line in lines if line.startswith("| best |"))
    tried = next(line for line in lines if line.startswith("| tried |"))
    assert "-" not in scored.split("|")[8]                      # test MPJPE of the checkpoint: a number
    assert tried == "| tried | 10 | 2.500 | 7.00 | 12.00 | 6.00 | 9.00 | - | - | - | - | - | - | - |"
    assert "never scored on the test side" in md
    assert not any(line.startswith("| tried |") for line in lines[lines.index(tried) + 1:])   # not per dataset


def test_every_config_reads_and_each_kept_train_log_is_a_run_of_its_candidate_config():
    for path in sorted((TRAINING / "configs").rglob("*.json")):
        read_config(path)
    logs = sorted((REPO / "checkpoints" / "validation-only").glob("*.json"))
    assert logs, "checkpoints/validation-only holds no train log"
    defaults = asdict(TrainConfig())
    for path in logs:
        ran = read_train_log(path)["config"]
        want = asdict(read_config(TRAINING / "configs" / "candidates" / path.name))
        # a field added after the run was trained has its default in the config
        assert {k: ran.get(k, defaults[k]) for k in want} == want, path.name
