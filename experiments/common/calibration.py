"""Calibrate micro-parameters to target macro-properties (thesis 4.5, done by hand there), for any chapter.

Usage: python -m experiments.common.calibration MODULE SIZE RUNDIR [NAME] [--bpm CMD] [--allow-unconverged]
MODULE is a chapter's scenes module (experiments.ch4.scenes); its `calibrations(size, rundir)` maps each
calibration's NAME ("" where the chapter has one) to a `Calibration`.

Runs uniaxial tests on the calibration's sample (its folder's sample.h5, packed once; the positions stay
fixed while the micro-parameters change) and updates, after each test:
  E   : both moduli E_c and E_c_bar scaled by E_target / E        (E is proportional to them)
  nu  : both stiffness ratios k_n/k_s scaled by (nu_target / nu)^p, p from the secant of the
        last two tests (p = 1 at first)                          (nu grows with k_n/k_s)
  UCS : both strength means and deviations scaled by UCS_target / UCS (strength proportional)
until all three are within `tol` of their targets, or reports that it cannot get there in `max_iter`
tests (exit status 1, or 0 with --allow-unconverged, as the chapter pipelines use it). Writes
calibration.json in the calibration's folder: every iteration and the result. Each test
calibration_K is a run of experiments/common/run.py (stamp and lock), so a calibration given again
reuses its finished tests and resumes an interrupted one; a test that is a finished run in one of
`reuse` (the same scene but for its file names) is copied from there.
"""
import argparse
import importlib
import json
import math
import pathlib
import sys
from dataclasses import dataclass, field
from typing import Callable

from bpm_analysis import lab

from experiments.common import run, scene

KEYS = ("Ec", "Ec_bar", "kn_ks", "kn_ks_bar", "sigma_c", "sigma_sd", "tau_c", "tau_sd")


@dataclass
class Calibration:
    folder: pathlib.Path            # holds sample.h5, the tests and calibration.json
    start: dict                     # starting micro-parameters (the keys of a chapter's material table)
    targets: dict                   # E [Pa], nu, ucs [Pa]
    test: Callable[[str, dict], dict]  # (run name, micro-parameters) -> scene data of the uniaxial test
    radius: float                   # specimen radius [m] (radial strain of the gauge balls)
    max_iter: int = 8
    tol: float = 0.03
    reuse: list = field(default_factory=list)  # folders of finished runs that may be copied


def calibrated(folder, start):
    """`start` with the micro-parameters the calibration in `folder` found, if it ran."""
    p = pathlib.Path(folder) / "calibration.json"
    return {**start, **(json.loads(p.read_text())["params"] if p.exists() else {})}


def test(cal, k, params, bpm):
    """Calibration test k with micro-parameters `params`: its uniaxial E, nu and UCS."""
    name = f"calibration_{k}"
    run.prepare(cal.folder, name, cal.test(name, {**cal.start, **params}), f"Calibration test {k}")
    path = cal.folder / f"{name}.toml"
    if not run.stamped(path) and (same := run.finished_same_run(path, cal.reuse)) is not None:
        run.copy_finished(same, cal.folder, name)
        print(f"calibration {k}: copied from {same}", flush=True)
    elif not run.run(cal.folder, name, bpm):
        print(f"calibration {k}: reusing {name}.h5", flush=True)
    return lab.analyse(lab.read_curve(cal.folder / f"{name}.h5", gauge="gauge", specimen_radius=cal.radius))


def calibrate(cal, bpm=run.BPM):
    """Run the calibration; returns the result written to calibration.json."""
    if not (cal.folder / "sample.h5").exists():
        raise run.RunError(f"{cal.folder}/sample.h5 missing: run the calibration sample's genesis first")
    a = cal.targets
    p = {k: cal.start[k] for k in KEYS}
    history, prev = [], None
    for k in range(1, cal.max_iter + 1):
        r = test(cal, k, p, bpm)
        err = dict(E=r.E / a["E"] - 1, nu=r.nu / a["nu"] - 1, ucs=r.peak_stress / a["ucs"] - 1)
        history.append(dict(iteration=k, params=dict(p), E=r.E, nu=r.nu, ucs=r.peak_stress, error=err))
        print(f"calibration {k}: E {r.E / 1e9:.2f} GPa ({100 * err['E']:+.1f} %), nu {r.nu:.3f} "
              f"({100 * err['nu']:+.1f} %), UCS {r.peak_stress / 1e6:.1f} MPa ({100 * err['ucs']:+.1f} %)", flush=True)
        if all(abs(e) <= cal.tol for e in err.values()):
            break
        expo = 1.0
        if prev is not None and prev[1] != r.nu and prev[0] != p["kn_ks"]:
            expo = math.log(p["kn_ks"] / prev[0]) / math.log(r.nu / prev[1])  # d ln(kn/ks) / d ln(nu)
            expo = min(max(expo, 0.3), 5.0)
        prev = (p["kn_ks"], r.nu)
        sE, snu, sS = a["E"] / r.E, (a["nu"] / r.nu) ** expo, a["ucs"] / r.peak_stress
        p = dict(Ec=p["Ec"] * sE, Ec_bar=p["Ec_bar"] * sE, kn_ks=p["kn_ks"] * snu, kn_ks_bar=p["kn_ks_bar"] * snu,
                 sigma_c=p["sigma_c"] * sS, sigma_sd=p["sigma_sd"] * sS, tau_c=p["tau_c"] * sS, tau_sd=p["tau_sd"] * sS)
    ok = all(abs(e) <= cal.tol for e in history[-1]["error"].values())
    result = dict(converged=ok, tolerance=cal.tol, targets=dict(E=a["E"], nu=a["nu"], ucs=a["ucs"]),
                  iterations=history, params=history[-1]["params"])
    scene.replace_text(cal.folder / "calibration.json", json.dumps(result, indent=1))  # read by make -j's scene writers
    return result


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("module", help="a chapter's scenes module, e.g. experiments.ch4.scenes")
    ap.add_argument("size")
    ap.add_argument("rundir")
    ap.add_argument("name", nargs="?", default="", help="which of the chapter's calibrations (default: its only one)")
    ap.add_argument("--bpm", default=run.BPM, help="solver command, with its launcher if any")
    ap.add_argument("--allow-unconverged", action="store_true")
    a = ap.parse_args()
    cals = importlib.import_module(a.module).calibrations(a.size, pathlib.Path(a.rundir))
    if a.name not in cals:
        ap.error(f"{a.module} has no calibration {a.name!r} (it has: {', '.join(map(repr, cals))})")
    cal = cals[a.name]
    try:
        result = calibrate(cal, a.bpm)
    except run.RunError as e:
        sys.exit(str(e))
    if not result["converged"]:
        print(f"calibration did not reach {cal.tol:.0%} of every target in {cal.max_iter} tests", file=sys.stderr)
        return 0 if a.allow_unconverged else 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
