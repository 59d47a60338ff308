"""`prepare`: a folder of mocap clips -> the GeoPose dataset (X, Y, avatar frames, skeletons, splits).

The output folder holds `data.npz` (all frames of all clips, in clip order), `manifest.tsv`,
`splits.json` and `skipped.tsv`. It is cached: rerunning with the same files and code version
reuses it.
"""
from __future__ import annotations

import csv
import hashlib
import json
import os
import re
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import features as F
from . import jsonio
from .outputs import check_folder
from .errors import MocapError
from .progress import bar as progress_bar

FORMAT_VERSION = 1
MOTION_SUFFIXES = (".bvh", ".bvh.gz", ".amc", ".amc.gz")
# When a trial exists in several formats, the original capture format wins.
FORMAT_PRIORITY = {"asf": 0, "cgspeed": 1, "cgspeed-3dsmax": 2, "daz": 3}
SEGMENT = 120          # frames per chunk of the `paper` split (2 s at 60 Hz; whole 35-frame windows)


@dataclass
class ClipInfo:
    clip: str
    dataset: str
    subject: str
    trial: str
    category: str
    source_file: str
    naming: str = ""
    frames: int = 0
    standing_height: float = 0.0
    description: str = ""


def find_motion_files(data: Path, problems: list | None = None) -> list[Path]:
    """Every motion file under ``data``, following symbolic links to folders. What cannot be read
    is appended to ``problems`` as (path relative to data, reason): a link back to a folder above
    it (a loop) or to a folder already read, a broken link, a folder that cannot be listed."""
    problems = [] if problems is None else problems
    files, seen, stack = [], {}, [Path(data)]
    while stack:
        d = stack.pop()
        rel = d.relative_to(data).as_posix()
        try:
            st = d.stat()
            key = (st.st_dev, st.st_ino)
            if key in seen:
                problems.append((rel, f"{d}: symbolic link to the folder {seen[key]!r}, which is read already "
                                      f"(a loop, or a second path to the same clips): not followed"))
                continue
            seen[key] = rel
            entries = sorted(os.scandir(d), key=lambda e: e.name)
        except OSError as e:
            problems.append((rel, f"{d}: cannot list the folder: {e.strerror or e}"))
            continue
        folders = []
        for e in entries:
            p = Path(e.path)
            try:
                if e.is_dir():
                    folders.append(p)
                elif e.is_file():
                    if e.name.lower().endswith(MOTION_SUFFIXES):
                        files.append(p)
                elif e.name.lower().endswith(MOTION_SUFFIXES) and p.exists():
                    problems.append((p.relative_to(data).as_posix(), f"{p}: not a regular file (a FIFO or device)"))
                elif e.is_symlink() and not p.exists():
                    problems.append((p.relative_to(data).as_posix(), f"{p}: broken symbolic link (to "
                                                                     f"{os.readlink(p)!r})"))
            except OSError as err:
                problems.append((p.relative_to(data).as_posix(), f"{p}: {err.strerror or err}"))
        stack.extend(reversed(folders))
    return sorted(files)


def _stem(p: Path) -> str:
    name = p.name
    for s in sorted(MOTION_SUFFIXES, key=len, reverse=True):
        if name.lower().endswith(s):
            return name[: -len(s)]
    return p.stem


def describe(path: Path, data: Path, manifest: dict) -> ClipInfo:
    """Dataset, subject, trial and category of a file, from MANIFEST.tsv when present, else its name."""
    rel = path.relative_to(data).as_posix()
    stem = _stem(path)
    row = manifest.get(rel, {})
    m = re.match(r"^HDM_([a-z]{2})_(.+)$", stem)
    if m:
        dataset, subject, trial = "HDM05", m.group(1), stem
    else:
        m = re.match(r"^(\d+)_(\d+)$", stem)
        dataset = "CMU" if (m or "cmu" in rel.lower()) else "other"
        subject = m.group(1) if m else path.parent.name
        trial = stem
    return ClipInfo(clip=rel, dataset=row.get("dataset", dataset), subject=row.get("subject", subject),
                    trial=row.get("trial", trial), category=row.get("category", "unknown") or "unknown",
                    source_file=rel, description=row.get("description", ""))


def read_manifest(data: Path) -> dict:
    """MANIFEST.tsv's rows by path (UTF-8, a byte-order mark allowed); SystemExit naming the file
    when it cannot be read or has no 'path' column."""
    f = data / "MANIFEST.tsv"
    if not f.exists():
        return {}
    try:
        with open(f, newline="", encoding="utf-8-sig") as fh:
            rows = list(csv.DictReader(fh, delimiter="\t"))
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        raise SystemExit(f"prepare: {f}: cannot read: {e}") from None
    if rows and "path" not in rows[0]:
        raise SystemExit(f"prepare: {f}:1: no 'path' column (columns: {', '.join(map(str, rows[0]))}; "
                         f"tab-separated)")
    return {r["path"]: r for r in rows}


def _load(args):
    """Worker: one file -> (info, arrays) or (info, error string). Never raises. With automap, a
    BVH that no hand-written naming reads goes through the automatic mapping (readers.automap)."""
    path, info, automap = args
    try:
        motion = _read(path, automap)
        clip = F.canonicalize(motion)
        x, y, origin, m = F.features(clip)
        info.naming = motion.naming
        info.frames = clip.frames
        info.standing_height = float(motion.standing_height)
        arrays = dict(x=x.astype(np.float32), y=y.astype(np.float32), origin=origin.astype(np.float32),
                      m=m.astype(np.float32), offsets=clip.offsets.astype(np.float32))
        check_finite(str(path), arrays)
        return info, arrays
    except MocapError as e:
        return info, str(e)
    except Exception as e:  # a reader bug must not lose the other clips either
        return info, f"{path}: unexpected {type(e).__name__}: {e}"


def _read(path: Path, automap: bool):
    """The file through its hand-written naming; with automap, a BVH whose joint names fit none
    goes through the automatic mapping instead (a file a naming fits loads exactly as without it)."""
    from .readers import load_motion
    if automap and path.name.lower().endswith((".bvh", ".bvh.gz")):
        from .readers.automap import fits_a_table, load_auto
        if not fits_a_table(str(path)):
            return load_auto(str(path))[0]
    return load_motion(str(path))


def check_finite(path: str, arrays: dict) -> None:
    """MocapError unless every array, as stored (float32: a value beyond 3.4e38 becomes inf), is finite."""
    for name, a in arrays.items():
        bad = ~np.isfinite(a)
        if bad.any():
            at = tuple(int(i) for i in np.argwhere(bad)[0])
            raise MocapError(path, None, f"non-finite {name}{list(at)} after conversion to float32 "
                                         f"(values too large for the clip's units?)")




def dedupe(infos: list[ClipInfo], namings: dict) -> tuple[list[ClipInfo], list[tuple[ClipInfo, str]]]:
    """One clip per (dataset, trial): the best format wins; the others are listed as duplicates."""
    best: dict = {}
    for info in infos:
        key = (info.dataset, info.trial)
        pri = FORMAT_PRIORITY.get(namings.get(info.clip, ""), 9)
        if key not in best or pri < best[key][0]:
            best[key] = (pri, info)
    keep = {id(v[1]) for v in best.values()}
    kept = [i for i in infos if id(i) in keep]
    dropped = [(i, f"duplicate of {best[(i.dataset, i.trial)][1].clip}") for i in infos if id(i) not in keep]
    return kept, dropped


def make_splits(infos: list[ClipInfo], seed: int, test_fraction: float = 0.1) -> dict:
    """`paper`: random 90/10 over 2-s chunks of every clip (the paper splits frames at random);
    `heldout`: 90/10 by trial within each dataset, so no trial is on both sides.
    Each split is a list of [clip index, start frame, end frame) segments."""
    rng = np.random.default_rng(seed)
    paper = {"train": [], "test": []}
    for ci, info in enumerate(infos):
        cuts = list(range(0, info.frames, SEGMENT)) + [info.frames]
        if len(cuts) > 2 and cuts[-1] - cuts[-2] < 35:   # fold a short tail into the chunk before
            del cuts[-2]
        for s, e in zip(cuts[:-1], cuts[1:]):
            paper["test" if rng.random() < test_fraction else "train"].append([ci, s, e])
    heldout = {"train": [], "test": []}
    for ds in sorted({i.dataset for i in infos}):
        trials = sorted({i.trial for i in infos if i.dataset == ds})
        order = rng.permutation(len(trials))
        n_test = max(1, int(round(test_fraction * len(trials)))) if len(trials) > 1 else 0
        test_trials = {trials[k] for k in order[:n_test]}
        for ci, info in enumerate(infos):
            if info.dataset == ds:
                heldout["test" if info.trial in test_trials else "train"].append([ci, 0, info.frames])
    return {"seed": seed, "segment": SEGMENT, "paper": paper, "heldout": heldout}


def _fingerprint(files: list[Path], seed: int, automap: bool = False) -> str:
    h = hashlib.sha1(f"v{FORMAT_VERSION};seed={seed}{';automap' if automap else ''}".encode())
    code = Path(__file__).parent
    for src in sorted(list(code.glob("*.py")) + list(code.glob("*.json")) + list((code / "readers").glob("*.py"))):
        h.update(src.read_bytes())
    for f in files:
        st = f.stat()
        h.update(f"{f}:{st.st_size}:{int(st.st_mtime)}".encode())
    return h.hexdigest()


def prepare(data: Path, out: Path, seed: int = 0, workers: int | None = None, force: bool = False,
            progress: bool = True, automap: bool = False) -> dict:
    """Build (or reuse) the dataset; returns the summary dict (also written as summary.json).
    automap: BVH files that fit no hand-written naming are mapped automatically (see _load)."""
    data, out = Path(data), Path(out)
    if not data.is_dir():
        raise SystemExit(f"prepare: data folder not found: {data}" if not data.exists() else
                         f"prepare: --data {data} is not a folder")
    unreadable = []
    files = find_motion_files(data, unreadable)
    fp = _fingerprint(files, seed, automap)
    summary_file = out / "summary.json"
    if not force and summary_file.exists():
        try:
            s = json.loads(summary_file.read_text())
        except (OSError, ValueError):
            s = {}                                  # an unreadable cache is a stale one
        if isinstance(s, dict) and s.get("fingerprint") == fp and (out / "data.npz").exists():
            s["cached"] = True
            return s
    check_folder(out, "prepare: --out")             # a cached dataset may be read-only; a new one not
    manifest = read_manifest(data)
    infos = [describe(p, data, manifest) for p in files]
    t0 = time.time()
    if seed < 0:                                    # numpy's generators take no negative seed
        raise SystemExit(f"prepare: --seed {seed} must be >= 0")
    if workers is not None and workers < 0:
        raise SystemExit(f"prepare: --workers {workers} must be >= 1 (0 or none: up to 4)")
    workers = workers or min(os.cpu_count() or 1, 4)
    results = []
    jobs = [(f, i, automap) for f, i in zip(files, infos)]
    bar = progress_bar(len(jobs), "reading clips", "clip", progress)
    if workers > 1:
        with ProcessPoolExecutor(workers) as ex:
            for r in ex.map(_load, jobs, chunksize=4):
                results.append(r)
                bar.update(1)
    else:
        for j in jobs:
            results.append(_load(j))
            bar.update(1)
    bar.close()
    ok = [(i, a) for i, a in results if isinstance(a, dict)]
    skipped = [(i, a) for i, a in results if not isinstance(a, dict)]
    skipped += [(ClipInfo(rel, "", "", "", "", rel), why) for rel, why in unreadable]
    namings = {i.clip: i.naming for i, _ in ok}
    kept, dups = dedupe([i for i, _ in ok], namings)
    arrays = {i.clip: a for i, a in ok}
    out.mkdir(parents=True, exist_ok=True)
    if not kept:
        return {"fingerprint": None, "files": len(files), "clips": 0, "duplicates": 0, "frames": 0,
                "skipped": [{"clip": i.clip, "reason": why} for i, why in skipped], "split_frames": {},
                "per_dataset": {}, "seconds": round(time.time() - t0, 1), "cached": False}
    starts = np.cumsum([0] + [i.frames for i in kept])
    np.savez(out / "data.npz",
             x=np.concatenate([arrays[i.clip]["x"] for i in kept]),
             y=np.concatenate([arrays[i.clip]["y"] for i in kept]),
             origin=np.concatenate([arrays[i.clip]["origin"] for i in kept]),
             m=np.concatenate([arrays[i.clip]["m"] for i in kept]),
             offsets=np.stack([arrays[i.clip]["offsets"] for i in kept]),
             starts=starts)
    cols = ["clip", "dataset", "subject", "trial", "category", "frames", "standing_height", "source_file", "naming"]
    with open(out / "manifest.tsv", "w", newline="") as fh:
        w = csv.writer(fh, delimiter="\t")
        w.writerow(cols)
        for i in kept:
            w.writerow([getattr(i, c) if c != "standing_height" else f"{i.standing_height:.3f}" for c in cols])
    with open(out / "skipped.tsv", "w", newline="") as fh:
        w = csv.writer(fh, delimiter="\t")
        w.writerow(["clip", "reason"])
        for i, why in skipped:
            w.writerow([i.clip, why])
        for i, why in dups:
            w.writerow([i.clip, why])
    splits = make_splits(kept, seed)
    (out / "splits.json").write_text(jsonio.dumps(splits))
    frames = {name: {side: int(sum(e - s for _, s, e in segs)) for side, segs in sp.items()}
              for name, sp in splits.items() if isinstance(sp, dict)}
    # The standing HMD height of the training subjects: the runtime's height calibration scales a
    # user to it (GeoPoseResourceSet.trainingEyeHeight).
    walk = [np.percentile(arrays[i.clip]["x"][:, 1], 95) for i in kept if i.category == "walk"]
    hmd = float(np.median(walk)) if walk else float(np.median([np.percentile(arrays[i.clip]["x"][:, 1], 95) for i in kept]))
    summary = {"fingerprint": fp, "files": len(files), "clips": len(kept), "duplicates": len(dups),
               "standing_hmd_height": round(hmd, 3),
               "skipped": [{"clip": i.clip, "reason": why} for i, why in skipped],
               "frames": int(starts[-1]), "split_frames": frames, "seconds": round(time.time() - t0, 1),
               "per_dataset": {ds: int(sum(i.frames for i in kept if i.dataset == ds))
                               for ds in sorted({i.dataset for i in kept})},
               "cached": False}
    summary_file.write_text(jsonio.dumps(summary, indent=1))
    return summary


def print_summary(s: dict, out=sys.stdout) -> None:
    print(f"{s['files']} files -> {s['clips']} clips ({s['duplicates']} duplicate trials counted once), "
          f"{s['frames']} frames at 60 Hz" + (" [cached]" if s.get("cached") else f" in {s['seconds']} s"), file=out)
    if s.get("standing_hmd_height"):
        print(f"  standing HMD height (median over walking clips of the 95th percentile): {s['standing_hmd_height']} m",
              file=out)
    for ds, n in s["per_dataset"].items():
        print(f"  {ds}: {n} frames", file=out)
    for name, sides in s["split_frames"].items():
        print(f"  split {name}: " + ", ".join(f"{k} {v} frames" for k, v in sides.items()), file=out)
    if s["skipped"]:
        print(f"  skipped {len(s['skipped'])} clips:", file=out)
        for r in s["skipped"]:
            print(f"    {r['reason']}", file=out)


@dataclass
class Dataset:
    """The prepared dataset in memory."""
    folder: Path
    x: np.ndarray
    y: np.ndarray
    origin: np.ndarray
    m: np.ndarray
    offsets: np.ndarray
    starts: np.ndarray
    clips: list = field(default_factory=list)
    splits: dict = field(default_factory=dict)

    @classmethod
    def load(cls, folder: Path) -> "Dataset":
        folder = Path(folder)
        f = folder / "data.npz"
        if not f.exists():
            raise SystemExit(f"no prepared dataset in {folder}: run `prepare` first")
        try:
            d = np.load(f)
            arrays = [d[k] for k in ("x", "y", "origin", "m", "offsets", "starts")]
            with open(folder / "manifest.tsv", newline="") as fh:
                clips = list(csv.DictReader(fh, delimiter="\t"))
            splits = json.loads((folder / "splits.json").read_text())
        except Exception as e:          # a damaged or half-copied dataset folder
            raise SystemExit(f"dataset {folder} is damaged or incomplete ({type(e).__name__}: {e}): "
                             f"run `prepare` again with --force") from None
        for name, a in zip(("x", "y", "origin", "m", "offsets"), arrays):
            if not np.isfinite(a).all():
                raise SystemExit(f"dataset {folder}: data.npz's {name} holds non-finite values (prepare never "
                                 f"writes them): run `prepare` again with --force")
        if len(clips) + 1 != len(arrays[5]):
            raise SystemExit(f"dataset {folder} is damaged: manifest.tsv lists {len(clips)} clips, data.npz "
                             f"holds {len(arrays[5]) - 1}: run `prepare` again with --force")
        return cls(folder, *arrays, clips, splits)

    def standing_hmd_height(self) -> float:
        """The subjects' standing HMD height `prepare` measured (summary.json), metres."""
        try:
            return float(json.loads((self.folder / "summary.json").read_text())["standing_hmd_height"])
        except (OSError, KeyError, ValueError, TypeError):
            raise SystemExit(f"dataset {self.folder}: summary.json gives no standing_hmd_height: run `prepare` "
                             f"again with --force") from None

    def segments(self, split: str, side: str) -> list:
        """[clip, start, end) segments of a side: `all` (every frame), the splits prepare drew
        (paper, heldout), or a committed list of splits/ (splits.py) by its name."""
        if split == "all":
            return [[c, 0, int(self.starts[c + 1] - self.starts[c])] for c in range(len(self.clips))]
        if split not in self.splits or not isinstance(self.splits[split], dict):
            from . import splits as lists
            self.splits[split] = lists.segments(lists.list_path(split), self.clips)
        return self.splits[split][side]

    def split_frames(self, split: str) -> dict:
        """{dataset: {side: frames}} of a split over this dataset."""
        out = {}
        for side in ("train", "test"):
            for c, s, e in self.segments(split, side):
                d = out.setdefault(self.clips[c]["dataset"], {"train": 0, "test": 0})
                d[side] += e - s
        return out
