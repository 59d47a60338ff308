#!/usr/bin/env python3
"""`make stance-reach`: how close to a standing player's planted feet the network's feet can put a
stance, on people it never saw. For every stretch of the held-out-people test side in which the
truth's ankles both move slower than PLANTED_SPEED horizontally for at least MIN_SECONDS: the
network's ankles are set on the HMD as the driver sets the body (its pose moved so that its head
is the truth's), and their horizontal distance from the truth's mean ankles is taken
  - at the stretch's start (the mean of its first quarter second, where a stance plants), and
  - over the whole stretch (the mean of the network's ankles over all of it: more than any stance
    can know, since it sees the stretch's future).
Writes Documentation~/evaluation/stance-reach.json (the docs' measured spans read it).

Usage: stance_reach.py DATASET MODEL OUT_JSON
"""
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "Packages" / "com.geopose.avatar" / "Training~"))
from geopose import features as F  # noqa: E402
from geopose import skeleton as sk  # noqa: E402
from geopose.constants import RATE_HZ  # noqa: E402
from geopose.dataset import Dataset  # noqa: E402
from geopose.inference import network_x, run_streaming  # noqa: E402
from geopose.train import model_from_checkpoint  # noqa: E402

PLANTED_SPEED = 0.1      # m/s, the replay's PlantedFeet.PlantedSpeed
MIN_SECONDS = 2.0
PLANT_SECONDS = 0.25


def stretches(speed: np.ndarray, fps: float):
    """[start, end) of the runs where speed < PLANTED_SPEED for at least MIN_SECONDS."""
    still = np.r_[0, (speed < PLANTED_SPEED).astype(int), 0]
    edges = np.flatnonzero(np.diff(still))
    return [(a, b) for a, b in zip(edges[::2], edges[1::2]) if b - a >= MIN_SECONDS * fps]


def main(dataset: str, model: str, out: str) -> int:
    ds = Dataset.load(Path(dataset))
    net = model_from_checkpoint(Path(model))
    clips = sorted({c for c, _, _ in ds.segments("people", "test")})
    sl = [slice(ds.starts[c], ds.starts[c + 1]) for c in clips]
    preds = run_streaming(net, [network_x(net, ds.x[s], ds.m[s]) for s in sl])
    ank, head = [sk.INDEX["left_ankle"], sk.INDEX["right_ankle"]], sk.INDEX["head"]
    k = int(round(PLANT_SECONDS * RATE_HZ))
    rows = {}
    for c, s, yp in zip(clips, sl, preds):
        tp, _ = F.decode_y(ds.y[s], ds.origin[s], ds.m[s], ds.offsets[c])
        pp, _ = F.decode_y(yp, ds.origin[s], ds.m[s], ds.offsets[c])
        pp = pp - pp[:, head:head + 1] + tp[:, head:head + 1]
        ta, pa = tp[:, ank][..., [0, 2]], pp[:, ank][..., [0, 2]]
        speed = np.linalg.norm(np.diff(ta, axis=0, prepend=ta[:1]), axis=-1).max(1) * RATE_HZ
        for a, b in stretches(speed, RATE_HZ):
            truth = ta[a:b].mean(0)
            rows.setdefault(ds.clips[c]["dataset"], []).append(
                (float(np.linalg.norm(pa[a:a + k].mean(0) - truth, axis=-1).mean()),
                 float(np.linalg.norm(pa[a:b].mean(0) - truth, axis=-1).mean()), (b - a) / RATE_HZ))
    if not rows:
        print(f"stance-reach: no standing stretch of {MIN_SECONDS:g} s on the test side of {dataset}", file=sys.stderr)
        return 2
    report = {"command": "make stance-reach", "model": Path(model).name, "planted_speed_m_per_s": PLANTED_SPEED,
              "min_seconds": MIN_SECONDS, "per_dataset": {}}
    for d, r in sorted(rows.items()):
        r = np.array(r)
        report["per_dataset"][d] = {
            "stretches": len(r), "seconds": float(r[:, 2].sum()),
            "at_start_mean_m": float(r[:, 0].mean()), "whole_stretch_mean_m": float(r[:, 1].mean()),
            "whole_stretch_within_2cm": float(np.mean(r[:, 1] <= 0.02))}
        print(f"{d}: {len(r)} stretches, {r[:, 2].sum():.0f} s: planted at the start {r[:, 0].mean() * 100:.1f} cm, "
              f"the whole stretch's mean {r[:, 1].mean() * 100:.1f} cm from the truth's feet")
    Path(out).write_text(json.dumps(report, indent=1) + "\n")
    print(out)
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 4:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(main(*sys.argv[1:]))
