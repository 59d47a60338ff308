"""The committed model-independent golden file equals what the current Python writes.

The C# tests read Tests/Data~/golden-frame.json; if the Python feature code changed after the file
was written, C# would be held to stale numbers. Regenerated into a temporary folder and compared
value by value (1e-7: far below the C# tolerance of 1e-5, above float printing noise across numpy
versions). golden-model.json depends on the trained weights and is rewritten by `make ship`.
"""
import json
import math
from pathlib import Path

from geopose.golden import write_frame_golden

DATA = Path(__file__).resolve().parents[2] / "Tests" / "Data~"
TOL = 1e-7


def _compare(a, b, where, problems):
    if len(problems) > 20:
        return
    if isinstance(a, dict) and isinstance(b, dict):
        if sorted(a) != sorted(b):
            problems.append(f"{where}: keys {sorted(a)} vs {sorted(b)}")
            return
        for k in a:
            _compare(a[k], b[k], f"{where}.{k}", problems)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            problems.append(f"{where}: length {len(a)} vs {len(b)}")
            return
        for i, (x, y) in enumerate(zip(a, b)):
            _compare(x, y, f"{where}[{i}]", problems)
    elif isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        if not (math.isfinite(a) and math.isfinite(b) and abs(a - b) <= TOL):
            problems.append(f"{where}: committed {a} vs current {b}")
    elif a != b:
        problems.append(f"{where}: committed {a!r} vs current {b!r}")


def test_committed_golden_frame_is_what_golden_writes_now(tmp_path):
    committed = json.loads((DATA / "golden-frame.json").read_text())
    current = json.loads(write_frame_golden(tmp_path).read_text())
    problems = []
    _compare(committed, current, "golden-frame.json", problems)
    assert not problems, ("Tests/Data~/golden-frame.json is stale (run `make golden`):\n  "
                          + "\n  ".join(problems))


def test_the_comparison_can_fail(tmp_path):
    doc = json.loads(write_frame_golden(tmp_path).read_text())
    changed = json.loads(json.dumps(doc))
    changed["frame_cases"][0]["x"][0] += 1e-6
    problems = []
    _compare(doc, changed, "g", problems)
    assert problems and "frame_cases[0].x[0]" in problems[0]
