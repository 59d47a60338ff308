"""`python3 -m geopose <command>`: prepare, inspect, train, ship, evaluate, ablation, export, golden, controller-prior, render, recording, variants."""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path


def _prepare(a):
    from .dataset import prepare, print_summary
    s = prepare(Path(a.data), Path(a.out), seed=a.seed, workers=a.workers, force=a.force, automap=a.automap)
    print_summary(s)
    if s["clips"] == 0:
        from .errors import EXIT_REFUSED
        print("prepare: no clip could be read", file=sys.stderr)
        return EXIT_REFUSED
    if a.split:
        from .dataset import Dataset
        ds = Dataset.load(Path(a.out))
        for name in a.split:
            print(f"  split {name}: " + "; ".join(f"{d} train {v['train']}, test {v['test']} frames"
                                                 for d, v in ds.split_frames(name).items()))
    return 0


def _inspect(a):
    from .errors import MocapError
    from .readers.automap import load_auto, report
    try:
        motion, mapping = load_auto(a.file)
    except MocapError as e:
        print(f"inspect: {e}", file=sys.stderr)
        return 2
    print(report(motion, mapping))


def _splits(a):
    from .splits import LISTS, write_lists
    for p in write_lists(Path(a.dataset), Path(a.data), Path(a.out) if a.out else LISTS, a.seed):
        print(p)
    return 0


def _train(a):
    from .train import TrainConfig, read_config, train
    cfg = read_config(Path(a.config)) if a.config else TrainConfig()
    for k in ("mode", "frame", "split", "iterations", "batch", "seed", "threads", "init", "max_clips",
              "val_every", "ckpt_every", "chunks"):
        v = getattr(a, k, None)
        if v is not None:
            setattr(cfg, k, v)
    try:
        cfg.__post_init__()
    except ValueError as e:
        raise SystemExit(f"train: {e}") from None
    r = train(Path(a.dataset), Path(a.out), cfg)
    print(f"trained {r['step']} iterations at {r['it_per_s']:.2f} it/s on {r['world_size']} process(es)")
    return 0


def _protocols(a):
    import sys
    from .evaluate import protocols_report
    path = protocols_report(Path(a.report), a.splits, Path(a.report) / "protocols.md",
                            a.command or "python3 -m geopose " + " ".join(sys.argv[1:]), a.note)
    print(path)
    return 0


def _evaluate(a):
    from .evaluate import main as evaluate_main
    return evaluate_main(a)


def _calibrate_sources(a):
    from .outputs import check_file
    from .source_calibration import TABLE, write
    print(write(Path(a.data), check_file(Path(a.out) if a.out else TABLE, "calibrate-sources: --out")))
    return 0


def _pelvis_pitch(a):
    from .source_calibration import pelvis_pitch_by_source
    if a.every < 1:
        raise SystemExit(f"pelvis-pitch: --every {a.every} must be >= 1")
    print(json.dumps(pelvis_pitch_by_source(Path(a.data), a.every), indent=1))
    return 0


def _smoothing_sweep(a):
    import itertools
    import sys as _sys
    from .dataset import Dataset
    from .evaluate import smoothing_sweep, sweep_report
    from .smoothing import Smoothing
    from .outputs import check_folder
    from .train import model_from_checkpoint, read_config
    # the ranges PipelineSettings.Validate accepts: a zero cutoff would freeze the pose
    for flag, values, lo in (("--min-cutoff", a.min_cutoff, 0.01), ("--beta", a.beta, 0.0),
                             ("--derivative-cutoff", a.derivative_cutoff, 0.01),
                             ("--input-min-cutoff", a.input_min_cutoff, 0.01), ("--input-beta", a.input_beta, 0.0),
                             ("--input-derivative-cutoff", a.input_derivative_cutoff, 0.01)):
        bad = [v for v in values if not lo <= v <= 100.0]
        if bad:
            raise SystemExit(f"smoothing-sweep: {flag} {bad[0]} is outside [{lo:g}, 100]")
    check_folder(Path(a.out).parent, "smoothing-sweep: --out's folder")
    read_config(Path(a.config))
    model_from_checkpoint(Path(a.model))
    grid = [Smoothing(*v) for v in itertools.product(a.min_cutoff, a.beta, a.derivative_cutoff)]
    inputs = [Smoothing(*v) for v in itertools.product(a.input_min_cutoff, a.input_beta, a.input_derivative_cutoff)]
    rows = smoothing_sweep(Dataset.load(Path(a.dataset)), Path(a.model), Path(a.config), grid, inputs)
    cmd = a.command or "python3 -m geopose " + " ".join(_sys.argv[1:])
    print(sweep_report(rows, Path(a.out), cmd))
    return 0


def _acceptance(a):
    from .acceptance import main as acceptance_main
    return acceptance_main(a)


def _ablation(a):
    import sys as _sys
    from .dataset import Dataset
    from .evaluate import ablation_report, read_train_log
    from .outputs import check_folder, plain_name
    from .train import model_from_checkpoint
    if a.name:
        plain_name(a.name, "ablation: --name")
    check_folder(Path(a.report), "ablation: --report")
    for ck in a.models:                # every network and log is checked before the first is scored
        model_from_checkpoint(Path(ck))
    for log in a.validation_only:
        read_train_log(Path(log))
    cmd = a.command or "python3 -m geopose " + " ".join(_sys.argv[1:])
    print(ablation_report(Dataset.load(Path(a.dataset)), a.models, a.split, Path(a.report), cmd, a.note, a.name,
                          [Path(p) for p in a.validation_only]))
    return 0


def _export(a):
    from .export import export_models
    paths = export_models(Path(a.checkpoint), Path(a.out), golden=Path(a.golden) if a.golden else None,
                          dataset=Path(a.dataset) if a.dataset else None)
    for p in paths:
        print(p)
    return 0


def _ship(a):
    from .outputs import check_file
    from .train import strip_checkpoint
    check_file(Path(a.out), "ship: --out")
    print(strip_checkpoint(Path(a.checkpoint), Path(a.out), Path(a.dataset) if a.dataset else None))
    return 0


def _golden(a):
    from .golden import write_frame_golden
    from .outputs import check_folder
    print(write_frame_golden(check_folder(Path(a.out), "golden: --out")))
    return 0


def _controller_prior(a):
    from .controller_prior import from_dataset
    print(from_dataset(Path(a.dataset), Path(a.out), a.split, Path(a.report) if a.report else None))
    return 0


def _render(a):
    from .render import render_clip
    for p in render_clip(Path(a.file), Path(a.out), frame=a.frame):
        print(p)
    return 0


def _lost(v):
    if not v:
        return None
    try:
        return float(v[0]), float(v[1]), v[2]
    except ValueError:
        raise SystemExit(f"recording: --lost AT SECONDS TRACKER: AT and SECONDS must be numbers, got {v[0]!r} {v[1]!r}")


def _variants(a):
    from .outputs import check_folder
    from .variants import write_variants
    if not Path(a.recording).is_file():
        raise SystemExit(f"variants: --recording {a.recording} is not a file")
    for name in write_variants(Path(a.recording), check_folder(Path(a.out), "variants: --out")):
        print(name)
    return 0


def _recording(a):
    from .recording import HeadsetOptions, write_recording
    headset = HeadsetOptions(eye_height=a.eye_height, floor_offset=a.floor_offset, time_jitter=a.time_jitter,
                             zero_first_frame=a.zero_first_frame,
                             time_step_back=tuple(a.time_step_back) if a.time_step_back else None,
                             grip_offset=tuple(a.grip_offset) if a.grip_offset else (0.0, 0.0),
                             lost=_lost(a.lost),
                             seed=a.seed, decimals=a.decimals, truth_positions=not a.no_truth_positions)
    warnings = []
    for p in write_recording(Path(a.file), Path(a.out), seconds=a.seconds, start=a.start, rate=a.rate,
                             model=Path(a.model) if a.model else None, name=a.name, headset=headset,
                             warnings=warnings, arms_from=Path(a.arms_from) if a.arms_from else None,
                             arms_start=a.arms_start):
        print(p)
    return _warned(warnings)


def _warned(warnings) -> int:
    """Print each warning as a WARNING line; EXIT_WARNING if there was one."""
    from .errors import EXIT_WARNING
    for w in warnings:
        print(f"WARNING: {w}", file=sys.stderr)
    return EXIT_WARNING if warnings else 0


def main(argv=None) -> int:
    from .splits import split_names
    p = argparse.ArgumentParser(prog="geopose", description="GeoPose Avatar training side")
    sub = p.add_subparsers(dest="cmd", required=True)
    s = sub.add_parser("prepare", help="mocap folder -> dataset (X, Y, splits)")
    s.add_argument("--data", required=True)
    s.add_argument("--out", required=True)
    s.add_argument("--seed", type=int, default=0)
    s.add_argument("--workers", type=int, default=None)
    s.add_argument("--force", action="store_true")
    s.add_argument("--automap", action="store_true",
                   help="map BVH files that fit no hand-written naming automatically (ReActIdle); "
                        "files a naming fits load as without it")
    s.add_argument("--split", action="append", choices=split_names(),
                   help="check a split (a committed list of splits/ too) against the data and print its frames per side")
    s.set_defaults(fn=_prepare)

    s = sub.add_parser("inspect", help="the skeleton mapping found for one BVH file: joints, height, units, "
                                       "rate and what had to be invented")
    s.add_argument("file")
    s.set_defaults(fn=_inspect)

    s = sub.add_parser("splits", help="write the split lists of splits/ from a prepared dataset (their one-time origin)")
    s.add_argument("--dataset", required=True)
    s.add_argument("--data", required=True, help="the mocap folder (its MANIFEST.tsv lists the trials not read yet)")
    s.add_argument("--out", help="default: Training~/splits")
    s.add_argument("--seed", type=int, default=0)
    s.set_defaults(fn=_splits)

    s = sub.add_parser("train", help="train the p-LSTM chain")
    s.add_argument("--dataset", required=True)
    s.add_argument("--out", required=True)
    s.add_argument("--config", help="JSON TrainConfig (command-line flags override it)")
    s.add_argument("--mode", choices=["windowed", "streaming"])
    s.add_argument("--frame", choices=["avatar", "head-world"])
    s.add_argument("--split", choices=split_names())
    for k in ("iterations", "batch", "seed", "threads", "max_clips", "val_every", "ckpt_every", "chunks"):
        s.add_argument("--" + k.replace("_", "-"), dest=k, type=int)
    s.add_argument("--init")
    s.set_defaults(fn=_train)

    s = sub.add_parser("evaluate", help="metrics, baselines and reports")
    from .evaluate import add_arguments
    add_arguments(s)
    s.set_defaults(fn=_evaluate)

    s = sub.add_parser("protocols", help="the test protocols' reports side by side (protocols.md)")
    s.add_argument("--report", required=True, help="the folder of the report-<protocol>.json files")
    s.add_argument("--splits", nargs="+", required=True, choices=split_names())
    s.add_argument("--command")
    s.add_argument("--note", default="")
    s.set_defaults(fn=_protocols)

    s = sub.add_parser("calibrate-sources", help="measure the per-naming corrections against ASF/AMC (source_calibration.json)")
    s.add_argument("--data", required=True)
    s.add_argument("--out", help="default: geopose/source_calibration.json")
    s.set_defaults(fn=_calibrate_sources)

    s = sub.add_parser("pelvis-pitch", help="median upright pelvis pitch of the CMU and HDM05 ASF/AMC clips")
    s.add_argument("--data", required=True)
    s.add_argument("--every", type=int, default=4, help="use every n-th clip of each dataset")
    s.set_defaults(fn=_pelvis_pitch)

    s = sub.add_parser("ablation", help="one table of several checkpoints (validation and streaming test metrics)")
    s.add_argument("--dataset", required=True)
    s.add_argument("--models", nargs="+", required=True, help="checkpoints, in the order of the table")
    s.add_argument("--split", default="heldout", choices=split_names())
    s.add_argument("--report", required=True)
    s.add_argument("--command")
    s.add_argument("--note", default="")
    s.add_argument("--name", default="", help="report file name without .md (default ablation-<split>)")
    s.add_argument("--validation-only", nargs="+", default=[], metavar="TRAIN_LOG",
                   help="train-log.json of recipes tried and not chosen: validation columns only, never scored on test")
    s.set_defaults(fn=_ablation)

    s = sub.add_parser("smoothing-sweep", help="one-euro settings of the input and output filters on the validation runs, with and without tracker noise")
    s.add_argument("--dataset", required=True)
    s.add_argument("--model", required=True)
    s.add_argument("--config", required=True, help="the model's training config (its validation runs)")
    s.add_argument("--min-cutoff", type=float, nargs="+", default=[4.0])
    s.add_argument("--beta", type=float, nargs="+", default=[0.7])
    s.add_argument("--derivative-cutoff", type=float, nargs="+", default=[1.0])
    s.add_argument("--input-min-cutoff", type=float, nargs="*", default=[],
                   help="input filter settings (the grid of the three; none: raw trackers only)")
    s.add_argument("--input-beta", type=float, nargs="+", default=[0.7])
    s.add_argument("--input-derivative-cutoff", type=float, nargs="+", default=[1.0])
    s.add_argument("--out", required=True, help="the table (.md)")
    s.add_argument("--command")
    s.set_defaults(fn=_smoothing_sweep)

    s = sub.add_parser("acceptance", help="table of the runtime's bounds on the headset-like replays, per candidate")
    s.add_argument("--runs", required=True, help="folder of <candidate>/<recording>/summary.json")
    s.add_argument("--out", required=True, help="Markdown file to write")
    s.add_argument("--command")
    s.set_defaults(fn=_acceptance)

    s = sub.add_parser("export", help="checkpoint -> windowed + streaming ONNX (+ golden pairs)")
    s.add_argument("--checkpoint", required=True)
    s.add_argument("--out", required=True)
    s.add_argument("--golden", help="folder for golden-model.json")
    s.add_argument("--dataset", help="prepared dataset of a checkpoint that does not record its training eye height")
    s.set_defaults(fn=_export)

    s = sub.add_parser("ship", help="checkpoint -> model-only checkpoint (no optimizer) for committing")
    s.add_argument("--checkpoint", required=True)
    s.add_argument("--out", required=True)
    s.add_argument("--dataset", help="prepared dataset the checkpoint was trained on: recorded in it (the "
                                     "training eye height export writes into the models)")
    s.set_defaults(fn=_ship)

    s = sub.add_parser("golden", help="write golden-frame.json for the C# tests")
    s.add_argument("--out", required=True)
    s.set_defaults(fn=_golden)

    s = sub.add_parser("controller-prior", help="the training trackers' hand rotations by hand position (geopose-controller-prior.csv)")
    s.add_argument("--dataset", required=True, help="a prepared dataset (prepare --out)")
    s.add_argument("--out", required=True, help="file or folder (Runtime/Models)")
    s.add_argument("--split", default="heldout", choices=("heldout", "paper"), help="its train side is used")
    s.add_argument("--report", help="JSON of the hanging hands and the estimate's error on the test side")
    s.set_defaults(fn=_controller_prior)

    s = sub.add_parser("render", help="PNG of one clip's frame: skeleton, trackers, avatar frame")
    s.add_argument("--file", required=True)
    s.add_argument("--out", required=True)
    s.add_argument("--frame", type=int, default=60)
    s.set_defaults(fn=_render)

    s = sub.add_parser("variants", help="a real tracker CSV again as other setups would record it (variants.py)")
    s.add_argument("--recording", required=True, help="tracker CSV (.csv or .csv.gz)")
    s.add_argument("--out", required=True, help="folder for NAME.csv of each variant")
    s.set_defaults(fn=_variants)

    s = sub.add_parser("recording", help="tracker CSV (+ ground truth) from a mocap clip")
    s.add_argument("--file", required=True)
    s.add_argument("--out", required=True)
    s.add_argument("--seconds", type=float, default=10.0)
    s.add_argument("--start", type=float, default=0.0)
    s.add_argument("--rate", type=float, default=60.0, help="rate of the recording (Hz); 60 = exact model ticks")
    s.add_argument("--model", help="checkpoint whose metrics on this recording go into the truth file")
    s.add_argument("--name", default="replay")
    s.add_argument("--eye-height", type=float, help="scale the clip to a player of this standing eye height (m)")
    s.add_argument("--floor-offset", type=float, default=0.0,
                   help="the tracking floor lies this far below the real one (m): every height reads this much higher")
    s.add_argument("--time-jitter", type=float, default=0.0, help="move each stamp by up to +- this (s); poses follow")
    s.add_argument("--zero-first-frame", action="store_true", help="first row: every device at the origin, identity")
    s.add_argument("--time-step-back", type=float, nargs=2, metavar=("AT", "BY"),
                   help="from AT seconds on, the clock reads BY seconds early (a backwards step)")
    s.add_argument("--grip-offset", type=float, nargs=2, metavar=("CM", "DEG"),
                   help="controllers held CM off the wrist and tilted DEG about their x axis")
    s.add_argument("--lost", nargs=3, metavar=("AT", "SECONDS", "TRACKER"),
                   help="tracking lost (tracked = 0, pose frozen) for TRACKER: head, left, right, controllers, all")
    s.add_argument("--seed", type=int, default=0, help="seed of the time jitter")
    s.add_argument("--decimals", type=int, default=6, help="decimals of positions and quaternions in the CSV")
    s.add_argument("--no-truth-positions", action="store_true",
                   help="truth file without per-frame positions (only the recording's facts; small)")
    s.add_argument("--arms-from", metavar="CLIP", help="the arms (collars to wrists) of this clip over the body of --file")
    s.add_argument("--arms-start", type=float, default=0.0, help="seconds into --arms-from where its arms start")
    s.set_defaults(fn=_recording)

    a = p.parse_args(argv)
    return a.fn(a)


def run(argv=None) -> int:
    """main() as a process: a refusal (SystemExit with a message, a MocapError) prints its message
    without a traceback and exits EXIT_REFUSED; any other exception is a bug, EXIT_INTERNAL with
    its traceback."""
    import traceback
    from .errors import EXIT_INTERNAL, EXIT_REFUSED, MocapError
    try:
        return main(argv)
    except SystemExit as e:
        if isinstance(e.code, str):
            print(e.code, file=sys.stderr)
            return EXIT_REFUSED
        raise
    except MocapError as e:
        print(e, file=sys.stderr)
        return EXIT_REFUSED
    except Exception:
        traceback.print_exc()
        print("geopose: internal error (the traceback above is a bug: please report it)", file=sys.stderr)
        return EXIT_INTERNAL


if __name__ == "__main__":
    sys.exit(run())
