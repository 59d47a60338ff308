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

.PHONY: setup setup-python setup-dotnet test test-python test-dotnet demo prepare train evaluate export bench golden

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

prepare: setup-python
	$(GEOPOSE) prepare --data "$(ABS_DATA)" --out "$(ABS_BUILD)/dataset"

demo: setup prepare
	dotnet run --project dotnet/GeoPose.Demo -c Release -- --out "$(ABS_BUILD)/demo"

train: setup-python prepare
	$(GEOPOSE) train --dataset "$(ABS_BUILD)/dataset" --out "$(ABS_BUILD)/train" --ship "$(abspath $(PKG))"

evaluate: setup-python prepare
	$(GEOPOSE) evaluate --data "$(ABS_DATA)" --dataset "$(ABS_BUILD)/dataset" --model "$(abspath $(PKG))/Runtime/Models" --split paper --report "$(abspath $(PKG))/Documentation~/evaluation"

golden: setup-python
	$(GEOPOSE) golden --out "$(abspath $(PKG))/Tests/Data~"

bench: setup-dotnet
	dotnet run --project dotnet/GeoPose.Benchmarks -c Release
