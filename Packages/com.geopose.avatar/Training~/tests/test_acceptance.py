"""acceptance: the table counts a replay as passing only when every bound holds, and names the rest."""
import json

from geopose.__main__ import main


def _summary(eyes, hands=0.0, contact=1.0, sink=0.0):
    return {"head_to_hmd_error_mean_after_calibration_m": eyes, "hand_to_controller_error_mean_after_calibration_m": hands,
            "foot_contact_fraction_standing_after_calibration": contact, "floor_penetration_max_m": sink}


def test_table_counts_and_names_the_failing_replays(tmp_path):
    runs = {"good": {"rec-a": (_summary(0.004), _summary(0.009)), "rec-b": (_summary(0.01), _summary(0.002))},
            "bad": {"rec-a": (_summary(0.0123), _summary(0.002)), "rec-b": (_summary(0.002), _summary(0.002, contact=0.75))}}
    for cand, recs in runs.items():
        for rec, (s, w) in recs.items():
            d = tmp_path / "runs" / cand / rec
            d.mkdir(parents=True)
            (d / "summary.json").write_text(json.dumps({"streaming": s, "windowed": w}))
    out = tmp_path / "acceptance.md"
    assert main(["acceptance", "--runs", str(tmp_path / "runs"), "--out", str(out)]) == 0
    rows = {r.split("|")[1].strip(): r for r in out.read_text().splitlines() if r.startswith("| good") or r.startswith("| bad")}
    assert "| 4 of 4 |" in rows["good"] and rows["good"].rstrip().endswith("| none |")
    assert "| 2 of 4 |" in rows["bad"]
    assert "rec-a streaming: eyes to HMD 1.23" in rows["bad"] and "rec-b windowed: foot contact standing 75.00" in rows["bad"]
    assert "| 1.23 |" in rows["bad"] and "| 75.00 |" in rows["bad"]       # the worst values


def test_the_bounds_are_the_shared_files(tmp_path):
    # one copy of the bounds: the table's are Tests/Data~/avatar-bounds.json's, and a bound the file lacks is an error
    import pytest
    from geopose import acceptance
    shared = json.loads(acceptance.BOUNDS_FILE.read_text())["bounds"]
    for (key, bound, kind, *_), (_, name, *_) in zip(acceptance.BOUNDS, acceptance.COLUMNS):
        assert bound == shared[name][kind] and shared[name]["reason"]
    broken = dict(shared)
    broken.pop("eyes_to_hmd_mean_m")
    f = tmp_path / "bounds.json"
    f.write_text(json.dumps({"bounds": broken}))
    with pytest.raises(SystemExit, match="eyes_to_hmd_mean_m"):
        acceptance.read_bounds(f)
