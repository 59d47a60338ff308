# GeoPose Avatar — developer commands. `make test` and `make demo` install what they need first.
SHELL := /bin/bash
PY ?= /usr/bin/python3
DATA ?= ../shared/mocap
BUILD ?= build
PKG := Packages/com.geopose.avatar
# absolute, so that several $(GEOPOSE) in one recipe line (a for loop) each find it
TRAIN_DIR := $(abspath $(PKG))/Training~
GEOPOSE := cd "$(TRAIN_DIR)" && OMP_NUM_THREADS=$${OMP_NUM_THREADS:-$$(nproc)} $(PY) -m geopose
ABS_DATA = $(abspath $(DATA))
ABS_BUILD = $(abspath $(BUILD))
DEB_PACKAGES := python3-torch python3-onnx python3-numpy python3-pytest python3-tqdm python3-matplotlib libopenblas0-pthread

.PHONY: candidates cross-dataset driver-report bench-driver setup setup-python setup-dotnet setup-npm setup-viewer setup-mono bench-mono docs test-docs test test-python test-python-slow test-dotnet test-viewer demo prepare train ship train-baselines evaluate bench bench-quick golden headset-recordings headset-acceptance controller-prior arms-over-standing arms-composition recordings smoothing-sweep dataset-shares heading-history stance-reach

setup: setup-python setup-dotnet setup-viewer

setup-python:
	@missing=$$(for p in $(DEB_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "installing Debian packages: $$missing"; \
	  SUDO=$$([ "$$(id -u)" = 0 ] || echo sudo); \
	  $$SUDO apt-get update -q && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -q $$missing; \
	fi

setup-dotnet:
	@command -v dotnet >/dev/null || { echo "the .NET SDK 10 is required (every project targets net10.0): https://dot.net"; exit 1; }
	dotnet restore dotnet/GeoPose.sln -v q

test: setup
	$(MAKE) test-python
	$(MAKE) test-dotnet
	$(MAKE) test-viewer
	$(MAKE) test-docs

# Numbers in README and Documentation~ come from the commands that measure them (tools/docs.py):
# `make docs` rewrites every measured span from its source, `test-docs` fails on a stale one.
docs:
	$(PY) tools/docs.py

test-docs:
	$(PY) tools/docs.py --check
	$(PY) -m pytest -q -p no:cacheprovider tools/test_docs.py

test-python:
	cd "$(TRAIN_DIR)" && GEOPOSE_DATA="$(ABS_DATA)" $(PY) -m pytest -q -p no:cacheprovider tests

# the tests marked slow too: every shared BVH against its hand table, every ReActIdle file (minutes)
test-python-slow:
	cd "$(TRAIN_DIR)" && GEOPOSE_DATA="$(ABS_DATA)" $(PY) -m pytest -q -s -p no:cacheprovider tests --slow -m slow

test-dotnet:
	dotnet test dotnet/GeoPose.sln -c Release --no-restore -v q --logger "console;verbosity=minimal"
	# the managed backend, its kernels and maths again as Unity runs them: Runtime/Core built for
	# netstandard2.1 (no .NET 9 FMA branches), no AVX2, 4-lane vectors
	DOTNET_EnableAVX2=0 dotnet test dotnet/GeoPose.Core.Tests.Portable -c Release -v q --filter "FullyQualifiedName~ManagedPoseModel|FullyQualifiedName~PackedLinear|FullyQualifiedName~MathTests" --logger "console;verbosity=normal"

# viewer.html's three.js: npm ci into dotnet/GeoPose.Viewer/node_modules (git-ignored), again
# whenever package-lock.json is newer than the install
VIEWER := dotnet/GeoPose.Viewer
setup-npm:
	@command -v npm >/dev/null || { echo "installing Debian packages: nodejs npm"; SUDO=$$([ "$$(id -u)" = 0 ] || echo sudo); \
	  $$SUDO apt-get update -q && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -q nodejs npm; }
	@if [ ! -f $(VIEWER)/node_modules/.package-lock.json ] || [ $(VIEWER)/package-lock.json -nt $(VIEWER)/node_modules/.package-lock.json ]; then \
	  cd $(VIEWER) && npm ci --no-audit --no-fund; fi

# the browser the viewer's test drives
setup-viewer: setup-npm
	@dpkg -s chromium >/dev/null 2>&1 || { echo "installing Debian packages: chromium"; SUDO=$$([ "$$(id -u)" = 0 ] || echo sudo); \
	  $$SUDO apt-get update -q && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -q chromium; }

# viewer.html in headless Chromium: the demo and the real recording (required under CI=true)
# replayed, then dotnet/GeoPose.Viewer/test/viewer-test.mjs on both pages. VIEWER_TEST_ARGS=--update-reference
# rewrites the reference screenshot (the picture in the README and the manual).
REAL_RECORDING ?= ../shared/recordings/beatsaber-quest2.csv.gz
VIEWER_OUT = $(ABS_BUILD)/test-viewer
VIEWER_REFERENCE = $(abspath $(PKG))/Documentation~/images/replay-viewer.png
REPLAY_DLL = dotnet/GeoPose.Demo/bin/Release/net10.0/GeoPose.Demo.dll
REPLAY_QUICK = --no-compare --no-pictures --no-warmup --quiet
test-viewer: setup-dotnet setup-viewer
	dotnet build dotnet/GeoPose.Demo -c Release -v q --no-restore
	mkdir -p "$(VIEWER_OUT)"
	set -o pipefail; dotnet $(REPLAY_DLL) --out "$(VIEWER_OUT)/demo" $(REPLAY_QUICK) | tee "$(VIEWER_OUT)/demo.log"
	set -o pipefail; if [ -f "$(REAL_RECORDING)" ]; then \
	  dotnet $(REPLAY_DLL) replay "$(REAL_RECORDING)" --out "$(VIEWER_OUT)/real" $(REPLAY_QUICK) | tee "$(VIEWER_OUT)/real.log"; \
	else rm -rf "$(VIEWER_OUT)/real"; fi
	cd $(VIEWER) && node test/viewer-test.mjs --demo "$(VIEWER_OUT)/demo" --real "$(VIEWER_OUT)/real" --reference "$(VIEWER_REFERENCE)" $(VIEWER_TEST_ARGS)

# The page of a 10-minute 90 Hz replay (the real recording played twice over, cut at 600 s) and its size
prepare: setup-python
	$(GEOPOSE) prepare --data "$(ABS_DATA)" --out "$(ABS_BUILD)/dataset"
	$(GEOPOSE) prepare --data "$(ABS_DATA)" --out "$(DATASET_ALL)" --automap

# .NET only: the replay runs the shipped models in C#, no Python or torch needed.
demo: setup-dotnet setup-npm
	dotnet run --project dotnet/GeoPose.Demo -c Release -- --out "$(ABS_BUILD)/demo"

# Two prepared datasets: build/dataset reads the three hand-written namings (CMU, HDM05: the
# held-out-trial and paper splits of the earlier networks are prepare's draws over it), and
# build/dataset-all reads ReActIdle too (--automap), for the committed protocol lists.
DATASET_ALL = $(ABS_BUILD)/dataset-all

# The shipped network: configs/geopose.json (X with the heading history, ReActIdle drawn for a fifth of
# the sequences) on the `shipped` split of all three datasets (no trial
# of held-out people or of strict held-out trials is trained on), the checkpoint chosen on
# validation (best.pt); then export both graphs, the weights and the golden pairs, and the replay
# recording of a test-side trial. Resumes from build/train/geopose/checkpoint.pt after a stop.
# About two hours on one core of this 2-core machine. Its baseline (b): head-world-shipped.
TRAINED = $(ABS_BUILD)/train
SHIP_CKPT = $(abspath checkpoints)
DEMO_CLIP = cmu/bvh-cgspeed/09/09_12.bvh.gz
train: setup-python prepare
	$(GEOPOSE) train --dataset "$(DATASET_ALL)" --out "$(TRAINED)/geopose" --config configs/geopose.json
	$(GEOPOSE) train --dataset "$(DATASET_ALL)" --out "$(TRAINED)/head-world-shipped" --config configs/head-world-shipped.json
	$(GEOPOSE) ship --checkpoint "$(TRAINED)/head-world-shipped/best.pt" --out "$(SHIP_CKPT)/head-world-shipped.pt" --dataset "$(DATASET_ALL)"
	$(MAKE) ship

ship: setup-python
	$(GEOPOSE) ship --checkpoint "$(TRAINED)/geopose/best.pt" --out "$(SHIP_CKPT)/geopose.pt" --dataset "$(DATASET_ALL)"
	$(GEOPOSE) export --checkpoint "$(SHIP_CKPT)/geopose.pt" --out "$(abspath $(PKG))/Runtime/Models" --golden "$(abspath $(PKG))/Tests/Data~"
	$(GEOPOSE) recording --file "$(ABS_DATA)/$(DEMO_CLIP)" --seconds 8.2 --model "$(SHIP_CKPT)/geopose.pt" --out "$(abspath $(PKG))/Tests/Data~"
	$(GEOPOSE) recording --file "$(ABS_DATA)/cmu/bvh-cgspeed-3dsmax/131_01.bvh.gz" --seconds 8.2 --model "$(SHIP_CKPT)/geopose.pt" --name train-clip --out "$(abspath $(PKG))/Tests/Data~"

# The comparison networks of the evaluation, each resumable like `make train`:
# - the previous shipped network (heldout: grip offsets and tracker noise on CMU + HDM05's held-out
#   trial split, configs/heldout.json), and at its budget (3100 x 256) on that split: the recipe with all five augmentations
#   (augmented), the one without any (no-augmentation), and no-augmentation on head-relative world
#   inputs (head-world: baseline b);
# - the paper protocol: the augmented recipe on the paper's random split (paper-protocol);
# - the equal-budget ladder of configs/ablation/ (600 x 128): each numbered step adds one change to
#   the one before; the 1-<name> rows add a single augmentation to row 1.
RECIPES = heldout augmented no-augmentation head-world paper-protocol
ABLATIONS = 0-first-recipe 1-sampler-and-loss 1-mirror 1-scale 1-warp 1-grip 1-noise 1-weight-decay 2-augmentation 2-augmentation-head-world
train-baselines: setup-python prepare
	for n in $(RECIPES); do \
	  $(GEOPOSE) train --dataset "$(ABS_BUILD)/dataset" --out "$(TRAINED)/$$n" --config configs/$$n.json && \
	  $(GEOPOSE) ship --checkpoint "$(TRAINED)/$$n/best.pt" --out "$(SHIP_CKPT)/$$n.pt" || exit 1; done
	for n in $(ABLATIONS); do \
	  $(GEOPOSE) train --dataset "$(ABS_BUILD)/dataset" --out "$(TRAINED)/ablation/$$n" --config configs/ablation/$$n.json && \
	  $(GEOPOSE) ship --checkpoint "$(TRAINED)/ablation/$$n/best.pt" --out "$(SHIP_CKPT)/ablation/$$n.pt" || exit 1; done

# The evaluation reports in Documentation~/evaluation (uses the committed checkpoints).
REPORT = $(abspath $(PKG))/Documentation~/evaluation
NOTE_PEOPLE = The shipped network (checkpoints/geopose.pt, configs/geopose.json) on held-out people: whole CMU subjects, HDM05 actors and ReActIdle persons that appear in no training or validation trial (splits/people.tsv; the shipped split, splits/shipped.tsv, also leaves out the strict held-out trials). It reads the 27 tracker columns in the avatar frame and the heading history (the sin, cos of the angle from the heading to its exponential average over 0.5 s and over 2 s, features.heading_history). It trained on CMU, HDM05 and ReActIdle (ReActIdle drawn for a fifth of the training sequences) with grip offsets 2 cm / 5 deg, tracker noise 3 mm / 1 deg and the arm composition (a quarter of the sequences carry the arms of another clip over a standing body), batches of 256; its checkpoint was chosen on validation (5 percent of the train-side trials). Baseline (b): the same network on head-relative world inputs without augmentation, the same data and budget (checkpoints/head-world-shipped.pt). The -smoothed rows are the streaming networks as the runtime's defaults smooth them: its one-euro filter on the trackers they read, then on the decoded pose; -output-smoothed: the output filter alone; -noisy: trackers with 5 mm / 1 deg white noise per frame, 2 frames late (evaluate.Noise); -turned: each clip in a tracking space turned about the vertical by an angle drawn per clip (evaluate.world_turn), as a headset's tracking space faces wherever it was started, where a capture room has a front that most of its takes face.
NOTE_TRIALS = The shipped network and its baseline as in report-people.md, on strict held-out trials: CMU trials as the held-out split draws them and every repetition of an HDM05 actor x motion on one side (splits/trials-strict.tsv); none of them was trained on. Their people are in training except for 3 of the 66 trials, whose people are held out too.
NOTE_PROTOCOLS = Streaming. Held-out people and held-out trials: the shipped network (checkpoints/geopose.pt) and its two baselines, the same network on both, no test trial of either trained on (evaluate refuses one that was). Cross-dataset: the shipped recipe and its baseline (b) trained on CMU and ReActIdle only (checkpoints/geopose-cross-dataset.pt, checkpoints/head-world-cross-dataset.pt; make cross-dataset), scored on every HDM05 clip. baseline-head-world-streaming-turned: baseline (b) with each clip in a tracking space turned about the vertical (evaluate.world_turn); the avatar frame does not see the turn, so the network's rows hold for it.
NOTE_CROSS = The cross-dataset protocol: configs/geopose-cross-dataset.json, the shipped recipe (the heading history over 0.5 and 2 s, ReActIdle drawn for a fifth of the sequences, grip offsets 2 cm / 5 deg, tracker noise 3 mm / 1 deg, the arm composition, 3100 iterations of 256) trained on CMU and ReActIdle only (splits/cross-dataset.tsv; its checkpoint chosen on validation, 5 percent of the train-side trials), scored on every HDM05 clip: actors, motions and a lab it never saw. Baseline (b): configs/head-world-cross-dataset.json, the same data and budget on head-relative world inputs without augmentation. The -smoothed, -output-smoothed, -noisy and -turned rows as in report-people.md.
NOTE_HELDOUT = The previous shipped network (checkpoints/heldout.pt, configs/heldout.json: trained for 3100 iterations of 256 sequences with grip offsets and tracker noise; the checkpoint of step 1600 had the best validation score among the candidates that kept the runtime's bounds at the time, see recipes-heldout.md) on held-out trials of CMU and HDM05: 90/10 by trial within each dataset (seed 0), so no test trial was seen in training or in checkpoint selection (validation uses 5 percent of the train-side trials). Baseline (b): the same network and budget on head-relative world inputs, trained without augmentation (checkpoints/head-world.pt, configs/head-world.json, checkpoint of step 3000 chosen on validation). The -smoothed rows are the streaming networks as the runtime's defaults smooth them (its one-euro filter on the trackers they read, then on the decoded pose; -output-smoothed: the output filter alone). The -noisy rows feed the streaming networks trackers with 5 mm / 1 deg white noise per frame, 2 frames late, the avatar frame taken from those trackers as the runtime does, scored against the un-noised truth (evaluate.Noise). The -turned rows: each clip in a tracking space turned about the vertical (evaluate.world_turn).
NOTE_PAPER = The paper protocol: configs/paper-protocol.json, the augmented recipe (configs/augmented.json: all five augmentations, which the shipped recipe narrows to grip offsets and tracker noise), trained for 3100 iterations of 256 on the train side of a random 90/10 split of 2-second chunks (seed 0), so test chunks have neighbours from the same take in training; the checkpoint of step 3100 was chosen on validation. Baseline (b): checkpoints/paper-head-world.pt (the first recipe, 600 iterations of 128, so about a tenth of the budget). The other rows as in report-people.md.
NOTE_RECIPES = The candidate recipes at the shipped budget (3100 iterations of 256 on the held-out split), each checkpoint chosen on validation; all sample every training frame and use the balanced loss. heldout (the network shipped before the all-data one): grip offsets 2 cm / 5 deg and tracker noise 3 mm / 1 deg, the two augmentations that helped alone at the ablation budget. augmented: all five (plus mirroring, body scale 0.85-1.2, time warp 0.8-1.25). no-augmentation: none. head-world: no-augmentation on head-relative world inputs (baseline b; the runtime has no such input path). It was chosen as the avatar-frame candidate with the best validation score among those that kept the runtime's bounds on the headset-like replays with the avatar driver of the time (no-augmentation, better on validation than augmented, left the eyes more than 1 cm from the HMD on several of them); with today's driver every candidate keeps them (headset-acceptance.md). The test columns played no part in the choice.
NOTE_ABLATION = Each numbered row adds changes to the row above, all at 600 iterations of batch 128 on the held-out split, checkpoint chosen on validation. 0: the first recipe (sequences only from runs of 4 x 35 frames, the paper's lambdas l4 = 0.01). 1: sequences from any window to the end of their run, and the balanced loss (l4 = 0.15). 1-mirror, 1-scale, 1-warp, 1-grip, 1-noise: row 1 plus that one augmentation (mirroring; body scale 0.85-1.2; time warp 0.8-1.25; grip offsets 2 cm / 5 deg; tracker noise 3 mm / 1 deg). 1-weight-decay: row 1 with Adam weight decay 1e-4 (the only regulariser tried). 2: row 1 plus all five augmentations (the augmented recipe). 2-head-world: row 2 on head-relative world inputs.
# The runtime's one-euro settings, of the input filter (on the trackers the network reads) and of
# the output filter, on the shipped network's validation runs, clean and under tracker noise.
smoothing-sweep: setup-python prepare
	$(GEOPOSE) smoothing-sweep --dataset "$(DATASET_ALL)" --model "$(SHIP_CKPT)/geopose.pt" --config configs/geopose.json --min-cutoff 4 2 1.5 1 --beta 0.7 3 5 --derivative-cutoff 1 --input-min-cutoff 0.5 1 2 4 --input-beta 3 5 10 --input-derivative-cutoff 1 --out "$(REPORT)/smoothing-validation.md" --command "make smoothing-sweep"

evaluate: setup-python prepare
	$(GEOPOSE) evaluate --dataset "$(DATASET_ALL)" --model "$(SHIP_CKPT)/geopose.pt" --head-world "$(SHIP_CKPT)/head-world-shipped.pt" --split people --report "$(REPORT)" --command "make evaluate" --note "$(NOTE_PEOPLE)"
	$(GEOPOSE) evaluate --dataset "$(DATASET_ALL)" --model "$(SHIP_CKPT)/geopose.pt" --head-world "$(SHIP_CKPT)/head-world-shipped.pt" --split trials-strict --report "$(REPORT)" --command "make evaluate" --note "$(NOTE_TRIALS)"
	$(GEOPOSE) protocols --report "$(REPORT)" --splits people trials-strict cross-dataset --command "make evaluate; make cross-dataset" --note "$(NOTE_PROTOCOLS)"
	$(GEOPOSE) evaluate --dataset "$(ABS_BUILD)/dataset" --model "$(SHIP_CKPT)/heldout.pt" --head-world "$(SHIP_CKPT)/head-world.pt" --split heldout --report "$(REPORT)" --command "make evaluate" --note "$(NOTE_HELDOUT)"
	$(GEOPOSE) evaluate --dataset "$(ABS_BUILD)/dataset" --model "$(SHIP_CKPT)/paper-protocol.pt" --head-world "$(SHIP_CKPT)/paper-head-world.pt" --split paper --report "$(REPORT)" --command "make evaluate" --note "$(NOTE_PAPER)"
	$(GEOPOSE) ablation --dataset "$(ABS_BUILD)/dataset" --split heldout --report "$(REPORT)" --name recipes-heldout --command "make evaluate" --note "$(NOTE_RECIPES)" --models $(foreach n,$(filter-out paper-protocol,$(RECIPES)),"$(SHIP_CKPT)/$(n).pt")
	$(GEOPOSE) ablation --dataset "$(ABS_BUILD)/dataset" --split heldout --report "$(REPORT)" --command "make evaluate" --note "$(NOTE_ABLATION)" --models $(foreach n,$(ABLATIONS),"$(SHIP_CKPT)/ablation/$(n).pt")

# The cross-dataset protocol: the shipped recipe and its baseline (b) trained on everything but
# HDM05 (splits/cross-dataset.tsv), scored on HDM05 (report-cross-dataset.md). About three hours
# on one core of this 2-core machine (the two trainings can run side by side, one core each).
CROSS = geopose-cross-dataset head-world-cross-dataset
cross-dataset: setup-python prepare
	for n in $(CROSS); do \
	  $(GEOPOSE) train --dataset "$(DATASET_ALL)" --out "$(TRAINED)/$$n" --config configs/$$n.json && \
	  $(GEOPOSE) ship --checkpoint "$(TRAINED)/$$n/best.pt" --out "$(SHIP_CKPT)/$$n.pt" --dataset "$(DATASET_ALL)" || exit 1; done
	$(GEOPOSE) evaluate --dataset "$(DATASET_ALL)" --model "$(SHIP_CKPT)/geopose-cross-dataset.pt" --head-world "$(SHIP_CKPT)/head-world-cross-dataset.pt" --split cross-dataset --report "$(REPORT)" --command "make cross-dataset" --note "$(NOTE_CROSS)"
	$(GEOPOSE) protocols --report "$(REPORT)" --splits people trials-strict cross-dataset --command "make evaluate; make cross-dataset" --note "$(NOTE_PROTOCOLS)"

# The recipe before the heading history (configs/geopose-tracker-only.json, the network shipped before
# this one) with ReActIdle drawn for a fifth of the training sequences instead of its share of the
# frames (about two fifths), against it (Documentation~/evaluation/dataset-shares-*.md).
NOTE_SHARES = Both rows: the tracker-only recipe (configs/geopose-tracker-only.json: 3100 iterations of 256 on the shipped split, X the 27 tracker columns, grip offsets, tracker noise and the arm composition; the network shipped before the heading history), each checkpoint chosen on validation (the same validation runs for both). geopose-tracker-only: every training sequence drawn uniformly over the training frames, so ReActIdle's idle standing starts about two fifths of them. geopose-reactidle-fifth: configs/geopose-reactidle-fifth.json, the same with dataset_shares {ReActIdle: 0.2}. One seed each.
dataset-shares: setup-python prepare
	for n in geopose-tracker-only geopose-reactidle-fifth; do \
	  $(GEOPOSE) train --dataset "$(DATASET_ALL)" --out "$(TRAINED)/$$n" --config configs/$$n.json && \
	  $(GEOPOSE) ship --checkpoint "$(TRAINED)/$$n/best.pt" --out "$(SHIP_CKPT)/$$n.pt" --dataset "$(DATASET_ALL)" || exit 1; done
	for s in people trials-strict; do \
	  $(GEOPOSE) ablation --dataset "$(DATASET_ALL)" --split $$s --report "$(REPORT)" --name dataset-shares-$$s --command "make dataset-shares" --note "$(NOTE_SHARES)" --models "$(SHIP_CKPT)/geopose-tracker-only.pt" "$(SHIP_CKPT)/geopose-reactidle-fifth.pt" || exit 1; done

# How near a standing player's planted feet the network's feet can stand on people it never saw
# (Documentation~/evaluation/stance-reach.json, Documentation~/avatar-driver.md "Stance").
stance-reach: setup-python prepare
	OMP_NUM_THREADS=$${OMP_NUM_THREADS:-$$(nproc)} $(PY) tools/stance_reach.py "$(DATASET_ALL)" "$(SHIP_CKPT)/geopose.pt" "$(REPORT)/stance-reach.json"
	$(PY) tools/docs.py

# The heading history (Documentation~/evaluation/heading-history-*.md): the tracker-only recipe, that
# with X also carrying where the head has been facing over 0.5 and 2 s (features.heading_history), and
# the shipped network (that with ReActIdle drawn for a fifth); the same on the cross-dataset split.
# The shipped pair comes from `make train` and `make cross-dataset`, the tracker-only one from
# `make dataset-shares`.
NOTE_HISTORY = All rows: 3100 iterations of 256 on the shipped split with grip offsets, tracker noise and the arm composition, each checkpoint chosen on validation (the same validation runs for all). geopose-tracker-only: configs/geopose-tracker-only.json, X the 27 tracker columns in the avatar frame (the network shipped before this one). geopose-heading-history: configs/geopose-heading-history.json, X with 4 more columns, the (sin, cos) of the angle from the heading to its exponential average over 0.5 s and over 2 s (features.heading_history). geopose: the shipped network (configs/geopose.json), that with ReActIdle drawn for a fifth of the training sequences (as configs/geopose-reactidle-fifth.json). One seed each.
NOTE_HISTORY_CROSS = All rows: the recipes of heading-history-people.md trained without HDM05 (the cross-dataset protocol's split), each checkpoint chosen on validation, scored on HDM05. geopose-tracker-only-cross-dataset: configs/geopose-tracker-only-cross-dataset.json. geopose-heading-history-cross-dataset: configs/geopose-heading-history-cross-dataset.json. geopose-cross-dataset: the network of report-cross-dataset.md (configs/geopose-cross-dataset.json, the shipped recipe). One seed each.
HISTORY_RUNS = geopose-heading-history geopose-heading-history-cross-dataset geopose-tracker-only-cross-dataset
heading-history: setup-python prepare
	for n in $(HISTORY_RUNS); do \
	  $(GEOPOSE) train --dataset "$(DATASET_ALL)" --out "$(TRAINED)/$$n" --config configs/$$n.json && \
	  $(GEOPOSE) ship --checkpoint "$(TRAINED)/$$n/best.pt" --out "$(SHIP_CKPT)/$$n.pt" --dataset "$(DATASET_ALL)" || exit 1; done
	for s in people trials-strict; do \
	  $(GEOPOSE) ablation --dataset "$(DATASET_ALL)" --split $$s --report "$(REPORT)" --name heading-history-$$s --command "make heading-history" --note "$(NOTE_HISTORY)" --models "$(SHIP_CKPT)/geopose-tracker-only.pt" "$(SHIP_CKPT)/geopose-heading-history.pt" "$(SHIP_CKPT)/geopose.pt" || exit 1; done
	$(GEOPOSE) ablation --dataset "$(DATASET_ALL)" --split cross-dataset --report "$(REPORT)" --name heading-history-cross-dataset --command "make heading-history" --note "$(NOTE_HISTORY_CROSS)" --models "$(SHIP_CKPT)/geopose-tracker-only-cross-dataset.pt" "$(SHIP_CKPT)/geopose-heading-history-cross-dataset.pt" "$(SHIP_CKPT)/geopose-cross-dataset.pt"

# Recipes tried against the shipped ones on validation (Documentation~/evaluation/candidates-*.md):
# each trained at the shipped budget from configs/candidates/, its train log kept in
# checkpoints/validation-only/ (the runs that were stopped early say so there). The tables score the
# shipped networks and the finalist (the candidate that validated best, and its cross-dataset twin) on
# the test side, the rest on validation only.
NOTE_CANDIDATES = The shipped network (configs/geopose.json) and the recipes tried against it on validation at the same budget (3100 iterations of 256 on the shipped split), from configs/candidates/: geopose-fast-decay, the learning rate times 0.8 every 300 iterations instead of 0.99 (a tenth at the end) and twice the weight on the pelvis rotation (l2 2); geopose-heading-history-8s, the heading history over 0.5, 2 and 8 s; geopose-average, weight averaging from step 1500 (TrainConfig.average_from; its single steps repeat the shipped run's, so its best single step is the shipped network); geopose-dropout-0.1 and -0.2, dropout on each unit's LSTM output while training (TrainConfig.dropout). Each row is the network its run selected on validation. geopose-dropout-0.1 validated best, so it is the finalist and is scored on the test side beside the shipped network (checkpoints/geopose-dropout-0.1.pt); the rows without test columns were never scored there. One seed each.
NOTE_CANDIDATES_CROSS = The shipped cross-dataset network (configs/geopose-cross-dataset.json, trained without HDM05, scored on HDM05) and the same recipes as candidates-people.md tried against it on validation, without HDM05 (configs/candidates/): geopose-fast-decay-cross-dataset, geopose-average-cross-dataset and geopose-dropout-0.1-cross-dataset, the finalist's twin, scored on the test side beside it (checkpoints/geopose-dropout-0.1-cross-dataset.pt); the rows without test columns were never scored there. One seed each.
CANDIDATES = geopose-fast-decay geopose-heading-history-8s geopose-average geopose-dropout-0.1 geopose-dropout-0.2
CANDIDATES_CROSS = geopose-fast-decay-cross-dataset geopose-average-cross-dataset geopose-dropout-0.1-cross-dataset
FINALIST = geopose-dropout-0.1
candidates: setup-python prepare
	mkdir -p "$(SHIP_CKPT)/validation-only"
	for n in $(CANDIDATES) $(CANDIDATES_CROSS); do \
	  $(GEOPOSE) train --dataset "$(DATASET_ALL)" --out "$(TRAINED)/$$n" --config configs/candidates/$$n.json && \
	  cp "$(TRAINED)/$$n/train-log.json" "$(SHIP_CKPT)/validation-only/$$n.json" || exit 1; done
	for n in $(FINALIST) $(FINALIST)-cross-dataset; do \
	  $(GEOPOSE) ship --checkpoint "$(TRAINED)/$$n/best.pt" --out "$(SHIP_CKPT)/$$n.pt" --dataset "$(DATASET_ALL)" || exit 1; done
	$(GEOPOSE) ablation --dataset "$(DATASET_ALL)" --split people --report "$(REPORT)" --name candidates-people --command "make candidates" --note "$(NOTE_CANDIDATES)" --models "$(SHIP_CKPT)/geopose.pt" "$(SHIP_CKPT)/$(FINALIST).pt" --validation-only $(foreach n,$(filter-out $(FINALIST),$(CANDIDATES)),"$(SHIP_CKPT)/validation-only/$(n).json")
	$(GEOPOSE) ablation --dataset "$(DATASET_ALL)" --split cross-dataset --report "$(REPORT)" --name candidates-cross-dataset --command "make candidates" --note "$(NOTE_CANDIDATES_CROSS)" --models "$(SHIP_CKPT)/geopose-cross-dataset.pt" "$(SHIP_CKPT)/$(FINALIST)-cross-dataset.pt" --validation-only $(foreach n,$(filter-out $(FINALIST)-cross-dataset,$(CANDIDATES_CROSS)),"$(SHIP_CKPT)/validation-only/$(n).json")

# The arm-composition augmentation at the ablation budget (Documentation~/evaluation/arms-composition-heldout.md):
# grip offsets + tracker noise, without and with arm composition, one seed each.
ARMS_ABLATIONS = 1-grip-noise 1-grip-noise-arms
NOTE_ARMS = Both rows: row 1 of the ablation ladder (600 iterations of batch 128 on the held-out split, checkpoint chosen on validation) with grip offsets 2 cm / 5 deg and tracker noise 3 mm / 1 deg. 1-grip-noise-arms adds the arm composition: a quarter of the training sequences keep their arms over the body of a standing stretch of a training clip (head and ankles slower than 0.2 m/s horizontally for the whole 140-frame sequence). One seed each.
arms-composition: setup-python prepare
	for n in $(ARMS_ABLATIONS); do \
	  $(GEOPOSE) train --dataset "$(ABS_BUILD)/dataset" --out "$(TRAINED)/ablation/$$n" --config configs/ablation/$$n.json && \
	  $(GEOPOSE) ship --checkpoint "$(TRAINED)/ablation/$$n/best.pt" --out "$(SHIP_CKPT)/ablation/$$n.pt" || exit 1; done
	$(GEOPOSE) ablation --dataset "$(ABS_BUILD)/dataset" --split heldout --report "$(REPORT)" --name arms-composition-heldout --command "make arms-composition" --note "$(NOTE_ARMS)" --models $(foreach n,$(ARMS_ABLATIONS),"$(SHIP_CKPT)/ablation/$(n).pt")

# The runtime's bounds on the headset-like recordings for each candidate at the shipped budget
# (Documentation~/evaluation/headset-acceptance.md): every candidate exported to build/acceptance and
# replayed through the avatar driver (C#) with the component's defaults.
ACCEPT = $(ABS_BUILD)/acceptance
ACCEPT_CANDIDATES = $(filter-out head-world paper-protocol,$(RECIPES)) geopose geopose-tracker-only geopose-reactidle-fifth geopose-heading-history
headset-acceptance: setup-python setup-dotnet
	dotnet build dotnet/GeoPose.Demo -c Release -v q --no-restore
	for n in $(ACCEPT_CANDIDATES); do \
	  ( $(GEOPOSE) export --checkpoint "$(SHIP_CKPT)/$$n.pt" --out "$(ACCEPT)/models/$$n" >/dev/null 2>&1 ) || exit 1; \
	  for f in "$(HEADSET)"/*-truth.json; do r=$$(basename "$$f" -truth.json); \
	    dotnet dotnet/GeoPose.Demo/bin/Release/net10.0/GeoPose.Demo.dll replay "$(HEADSET)/$$r.csv" --truth "$$f" \
	      --models "$(ACCEPT)/models/$$n" --out "$(ACCEPT)/runs/$$n/$$r" --no-compare --no-pictures --no-viewer --no-warmup --quiet || exit 1; done; done
	$(GEOPOSE) acceptance --runs "$(ACCEPT)/runs" --out "$(REPORT)/headset-acceptance.md" --command "make headset-acceptance"

# The auto controller convention's prior (Runtime/Models/geopose-controller-prior.csv) from the
# train side of the held-out split, and the estimate's error on the test side's clips of 10 s or
# more (Documentation~/controllers.md). Seconds once the dataset is prepared.
controller-prior: setup-python prepare
	$(GEOPOSE) controller-prior --dataset "$(ABS_BUILD)/dataset" --out "$(abspath $(PKG))/Runtime/Models" --report "$(REPORT)/controller-prior.json"

golden: setup-python
	$(GEOPOSE) golden --out "$(abspath $(PKG))/Tests/Data~"

bench: setup-dotnet
	dotnet run --project dotnet/GeoPose.Benchmarks -c Release -- --summary "$(PKG)/Documentation~/benchmarks.md" --artifacts "$(BUILD)/bench"

# The avatar driver alone (one avatar, 32 in one batched call, the solve): Documentation~/benchmarks-driver.md.
bench-driver: setup-dotnet
	dotnet run --project dotnet/GeoPose.Benchmarks -c Release -- --quick --driver-only --summary "$(PKG)/Documentation~/benchmarks-driver.md" --artifacts "$(BUILD)/bench-driver"

bench-quick: setup-dotnet
	dotnet run --project dotnet/GeoPose.Benchmarks -c Release -- --quick --artifacts "$(ABS_BUILD)/bench"

# Every real headset recording under ../shared/recordings (no ground truth) replayed with the
# component's defaults, both modes; prints the measures for real recordings (tracker-formats.md)
# per file. Outputs in build/recordings/<file>.
RECORDINGS ?= ../shared/recordings
recordings: setup-dotnet
	dotnet build dotnet/GeoPose.Demo -c Release -v q
	@mkdir -p "$(ABS_BUILD)/recordings"; status=0; first=1; \
	for f in "$(RECORDINGS)"/*.csv "$(RECORDINGS)"/*.csv.gz; do \
	  [ -f "$$f" ] || continue; n=$$(basename "$$f"); out="$(ABS_BUILD)/recordings/$$n"; \
	  dotnet run --no-build --project dotnet/GeoPose.Demo -c Release -- replay "$$f" --out "$$out" --no-compare --no-pictures --quiet > "$$out.log" 2>&1; \
	  code=$$?; [ $$code -eq 0 ] || { echo "$$n: replay exit $$code (see $$out.log)"; status=$$code; }; \
	  [ -f "$$out/summary.json" ] || continue; \
	  [ $$first -eq 0 ] || $(PY) tools/summary_keys.py - "$$out/summary.json"; first=0; \
	  $(PY) tools/summary_keys.py "$$n" "$$out/summary.json"; \
	done; exit $$status

# The real-headset-like test recordings in Tests/Data~/headset (the integration tests replay them):
# the same 2.4 s of a start-walk clip (standing, then walking) as players of three eye heights at
# three headset rates with frame-time jitter, and with a floor calibrated 10 cm low, a zero first
# frame, the clock stepping back 50 ms, controllers held 3 cm / 10 deg off, both controllers lost for 1 s.
HEADSET = $(abspath $(PKG))/Tests/Data~/headset
# Tests/Data~/arms-over-standing: 4 s of CMU 29_07 (standing, basketball signals) moving the arms of
# 17_10 (boxing) from its 15th second on, at 90 Hz, with the truth (the stance test replays it).
ARMS_OVER_STANDING = --file "$(ABS_DATA)/cmu/asf-amc/29/29_07.amc.gz" --arms-from "$(ABS_DATA)/cmu/asf-amc/17/17_10.amc.gz" --arms-start 15 --seconds 4 --rate 90 --eye-height 1.75 --decimals 5 --model "$(SHIP_CKPT)/geopose.pt" --name arms-over-standing --out "$(abspath $(PKG))/Tests/Data~/arms-over-standing"
arms-over-standing: setup-python
	$(GEOPOSE) recording $(ARMS_OVER_STANDING)

HEADSET_CLIP = --file "$(ABS_DATA)/cmu/bvh-cgspeed-3dsmax/131_01.bvh.gz" --seconds 2.4 --decimals 5 --no-truth-positions --out "$(HEADSET)"
headset-recordings: setup-python
	$(GEOPOSE) recording $(HEADSET_CLIP) --name eye150-72hz --eye-height 1.50 --rate 72 --time-jitter 0.002
	$(GEOPOSE) recording $(HEADSET_CLIP) --name eye175-90hz --eye-height 1.75 --rate 90 --time-jitter 0.002
	$(GEOPOSE) recording $(HEADSET_CLIP) --name eye200-120hz --eye-height 2.00 --rate 120 --time-jitter 0.002
	$(GEOPOSE) recording $(HEADSET_CLIP) --name floor-10cm-low --eye-height 1.75 --rate 90 --time-jitter 0.002 --floor-offset 0.10
	$(GEOPOSE) recording $(HEADSET_CLIP) --name zero-first-frame --eye-height 1.75 --rate 90 --time-jitter 0.002 --zero-first-frame
	$(GEOPOSE) recording $(HEADSET_CLIP) --name clock-step-back --eye-height 1.75 --rate 90 --time-jitter 0.002 --time-step-back 1.2 0.05
	$(GEOPOSE) recording $(HEADSET_CLIP) --name grip-offset --eye-height 1.75 --rate 90 --time-jitter 0.002 --grip-offset 3 10
	$(GEOPOSE) recording $(HEADSET_CLIP) --name controllers-lost-1s --eye-height 1.75 --rate 90 --time-jitter 0.002 --lost 1.0 1.0 controllers

# The managed backend as Unity's Mono runs it: the avatar driver's frame (GeoPose.MonoBench, one
# source) on the netstandard2.1 build of Runtime/Core under Debian's Mono and under .NET, written to
# Documentation~/benchmarks-mono.md. Debian's Mono 6.8 declares ReadOnlySpan<T>'s ref-readonly
# members without netstandard's modreq, so GeoPose.MonoShim rewrites those call sites first.
MONO_DEB := mono-runtime mono-mcs mono-devel
MONO_OUT := $(ABS_BUILD)/monobench
setup-mono:
	@missing=$$(for p in $(MONO_DEB); do dpkg -s $$p >/dev/null 2>&1 || echo $$p; done); \
	if [ -n "$$missing" ]; then SUDO=$$([ "$$(id -u)" = 0 ] || echo sudo); \
	  $$SUDO apt-get update -q && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -q $$missing; fi

bench-mono: setup-dotnet setup-mono
	dotnet build dotnet/GeoPose.MonoBench -c Release -v q --no-restore
	dotnet build dotnet/GeoPose.MonoShim -c Release -v q --no-restore
	mkdir -p "$(MONO_OUT)"
	dotnet dotnet/GeoPose.MonoShim/bin/Release/net10.0/MonoShim.dll dotnet/GeoPose.Core/bin/Release/netstandard2.1/GeoPose.Core.dll "$(MONO_OUT)/GeoPose.Core.dll"
	mcs -langversion:6 -optimize+ -nologo -out:"$(MONO_OUT)/GeoPose.MonoBench.exe" -r:"$(MONO_OUT)/GeoPose.Core.dll" \
	  -r:/usr/lib/mono/4.5/Facades/netstandard.dll dotnet/GeoPose.MonoBench/Program.cs
	W=$(PKG)/Runtime/Models/geopose-weights.bytes; R=$(PKG)/Tests/Data~/replay.csv; \
	for m in streaming windowed; do for r in dotnet mono; do \
	  if [ $$r = mono ]; then mono "$(MONO_OUT)/GeoPose.MonoBench.exe" $$W $$R $$m 10; \
	  else dotnet dotnet/GeoPose.MonoBench/bin/Release/net10.0/GeoPose.MonoBench.dll $$W $$R $$m 10; fi || exit 1; \
	done; done > "$(MONO_OUT)/results.jsonl"
	$(PY) tools/bench_mono.py "$(MONO_OUT)/results.jsonl" "$(PKG)/Documentation~/benchmarks-mono.md"

# The avatar as a user sees it on the recordings the docs quote (the demo, the training-side clip,
# arms over a standing body, every real recording under ../shared/recordings), both modes, with the
# component's defaults: Documentation~/evaluation/driver-report.{json,md}. The docs' measured spans
# read the JSON (`make docs`).
driver-report: setup-dotnet
	dotnet build dotnet/GeoPose.Demo -c Release -v q --no-restore
	$(PY) tools/driver_report.py $(REPLAY_DLL) "$(RECORDINGS)" "$(REPORT)"
	$(PY) tools/docs.py
