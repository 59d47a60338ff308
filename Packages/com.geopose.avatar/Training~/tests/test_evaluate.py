"""evaluate: the report holds both modes, both baselines, per-dataset and per-category rows."""
import json
from pathlib import Path

import numpy as np
import pytest

from geopose import skeleton as sk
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
                                 "baseline-head-world-streaming-smoothed", "baseline-hung-pelvis",
                                 "geopose-streaming-noisy", "geopose-streaming-noisy-smoothed",
                                 "baseline-head-world-streaming-noisy", "baseline-head-world-streaming-noisy-smoothed",
                                 "geopose-streaming-output-smoothed", "geopose-streaming-noisy-output-smoothed",
                                 "geopose-streaming-turned", "baseline-head-world-streaming-turned"}
    for m in r["methods"].values():
        assert set(m["per_dataset"]) == {"CMU", "HDM05"}
        assert "walk" in m["per_category"]
        assert all(np.isfinite(m["all"][k]) for k in ("mpjpe", "mpjre", "root_pe", "root_re"))
    md = (tmp_path / "report-all.md").read_text()
    assert "baseline-hung-pelvis" in md and "Per category" in md
    assert (tmp_path / "per-joint-all.png").stat().st_size > 1000
    # per joint, by its own path: the means over the joints are the headline numbers (metrics.per_frame)
    main_ = r["methods"]["geopose-streaming"]
    for d in ("all", "CMU", "HDM05"):
        headline = main_["all"] if d == "all" else main_["per_dataset"][d]
        rot = main_["per_joint"][d]["rotation_deg"]
        pos = main_["per_joint"][d]["position_cm"]
        assert list(rot) == list(sk.JOINTS) and list(pos) == list(sk.POINTS)
        assert np.mean(list(rot.values())) == pytest.approx(headline["mpjre"], rel=1e-6)
        assert rot["pelvis"] == pytest.approx(headline["root_re"], rel=1e-6)
        assert pos["pelvis"] is None        # root-aligned: zero by construction, so not reported
        assert np.sum([v for v in pos.values() if v is not None]) / sk.N_POINTS == pytest.approx(headline["mpjpe"], rel=1e-6)
    assert "## Per joint" in md and f"| left_elbow | {main_['per_joint']['all']['rotation_deg']['left_elbow']:.2f} |" in md
    # the hung-pelvis baseline has its legs in the rest pose: its rotation error is large
    assert r["methods"]["baseline-hung-pelvis"]["all"]["mpjre"] > 10
    # the runtime's smoothing is a low-pass: it lowers the jerk of the same network's output
    m = r["methods"]
    assert m["geopose-streaming-smoothed"]["all"]["jitter"] < m["geopose-streaming"]["all"]["jitter"]
    # white tracker noise raises the jerk of the raw output; the truth it is scored against is the same
    assert m["geopose-streaming-noisy"]["all"]["jitter"] > m["geopose-streaming"]["all"]["jitter"]
    assert m["geopose-streaming-noisy"]["all"]["jitter_truth"] == m["geopose-streaming"]["all"]["jitter_truth"]
    # filtering the noisy trackers as well (the defaults) takes out more of the jerk than the output filter alone
    assert m["geopose-streaming-noisy-smoothed"]["all"]["jitter"] < m["geopose-streaming-noisy-output-smoothed"]["all"]["jitter"]
    assert m["baseline-head-world-streaming-noisy-smoothed"]["all"]["jitter"] < m["baseline-head-world-streaming-noisy"]["all"]["jitter"]
    # the avatar frame cannot see a turned tracking space; head-relative world inputs can
    for k in ("mpjpe", "mpjre", "root_pe", "root_re"):
        assert m["geopose-streaming-turned"]["all"][k] == pytest.approx(m["geopose-streaming"]["all"][k], abs=0.02)
    assert m["baseline-head-world-streaming-turned"]["all"]["root_re"] != pytest.approx(
        m["baseline-head-world-streaming"]["all"]["root_re"], abs=0.02)


def test_noisy_trackers_are_the_lagged_trackers_plus_seeded_white_noise(small_dataset):
    from geopose import features as F
    from geopose.dataset import Dataset
    from geopose.evaluate import Noise, noisy_inputs, noisy_trackers
    ds = Dataset.load(small_dataset[0])
    sl = slice(ds.starts[0], ds.starts[1])
    x, o, m = ds.x[sl], ds.origin[sl], ds.m[sl]
    tp, tr = F.decode_trackers(x, o, m)
    lag = noisy_trackers(x, o, m, 0, Noise(m=0.0, deg=0.0, lag_frames=2))
    assert np.allclose(lag[0][2:], tp[:-2], atol=1e-5) and np.allclose(lag[0][:3], tp[0], atol=1e-5)
    assert np.allclose(lag[1][2:], tr[:-2], atol=1e-5)
    p, r = noisy_trackers(x, o, m, 0, Noise(lag_frames=0))
    assert np.std(p - tp) == pytest.approx(0.005, rel=0.1)
    ang = np.degrees(np.arccos(np.clip((np.einsum("...ii", np.swapaxes(tr, -1, -2) @ r) - 1) / 2, -1, 1)))
    assert np.sqrt(np.mean(ang ** 2)) == pytest.approx(1.0, rel=0.1)     # N(0, 1 deg) about a random axis
    assert np.array_equal(p, noisy_trackers(x, o, m, 0, Noise(lag_frames=0))[0])     # seeded
    # the runtime's frame comes from the noisy trackers: without noise it is the stored frame
    x2, o2, m2 = noisy_inputs(x, o, m, 0, False, Noise(m=0.0, deg=0.0, lag_frames=0))
    assert np.allclose(x2, x, atol=1e-4) and np.allclose(o2, o, atol=1e-5) and np.allclose(m2, m, atol=1e-5)
    # through the input filter the network and its frame read the filtered trackers: the inputs the
    # runtime computes from smooth_trackers' output, steadier than the noisy ones
    from geopose.evaluate import tracker_inputs
    from geopose.smoothing import INPUT, smooth_trackers
    xs, os_, ms = noisy_inputs(x, o, m, 0, False, Noise(), presmooth=INPUT)
    from geopose.constants import RATE_HZ
    fp, fr = smooth_trackers(*noisy_trackers(x, o, m, 0, Noise()), 1.0 / RATE_HZ, INPUT)
    origin, frame = F.avatar_frame(fp, fr)
    assert np.allclose(os_, origin) and np.allclose(ms, frame)
    assert np.allclose(xs, F.encode_x(fp, fr, origin, frame), atol=1e-6)
    xn = noisy_inputs(x, o, m, 0, False, Noise())[0]
    jerk = lambda v: np.abs(np.diff(v, 3, axis=0)).mean()
    assert jerk(xs) < 0.5 * jerk(xn)
    assert np.allclose(tracker_inputs(tp, tr, False)[0], x, atol=1e-4)


def test_ablation_table_rows_match_the_evaluation_of_each_checkpoint(small_dataset, tiny_model, tmp_path):
    rc = main(["evaluate", "--dataset", str(small_dataset[0]), "--model", str(tiny_model), "--split", "heldout",
               "--report", str(tmp_path / "eval")])
    assert rc == 0
    report = json.loads((tmp_path / "eval" / "report-heldout.json").read_text())["methods"]["geopose-streaming"]
    mpjpe = report["all"]["mpjpe"]
    rc = main(["ablation", "--dataset", str(small_dataset[0]), "--models", str(tiny_model), str(tiny_model),
               "--split", "heldout", "--report", str(tmp_path), "--name", "recipes-heldout"])
    assert rc == 0
    assert not (tmp_path / "ablation-heldout.md").exists()
    rows = [r for r in (tmp_path / "recipes-heldout.md").read_text().splitlines() if r.startswith("| checkpoint")]
    datasets = sorted(report["per_dataset"])
    assert len(rows) == (4 if len(datasets) > 1 else 2)
    # column 8 is the test MPJPE: the same number the evaluation report gives for this checkpoint
    assert all(float(r.split("|")[8]) == pytest.approx(mpjpe, abs=0.006) for r in rows[:2])
    # then, for a test side of several datasets, per dataset: MPJPE first in each cell
    for r in rows[2:]:
        for cell, d in zip(r.split("|")[2:2 + len(datasets)], datasets):
            assert float(cell.split("/")[0]) == pytest.approx(report["per_dataset"][d]["mpjpe"], abs=0.006)


def test_the_per_dataset_table_puts_each_recipes_headline_numbers_under_its_dataset():
    from geopose.evaluate import per_dataset_table
    one = {"mpjpe": 1.0, "mpjre": 2.0, "root_pe": 3.0, "root_re": 4.0}
    two = {"mpjpe": 5.0, "mpjre": 6.0, "root_pe": 7.0, "root_re": 8.125}
    assert per_dataset_table([("a", {"CMU": one})]) == []
    md = per_dataset_table([("a", {"HDM05": two, "CMU": one}), ("b", {"CMU": two})])
    assert md[3] == "| recipe | CMU | HDM05 |"
    assert md[5] == "| a | 1.00 / 2.00 / 3.00 / 4.00 | 5.00 / 6.00 / 7.00 / 8.12 |"
    assert md[6] == "| b | 5.00 / 6.00 / 7.00 / 8.12 | - |"


def test_smoothing_sweep_scores_each_setting_clean_and_noisy(small_dataset, tiny_model, tmp_path):
    cfg = tmp_path / "cfg.json"
    cfg.write_text(json.dumps({"split": "heldout", "val_fraction": 0.5}))
    out = tmp_path / "sweep.md"
    rc = main(["smoothing-sweep", "--dataset", str(small_dataset[0]), "--model", str(tiny_model), "--config", str(cfg),
               "--min-cutoff", "4", "1", "--input-min-cutoff", "2", "--input-beta", "3", "--out", str(out)])
    assert rc == 0
    rows = [[c.strip() for c in r.split("|")] for r in out.read_text().splitlines()
            if r.startswith("| raw") or r.startswith("| 2 / 3 / 1")]
    assert len(rows) == 12                      # input (raw, 2/3/1) x (clean, noisy) x output (raw, 4 Hz, 1 Hz)
    jitter = {(r[1], r[2].split(" ")[0], r[3]): float(r[8]) for r in rows}
    # a lower minimum cutoff smooths more; noise raises the raw jerk; so does filtering the input
    assert jitter[("raw", "1", "yes")] < jitter[("raw", "4", "yes")] < jitter[("raw", "raw", "yes")]
    assert jitter[("raw", "raw", "yes")] > jitter[("raw", "raw", "no")]
    assert jitter[("2 / 3 / 1", "raw", "yes")] < jitter[("raw", "raw", "yes")]
    from geopose.evaluate import read_sweep
    back = read_sweep(out.with_suffix(".json"))
    assert len(back) == 12 and {r["smoothing"].min_cutoff_hz for r in back if r["smoothing"]} == {4.0, 1.0}
    assert all(len(r["run_person"]) == len(r["run_jitter"]) > 0 for r in back)


@pytest.mark.parametrize("flag,value", [("--min-cutoff", "0"), ("--beta", "-1"), ("--derivative-cutoff", "nan")])
def test_smoothing_sweep_refuses_a_setting_the_runtime_refuses(small_dataset, tiny_model, tmp_path, flag, value):
    from geopose.__main__ import run
    cfg = tmp_path / "cfg.json"
    cfg.write_text(json.dumps({"split": "heldout", "val_fraction": 0.5}))
    rc = run(["smoothing-sweep", "--dataset", str(small_dataset[0]), "--model", str(tiny_model), "--config", str(cfg),
              flag, value, "--out", str(tmp_path / "sweep.md")])
    assert rc == 2 and not (tmp_path / "sweep.md").exists()


def test_posture_bands_by_head_height():
    from geopose.evaluate import posture_of
    got = posture_of(np.array([1.0, 0.75, 0.7499, 0.40, 0.3999, 0.0]))
    assert list(got) == ["upright", "upright", "crouched", "crouched", "near the floor", "near the floor"]


def test_a_network_is_only_scored_on_frames_it_never_trained_on(small_mocap, small_dataset, tiny_model, tmp_path):
    # The committed lists: `cross-dataset` trains on every CMU trial, `people` tests on CMU subject 02, so
    # a network of the cross-dataset split has trained on 02_01, a test clip of `people`.
    import torch
    from geopose.train import load_checkpoint
    state = load_checkpoint(tiny_model)
    state["config"] = dict(state["config"], split="cross-dataset")
    crossed = tmp_path / "cross.pt"
    torch.save(state, crossed)
    with pytest.raises(SystemExit, match=r"trained on split 'cross-dataset'.*02_01.*not held out"):
        main(["evaluate", "--dataset", str(small_dataset[0]), "--model", str(crossed), "--split", "people",
              "--report", str(tmp_path), "--streaming-only"])
    # a shipped checkpoint names the trials it trained on: they decide, whatever the split's name
    state["config"] = dict(state["config"], split="people")
    state["data"] = dict(state.get("data") or {}, train_trials=["CMU/02_01"])
    torch.save(state, crossed)
    with pytest.raises(SystemExit, match=r"02_01.*not held out"):
        main(["evaluate", "--dataset", str(small_dataset[0]), "--model", str(crossed), "--split", "people",
              "--report", str(tmp_path), "--streaming-only"])
    state["data"]["train_trials"] = ["CMU/08_01"]
    # the held-out people of `shipped` are its own test side: scored
    state["config"] = dict(state["config"], split="shipped")
    torch.save(state, crossed)
    assert main(["evaluate", "--dataset", str(small_dataset[0]), "--model", str(crossed), "--split", "people",
                 "--report", str(tmp_path), "--streaming-only"]) == 0


def test_a_turned_tracking_space_reaches_the_network_only_through_head_world_inputs(small_dataset):
    from geopose import features as F
    from geopose import geometry as g
    from geopose.dataset import Dataset
    from geopose.evaluate import clean_inputs, turned_inputs, world_turn
    ds = Dataset.load(small_dataset[0])
    sl = slice(ds.starts[0], ds.starts[1])
    x, o, m = ds.x[sl], ds.origin[sl], ds.m[sl]
    turn = g.rot_y(np.radians(70.0))
    # the avatar frame turns with the trackers: the features, and the frame carried back, are the stored ones
    xa, oa, ma = turned_inputs(x, o, m, turn, False)
    assert np.allclose(xa, x, atol=1e-4) and np.allclose(oa, o, atol=1e-6) and np.allclose(ma, m, atol=1e-6)
    # head-relative world inputs change, and the frame carried back decodes them onto the clip's own trackers
    xb, ob, mb = turned_inputs(x, o, m, turn, True)
    x0 = clean_inputs(x, o, m, True)[0]
    assert np.abs(xb - x0).max() > 0.1
    tp, tr = F.decode_trackers(x, o, m)
    bp, br = F.decode_trackers(xb, ob, mb)
    assert np.allclose(bp, tp, atol=1e-5) and np.allclose(br, tr, atol=1e-5)
    # one turn per clip, drawn the same every run, from the whole circle
    angles = [np.degrees(np.arctan2(world_turn(c)[0, 2], world_turn(c)[0, 0])) for c in range(200)]
    assert world_turn(3).tolist() == world_turn(3).tolist() and min(angles) < -150 and max(angles) > 150


def test_protocols_side_by_side(small_dataset, tiny_model, tmp_path):
    rc = main(["evaluate", "--dataset", str(small_dataset[0]), "--model", str(tiny_model), "--head-world",
               str(tiny_model), "--split", "heldout", "--report", str(tmp_path), "--streaming-only"])
    assert rc == 0
    r = json.loads((tmp_path / "report-heldout.json").read_text())
    for m in r["methods"].values():
        assert set(m["per_posture"]) <= {"upright", "crouched", "near the floor"} and m["per_posture"]
    assert "## Per posture" in (tmp_path / "report-heldout.md").read_text()
    assert main(["protocols", "--report", str(tmp_path), "--splits", "heldout", "--command", "x"]) == 0
    md = (tmp_path / "protocols.md").read_text()
    ours = r["methods"]["geopose-streaming"]["all"]["mpjpe"]
    assert f"| held-out trials | geopose-streaming | {r['frames']} | {r['clips']} | {ours:.2f} |" in md
    t = json.loads((tmp_path / "protocols.json").read_text())["targets"]
    want_met = ours <= 7.0
    assert {"protocol": "heldout", "target": "mpjpe <= 7.00", "value": round(ours, 4), "met": want_met} in t
    # the head-world baseline is the same network here: it cannot be beaten, so that check says no
    assert [x["met"] for x in t if "below both baselines" in x["target"]] == [False] * 4
    assert len([x for x in t if "below baseline b in a turned tracking space" in x["target"]]) == 4
    with pytest.raises(SystemExit, match="report-people.json not found"):
        main(["protocols", "--report", str(tmp_path), "--splits", "people"])


def _sweep_row(noisy, root_pe, people, jitter, truth, smoothing="s"):
    return {"noisy": noisy, "smoothing": smoothing, "input": None, "root_pe": root_pe, "jitter": sum(jitter),
            "jitter_truth": sum(truth), "run_person": people, "run_jitter": np.array(jitter, float),
            "run_jitter_truth": np.array(truth, float)}


def test_the_jitter_ratio_is_judged_over_people_drawn_again():
    from geopose.evaluate import jitter_ratio_over_people
    # Person A (two runs, 10 / 10 in all) and person B (30 / 10). Drawing two people with
    # replacement: AA 1.0 (1/4), AB 2.0 (1/2), BB 3.0 (1/4); the 95th percentile is BB's 3.0, the
    # 20th AA's 1.0, the median AB's 2.0.
    row = _sweep_row(True, 1.0, ["D/A", "D/B", "D/A"], [4.0, 30.0, 6.0], [5.0, 10.0, 5.0])
    assert jitter_ratio_over_people(row) == pytest.approx(3.0)
    assert jitter_ratio_over_people(row, q=0.2) == pytest.approx(1.0)
    assert jitter_ratio_over_people(row, q=0.5) == pytest.approx(2.0)
    # People are drawn within their dataset: a second dataset's one person (E/C, 10 / 10) is in
    # every draw, so the ratios are (20 + 10) / 30 = 1, 50 / 30, 70 / 30.
    row = _sweep_row(True, 1.0, ["D/A", "D/B", "E/C"], [10.0, 30.0, 10.0], [10.0, 10.0, 10.0])
    assert jitter_ratio_over_people(row) == pytest.approx(70 / 30)
    assert jitter_ratio_over_people(row, q=0.2) == pytest.approx(1.0)


def test_the_default_pair_is_the_least_root_error_within_the_aim_over_people():
    from geopose.evaluate import pick_smoothing
    steady = _sweep_row(True, 6.5, ["D/A", "D/B"], [10.0, 11.0], [10.0, 10.0], "steady")        # 1.1 at worst
    lagging = _sweep_row(True, 7.0, ["D/A", "D/B"], [5.0, 5.0], [10.0, 10.0], "lagging")        # 0.5
    loose = _sweep_row(True, 6.0, ["D/A", "D/B"], [10.0, 14.0], [10.0, 10.0], "loose")          # 1.4 at worst
    clean = _sweep_row(False, 5.0, ["D/A", "D/B"], [1.0, 1.0], [10.0, 10.0], "clean")          # not under noise
    raw = _sweep_row(True, 5.5, ["D/A", "D/B"], [1.0, 1.0], [10.0, 10.0], None)                # no output filter
    assert pick_smoothing([steady, lagging, loose, clean, raw])["smoothing"] == "steady"
    assert pick_smoothing([loose, clean]) is None


def test_the_runtime_defaults_are_the_sweeps_pick():
    """smoothing.py's pair (and through golden-frame.json the C# PipelineSettings') is what
    pick_smoothing takes from the committed sweep (`make smoothing-sweep`)."""
    from geopose.evaluate import pick_smoothing, read_sweep
    from geopose.smoothing import INPUT, INPUT_ON, Smoothing
    sweep = Path(__file__).resolve().parents[2] / "Documentation~" / "evaluation" / "smoothing-validation.json"
    best = pick_smoothing(read_sweep(sweep))
    assert best is not None
    assert (best["input"], best["smoothing"]) == ((INPUT if INPUT_ON else None), Smoothing())
