# SPDX-License-Identifier: MIT
"""`make bench`'s program (solver/bench/bench.cpp) on chapter 4's full-size genesis sample: it loads the
sample to failure and reports the elastic phase and the failure burst apart. What it measures is a speed,
never tested; that it runs, finds the peak and splits the phases is."""
import csv
import importlib.util
import json
import subprocess

import pytest

from bpm_run import BPM, ROOT

SAMPLE = ROOT / "runs" / "ch4" / "full" / "sample.h5"  # 10,578 balls, committed


def docs_script(name):
    """docs/NAME.py as a module (docs/ is not a package)."""
    spec = importlib.util.spec_from_file_location(name, ROOT / "docs" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def bench(*args):
    return subprocess.run([str(BPM.parent / "bpm_bench"), *args], capture_output=True, text=True, timeout=600)


@pytest.mark.slow
def test_the_bench_loads_a_sample_to_failure_and_reports_its_elastic_phase_and_burst_apart(tmp_path):
    out = tmp_path / "bench.jsonl"  # at 2 m/s a platen, 4 times make bench's speed: failure in 3,000 steps
    r = bench("--sample", str(SAMPLE), "--threads", "1", "--speed", "2", "--energy", "1", "--ae", "1", "--receivers", "10",
              "--out", str(out))
    assert r.returncode == 0, r.stderr
    row = json.loads(r.stdout)
    assert json.loads(out.read_text()) == row
    assert row["balls"] == 10578 and row["receivers"] == 10 and row["bonds"] > 0 and row["peak_stress"] > 0 and row["KiB_per_ball"] > 0
    elastic, burst = row["elastic"], row["burst"]
    for phase in (elastic, burst):
        assert phase["steps"] > 0 and phase["contact_updates_per_second"] > 0 and phase["ns_per_contact_update"] > 0
    assert elastic["steps"] + burst["steps"] <= row["steps"]
    assert burst["cracks"] > elastic["cracks"]  # the bonds break near the peak
    short = bench("--sample", str(SAMPLE), "--threads", "1", "--steps", "500")  # cut off while loading
    assert short.returncode == 3 and "no failure within 500 steps" in short.stderr, short.stderr
    # what make bench-peers times: every step after the 300 of the ramp, whichever phase it falls in
    loading = json.loads(short.stdout)["loading"]
    assert loading["steps"] == 200 and loading["contact_updates_per_second"] > 0
    # the simulated time the timed steps advanced (bench-peers' mean step): about steps x the last step, which
    # the solver's estimate changes by a few % as the contacts change; the phases within the loading, no more
    short_row = json.loads(short.stdout)
    assert loading["simulated_seconds"] == pytest.approx(200 * short_row["dt"], rel=0.15)
    assert elastic["simulated_seconds"] + burst["simulated_seconds"] <= row["loading"]["simulated_seconds"]
    assert row["loading"]["steps"] == row["steps"] - 300
    # the stiffness it ran with, which make bench-peers gives YADE: Table 4.3's, as the thesis prints it
    table = {r["symbol"]: float(r["value"]) for r in csv.DictReader(open(ROOT / "experiments/ch4/reference/table_4_3.csv"))}
    assert (row["Ec"], row["kn_ks"]) == (table["E_c"] * 1e9, table["kn/ks"])
    assert (row["Ec_bar"], row["kn_ks_bar"]) == (table["E_c_bar"] * 1e9, table["kbar_n/kbar_s"])


def test_the_bench_refuses_a_missing_sample_or_a_bad_argument():
    assert bench("--threads", "1").returncode == 2
    assert bench("--sample", "x.h5", "--threads", "0").returncode == 2
    assert bench("--sample", "x.h5", "--speeed", "1").returncode == 2
    assert bench("--sample", "x.h5", "--receivers", "-1").returncode == 2
    missing = bench("--sample", "no-such-sample.h5", "--threads", "1")
    assert missing.returncode == 1 and "no-such-sample.h5" in missing.stderr, missing.stderr


def test_the_bench_table_gives_medians_over_repeats_and_each_monitors_cost_against_the_run_without():
    bench_table = docs_script("bench_table")

    def row(ledger, ns, sps):
        phase = {"steps_per_second": sps, "contact_updates_per_second": 1e9 / ns, "ns_per_contact_update": ns, "cracks": 3}
        return {"sample": "runs/s.h5", "balls": 1000, "threads": 1, "energy_ledger": ledger, "acoustic_emission": False,
                "receivers": 0, "peak_memory_MiB": 20.0, "KiB_per_ball": 20.48, "elastic": phase, "burst": phase}
    # repeat 1: 100 ns off, 120 on (+20 %); repeat 2: 110 off, 121 on (+10 %): the median of the pairs, +15 %
    lines = bench_table.table([row(False, 100, 300), row(True, 120, 250), row(False, 110, 280), row(True, 121, 240)])
    ledger = [line for line in lines.splitlines() if "| ledger |" in line]
    assert len(ledger) == 2 and all("| +15 % |" in line for line in ledger), lines
    off = [line for line in lines.splitlines() if "| none |" in line][0]
    assert "| 2 | elastic | 290 | 9.55 | 105 (100–110) | – | 3 | 20 MiB (20.5) |" in off, off


def test_the_peers_table_gives_medians_their_ratio_and_simulated_time_per_wall_second():
    bench_peers = docs_script("bench_peers")

    def row(code, label, ups, dt, sps):
        return {"code": code, "label": label, "threads": 1, "updates_per_second": ups, "dt": dt, "steps_per_second": sps}
    # bpm 9 and 11 M/s (median 10), YADE's contact setting 2 and 3 M/s (median 2.5): a ratio of 4; simulated time
    # per wall second = dt x steps/s: 1e-8 s x 400 = 4 us for bpm, 4e-8 s x 100 = 4 us for YADE
    rows = [row("bpm", "bpm", 9e6, 1e-8, 380), row("bpm", "bpm", 11e6, 1e-8, 420),
            row("yade", "contact", 2e6, 4e-8, 90), row("yade", "contact", 3e6, 4e-8, 110),
            row("yade", "bonded", 2e6, 2e-8, 100)]
    lines = bench_peers.table(rows).splitlines()
    contact = [ln for ln in lines if ln.startswith("| contact | 1 |")]
    assert contact == ["| contact | 1 | 10.00 | 2.50 | 4.00 | 1e-08 / 4e-08 s | 4.00 / 4.00 |"], lines
    bonded = [ln for ln in lines if ln.startswith("| bonded | 1 |")]
    assert bonded == ["| bonded | 1 | 10.00 | 2.00 | 5.00 | 1e-08 / 2e-08 s | 4.00 / 2.00 |"], lines


def test_the_peers_give_yade_the_stiffness_bpm_ran_with():
    bench_peers = docs_script("bench_peers")
    bpm = {"Ec": 40e9, "kn_ks": 2.0, "Ec_bar": 20e9, "kn_ks_bar": 2.0}
    # contact: young 2 E_c = 80 GPa; bonded: 2 E_c + pi Ebar_c / 2 = 80 + 10 pi GPa; poisson 1 / (kn/ks)
    assert bench_peers.yade_springs(bpm, "contact") == (80e9, 0.5)
    assert bench_peers.yade_springs(bpm, "bonded") == pytest.approx((80e9 + 10e9 * 3.141592653589793, 0.5), rel=1e-15)
