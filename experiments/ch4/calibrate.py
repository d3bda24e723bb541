"""Calibrate micro-parameters to target macro-properties (thesis 4.5, done by hand there).

Usage: python calibrate.py SIZE RUNDIR [--E 39.6e9 --nu 0.26 --ucs 175.6e6 --tol 0.03 --max-iter 8]
                          [--start PARAMS.json --radius R --height H]

--start names a JSON object of starting micro-parameters (keys of scenes.TABLE_4_3, e.g. another
chapter's table; missing keys keep Table 4.3's) and --radius/--height the specimen [m] when it is
not the chapter-4 SIZE's, so another chapter's sample is calibrated with the same command.

Runs uniaxial tests on the chapter's genesis sample (RUNDIR/sample.h5, packed once; the
positions stay fixed while the micro-parameters change) and updates, after each test:
  E   : both moduli E_c and E_c_bar scaled by E_target / E        (E is proportional to them)
  nu  : both stiffness ratios k_n/k_s scaled by (nu_target / nu)^p, p from the secant of the
        last two tests (p = 1 at first)                          (nu grows with k_n/k_s)
  UCS : both strength means and deviations scaled by UCS_target / UCS (strength proportional)
until all three are within `tol` of their targets, or reports that it cannot get there in
`max-iter` tests (exit status 1, or 0 with --allow-unconverged, as the chapter pipeline uses it).
Writes RUNDIR/calibration.json: every iteration and the result. Each test is the chapter's
uniaxial test (production loading rate) with checkpoints; given again, the command reuses the
tests already complete and resumes an interrupted one.
"""
import argparse
import json
import math
import pathlib
import shlex
import subprocess
import sys


HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(ROOT / "analysis"))
sys.path.insert(0, str(HERE))
import scenes  # noqa: E402
from bpm_analysis import lab, runs  # noqa: E402


def run_uniaxial(bpm, rundir, g, base, params, k):
    text = scenes.compression(f"calibration_{k}", "sample.h5", g["radius"], g["height"], 0.0,
                              0.5 * scenes.STRAIN_RATE * g["height"], 2_000_000, 50000, {**base, **params})
    scene, out = rundir / f"calibration_{k}.toml", rundir / f"calibration_{k}.h5"
    if scene.exists() and scene.read_text() == text and runs.run_complete(out):
        print(f"calibration {k}: reusing {out.name}", flush=True)
    else:  # a new test, or one that was interrupted: it continues from its checkpoint
        if not scene.exists() or scene.read_text() != text:
            pathlib.Path(f"{out}.ckpt").unlink(missing_ok=True)  # written for other parameters
            scene.write_text(text)
        with open(rundir / f"calibration_{k}.log", "a") as log:
            subprocess.run([*shlex.split(bpm), "run", scene.name], cwd=rundir, stderr=log, check=True)
    return lab.analyse(lab.read_curve(out, gauge="gauge", specimen_radius=g["radius"]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("size", help=f"one of {', '.join(scenes.SIZES)}, or any name with --radius and --height")
    ap.add_argument("rundir")
    ap.add_argument("--E", type=float, default=39.6e9)
    ap.add_argument("--nu", type=float, default=0.26)
    ap.add_argument("--ucs", type=float, default=175.6e6)
    ap.add_argument("--tol", type=float, default=0.03)
    ap.add_argument("--max-iter", type=int, default=8)
    ap.add_argument("--bpm", default=str(ROOT / "build" / "solver" / "bpm"),
                    help="solver command, with its launcher if any (e.g. 'srun -c 8 build/solver/bpm')")
    ap.add_argument("--allow-unconverged", action="store_true")
    ap.add_argument("--start", help="JSON file of starting micro-parameters (default: thesis Table 4.3)")
    ap.add_argument("--radius", type=float, help="specimen radius [m] (default: the SIZE's)")
    ap.add_argument("--height", type=float, help="specimen height [m] (default: the SIZE's)")
    a = ap.parse_args()
    if (a.radius is None or a.height is None) and a.size not in scenes.SIZES:
        ap.error(f"size {a.size!r} is not one of {', '.join(scenes.SIZES)}: give --radius and --height")
    g = {**scenes.SIZES.get(a.size, {}), **{k: v for k, v in (("radius", a.radius), ("height", a.height)) if v}}
    base = {**scenes.TABLE_4_3, **(json.loads(pathlib.Path(a.start).read_text()) if a.start else {})}
    rundir = pathlib.Path(a.rundir).resolve()
    if not (rundir / "sample.h5").exists():
        sys.exit(f"{rundir}/sample.h5 missing: run the chapter's genesis first (make ch4 SIZE={a.size})")
    keys = ("Ec", "Ec_bar", "kn_ks", "kn_ks_bar", "sigma_c", "sigma_sd", "tau_c", "tau_sd")
    p = {k: base[k] for k in keys}
    history, prev = [], None
    for k in range(1, a.max_iter + 1):
        r = run_uniaxial(a.bpm, rundir, g, base, p, k)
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
    tmp = rundir / "calibration.json.tmp"  # atomic: scene writers running in parallel (make -j) read it
    tmp.write_text(json.dumps(result, indent=1))
    tmp.replace(rundir / "calibration.json")
    if not ok:
        print(f"calibration did not reach {a.tol:.0%} of every target in {a.max_iter} tests", file=sys.stderr)
        return 0 if a.allow_unconverged else 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
