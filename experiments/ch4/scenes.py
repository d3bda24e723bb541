"""Write the scene files of chapter 4 (thesis 4.2-4.6) for one size into a run folder.

Usage: python scenes.py SIZE OUTDIR. A file is rewritten only when its text changes, so Make
does not redo finished runs. Sizes: `small` (CI: a 2,000-ball cylinder of the thesis' shape,
radii as the thesis) and `full` (thesis scale: r 5 mm, h 20 mm, about 10,500 balls).
"""
import json
import math
import os
import pathlib
import sys

# Thesis Table 4.3 with R_min, R_max and sigma_0 of section 4.5; damping 0.7 (thesis 5.2.3).
TABLE_4_3 = dict(density=3400.0, Ec=37.9e9, kn_ks=1.9, mu=0.6, lam=1.0, Ec_bar=38.9e9, kn_ks_bar=1.9,
                 sigma_c=156e6, sigma_sd=35e6, tau_c=156e6, tau_sd=35e6, rmin=0.14e-3, rmax=0.392e-3,
                 sigma0=1.0e6, porosity=0.35, damping=0.7)
SEED = 10000                    # thesis 5.2.3: "the default seed"
CONFINEMENTS_MPA = [10, 20, 30, 50]
RATIOS = [2.8, 5.0, 10.0, 15.0]  # Table 4.1, R_max fixed at 0.392 mm
STRAIN_RATE = 5.0                # 1/s: 0.05 m/s per platen on the 20 mm cylinder (physics.md 7.2)
CONFINE_STEPS = 20000            # triaxial: all walls servo-controlled at sigma_3 before loading
# Servo gain factor of the confining cylinder (physics.md 7.1: stable for 0 < alpha < 1; PFC 5's default
# 0.8): at the solver's 0.5 the full-size 10 MPa test's sigma_3 lagged 1.44 % behind the dilating sample
# after its peak, at 0.8 0.80 % (peak -0.2 %, E and nu unchanged), within the 1 % the tests must hold.
CYLINDER_SERVO_ALPHA = 0.8
# Thesis 4.4, Table 4.2 / Fig 4.2: the genesis sample again, then balls of 0.5-1 R_min inserted
# into its voids (genesis step 4) down to porosity 0.34 (the floaters' growth then takes it lower;
# thesis: 0.3748 -> 0.2457), with 6 floater rounds, which keep the small genesis to minutes; and
# the 10 MPa triaxial test on both samples.
REDUCTION = dict(target_porosity=0.34, r_insert_min=0.5 * TABLE_4_3["rmin"], r_insert_max=TABLE_4_3["rmin"],
                 angle=60.0, max_attempts=2_000_000, max_iterations=6)

SIZES = {
    "small": dict(radius=2.87e-3, height=11.48e-3, sweep_radius=1.6e-3, sweep_height=6.4e-3,
                  disc_radius=2.87e-3, disc_thickness=2.87e-3),
    "full": dict(radius=5.0e-3, height=20.0e-3, sweep_radius=5.0e-3, sweep_height=20.0e-3,
                 disc_radius=5.0e-3, disc_thickness=5.0e-3),
}

MATERIAL = """[material]
density = {density}
Ec = {Ec}
kn_ks = {kn_ks}
mu = {mu}
damping = {damping}

[material.parallel_bond]
lambda = {lam}
Ec = {Ec_bar}
kn_ks = {kn_ks_bar}
sigma_c_mean = {sigma_c}
sigma_c_sd = {sigma_sd}
tau_c_mean = {tau_c}
tau_c_sd = {tau_sd}
"""

CONTAINER = """[[walls]]
name = "cylinder"
type = "cylinder"
radius = {r}
height_from_a = "top"
height_from_b = "bottom"
{cylinder_extra}
[[walls]]
name = "top"
type = "plane"
point = [0.0, 0.0, {zt}]
normal = [0.0, 0.0, -1.0]
{area}
{top_extra}
[[walls]]
name = "bottom"
type = "plane"
point = [0.0, 0.0, {zb}]
normal = [0.0, 0.0, 1.0]
{area}
{bottom_extra}
"""


def genesis(name, r, h, rmin, rmax, seed, sample, reduction=None):
    """Genesis steps 1-3; with `reduction` (keys of REDUCTION) step 4 after them, the same steps 1-3."""
    m = TABLE_4_3
    walls = CONTAINER.format(r=r, zt=0.5 * h, zb=-0.5 * h, area='area_from = "cylinder"', cylinder_extra="",
                             top_extra="", bottom_extra="")
    step4, then = "", ""
    if reduction:
        step4 = "\n[balls.packing.porosity_reduction]\n" + "".join(f"{k} = {v}\n" for k, v in reduction.items())
        then = " Then insert balls into the voids (thesis 4.4)."
    return f"""# Chapter 4 genesis (thesis 4.2, physics.md 8): pack, install {m['sigma0']:.3g} Pa, remove floaters.{then}
[run]
seed = {seed}
steps = 1

{MATERIAL.format(**m)}
[balls]
source = "packing"

[balls.packing]
region = "cylinder"
radius = {r}
height = {h}
rmin = {rmin}
rmax = {rmax}
porosity = {m['porosity']}
isotropic_stress = {m['sigma0']}
{step4}
{walls}
[output]
file = "{name}.h5"
progress_seconds = 30
{f'sample = "{sample}"' if sample else ''}
"""


def tested_sample(sample, steps, params):
    """Run, material and balls of a test on a genesis sample, bonded where the balls touch."""
    return f"""[run]
seed = {SEED}
steps = {steps}

{MATERIAL.format(**params)}
[balls]
source = "file"
file = "{sample}"

[bonds]
install = "touching"
"""


def compression(name, sample, r, h, sigma3, v, steps, checkpoint, params=TABLE_4_3):
    """Uniaxial (sigma3 = 0: no cylinder, gauge balls) or triaxial (servo cylinder) test."""
    m = params
    ramp = 2000
    gauge = ""
    if sigma3 == 0:
        walls = CONTAINER.format(r=r, zt=0.5 * h, zb=-0.5 * h, area=f"area = {math.pi * r * r}", cylinder_extra="",
                                 top_extra=f"velocity = [0.0, 0.0, {-v}]\nramp_steps = {ramp}",
                                 bottom_extra=f"velocity = [0.0, 0.0, {v}]\nramp_steps = {ramp}")
        walls = walls[walls.index("[[walls]]\nname = \"top\""):]  # no radial wall (thesis 4.3)
        # Gauge balls near the mid-height surface (thesis 4.3; physics.md 17 #26).
        gauge = f"""[[groups]]
name = "gauge"
shape = "cylinder_shell"
inner = {r - 2.5 * m['rmax']}
outer = {r}
z_lo = {-0.1 * h}
z_hi = {0.1 * h}
"""
        stop_wall = "top"
    else:
        servo = f"servo = {{ stress = {sigma3}, vmax = 0.5, steps = {CONFINE_STEPS} }}"
        walls = CONTAINER.format(r=r, zt=0.5 * h, zb=-0.5 * h, area='area_from = "cylinder"',
                                 cylinder_extra=f"servo = {{ stress = {sigma3}, vmax = 0.5, alpha = {CYLINDER_SERVO_ALPHA} }}",
                                 top_extra=f"{servo}\nvelocity = [0.0, 0.0, {-v}]\nramp_steps = {ramp}",
                                 bottom_extra=f"{servo}\nvelocity = [0.0, 0.0, {v}]\nramp_steps = {ramp}")
    return f"""# Chapter 4 {'uniaxial' if sigma3 == 0 else f'triaxial ({sigma3 / 1e6:g} MPa)'} compression (thesis 4.3, 4.6).
{tested_sample(sample, steps, params)}
{walls}
{gauge}
[[stop]]
type = "post_peak"
wall = "top"
fraction = 0.8
min_peak = {sigma3 + 20e6}

[output]
file = "{name}.h5"
history_interval = 100
checkpoint_interval = {checkpoint}
progress_seconds = 30
{'history_groups = ["gauge"]' if sigma3 == 0 else ''}
"""


def brazilian(name, sample, r, t, v, steps, checkpoint, params=TABLE_4_3):
    """Diametral compression of a disc between two planes (thesis 2.2.3, 4.3)."""
    return f"""# Chapter 4 Brazilian test (thesis 4.3): disc of diameter {2 * r} m, thickness {t} m, loaded along x.
{tested_sample(sample, steps, params)}
[[walls]]
name = "xplus"
type = "plane"
point = [{r}, 0.0, 0.0]
normal = [-1.0, 0.0, 0.0]
velocity = [{-v}, 0.0, 0.0]
ramp_steps = 2000
area = {2 * r * t}

[[walls]]
name = "xminus"
type = "plane"
point = [{-r}, 0.0, 0.0]
normal = [1.0, 0.0, 0.0]
velocity = [{v}, 0.0, 0.0]
ramp_steps = 2000
area = {2 * r * t}

# Load drops from the balls under the line loads settling break few bonds: the test ends at 70 %
# of a peak above 8 MPa of F/(D t) once 20 bonds have broken, or at 2 % diametral strain.
[[stop]]
type = "post_peak"
wall = "xplus"
fraction = 0.7
min_peak = 8.0e6
min_cracks = 20

[[stop]]
type = "axial_strain"
wall_a = "xplus"
wall_b = "xminus"
strain = 0.02

[output]
file = "{name}.h5"
history_interval = 100
checkpoint_interval = {checkpoint}
progress_seconds = 30
"""


def calibrated(rundir):
    """Table 4.3 with the micro-parameters the chapter's calibration found (calibrate.py), if it ran."""
    p = pathlib.Path(rundir) / "calibration.json"
    return {**TABLE_4_3, **(json.loads(p.read_text())["params"] if p.exists() else {})}


def sweep_run(size, ratio):
    """The run of Table 4.1's row `ratio`. Where the sweep's cylinder is the sample's (SIZE=full), the
    R_max/R_min = 2.8 row (Table 4.3's radii, the same seed) is the genesis sample itself."""
    g = SIZES[size]
    same = (g["sweep_radius"], g["sweep_height"]) == (g["radius"], g["height"])
    return "genesis" if same and ratio == RATIOS[0] else f"genesis_ratio_{ratio:g}"


def scenes(size, params=TABLE_4_3):
    """Genesis scenes with Table 4.3; the laboratory tests with `params` (the calibrated set)."""
    g = SIZES[size]
    m = TABLE_4_3
    r, h = g["radius"], g["height"]
    v = 0.5 * STRAIN_RATE * h  # per platen
    out = {"genesis": genesis("genesis", r, h, m["rmin"], m["rmax"], SEED, "sample.h5"),
           "genesis_disc": genesis("genesis_disc", g["disc_radius"], g["disc_thickness"], m["rmin"], m["rmax"],
                                   SEED, "sample_disc.h5")}
    for ratio in RATIOS:
        name = sweep_run(size, ratio)
        if name != "genesis":
            out[name] = genesis(name, g["sweep_radius"], g["sweep_height"], m["rmax"] / ratio, m["rmax"], SEED, None)
    steps = 2_000_000  # upper bound; the post-peak rule ends each test
    out["uniaxial"] = compression("uniaxial", "sample.h5", r, h, 0.0, v, steps, 50000, params)
    # quasi-static check (speed against error): the same test at half the loading rate
    out["uniaxial_half_rate"] = compression("uniaxial_half_rate", "sample.h5", r, h, 0.0, 0.5 * v, steps, 50000, params)
    for s3 in CONFINEMENTS_MPA:
        out[f"triaxial_{s3}"] = compression(f"triaxial_{s3}", "sample.h5", r, h, s3 * 1e6, v, steps, 50000, params)
    # Table 4.2 / Fig 4.2: triaxial_10 on sample.h5 against the same test on the reduced sample.
    out["genesis_reduced"] = genesis("genesis_reduced", r, h, m["rmin"], m["rmax"], SEED, "sample_reduced.h5",
                                     REDUCTION)
    out["triaxial_10_reduced"] = compression("triaxial_10_reduced", "sample_reduced.h5", r, h, 10e6, v, steps, 50000,
                                             params)
    out["brazilian"] = brazilian("brazilian", "sample_disc.h5", g["disc_radius"], g["disc_thickness"],
                                 0.5 * STRAIN_RATE * g["disc_radius"], steps, 50000, params)
    return out


def write_if_changed(path, text):
    """Atomically (make -j may run a chapter's scenes.py twice at once), and only when the text changes."""
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if not path.exists() or path.read_text() != text:
        tmp = path.with_name(f".{path.name}.{os.getpid()}")
        tmp.write_text(text)
        os.replace(tmp, path)


def main(size, outdir):
    outdir = pathlib.Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    for name, text in scenes(size, calibrated(outdir)).items():
        write_if_changed(outdir / f"{name}.toml", text)


if __name__ == "__main__":
    if len(sys.argv) != 3 or sys.argv[1] not in SIZES:
        sys.exit(f"usage: {sys.argv[0]} {{{'|'.join(SIZES)}}} OUTDIR")
    main(sys.argv[1], sys.argv[2])
