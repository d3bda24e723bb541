# SPDX-License-Identifier: MIT
"""Chapter pipelines: a run one chapter takes from another must be the same run (ch5.mk copies
chapter 4's full-size genesis as chapter 5's seed-10000 sample); the run recipe's stamps and lock;
the two sizes of chapter 5 side by side."""
import csv
import importlib.util
import os
import pathlib
import shutil
import subprocess
import sys
import time

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "analysis"))
from bpm_analysis.runs import same_run  # noqa: E402


def load(chapter, name="scenes"):
    spec = importlib.util.spec_from_file_location(f"{chapter}_{name}", ROOT / "experiments" / chapter / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_full_size_seed_10000_sample_of_chapter_5_is_chapter_4s_genesis(tmp_path):
    ch4, ch5 = load("ch4"), load("ch5")
    genesis = ch4.scenes("full")["genesis"]
    ch5_full = ch5.scenes("full", tmp_path)
    assert same_run(genesis, ch5_full["s52_genesis_10000"])
    # other seeds, another material, or the smaller sizes are other runs
    assert not same_run(genesis, ch5_full["s52_genesis_7"])
    assert not same_run(genesis, ch5_full["s51_genesis"])
    assert not same_run(genesis, ch5.scenes("small", tmp_path)["s52_genesis_10000"])


def test_resolution_check_at_full_size_copies_the_chapters_full_size_geneses(tmp_path):
    """resolution.py --reuse copies its thesis-cylinder geneses: seed 10000 is chapter 4's full-size
    genesis, seeds 7 and 8 are chapter 5's."""
    ch4, ch5, res = load("ch4"), load("ch5"), load("ch4", "resolution")
    mine = {s: res.genesis_scene(5.0, s)[1] for s in res.SEEDS}
    assert 5.0 in res.RADII_MM
    ch5_full = ch5.scenes("full", tmp_path)
    assert same_run(mine[ch4.SEED], ch4.scenes("full")["genesis"])
    for s in res.SEEDS[1:]:
        assert same_run(mine[s], ch5_full[f"s52_genesis_{s}"])
    assert not same_run(mine[7], ch5_full["s52_genesis_8"])


def test_run_stamps_survive_new_time_stamps_and_a_second_make_is_refused(tmp_path):
    """The Makefile's run_scene recipe with a stand-in solver: a finished run is not redone when its
    scene only gets a newer time stamp (a fresh clone), is redone when its text changes, and a second
    make started while it runs stops with a message instead of running it too."""
    size = f"stamptest{time.time_ns()}"
    rundir = ROOT / "runs" / "ch4" / size
    rundir.mkdir(parents=True)
    calls = tmp_path / "calls"
    fake = tmp_path / "bpm"
    fake.write_text(f"#!/bin/bash\necho $2 >> {calls}\nsleep 2\n")
    fake.chmod(0o755)
    env = {k: v for k, v in os.environ.items() if k not in ("MAKEFLAGS", "MFLAGS", "MAKELEVEL")}  # under make test
    make = ["make", "-s", "-C", str(ROOT), "-o", "build", "-o", "deps", f"SIZE={size}", f"BPM={fake}",
            f"runs/ch4/{size}/x.done"]
    try:
        (rundir / "x.toml").write_text("# one\n")
        first = subprocess.Popen(make, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
        time.sleep(0.5)
        second = subprocess.run(make, capture_output=True, text=True, env=env)
        assert first.wait() == 0
        assert second.returncode != 0 and "already running" in second.stdout + second.stderr
        assert calls.read_text().split() == ["x.toml"]
        time.sleep(0.01)
        (rundir / "x.toml").touch()  # newer than its stamp, same text
        assert subprocess.run(make, env=env).returncode == 0
        assert calls.read_text().split() == ["x.toml"]
        (rundir / "x.toml").write_text("# two\n")
        assert subprocess.run(make, env=env).returncode == 0
        assert calls.read_text().split() == ["x.toml", "x.toml"]
    finally:
        shutil.rmtree(rundir)


def test_size_comparison_reads_each_number_with_its_thesis_value(tmp_path):
    """sizes.py on the committed SIZE=small tables, given as both sizes: every row found, the thesis
    value taken from the column after the number (after its standard error in the E-Mw fit), no change."""
    sizes, small = load("ch5", "sizes"), ROOT / "figures" / "ch5" / "small"
    assert sizes.cell(small, "table_energy_magnitude", "slope", "measurement sphere")[1] == 1.86  # eq. 5.6
    assert sizes.cell(small, "table_5_6", "mean", "UCS [MPa]")[1] == pytest.approx(178.1, abs=0.05)  # Table 5.6
    sizes.main(small, small, tmp_path)
    with open(tmp_path / "sizes.csv", newline="") as f:
        rows = list(csv.reader(f))[1:]
    assert len(rows) == len(sizes.QUANTITIES) + 2 * len(sizes.B_ROWS)
    assert all(float(r[1]) == float(r[2]) and float(r[4]) == 0.0 for r in rows)
