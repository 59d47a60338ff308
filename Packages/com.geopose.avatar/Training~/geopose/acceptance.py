"""`acceptance`: the runtime's promises on the headset-like recordings, per candidate network.

The avatar driver (C#, `dotnet/GeoPose.Demo replay`) replays each recording of Tests/Data~/headset
with a candidate's exported models and writes a summary.json; this reads them and tabulates the
bounds that Tests/Integration's HeadsetRecordingTests assert for the shipped network, so a recipe
can be chosen on what the user gets as well as on the validation score. The recordings are made
from a training clip: nothing here is test data.
"""
from __future__ import annotations

import json
from pathlib import Path

MODES = ("streaming", "windowed")
BOUNDS_FILE = Path(__file__).resolve().parents[2] / "Tests" / "Data~" / "avatar-bounds.json"
# (summary key, bound name in avatar-bounds.json, label, scale for display, unit)
COLUMNS = (
    ("head_to_hmd_error_mean_after_calibration_m", "eyes_to_hmd_mean_m", "eyes to HMD", 100.0, "cm"),
    ("hand_to_controller_error_mean_after_calibration_m", "hands_to_controllers_mean_m", "hands to controllers", 100.0, "cm"),
    ("foot_contact_fraction_standing_after_calibration", "foot_contact_fraction_standing", "foot contact standing", 100.0, "%"),
    ("floor_penetration_max_m", "floor_penetration_max_m", "sinking, max", 100.0, "cm"),
)


def read_bounds(path: Path = BOUNDS_FILE) -> tuple:
    """The bounds of `COLUMNS` from avatar-bounds.json: (summary key, bound, "max" | "min", label, scale, unit)."""
    try:
        bounds = json.loads(Path(path).read_text())["bounds"]
    except (OSError, ValueError, KeyError) as e:
        raise SystemExit(f"acceptance: cannot read the bounds in {path}: {e}")
    out = []
    for key, name, label, scale, unit in COLUMNS:
        b = bounds.get(name)
        kind = "max" if isinstance(b, dict) and "max" in b else "min" if isinstance(b, dict) and "min" in b else None
        if kind is None:
            raise SystemExit(f"acceptance: {path}: bounds.{name} has no max or min")
        out.append((key, float(b[kind]), kind, label, scale, unit))
    return tuple(out)


BOUNDS = read_bounds()


def _passes(value, bound, kind) -> bool:
    return value is not None and (value <= bound if kind == "max" else value >= bound)


def read_runs(root: Path) -> dict:
    """root/<candidate>/<recording>/summary.json -> {candidate: {recording: summary}}."""
    out: dict = {}
    if not Path(root).is_dir():
        raise SystemExit(f"acceptance: --runs {root} is not a folder")
    for cand in sorted(p for p in Path(root).iterdir() if p.is_dir()):
        for rec in sorted(p for p in cand.iterdir() if p.is_dir()):
            f = rec / "summary.json"
            if f.exists():
                try:
                    out.setdefault(cand.name, {})[rec.name] = json.loads(f.read_text())
                except (OSError, ValueError) as e:          # a replay that stopped half-way
                    raise SystemExit(f"acceptance: {f}: unreadable summary ({e})") from None
    if not out:
        raise SystemExit(f"acceptance: no <candidate>/<recording>/summary.json under {root}")
    return out


def table(runs: dict, command: str) -> str:
    md = ["# Headset-like recordings: the runtime's bounds per candidate network", "",
          "Each candidate's exported models drive the avatar driver with the component's defaults over the "
          "recordings of `Tests/Data~/headset` (a training clip replayed as players of other heights, at other "
          "rates, with a floor error, timing faults, grip offsets and lost controllers), both modes. The bounds are "
          "those the integration tests assert for the shipped network; means are taken after the height "
          "calibration (about 0.5 s).", "", "Produced by:", "", "```", command, "```", "",
          "| candidate | replays within every bound | " + " | ".join(f"{b[3]} ({'<=' if b[2] == 'max' else '>='} "
                                                        f"{b[1] * b[4]:g} {b[5]}): worst" for b in BOUNDS) + " | failing replays |",
          "|---|---|" + "---|" * len(BOUNDS) + "---|"]
    for cand, recs in runs.items():
        total, ok, fails = 0, 0, []
        worst = {b[0]: None for b in BOUNDS}
        for rec, s in recs.items():
            for mode in MODES:
                m = s.get(mode)
                if m is None:
                    continue
                total += 1
                bad = []
                for key, bound, kind, label, scale, unit in BOUNDS:
                    v = m.get(key)
                    w = worst[key]
                    if v is not None and (w is None or (v > w if kind == "max" else v < w)):
                        worst[key] = v
                    if not _passes(v, bound, kind):
                        bad.append(f"{label} {'n/a' if v is None else f'{v * scale:.2f}'}")
                if bad:
                    fails.append(f"{rec} {mode}: " + ", ".join(bad))
                else:
                    ok += 1
        cells = [("n/a" if worst[b[0]] is None else f"{worst[b[0]] * b[4]:.2f}") for b in BOUNDS]
        md.append(f"| {cand} | {ok} of {total} | " + " | ".join(cells) + " | " + ("; ".join(fails) or "none") + " |")
    return "\n".join(md) + "\n"


def main(a) -> int:
    from .outputs import check_file
    path = check_file(Path(a.out), "acceptance: --out")
    path.write_text(table(read_runs(Path(a.runs)), a.command or "python3 -m geopose acceptance"))
    print(path)
    return 0
