"""Committed split lists (Training~/splits/NAME.tsv), one file per test protocol, in the manner of
AGRoL's and AvatarPoser's data_split lists: which trial (or 2-s chunk of a trial) is on which side.

A row is `side dataset subject trial start end`: side train|test; a trial as `prepare` names it
(one row per trial however many formats it exists in); start/end the 60 Hz frames of a chunk, or
empty for the whole trial. Lines starting with # are comments.

- paper, heldout: the two splits `prepare` draws (dataset.make_splits, seed 0) on the shared mocap,
  written down so that other tools can read them; a test checks that they are that draw.
- trials-strict: held-out trials with every repetition of one HDM05 actor x motion on one side.
- people: held-out people (CMU subjects, HDM05 actors, ReActIdle persons), about 10 % of each
  dataset's frames.
- cross-dataset: train on everything but HDM05, test on HDM05.
- shipped: the shipped network's split: trains only on what both `people` and `trials-strict` train
  on, so one network is measured on held-out people and on held-out trials without having seen
  either test side.
`write_lists` made them (`geopose splits`); from then on the files are the definition.
"""
from __future__ import annotations

import csv
import re
from pathlib import Path

import numpy as np

LISTS = Path(__file__).resolve().parents[1] / "splits"
COLUMNS = ["side", "dataset", "subject", "trial", "start", "end"]
SIDES = ("train", "test")
PROTOCOLS = ("trials-strict", "people", "cross-dataset", "shipped")
TEST_SHARE = 0.10
HDM05_TRIAL = re.compile(r"^HDM_([a-z]{2})_(.+)_(\d{3})_(\d+)$")   # actor, motion, repetition, rate


def split_names() -> list[str]:
    """The splits a run or an evaluation may name: prepare's two draws and the committed lists."""
    return ["paper", "heldout"] + [n for n in available() if n not in ("paper", "heldout")]


def list_path(name: str, folder: Path = LISTS) -> Path:
    return Path(folder) / f"{name}.tsv"


def available(folder: Path = LISTS) -> list[str]:
    """Names of the committed lists."""
    return sorted(p.name[:-4] for p in Path(folder).glob("*.tsv"))


def read_list(path: Path) -> list[dict]:
    """The rows of a split list; SystemExit naming the file and line of a malformed row."""
    path = Path(path)
    if not path.is_file():
        raise SystemExit(f"split list not found: {path} (lists: {', '.join(available(path.parent)) or 'none'})")
    rows, header = [], None
    with open(path, newline="") as fh:
        for n, line in enumerate(fh, 1):
            if not line.strip() or line.startswith("#"):
                continue
            cells = line.rstrip("\n").split("\t")
            if header is None:
                if cells != COLUMNS:
                    raise SystemExit(f"{path}:{n}: header must be {' '.join(COLUMNS)}, found {' '.join(cells)!r}")
                header = cells
                continue
            if len(cells) != len(COLUMNS):
                raise SystemExit(f"{path}:{n}: {len(cells)} fields, expected {len(COLUMNS)}")
            r = dict(zip(COLUMNS, cells))
            if r["side"] not in SIDES:
                raise SystemExit(f"{path}:{n}: side {r['side']!r} is not train|test")
            try:
                r["start"] = int(r["start"]) if r["start"] else None
                r["end"] = int(r["end"]) if r["end"] else None
            except ValueError:
                raise SystemExit(f"{path}:{n}: start/end must be frame numbers or empty") from None
            if (r["start"] is None) != (r["end"] is None) or (r["start"] is not None and not 0 <= r["start"] < r["end"]):
                raise SystemExit(f"{path}:{n}: chunk {r['start']}-{r['end']} is not 0 <= start < end")
            r["line"] = n
            rows.append(r)
    if header is None:
        raise SystemExit(f"{path}: no header line")
    return rows


def segments(path: Path, clips: list[dict]) -> dict:
    """{side: [[clip index, start, end], ...]} of a prepared dataset's clips (manifest rows) under a
    list. Every clip of the dataset must be listed; listed trials the dataset lacks (a dataset not
    read yet) are left out."""
    index = {(c["dataset"], c["trial"]): i for i, c in enumerate(clips)}
    out = {s: [] for s in SIDES}
    seen = set()
    for r in read_list(path):
        ci = index.get((r["dataset"], r["trial"]))
        if ci is None:
            continue
        frames = int(clips[ci]["frames"])
        s, e = (0, frames) if r["start"] is None else (r["start"], r["end"])
        if e > frames:
            raise SystemExit(f"{path}:{r['line']}: chunk {s}-{e} of {r['trial']} ends after its {frames} frames")
        out[r["side"]].append([ci, s, e])
        seen.add(ci)
    missing = [clips[i]["clip"] for i in range(len(clips)) if i not in seen]
    if missing:
        raise SystemExit(f"split list {path} does not place {len(missing)} clip(s) of the dataset, e.g. "
                         f"{', '.join(missing[:3])}: regenerate the lists (`geopose splits`) for this data")
    for side in SIDES:
        out[side].sort()
    return out


def write_list(path: Path, rows: list[tuple], comment: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="\n") as fh:
        for line in comment.strip().splitlines():
            fh.write(f"# {line}\n")
        fh.write("\t".join(COLUMNS) + "\n")
        for r in rows:
            fh.write("\t".join("" if v is None else str(v) for v in r) + "\n")
    return path


def _pick_share(groups: dict, rng: np.random.Generator) -> set:
    """Whole groups (key -> frames) for the test side: in a seeded order, each group that keeps the
    total within 12 % of the frames, until it reaches 8 %; one group alone when none fits (the one
    closest to 10 %)."""
    total = sum(groups.values())
    keys = sorted(groups)
    chosen, n = set(), 0
    for k in (keys[i] for i in rng.permutation(len(keys))):
        if n >= 0.08 * total:
            break
        if n + groups[k] <= 0.12 * total:
            chosen.add(k)
            n += groups[k]
    if not chosen:
        chosen = {min(keys, key=lambda k: abs(groups[k] / total - TEST_SHARE))}
    return chosen


def protocol_sides(trials: list[dict], heldout: dict, seed: int = 0) -> dict:
    """{protocol: {(dataset, trial): side}} over trials [{dataset, subject, trial, frames}] by the
    rules of the module docstring. heldout: (dataset, trial) -> side of the `heldout` split; its
    datasets other than HDM05 keep those sides in trials-strict (a CMU trial is one take), a
    dataset it lacks gets a seeded 10 % of its trials."""
    rng = np.random.default_rng(seed)
    datasets = sorted({t["dataset"] for t in trials})
    strict = {}
    for ds in datasets:
        mine = [t for t in trials if t["dataset"] == ds]
        if ds == "HDM05":
            group = {t["trial"]: HDM05_TRIAL.match(t["trial"]).groups()[:2] for t in mine}
        elif all((ds, t["trial"]) in heldout for t in mine):
            strict.update({(ds, t["trial"]): heldout[(ds, t["trial"])] for t in mine})
            continue
        else:
            group = {t["trial"]: t["trial"] for t in mine}
        keys = sorted(set(group.values()))
        test = {keys[k] for k in rng.permutation(len(keys))[: max(1, int(round(TEST_SHARE * len(keys))))]}
        strict.update({(ds, t["trial"]): "test" if group[t["trial"]] in test else "train" for t in mine})
    people = {}
    for ds in datasets:
        per = {}
        for t in trials:
            if t["dataset"] == ds:
                per[t["subject"]] = per.get(t["subject"], 0) + t["frames"]
        test = _pick_share(per, rng)
        people.update({(ds, t["trial"]): "test" if t["subject"] in test else "train" for t in trials if t["dataset"] == ds})
    cross = {(t["dataset"], t["trial"]): "test" if t["dataset"] == "HDM05" else "train" for t in trials}
    shipped = {k: "train" if strict[k] == people[k] == "train" else "test" for k in people}
    return {"trials-strict": strict, "people": people, "cross-dataset": cross, "shipped": shipped}


def write_lists(dataset: Path, mocap: Path, out: Path = LISTS, seed: int = 0) -> list[Path]:
    """The six lists from a prepared dataset (its paper and heldout draws, its clips' frames) and
    the mocap folder's MANIFEST.tsv (the trials of datasets the readers cannot read yet, with
    frames from their duration)."""
    import json
    folder = Path(dataset)
    with open(folder / "manifest.tsv", newline="") as fh:
        clips = list(csv.DictReader(fh, delimiter="\t"))
    drawn = json.loads((folder / "splits.json").read_text())
    trials = [{"dataset": c["dataset"], "subject": c["subject"], "trial": c["trial"], "frames": int(c["frames"])}
              for c in clips]
    have = {(t["dataset"], t["trial"]) for t in trials}
    with open(Path(mocap) / "MANIFEST.tsv", newline="") as fh:
        for r in csv.DictReader(fh, delimiter="\t"):
            if r["dataset"] not in {c["dataset"] for c in clips} and (r["dataset"], r["trial"]) not in have:
                trials.append({"dataset": r["dataset"], "subject": r["subject"], "trial": r["trial"],
                               "frames": int(round(float(r["seconds"]) * 60))})
                have.add((r["dataset"], r["trial"]))
    paths = []
    for name in ("paper", "heldout"):
        rows = []
        for side in SIDES:
            for ci, s, e in drawn[name][side]:
                c = clips[ci]
                whole = name == "heldout"
                rows.append((ci, s, (side, c["dataset"], c["subject"], c["trial"], None if whole else s, None if whole else e)))
        rows.sort(key=lambda r: (r[0], r[1]))
        paths.append(write_list(list_path(name, out), [r[2] for r in rows],
                                f"split `{name}` as prepare draws it (dataset.make_splits, seed {drawn['seed']}) on the "
                                f"shared mocap; rows in the dataset's clip order"))
    sides = protocol_sides(trials, {(clips[ci]["dataset"], clips[ci]["trial"]): side for side in SIDES
                                    for ci, _, _ in drawn["heldout"][side]}, seed)
    notes = {"trials-strict": "held-out trials, strict: CMU as `heldout`; HDM05 by actor x motion (every repetition on "
                              "one side), 10 % of the groups; other datasets 10 % of their trials",
             "people": "held-out people: whole CMU subjects, HDM05 actors and ReActIdle persons, about 10 % of each "
                       "dataset's frames (HDM05 has five actors: the one closest to 10 %)",
             "cross-dataset": "train on every dataset but HDM05, test on HDM05",
             "shipped": "the shipped network's split: train on what both `people` and `trials-strict` train on; "
                        "its test side is both of theirs"}
    for name in PROTOCOLS:
        rows = [(sides[name][(t["dataset"], t["trial"])], t["dataset"], t["subject"], t["trial"], None, None)
                for t in trials]
        paths.append(write_list(list_path(name, out), rows, f"protocol `{name}` (seed {seed}): {notes[name]}"))
    return paths
