# bpm: bonded-particle model solver and the reproduction of Chorney (2014), chapters 4-7.
#   make deps    install what is missing (Debian packages, Python venv); quick when nothing is
#   make test    build everything and run the whole suite (Catch2 + pytest)
#   make bench   throughput and memory benchmark (JSON under bench/out/)
#   make chN     regenerate chapter N's tables and figures under figures/chN (SIZE=small|full)

SHELL := /bin/bash
SIZE ?= small
BUILD ?= build
VENV ?= .venv
PY := $(VENV)/bin/python
JOBS ?= $(shell nproc)
# Every solver run goes through $(LAUNCH), e.g. LAUNCH='srun -c 8' on a SLURM cluster.
LAUNCH ?=
BPM := $(BUILD)/solver/bpm

APT_PACKAGES := build-essential cmake pkg-config git libeigen3-dev libhdf5-dev catch2 libtomlplusplus-dev
PY_PACKAGES := numpy scipy matplotlib h5py obspy pytest tomli-w

# $(call run_scene,CHAPTER,RUNDIR,NAME): run RUNDIR/NAME.toml into NAME.h5 (log NAME.log). The stamp
# NAME.done holds the scene text's sha256, so a run is not redone where Make's time stamps alone would
# (a fresh clone of committed full-size runs: runs/README.md). NAME.lock keeps a second make (another
# shell on the same tree) from running the same scene at the same time.
define run_scene
@cd $(2) && if sha256sum --status -c $(3).done 2>/dev/null; then touch $(3).done; else \
  exec 9> $(3).lock; flock -n 9 || { echo "$(2)/$(3) is already running (another make holds $(3).lock)"; exit 1; }; \
  echo "$(1) $(SIZE): running $(3) (log: $(2)/$(3).log)"; \
  $(LAUNCH) $(abspath $(BPM)) run $(3).toml > $(3).log 2>&1 || { tail -n 5 $(3).log; exit 1; }; \
  sha256sum $(3).toml > $(3).done; fi
endef

# Chapters whose pipelines exist; `make figures` rebuilds them all (CI: SIZE=small).
CHAPTERS := ch4 ch5
include experiments/ch4/ch4.mk
include experiments/ch5/ch5.mk

.PHONY: deps build test bench run clean figures

figures: $(CHAPTERS)

deps: $(VENV)/.stamp
	@missing=$$(for p in $(APT_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "installing Debian packages: $$missing"; \
	  SUDO=$$( [ "$$(id -u)" = 0 ] || echo sudo ); \
	  $$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq $$missing; \
	fi

# bpm_analysis is installed editable, so every script imports it (and `experiments`, run from the
# repository root as `python -m experiments.chN.NAME`) without path edits.
$(VENV)/.stamp: Makefile analysis/pyproject.toml
	@test -x $(PY) || python3 -m venv $(VENV)
	$(PY) -m pip install -q --disable-pip-version-check $(PY_PACKAGES) -e analysis
	@touch $@

build: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release >/dev/null
	@cmake --build $(BUILD) -j $(JOBS)

test: build
	$(BUILD)/tests/bpm_tests
	$(PY) -m pytest -q analysis tests/python

# About 10,000 and 40,000 balls (scale 1 is the thesis cylinder, r 5 mm x h 20 mm), 1 and 2
# threads, energy ledger off and on; packed samples are cached in bench/out, results appended
# to bench/out/bench.jsonl.
BENCH_SCALES ?= 1 1.5874
BENCH_THREADS ?= 1 2
BENCH_STEPS ?= 2000
# monitors: none, energy ledger, energy ledger + acoustic emission
BENCH_MONITORS ?= 0,0 1,0 1,1
bench: build
	@mkdir -p bench/out
	@rm -f bench/out/bench.jsonl
	@for s in $(BENCH_SCALES); do for t in $(BENCH_THREADS); do for m in $(BENCH_MONITORS); do \
	  $(LAUNCH) $(BUILD)/solver/bpm_bench --scale $$s --threads $$t --steps $(BENCH_STEPS) \
	    --energy $${m%,*} --ae $${m#*,} \
	    --sample bench/out/sample_$$s.h5 --out bench/out/bench.jsonl || exit 1; done; done; done
	@echo "results: bench/out/bench.jsonl"

# Run one scene (default: the example bonded block); output lands in runs/.
SCENE ?= tests/scenes/bonded_block_uniaxial.toml
run: build
	@mkdir -p runs
	cd runs && $(LAUNCH) ../$(BPM) run ../$(SCENE)

clean:
	rm -rf $(BUILD)
