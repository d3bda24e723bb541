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
PY_PACKAGES := numpy scipy matplotlib h5py obspy pytest

.PHONY: deps build test test-cpp test-py bench clean ch4 ch5 ch6 ch7

deps: $(VENV)/.stamp
	@missing=$$(for p in $(APT_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "installing Debian packages: $$missing"; \
	  SUDO=$$( [ "$$(id -u)" = 0 ] || echo sudo ); \
	  $$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq $$missing; \
	fi

$(VENV)/.stamp: Makefile
	@test -x $(PY) || python3 -m venv $(VENV)
	$(PY) -m pip install -q --disable-pip-version-check $(PY_PACKAGES)
	@touch $@

build: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release >/dev/null
	@cmake --build $(BUILD) -j $(JOBS)

test: build
	$(BUILD)/tests/bpm_tests
	$(PY) -m pytest -q analysis tests/python

bench: build
	@mkdir -p bench/out
	$(LAUNCH) $(BUILD)/solver/bpm_bench --out bench/out/bench.json

clean:
	rm -rf $(BUILD)
