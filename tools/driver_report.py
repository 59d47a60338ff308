#!/usr/bin/env python3
"""`make driver-report`: the avatar as a user sees it, measured by the replay CLI with the
component's defaults on the recordings the docs quote, into Documentation~/evaluation/
driver-report.json (the summaries, which the docs' measured spans read) and driver-report.md.

Usage: driver_report.py REPLAY_DLL REAL_RECORDING_DIR OUT_DIR
"""
import gzip
import json
import subprocess
import sys
import tempfile
from pathlib import Path


ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "Packages" / "com.geopose.avatar" / "Tests" / "Data~"

# name -> (recording, truth or None, what it is)
CASES = {
    "demo": (DATA / "replay.csv", DATA / "replay-truth.json",
             "CMU 09_12, a trial of the held-out split's test side, 8.2 s at 60 Hz (`make demo`'s recording)"),
    "train-clip": (DATA / "train-clip.csv", DATA / "train-clip-truth.json",
                   "CMU 131_01, a training-side trial: standing, then walking; 8.2 s at 60 Hz"),
    "arms-over-standing": (DATA / "arms-over-standing" / "arms-over-standing.csv",
                           DATA / "arms-over-standing" / "arms-over-standing-truth.json",
                           "CMU 29_07 standing with the arms of 17_10 boxing, 4 s at 90 Hz"),
}
MODES = ("streaming", "windowed")
# (key, label, scale, unit, digits)
ROWS = [
    ("hand_to_controller_error_mean_m", "hands to their wrist targets, mean", 100, "cm", 2),
    ("head_to_hmd_error_mean_m", "eyes to the HMD, mean", 100, "cm", 2),
    ("head_to_hmd_error_flicker_m", "eye error flicker, mean frame-to-frame change", 1000, "mm", 2),
    ("foot_contact_fraction", "lower sole within 2 cm of the floor", 100, "%", 1),
    ("foot_contact_fraction_standing", "... while standing", 100, "%", 1),
    ("lowest_foot_point_mean_m", "lowest sole above the floor, mean", 100, "cm", 2),
    ("still_fraction", "frames with the HMD still", 100, "%", 1),
    ("foot_speed_while_still_m_per_s", "feet, mean horizontal speed while still", 1, "m/s", 3),
    ("foot_lifts_per_min_while_still", "sole lifts over 5 cm per minute while still", 1, "", 1),
    ("foot_contact_fraction_while_still", "lower sole within 2 cm while still", 100, "%", 1),
    ("knee_bend_while_still_deg", "knees, bend from straight while still", 1, "deg", 0),
    ("truth_knee_bend_while_still_deg", "... the truth's knees, the same frames", 1, "deg", 0),
    ("hmd_jitter_m_per_s3", "HMD jitter", 1, "m/s^3", 0),
    ("lower_body_jitter_m_per_s3", "lower-body jitter", 1, "m/s^3", 0),
    ("foot_error_while_truth_planted_m", "feet to the truth's planted feet (horizontal)", 100, "cm", 1),
    ("foot_speed_while_truth_planted_m_per_s", "feet, speed while the truth's feet are planted", 100, "cm/s", 2),
    ("calibrated_eye_height_m", "calibrated eye height", 1, "m", 3),
    ("mpjpe_cm", "MPJPE against the truth (canonical skeleton)", 1, "cm", 2),
    ("nan_frames", "NaN frames", 1, "", 0),
]


def replay(dll, recording, truth, out, *extra):
    cmd = ["dotnet", str(dll), "replay", str(recording), "--out", str(out), "--no-compare", "--no-pictures",
           "--quiet", *extra]
    if truth is not None:
        cmd += ["--truth", str(truth)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode not in (0, 3):        # 3: written, with a warning the summary lists
        raise SystemExit(f"driver-report: {' '.join(cmd)} exited {r.returncode}:\n{r.stderr[-2000:]}")
    return json.loads((Path(out) / "summary.json").read_text())


# The real-recording targets (tracker-formats.md) as columns of the variants' table: (header, cell).
VARIANT_COLUMNS = [
    ("feet m/s (<= 0.05)", lambda s: f"{s['foot_speed_while_still_m_per_s']:.3f}"),
    ("lifts / min (<= 1)", lambda s: f"{s['foot_lifts_per_min_while_still']:.1f}"),
    ("contact % (>= 95)", lambda s: f"{100 * s['foot_contact_fraction_while_still']:.1f}"),
    ("lower-body jitter / HMD's (<= 3)", lambda s: f"{s['lower_body_jitter_m_per_s3'] / s['hmd_jitter_m_per_s3']:.2f}"),
    ("eyes cm (<= 1)", lambda s: f"{100 * s['head_to_hmd_error_mean_m']:.2f}"),
    ("eye flicker mm (<= 1)", lambda s: f"{1000 * s['head_to_hmd_error_flicker_m']:.2f}"),
    ("hands cm (<= 1)", lambda s: f"{100 * s['hand_to_controller_error_mean_m']:.2f}"),
    ("HMD still %", lambda s: f"{100 * s['still_fraction']:.0f}"),
    ("NaN", lambda s: f"{s['nan_frames']}"),
]


def cell(summary, key, scale, digits):
    v = summary.get(key)
    return "-" if v is None else f"{v * scale:.{digits}f}"


CONVENTIONS = ("tracker", "openxr-grip", "openxr-aim", "auto")


def ten_minutes(real: Path, out: Path) -> Path:
    """The real recording played over again until 600 s (a long session for the viewer's size)."""
    lines = gzip.open(real, "rt").read().splitlines() if real.suffix == ".gz" else real.read_text().splitlines()
    head = [l for l in lines if l.startswith("#") or l.startswith("t,")]
    rows = [l.split(",", 1) for l in lines if l and not l.startswith("#") and not l.startswith("t,")]
    span = float(rows[-1][0]) - float(rows[0][0]) + 1 / 90
    body, k = [], 0
    while True:
        for t, rest in rows:
            stamp = float(t) + k * span
            if stamp > 600:
                out.write_text("\n".join(head + body) + "\n")
                return out
            body.append(f"{stamp:.6f},{rest}")
        k += 1


def variants(recording: Path, out: Path) -> dict:
    """`geopose variants` of a recording: {name: (csv path, what the variant is)}, from each file's
    `# variant:` line."""
    r = subprocess.run([sys.executable, "-m", "geopose", "variants", "--recording", str(Path(recording).resolve()),
                        "--out", str(Path(out).resolve())],
                       cwd=ROOT / "Packages" / "com.geopose.avatar" / "Training~", capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"driver-report: geopose variants exited {r.returncode}:\n{r.stderr[-2000:]}")
    found = {}
    for name in r.stdout.split():
        path = out / f"{name}.csv"
        note = next(ln for ln in path.read_text().splitlines() if ln.startswith("# variant:"))
        found[name] = (path, note.split(":", 1)[1].strip())
    return found


def main(dll, real_dir, out_dir):
    cases = dict(CASES)
    reals = sorted(Path(real_dir).glob("*.csv*"))
    for rec in reals:
        cases[rec.name.split(".")[0]] = (rec, None, f"a real headset session ({rec.name}), no ground truth")
    report = {"command": "make driver-report", "cases": {}, "conventions": {}, "variants": {}, "viewer_mib": {}}
    with tempfile.TemporaryDirectory() as tmp:
        for name, (rec, truth, what) in cases.items():
            viewer = name == "demo" or rec in reals
            s = replay(dll, rec, truth, Path(tmp) / name, *([] if viewer else ["--no-viewer"]))
            report["cases"][name] = {"what": what, **{m: s[m] for m in MODES},
                                     "warnings": s.get("warnings", [])}
            page = Path(tmp) / name / "viewer.html"
            if viewer and page.exists():
                report["viewer_mib"][name] = round(page.stat().st_size / 2 ** 20, 1)
            print(f"driver-report: {name} done", file=sys.stderr)
        for rec in reals[:1]:                  # each convention on the first real recording
            for c in CONVENTIONS:
                s = replay(dll, rec, None, Path(tmp) / f"conv-{c}", "--no-viewer", "--controllers", c)
                report["conventions"][c] = {m: s[m] for m in MODES}
                print(f"driver-report: --controllers {c} done", file=sys.stderr)
            for v, (path, what) in variants(rec, Path(tmp) / "variants").items():
                s = replay(dll, path, None, Path(tmp) / f"variant-{v}", "--no-viewer")
                report["variants"][v] = {"what": what, **{m: s[m] for m in MODES}}
                print(f"driver-report: variant {v} done", file=sys.stderr)
            long = ten_minutes(rec, Path(tmp) / "ten-minutes.csv")
            replay(dll, long, None, Path(tmp) / "ten-minutes")
            page = Path(tmp) / "ten-minutes" / "viewer.html"
            if page.exists():
                report["viewer_mib"]["ten-minutes"] = round(page.stat().st_size / 2 ** 20, 1)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "driver-report.json").write_text(json.dumps(report, indent=1, sort_keys=True) + "\n")
    md = ["# The avatar as a user sees it: the driver on the docs' recordings", "",
          "Command: `make driver-report` (the replay CLI, `dotnet/GeoPose.Demo replay`, with the component's "
          "defaults, both modes; the summaries are in driver-report.json, whose keys tracker-formats.md "
          "describes). Each table is streaming / windowed.", ""]
    for name, c in report["cases"].items():
        md += [f"## {name}", "", c["what"] + ".", "", "| measure | streaming | windowed |", "|---|---|---|"]
        for key, label, scale, unit, digits in ROWS:
            if c["streaming"].get(key) is None:
                continue
            u = f" {unit}" if unit else ""
            md.append(f"| {label} | {cell(c['streaming'], key, scale, digits)}{u} | "
                      f"{cell(c['windowed'], key, scale, digits)}{u} |")
        md.append("")
    if report["variants"]:
        md += ["## The first real recording as other setups would record it", "",
               f"`geopose variants` (Training~/geopose/variants.py) writes {reals[0].name} again as each setup below would have "
               "recorded the same session; each cell is streaming / windowed, the first four while the HMD is "
               "still, the targets in the header.", "",
               "| variant | " + " | ".join(label for label, _ in VARIANT_COLUMNS) + " |",
               "|---|" + "---|" * len(VARIANT_COLUMNS)]
        for v, c in report["variants"].items():
            md.append(f"| {v}: {c['what']} | " + " | ".join(
                " / ".join(f(c[m]) for m in MODES) for _, f in VARIANT_COLUMNS) + " |")
        md.append("")
    (out_dir / "driver-report.md").write_text("\n".join(md))


if __name__ == "__main__":
    if len(sys.argv) != 4:
        raise SystemExit(__doc__)
    main(*sys.argv[1:])
