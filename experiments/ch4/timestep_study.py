"""Speed against error: the uniaxial test of chapter 4 at time-step safety factors 0.1 to 1.0,
with the energy ledger on (issue 4, "speed against error").

Usage: python timestep_study.py SIZE RUNDIR FIGDIR [--bpm PATH]. Runs (or reuses) RUNDIR/
timestep_<f>.h5 on the chapter's genesis sample and writes FIGDIR/timestep_study.{csv,md}:
safety factor, time step, steps, run time, closure residual / boundary work, UCS, E and their
differences from the finest step.
"""
import argparse
import pathlib
import re
import subprocess
import sys

import h5py

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(ROOT / "analysis"))
sys.path.insert(0, str(HERE))
import scenes  # noqa: E402
from bpm_analysis import lab  # noqa: E402
from bpm_analysis.tables import write_table  # noqa: E402

SAFETY = [0.1, 0.2, 0.4, 0.6, 0.8, 1.0]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("size", choices=list(scenes.SIZES))
    ap.add_argument("rundir")
    ap.add_argument("figdir")
    ap.add_argument("--bpm", default=str(ROOT / "build" / "solver" / "bpm"))
    a = ap.parse_args()
    rundir, figdir = pathlib.Path(a.rundir).resolve(), pathlib.Path(a.figdir)
    figdir.mkdir(parents=True, exist_ok=True)
    g = scenes.SIZES[a.size]
    rows = []
    for f in SAFETY:
        name = f"timestep_{f:g}"
        text = scenes.compression(name, "sample.h5", g["radius"], g["height"], 0.0,
                                  0.5 * scenes.STRAIN_RATE * g["height"], 20_000_000, 50000)
        text = text.replace("[balls]", f"[timestep]\nsafety = {f}\n\n[monitors]\nenergy = true\n\n[balls]", 1)
        scene = rundir / f"{name}.toml"
        if not scene.exists() or scene.read_text() != text:
            scene.write_text(text)
        done = rundir / f"{name}.done"
        if not done.exists() or done.stat().st_mtime < scene.stat().st_mtime:
            with open(rundir / f"{name}.log", "w") as log:
                subprocess.run([a.bpm, "run", scene.name], cwd=rundir, stderr=log, check=True)
            done.touch()
        with h5py.File(rundir / f"{name}.h5", "r") as h:
            e = h["history/energy"]
            closure = float(e["residual"][-1] / e["boundary_work"][-1])
            steps, dt = int(h["history/step"][-1]), float(h["history/dt"][-1])
        r = lab.analyse(lab.read_curve(rundir / f"{name}.h5", gauge="gauge", specimen_radius=g["radius"]))
        secs = float(re.search(r"([0-9.]+) s wall", (rundir / f"{name}.log").read_text()).group(1))
        rows.append([f, dt, steps, secs, closure, r.peak_stress / 1e6, r.E / 1e9])
    ref_ucs, ref_E = rows[0][5], rows[0][6]
    table = [row + [(row[5] - ref_ucs) / ref_ucs, (row[6] - ref_E) / ref_E] for row in rows]
    write_table(figdir, "timestep_study", ["safety factor", "dt [s]", "steps", "run time [s]", "residual / boundary work",
                                           "UCS [MPa]", "E [GPa]", "UCS vs f=0.1", "E vs f=0.1"], table,
                f"Speed against error: uniaxial test ({a.size}) at time-step safety factors 0.1-1.0")


if __name__ == "__main__":
    main()
