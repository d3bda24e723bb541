"""Speed against error: what a smaller sample costs in accuracy (issue 3, resolution check).

Usage: python -m experiments.ch4.resolution CALIBRATION RUNDIR FIGDIR [--bpm CMD] [--jobs N] [--reuse DIR ...].
For four cylinder sizes of the thesis' shape (h = 4 r, radii as Table 4.3, so about 1,000, 2,000 (= SIZE=small),
4,000 and 10,500 (= SIZE=full, the thesis cylinder) balls) and three packing seeds each, runs (or reuses)
a genesis and a uniaxial test with the same micro-parameters (the chapter's calibration, CALIBRATION =
runs/ch4/small/calibration.json) and writes FIGDIR/resolution.{csv,md}: E, nu and UCS per run, their
mean and standard deviation per size, and the run times. Each run goes through experiments/common/run.py
(stamp, lock; an interrupted one resumes from its checkpoint). A genesis that is a finished run in one of
the --reuse directories (the same scene but for its file names: the full-size chapter runs) is copied
from there, its run time with it.
"""
import argparse
import concurrent.futures
import os
import pathlib
import re

import h5py
import numpy as np
from bpm_analysis import lab
from bpm_analysis.tables import write_table

from experiments.ch4 import scenes
from experiments.common import run as recipe

RADII_MM = [2.28, 2.87, 3.62, 5.0]
SEEDS = [scenes.SEED, 7, 8]


def run(bpm, rundir, name, data, threads, reuse=()):
    """Run scene `data` as RUNDIR/NAME (experiments/common/run.py), or copy it from a finished run of
    the same scene in `reuse`; returns its run time [s]."""
    recipe.prepare(rundir, name, data, "Resolution check (experiments/ch4/resolution.py)")
    path = rundir / f"{name}.toml"
    same = None if recipe.stamped(path) else recipe.finished_same_run(path, reuse)
    if same is not None:
        recipe.copy_finished(same, rundir, name)
        print(f"{name}: copied from {same.with_suffix('')} (the same run)", flush=True)
    recipe.run(rundir, name, bpm, env=dict(os.environ, OMP_NUM_THREADS=str(threads)))
    return float(re.findall(r"([0-9.]+) s wall", (rundir / f"{name}.log").read_text())[-1])


def genesis_scene(r_mm, seed):
    """Name and scene data of the genesis of radius r_mm [mm] (h = 4 r) from packing seed `seed`."""
    tag, m = f"r{r_mm:g}_s{seed}", scenes.TABLE_4_3
    return f"genesis_{tag}", scenes.genesis(f"genesis_{tag}", r_mm * 1e-3, 4 * r_mm * 1e-3, m["rmin"], m["rmax"], seed,
                                            f"sample_{tag}.h5")


def sample(bpm, rundir, params, r_mm, seed, threads, reuse):
    r, h = r_mm * 1e-3, 4 * r_mm * 1e-3
    tag = f"r{r_mm:g}_s{seed}"
    t_gen = run(bpm, rundir, *genesis_scene(r_mm, seed), threads, reuse)
    t_uni = run(bpm, rundir, f"uniaxial_{tag}", scenes.uniaxial_on(f"sample_{tag}.h5", r, h, f"uniaxial_{tag}", params),
                threads)
    res = lab.analyse(lab.read_curve(rundir / f"uniaxial_{tag}.h5", gauge="gauge", specimen_radius=r))
    with h5py.File(rundir / f"genesis_{tag}.h5", "r") as f:
        balls = int(f["genesis"].attrs["balls"])
    return [r_mm, seed, balls, res.E / 1e9, res.nu, res.peak_stress / 1e6, t_gen, t_uni]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("calibration")
    ap.add_argument("rundir")
    ap.add_argument("figdir")
    ap.add_argument("--bpm", default=recipe.BPM, help="solver command, with its launcher if any")
    ap.add_argument("--jobs", type=int, default=2, help="runs at a time (each with cores/jobs threads)")
    ap.add_argument("--radii", type=float, nargs="+", default=RADII_MM, help="cylinder radii [mm]")
    ap.add_argument("--reuse", nargs="*", default=[], help="directories of finished runs whose geneses may be copied")
    a = ap.parse_args()
    rundir, figdir = pathlib.Path(a.rundir).resolve(), pathlib.Path(a.figdir)
    rundir.mkdir(parents=True, exist_ok=True)
    figdir.mkdir(parents=True, exist_ok=True)
    params = scenes.calibrated(pathlib.Path(a.calibration).parent)
    threads = max(1, (os.cpu_count() or 1) // a.jobs)
    cases = [(r, s) for r in a.radii for s in SEEDS]
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        rows = list(pool.map(lambda c: sample(a.bpm, rundir, params, c[0], c[1], threads, a.reuse), cases))
    summary = []
    for r in a.radii:
        sel = np.array([row[2:] for row in rows if row[0] == r], dtype=float)
        mean, sd = sel.mean(axis=0), sel.std(axis=0, ddof=1)
        summary.append([r, f"{mean[0]:.0f}", mean[1], sd[1], mean[2], sd[2], mean[3], sd[3], mean[4] + mean[5]])
    big = summary[-1]
    table = [row[:1] + row[1:] + [(row[2] - big[2]) / big[2], (row[4] - big[4]) / big[4], (row[6] - big[6]) / big[6]]
             for row in summary]
    write_table(figdir, "resolution_runs", ["r [mm]", "seed", "balls", "E [GPa]", "nu", "UCS [MPa]", "genesis [s]",
                                            "uniaxial [s]"], rows,
                f"Resolution check: every run (threads per run: {threads})")
    write_table(figdir, "resolution", ["r [mm]", "balls (mean)", "E [GPa]", "sd", "nu", "sd", "UCS [MPa]", "sd",
                                       "run time [s]", "E vs largest", "nu vs largest", "UCS vs largest"], table,
                f"Resolution check: uniaxial E, nu and UCS at {len(a.radii)} sample sizes (h = 4 r), {len(SEEDS)} seeds each, "
                "same micro-parameters (the chapter's calibration at SIZE=small); run time = genesis + test")


if __name__ == "__main__":
    main()
