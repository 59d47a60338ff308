# GeoPose Avatar — developer commands. `make test` and `make demo` install what they need first.
SHELL := /bin/bash
PY ?= /usr/bin/python3
DATA ?= ../shared/mocap
BUILD ?= build
PKG := Packages/com.geopose.avatar
TRAIN_DIR := $(PKG)/Training~
GEOPOSE := cd "$(TRAIN_DIR)" && OMP_NUM_THREADS=$${OMP_NUM_THREADS:-$$(nproc)} $(PY) -m geopose
ABS_DATA = $(abspath $(DATA))
ABS_BUILD = $(abspath $(BUILD))
DEB_PACKAGES := python3-torch python3-onnx python3-numpy python3-pytest python3-tqdm python3-matplotlib libopenblas0-pthread

.PHONY: setup setup-python setup-dotnet test test-python test-dotnet demo prepare train ship train-baselines evaluate bench bench-quick golden headset-recordings

setup: setup-python setup-dotnet

setup-python:
	@missing=$$(for p in $(DEB_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "installing Debian packages: $$missing"; \
	  SUDO=$$([ "$$(id -u)" = 0 ] || echo sudo); \
	  $$SUDO apt-get update -q && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -q $$missing; \
	fi

setup-dotnet:
	@command -v dotnet >/dev/null || { echo "the .NET SDK (8 or newer) is required: https://dot.net"; exit 1; }
	dotnet restore dotnet/GeoPose.sln -v q

test: setup
	$(MAKE) test-python
	$(MAKE) test-dotnet

test-python:
	cd "$(TRAIN_DIR)" && GEOPOSE_DATA="$(ABS_DATA)" $(PY) -m pytest -q -p no:cacheprovider tests

test-dotnet:
	dotnet test dotnet/GeoPose.sln -c Release --no-restore -v q --logger "console;verbosity=minimal"
	# the managed backend, its kernels and maths again as Unity runs them: Runtime/Core built for
	# netstandard2.1 (no .NET 9 FMA branches), no AVX2, 4-lane vectors
	DOTNET_EnableAVX2=0 dotnet test dotnet/GeoPose.Core.Tests.Portable -c Release -v q --filter "FullyQualifiedName~ManagedPoseModel|FullyQualifiedName~PackedLinear|FullyQualifiedName~MathTests" --logger "console;verbosity=normal"

prepare: setup-python
	$(GEOPOSE) prepare --data "$(ABS_DATA)" --out "$(ABS_BUILD)/dataset"

demo: setup
	dotnet run --project dotnet/GeoPose.Demo -c Release -- --out "$(ABS_BUILD)/demo"

# The shipped models: train (configs/paper.json), export both graphs + golden pairs, the replay recording.
# Resumes from build/train/paper/checkpoint.pt after a stop. About 30-60 min on 2 cores.
TRAINED = $(ABS_BUILD)/train
SHIP_CKPT = $(abspath $(TRAIN_DIR))/checkpoints
train: setup-python prepare
	$(GEOPOSE) train --dataset "$(ABS_BUILD)/dataset" --out "$(TRAINED)/paper" --config configs/paper.json
	$(MAKE) ship

ship: setup-python
	$(GEOPOSE) ship --checkpoint "$(TRAINED)/paper/checkpoint.pt" --out "$(SHIP_CKPT)/paper.pt"
	$(GEOPOSE) ship --checkpoint "$(TRAINED)/paper/checkpoint-600.pt" --out "$(SHIP_CKPT)/paper-600.pt"
	$(GEOPOSE) export --checkpoint "$(SHIP_CKPT)/paper.pt" --out "$(abspath $(PKG))/Runtime/Models" --golden "$(abspath $(PKG))/Tests/Data~"
	$(GEOPOSE) recording --file "$(ABS_DATA)/cmu/bvh-cgspeed-3dsmax/131_01.bvh.gz" --seconds 8.2 --model "$(SHIP_CKPT)/paper.pt" --out "$(abspath $(PKG))/Tests/Data~"

# The comparison networks of the evaluation: baseline (b) and the held-out-trial models.
train-baselines: setup-python prepare
	for n in paper-head-world heldout heldout-head-world; do \
	  $(GEOPOSE) train --dataset "$(ABS_BUILD)/dataset" --out "$(TRAINED)/$$n" --config configs/$$n.json && \
	  $(GEOPOSE) ship --checkpoint "$(TRAINED)/$$n/checkpoint.pt" --out "$(SHIP_CKPT)/$$n.pt" || exit 1; done

# The evaluation reports in Documentation~/evaluation (uses the committed checkpoints).
REPORT = $(abspath $(PKG))/Documentation~/evaluation
NOTE_PAPER = The shipped network (checkpoints/paper.pt: 2000 iterations of batch 128, truncated BPTT over 4 x 35 frames, one CPU thread at about 0.9 iterations/s: 37 min of training on this 2-core machine, see train-log.json of make train) on the paper protocol: a random 90/10 split of 2-second chunks (seed 0). Baseline (b) is the same network and recipe fed head-relative world inputs, trained 600 iterations; the equal-budget comparison is report-paper-600.md. Targets missed (see the Targets table): MPJRE, rootPE and rootRE. What was tried: the paper's network, losses, lambdas, optimizer and learning-rate schedule at a smaller budget (2000 x 128 windows against the paper's 3100 x 256) on about a fifth of its data; the rest-pose correction that gives every source one meaning of identity; the yaw-invariant avatar frame. The validation loss flattened after about 1000 iterations (0.636 at 1000, 0.601 at 2000, loss-paper.png) while the training loss kept falling: the model is data-bound, and more mocap (AMASS-scale) or regularisation is the next step, not more iterations. Never tuned on the test split: the validation loss uses 5 percent of the train side.
NOTE_600 = Equal budget: the GeoPose network and baseline (b) both after 600 iterations of the same recipe (the shipped run's 600-step snapshot, checkpoints/paper-600.pt, against checkpoints/paper-head-world.pt).
NOTE_HELDOUT = Held-out trials: 90/10 by trial within each dataset (seed 0), so no test trial was seen in training. Both networks trained 600 iterations of the shipped recipe on the train side (checkpoints/heldout.pt, checkpoints/heldout-head-world.pt).
evaluate: setup-python prepare
	$(GEOPOSE) evaluate --dataset "$(ABS_BUILD)/dataset" --model "$(SHIP_CKPT)/paper.pt" --head-world "$(SHIP_CKPT)/paper-head-world.pt" --split paper --report "$(REPORT)" --command "make evaluate" --note "$(NOTE_PAPER)"
	$(GEOPOSE) evaluate --dataset "$(ABS_BUILD)/dataset" --model "$(SHIP_CKPT)/paper-600.pt" --head-world "$(SHIP_CKPT)/paper-head-world.pt" --split paper --tag 600 --report "$(REPORT)" --command "make evaluate" --note "$(NOTE_600)"
	$(GEOPOSE) evaluate --dataset "$(ABS_BUILD)/dataset" --model "$(SHIP_CKPT)/heldout.pt" --head-world "$(SHIP_CKPT)/heldout-head-world.pt" --split heldout --report "$(REPORT)" --command "make evaluate" --note "$(NOTE_HELDOUT)"

golden: setup-python
	$(GEOPOSE) golden --out "$(abspath $(PKG))/Tests/Data~"

bench: setup-dotnet
	dotnet run --project dotnet/GeoPose.Benchmarks -c Release -- --summary "$(PKG)/Documentation~/benchmarks.md" --artifacts "$(BUILD)/bench"

bench-quick: setup-dotnet
	dotnet run --project dotnet/GeoPose.Benchmarks -c Release -- --quick --artifacts "$(ABS_BUILD)/bench"

# The real-headset-like test recordings in Tests/Data~/headset (the integration tests replay them):
# the same 2.4 s of a start-walk clip (standing, then walking) as players of three eye heights at
# three headset rates with frame-time jitter, and with a floor calibrated 10 cm low, a zero first
# frame, the clock stepping back 50 ms, controllers held 3 cm / 10 deg off, both controllers lost for 1 s.
HEADSET = $(abspath $(PKG))/Tests/Data~/headset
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
