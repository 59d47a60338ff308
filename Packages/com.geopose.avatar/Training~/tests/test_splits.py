"""The committed split lists: paper and heldout are exactly prepare's draw, the three protocols keep
what they promise (no person, no HDM05 actor x motion on both sides), and the dataset reads them."""
import csv
from collections import defaultdict

import pytest

from geopose import splits as S
from geopose.dataset import ClipInfo, make_splits


def _rows(name):
    return S.read_list(S.list_path(name))


def _sides(name):
    out = defaultdict(set)
    for r in _rows(name):
        out[(r["dataset"], r["trial"])].add(r["side"])
    return out


def test_paper_and_heldout_lists_are_prepares_draw():
    # The clips in the dataset's order and their frame counts, as the paper list's chunks give them;
    # the sides come from dataset.make_splits, the code that drew them.
    infos, seen = [], {}
    for r in _rows("paper"):
        key = (r["dataset"], r["trial"])
        if key not in seen:
            seen[key] = ClipInfo(clip=r["trial"], dataset=r["dataset"], subject=r["subject"], trial=r["trial"],
                                 category="", source_file="")
            infos.append(seen[key])
        seen[key].frames = max(seen[key].frames, r["end"])
    drawn = make_splits(infos, seed=0)
    for name, whole in (("paper", False), ("heldout", True)):
        want = {(side, infos[c].dataset, infos[c].trial, None if whole else s, None if whole else e)
                for side in S.SIDES for c, s, e in drawn[name][side]}
        got = {(r["side"], r["dataset"], r["trial"], r["start"], r["end"]) for r in _rows(name)}
        assert got == want, name
    assert sum(1 for r in _rows("heldout") if r["side"] == "test") == 63   # the 63 test clips of the reports


def test_lists_hold_every_trial_of_the_shared_mocap_once(mocap_dir):
    with open(mocap_dir / "MANIFEST.tsv", newline="") as fh:
        trials = {(r["dataset"], r["trial"]) for r in csv.DictReader(fh, delimiter="\t")}
    for name in S.PROTOCOLS:
        rows = _rows(name)
        keys = [(r["dataset"], r["trial"]) for r in rows]
        assert len(keys) == len(set(keys)) and set(keys) == trials, name
    old = {(r["dataset"], r["trial"]) for r in _rows("heldout")}
    assert old == {t for t in trials if t[0] != "ReActIdle"}


def test_people_are_on_one_side_only():
    rows = _rows("people")
    side_of = defaultdict(set)
    frames = defaultdict(lambda: defaultdict(int))
    for r in rows:
        side_of[(r["dataset"], r["subject"])].add(r["side"])
    assert all(len(v) == 1 for v in side_of.values())
    for ds in ("CMU", "HDM05", "ReActIdle"):
        test = {s for (d, s), v in side_of.items() if d == ds and v == {"test"}}
        train = {s for (d, s), v in side_of.items() if d == ds and v == {"train"}}
        assert test and train, ds
    # HDM05's five actors: exactly one is held out
    assert sum(1 for (d, _), v in side_of.items() if d == "HDM05" and v == {"test"}) == 1


def test_strict_trials_keep_every_repetition_together():
    side = {}
    for r in _rows("trials-strict"):
        if r["dataset"] == "HDM05":
            actor, motion = S.HDM05_TRIAL.match(r["trial"]).groups()[:2]
            assert side.setdefault((actor, motion), r["side"]) == r["side"], (actor, motion)
    assert {"test", "train"} == set(side.values())
    old, new = _sides("heldout"), _sides("trials-strict")
    assert all(new[k] == v for k, v in old.items() if k[0] == "CMU")
    # the old split did break groups: some HDM05 actor x motion had repetitions on both sides
    groups = defaultdict(set)
    for (d, t), v in old.items():
        if d == "HDM05":
            groups[S.HDM05_TRIAL.match(t).groups()[:2]] |= v
    assert any(len(v) == 2 for v in groups.values())


def test_cross_dataset_tests_on_hdm05_alone():
    for (d, _), v in _sides("cross-dataset").items():
        assert v == ({"test"} if d == "HDM05" else {"train"})


def test_the_dataset_reads_a_list(small_dataset, tmp_path):
    from geopose.dataset import Dataset
    folder, _ = small_dataset
    ds = Dataset.load(folder)
    sides = _sides("people")
    for side in S.SIDES:
        for c, s, e in ds.segments("people", side):
            assert sides[(ds.clips[c]["dataset"], ds.clips[c]["trial"])] == {side}
            assert (s, e) == (0, int(ds.clips[c]["frames"]))
    n = sum(len(ds.segments("people", side)) for side in S.SIDES)
    assert n == len(ds.clips)
    # a list that leaves a clip of the dataset out, and malformed lists, are named errors
    short = tmp_path / "short.tsv"
    S.write_list(short, [("train", "CMU", "08", "08_01", None, None)], "one trial")
    with pytest.raises(SystemExit, match="does not place"):
        S.segments(short, ds.clips)
    bad = tmp_path / "bad.tsv"
    bad.write_text("\t".join(S.COLUMNS) + "\nvalidate\tCMU\t08\t08_01\t\t\n")
    with pytest.raises(SystemExit, match=r"bad.tsv:2: side 'validate'"):
        S.read_list(bad)
    bad.write_text("\t".join(S.COLUMNS) + "\ntrain\tCMU\t08\t08_01\t50\t10\n")
    with pytest.raises(SystemExit, match=r"bad.tsv:2: chunk 50-10"):
        S.read_list(bad)
    with pytest.raises(SystemExit, match="split list not found"):
        ds.segments("no-such-protocol", "train")
