# bpm: bonded-particle model solver and the reproduction of Chorney (2014), chapters 4-7.
#   make deps    install what is missing (Debian packages, Python venv); quick when nothing is
#   make solver  the bpm command alone (the README's quickstart); make build: everything
#   make test      build everything and run the fast tier: Catch2 cases not tagged [slow], pytest -m "not slow"
#   make test-all  build everything and run the whole suite, slow cases included (tests/README.md)
#   make docs    docs/scenes.md's key table, written from the validator (`bpm schema`)
#   make speed-vs-error  docs/speed-vs-error.md, from the committed tables of the speed-against-error studies
#   make reliability  the fault cases of docs/reliability.md, run, and that table written
#   make test-sanitize  the fast tier against an ASan + UBSan build in build-sanitize/ (tests/README.md)
#   make test-sanitize-solver  its part CI runs: the Catch2 fast tier but [heavy], and the sanitized
#                solver through the input and resume tests
#   make bench   throughput and memory benchmark (JSON under bench/out/)
#   make bench-peers  the same sample and loading in bpm and in YADE's JCFpm, side by side (bench/out/peers.jsonl)
#   make timestep-limit  the time step's exact stability limit on chapter 4's full-size runs (docs/benchmarks.md)
#   make chN     regenerate chapter N's tables and figures under figures/chN (SIZE=small|full)
#   make run SCENE=path  run one scene (outputs beside it)

SHELL := /bin/bash
SIZE ?= small
BUILD ?= build
# BPM_MARCH=x86-64-v2 builds for a CPU without AVX2 (CMakeLists.txt's BPM_MARCH; unset: its default there,
# or what the build folder's cache already holds)
CMAKE_ARGS := -DCMAKE_BUILD_TYPE=Release $(if $(BPM_MARCH),-DBPM_MARCH=$(BPM_MARCH))
VENV ?= .venv
PY := $(VENV)/bin/python
JOBS ?= $(shell nproc)
# Every solver run goes through $(LAUNCH), e.g. LAUNCH='srun -c 8' on a SLURM cluster.
LAUNCH ?=
BPM := $(BUILD)/solver/bpm

APT_PACKAGES := build-essential cmake pkg-config git libeigen3-dev libhdf5-dev catch2 libtomlplusplus-dev libcli11-dev
PY_PACKAGES := numpy scipy matplotlib h5py obspy pyasdf pandas meshio pytest tomli-w hypothesis

# $(call run_scene,CHAPTER,RUNDIR,NAME): run RUNDIR/NAME.toml into its output file (log NAME.log) with
# experiments/common/run.py, the one run recipe: a run whose stamp NAME.done holds its scene data's sha256
# is skipped (so a fresh clone of committed full-size runs is not redone: runs/README.md), an interrupted
# one resumes, and NAME.lock refuses a second make on the same scene.
run_scene = @$(PY) -m experiments.common.run --bpm "$(LAUNCH) $(abspath $(BPM))" --label "$(1) $(SIZE)" $(2) $(3)
# $(call study,TARGET,README,RUNS): make TARGET a study apart from its chapter: its RUNS (.done stamps) join
# the chapter's README's prerequisites when TARGET is a goal of this make, so the README is made once, with
# the study's tables in it.
define study
.PHONY: $(1)
$(1): $(2)
$(2): $(if $(filter $(1),$(MAKECMDGOALS)),$(3))
endef
# $(call calibrate,CHAPTER,RUNDIR,NAME,FOLDER): calibration NAME of experiments/CHAPTER/scenes.py
# (experiments/common/calibration.py; log FOLDER/calibration.log), its tests run by the same recipe.
define calibrate
@echo "$(1) $(SIZE): calibrating $(3) (log: $(4)/calibration.log)"
@$(PY) -m experiments.common.calibration experiments.$(1).scenes $(SIZE) $(2) $(3) --allow-unconverged \
  --bpm "$(LAUNCH) $(abspath $(BPM))" > $(4)/calibration.log 2>&1 || { tail -n 5 $(4)/calibration.log; exit 1; }
endef

# $(call figure_code,CHAPTER): the code and thesis numbers a chapter's tables and figures are made from,
# its own and the shared layer's, so that a change to any of them remakes its README and figures.
figure_code = $(wildcard experiments/$(1)/*.py experiments/$(1)/reference/* experiments/common/*.py analysis/bpm_analysis/*.py)

# Chapter pipelines: every experiments/chN/chN.mk; `make figures` rebuilds them all (CI: SIZE=small).
CHAPTER_MAKEFILES := $(sort $(wildcard experiments/*/*.mk))
CHAPTERS := $(basename $(notdir $(CHAPTER_MAKEFILES)))
include $(CHAPTER_MAKEFILES)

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
	@cmake -S . -B $(BUILD) $(CMAKE_ARGS) >/dev/null
	@cmake --build $(BUILD) -j $(JOBS)

# The `bpm` command alone (no bench, no tests): the quickstart's build.
.PHONY: solver
solver: deps
	@cmake -S . -B $(BUILD) $(CMAKE_ARGS) >/dev/null
	@cmake --build $(BUILD) -j $(JOBS) --target bpm

# OpenMP threads that wait sleep instead of spinning: on cores that other work shares, spinning
# threads hold up the ones they wait for (a genesis of the 645-ball test block, 2 threads on 2 cores
# that other runs shared: 11 s spinning, 0.5 s sleeping).
test test-all: export OMP_WAIT_POLICY := passive
test: build
	$(call tier,$(BUILD)/tests/bpm_tests,~[slow],$(PY) -m pytest -q -m "not slow" analysis tests/python)

.PHONY: test-all
test-all: build
	$(call tier,$(BUILD)/tests/bpm_tests,,$(PY) -m pytest -q analysis tests/python && $(PY) tests/reliability.py)

# $(call tier,BINARY,SPEC,PYTEST): a test tier, in three parts side by side (a sub-make with -j3 and -O): the
# Catch2 cases of BINARY that SPEC selects, in two shards (tests/catch2_shard.sh), and the PYTEST command. Most
# cases run on one thread, so on 2 cores the tier takes about half the time of its parts one after another;
# -O prints each part whole as it ends, and the tier fails if any part fails.
define tier
@$(MAKE) --no-print-directory -j3 -O tier-catch2-0 tier-catch2-1 tier-pytest TIER_BINARY='$(1)' TIER_SPEC='$(2)' \
  TIER_PYTEST='$(3)'
endef
.PHONY: tier-catch2-0 tier-catch2-1 tier-pytest
tier-catch2-0 tier-catch2-1: tier-catch2-%:
	tests/catch2_shard.sh $(TIER_BINARY) '$(TIER_SPEC)' 2 $*
tier-pytest:
	$(TIER_PYTEST)

# docs/scenes.md's key table, from `bpm schema` over the examples and tests/scenes (docs/scene_table.py).
.PHONY: docs
docs: solver
	$(PY) docs/scene_table.py $(BPM)

# Speed against error in one place (docs/speed-vs-error.md and its figure), from the tables of the time-step,
# resolution and loading-rate studies as committed.
.PHONY: speed-vs-error
speed-vs-error: | deps
	$(PY) docs/speed_vs_error.py

# The reliability table (docs/reliability.md): every fault case of the reliability probe, the test that
# covers it and its outcome, run now (about 11 s).
.PHONY: reliability
reliability: export OMP_WAIT_POLICY := passive
reliability: build
	$(PY) tests/reliability.py --write docs/reliability.md

# The fast tier once more against a build with AddressSanitizer and UndefinedBehaviorSanitizer
# (CMake option BPM_SANITIZE) in build-sanitize/: a memory error, a leak or undefined behaviour
# fails the test that meets it. `test-sanitize-solver` is its part that CI runs: the Catch2 fast tier
# but the [heavy] cases (minutes each under the sanitizers; tests/README.md), and the
# sanitized `bpm` command through the tests that feed it scenes, sample files and checkpoints (the
# slow fuzz cases included) and interrupt and resume its runs.
SANITIZE_BUILD ?= build-sanitize
SANITIZE_SOLVER_TESTS := tests/python/test_fuzz.py tests/python/test_sample_files.py tests/python/test_output_guard.py \
  tests/python/test_old_checkpoints.py tests/python/test_cli.py
# SIGINT's case of the signal test is SIGTERM's again (one handler) and 83 to 87 s under the sanitizers: CI leaves it
# to the plain tier and `make test-sanitize`.
SANITIZE_SOLVER_SKIP := --deselect "tests/python/test_output_guard.py::test_a_signal_stops_after_a_step_and_the_same_command_resumes_bit_identically[2-130]"
.PHONY: test-sanitize test-sanitize-solver
test-sanitize test-sanitize-solver: export OMP_WAIT_POLICY := passive
test-sanitize test-sanitize-solver: export ASAN_OPTIONS := detect_leaks=1:abort_on_error=0
test-sanitize test-sanitize-solver: export UBSAN_OPTIONS := print_stacktrace=1
test-sanitize: deps
	@cmake -S . -B $(SANITIZE_BUILD) $(CMAKE_ARGS) -DBPM_SANITIZE=ON >/dev/null
	@cmake --build $(SANITIZE_BUILD) -j $(JOBS) --target bpm bpm_tests
	$(call tier,$(SANITIZE_BUILD)/tests/bpm_tests,~[slow],BUILD=$(SANITIZE_BUILD) $(PY) -m pytest -q -m "not slow" tests/python)
test-sanitize-solver: deps
	@cmake -S . -B $(SANITIZE_BUILD) $(CMAKE_ARGS) -DBPM_SANITIZE=ON >/dev/null
	@cmake --build $(SANITIZE_BUILD) -j $(JOBS) --target bpm bpm_tests
	$(call tier,$(SANITIZE_BUILD)/tests/bpm_tests,~[slow]~[heavy],BUILD=$(SANITIZE_BUILD) $(PY) -m pytest -q $(SANITIZE_SOLVER_SKIP) $(SANITIZE_SOLVER_TESTS))

# Chapter genesis samples (committed with their chapter's full-size runs): the chapter-4 cylinder, 10,578
# balls, and chapter 6's H1 cylinder, 72,551; each loaded to failure at 1 and 2 threads with the monitors
# off, the energy ledger on, the ledger and acoustic emission on, and 100 receivers on, BENCH_REPEATS times
# interleaved; results appended to bench/out/bench.jsonl, by phase (elastic loading, failure burst;
# solver/bench/bench.cpp), and their medians printed as docs/benchmarks.md's table (docs/bench_table.py).
# A sample not made yet is skipped with a note.
BENCH_SAMPLES ?= runs/ch4/full/sample.h5 runs/ch6/full/sample_h1.h5
BENCH_THREADS ?= 1 2
BENCH_SPEED ?= 0.5
BENCH_REPEATS ?= 3
# monitors, as ledger,acoustic emission,receivers: none, the ledger, the ledger and acoustic emission, 100 receivers
BENCH_MONITORS ?= 0,0,0 1,0,0 1,1,0 0,0,100
bench: build
	@mkdir -p bench/out
	@rm -f bench/out/bench.jsonl
	@for f in $(BENCH_SAMPLES); do if [ ! -f $$f ]; then echo "bench: $$f not made yet (its chapter's full-size genesis), skipped"; continue; fi; \
	  for r in $$(seq $(BENCH_REPEATS)); do for t in $(BENCH_THREADS); do for m in $(BENCH_MONITORS); do set -- $$(echo $$m | tr , ' '); \
	  $(LAUNCH) $(BUILD)/solver/bpm_bench --sample $$f --threads $$t --speed $(BENCH_SPEED) \
	    --energy $$1 --ae $$2 --receivers $$3 --out bench/out/bench.jsonl || exit 1; done; done; done; done
	@$(PY) docs/bench_table.py bench/out/bench.jsonl
	@echo "results: bench/out/bench.jsonl"

# bpm against YADE's JCFpm law (Debian's yade, installed here if missing, with python3-h5py for its script) on
# chapter 4's full-size sample: the same bond network, uniaxial loading and step count, PEERS_STEPS timed steps
# of the elastic loading at 1 and 2 threads, BENCH_REPEATS times interleaved, YADE at two stiffnesses
# (docs/bench_peers.py); rows in bench/out/peers.jsonl, their medians printed as docs/benchmarks.md's table.
PEERS_SAMPLE ?= runs/ch4/full/sample.h5
PEERS_STEPS ?= 2000
.PHONY: bench-peers
bench-peers: build
	@if ! command -v yade >/dev/null || ! dpkg -s python3-h5py >/dev/null 2>&1; then \
	  echo "installing Debian packages: yade python3-h5py"; SUDO=$$( [ "$$(id -u)" = 0 ] || echo sudo ); \
	  $$SUDO apt-get update -q && $$SUDO apt-get install -y -q yade python3-h5py; fi
	$(PY) docs/bench_peers.py --sample $(PEERS_SAMPLE) --bench $(BUILD)/solver/bpm_bench --steps $(PEERS_STEPS) \
	  --repeats $(BENCH_REPEATS) --out bench/out/peers.jsonl

# The exact stability limit of the time step (largest vibration frequency of the bonded assembly, by Lanczos
# iteration) against the solver's estimate, on the first snapshot of chapter 4's committed full-size runs;
# prints docs/benchmarks.md's table (docs/timestep_limit.py, a few seconds).
.PHONY: timestep-limit
timestep-limit: | deps
	$(PY) docs/timestep_limit.py

# Run one scene, any path (default: the genesis example); its outputs land beside it.
SCENE ?= examples/genesis.toml
run: solver
	$(LAUNCH) $(BPM) run "$(SCENE)"

clean:
	rm -rf $(BUILD)
