"""Calibrate micro-parameters to target macro-properties (thesis 4.5, done by hand there).

Usage: python calibrate.py SIZE RUNDIR [--E 39.6e9 --nu 0.26 --ucs 175.6e6 --tol 0.03 --max-iter 8]

Runs uniaxial tests on the chapter's genesis sample (RUNDIR/sample.h5, packed once; the
positions stay fixed while the micro-parameters change) and updates, after each test:
  E   : both moduli E_c and E_c_bar scaled by E_target / E        (E is proportional to them)
  nu  : both stiffness ratios k_n/k_s scaled by (nu_target / nu)^p, p from the secant of the
        last two tests (p = 1 at first)                          (nu grows with k_n/k_s)
  UCS : both strength means and deviations scaled by UCS_target / UCS (strength proportional)
until all three are within `tol` of their targets, or reports that it cannot get there in
`max-iter` tests (exit status 1, or 0 with --allow-unconverged, as the chapter pipeline uses it).
Writes RUNDIR/calibration.json: every iteration and the result.
"""
import argparse
import json
import math
import pathlib
import subprocess
import sys

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(ROOT / "analysis"))
sys.path.insert(0, str(HERE))
import scenes  # noqa: E402
from bpm_analysis import lab  # noqa: E402


def run_uniaxial(bpm, rundir, size, params, k):
    g = scenes.SIZES[size]
    saved = dict(scenes.TABLE_4_3)
    scenes.TABLE_4_3.update(params)
    try:
        text = scenes.compression(f"calibration_{k}", "sample.h5", g["radius"], g["height"], 0.0,
                                  0.5 * scenes.STRAIN_RATE * g["height"], 2_000_000, 0)
    finally:
        scenes.TABLE_4_3.clear()
        scenes.TABLE_4_3.update(saved)
    scene = rundir / f"calibration_{k}.toml"
    scene.write_text(text)
    with open(rundir / f"calibration_{k}.log", "w") as log:
        subprocess.run([str(bpm), "run", scene.name, "--fresh"], cwd=rundir, stderr=log, check=True)
    c = lab.read_curve(rundir / f"calibration_{k}.h5", gauge="gauge", specimen_radius=g["radius"])
    return lab.analyse(c)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("size", choices=list(scenes.SIZES))
    ap.add_argument("rundir")
    ap.add_argument("--E", type=float, default=39.6e9)
    ap.add_argument("--nu", type=float, default=0.26)
    ap.add_argument("--ucs", type=float, default=175.6e6)
    ap.add_argument("--tol", type=float, default=0.03)
    ap.add_argument("--max-iter", type=int, default=8)
    ap.add_argument("--bpm", default=str(ROOT / "build" / "solver" / "bpm"))
    ap.add_argument("--allow-unconverged", action="store_true")
    a = ap.parse_args()
    rundir = pathlib.Path(a.rundir).resolve()
    if not (rundir / "sample.h5").exists():
        sys.exit(f"{rundir}/sample.h5 missing: run the chapter's genesis first (make ch4 SIZE={a.size})")
    keys = ("Ec", "Ec_bar", "kn_ks", "kn_ks_bar", "sigma_c", "sigma_sd", "tau_c", "tau_sd")
    p = {k: scenes.TABLE_4_3[k] for k in keys}
    history, prev = [], None
    for k in range(1, a.max_iter + 1):
        r = run_uniaxial(a.bpm, rundir, a.size, p, k)
        err = dict(E=r.E / a.E - 1, nu=r.nu / a.nu - 1, ucs=r.peak_stress / a.ucs - 1)
        history.append(dict(iteration=k, params=dict(p), E=r.E, nu=r.nu, ucs=r.peak_stress, error=err))
        print(f"calibration {k}: E {r.E / 1e9:.2f} GPa ({100 * err['E']:+.1f} %), nu {r.nu:.3f} "
              f"({100 * err['nu']:+.1f} %), UCS {r.peak_stress / 1e6:.1f} MPa ({100 * err['ucs']:+.1f} %)", flush=True)
        if all(abs(e) <= a.tol for e in err.values()):
            break
        expo = 1.0
        if prev is not None and prev[1] != r.nu and prev[0] != p["kn_ks"]:
            expo = math.log(p["kn_ks"] / prev[0]) / math.log(r.nu / prev[1])  # d ln(kn/ks) / d ln(nu)
            expo = min(max(expo, 0.3), 5.0)
        prev = (p["kn_ks"], r.nu)
        sE, snu, sS = a.E / r.E, (a.nu / r.nu) ** expo, a.ucs / r.peak_stress
        p = dict(Ec=p["Ec"] * sE, Ec_bar=p["Ec_bar"] * sE, kn_ks=p["kn_ks"] * snu, kn_ks_bar=p["kn_ks_bar"] * snu,
                 sigma_c=p["sigma_c"] * sS, sigma_sd=p["sigma_sd"] * sS, tau_c=p["tau_c"] * sS, tau_sd=p["tau_sd"] * sS)
    ok = all(abs(e) <= a.tol for e in history[-1]["error"].values())
    result = dict(converged=ok, tolerance=a.tol, targets=dict(E=a.E, nu=a.nu, ucs=a.ucs), iterations=history,
                  params=history[-1]["params"])
    (rundir / "calibration.json").write_text(json.dumps(result, indent=1))
    if not ok:
        print(f"calibration did not reach {a.tol:.0%} of every target in {a.max_iter} tests", file=sys.stderr)
        return 0 if a.allow_unconverged else 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
