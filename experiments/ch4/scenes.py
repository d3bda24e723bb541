"""The scenes of chapter 4 (thesis 4.2-4.6) as data, and the chapter's calibration.

Usage: python -m experiments.ch4.scenes SIZE RUNDIR [NAME ...] writes the named scene files (all by
default; experiments/common/scene.py). Sizes: `small` (CI: a 2,000-ball cylinder of the thesis' shape,
radii as the thesis) and `full` (thesis scale: r 5 mm, h 20 mm, about 10,500 balls). Other chapters
build on `genesis`, `compression` and `material`, overriding keys of the data they return.
"""
import functools
import math
import pathlib
import typing

from experiments.common import calibration, report, scene

# Thesis Table 4.3 with R_min, R_max and sigma_0 of section 4.5; damping 0.7 (thesis 5.2.3).
# Thesis Table 4.3 in SI units (reference/table_4_3.csv, with R_min, R_max, sigma_0 from the 4.5 text and
# the calibration damping of 5.2.3), and the genesis porosity of 4.2 (reference/figures_numbers.csv).
TABLE_4_3 = {**report.micro_parameters("ch4", "table_4_3.csv"),
             "porosity": report.numbers("ch4")["genesis_input_porosity"]}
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
# the 10 MPa triaxial test on both samples. REDUCTION_AS_PRINTED draws the directions of eq 4.3 as the
# thesis prints it, biased towards the axis (E[d_z^2] = 1/2, not 1/3; docs/physics.md 8); the chapter's
# REDUCTION draws them uniformly on the sphere. At full size, aimed at the thesis' 0.2457, the study's
# thesis_target (eq 4.3) and uniform variants ended step 4 at 0.3058 and 0.3036, and this step 4 (target
# 0.34) ends at 0.3204 with eq 4.3 and 0.3200 with uniform directions: the porosity does not favour eq 4.3,
# and uniform directions leave no preferred axis in the sample.
REDUCTION_AS_PRINTED = dict(target_porosity=0.34, r_insert_min=0.5 * TABLE_4_3["rmin"], r_insert_max=TABLE_4_3["rmin"],
                            angle=60.0, max_attempts=2_000_000, max_iterations=6)
REDUCTION = {**REDUCTION_AS_PRINTED, "directions": "uniform"}

# Why the porosity reduction stops short of the thesis' (issue 22 part 3, `make ch4-porosity-study`): the
# genesis with step 4 as printed aimed at the thesis' final porosity instead of 0.34, each variant then
# changing one thing the thesis leaves open (name: what it changes, keys over REDUCTION_AS_PRINTED), with
# POROSITY_STUDY_ROUNDS floater rounds: the insertion, which the study is about, is the same whatever
# follows it, and the porosity it leaves is its own.
THESIS_REDUCED_POROSITY = float(next(r for r in report.read_ref("ch4", "table_4_2.csv")
                                     if r["sample"] == "after_insertion")["porosity"])
POROSITY_STUDY_ROUNDS = 1
POROSITY_STUDY = {
    "chapter": ("step 4 as printed (target 0.34)", {}),
    "thesis_target": (f"target {THESIS_REDUCED_POROSITY:g}", {"target_porosity": THESIS_REDUCED_POROSITY}),
    "angle_30": ("target, angle 30 deg", {"target_porosity": THESIS_REDUCED_POROSITY, "angle": 30.0}),
    "uniform": ("target, uniform directions", {"target_porosity": THESIS_REDUCED_POROSITY, "directions": "uniform"}),
    "fill": ("target, larger voids filled", {"target_porosity": THESIS_REDUCED_POROSITY, "too_large": "fill"}),
    "radius_2": ("target, radii 0.5-2 R_min",
                 {"target_porosity": THESIS_REDUCED_POROSITY, "r_insert_max": 2.0 * TABLE_4_3["rmin"]}),
    "radius_0.25": ("target, radii 0.25-1 R_min",
                    {"target_porosity": THESIS_REDUCED_POROSITY, "r_insert_min": 0.25 * TABLE_4_3["rmin"]}),
}


def porosity_study_run(variant):
    return f"porosity_{variant}"


# The peak change at the lowest porosity the study reached: at full size angle_30 ended step 4 at 0.2807 with
# 51,268 balls (next, radius_0.25 at 0.2824 with 150,853). Its genesis with the chapter's floater rounds
# (REDUCTION's max_iterations; its directions, as the study's, eq 4.3's), and that sample's 10 MPa triaxial test.
POROSITY_LOWEST = "angle_30"
LOWEST_GENESIS, LOWEST_TRIAXIAL = f"genesis_reduced_{POROSITY_LOWEST}", f"triaxial_10_reduced_{POROSITY_LOWEST}"


# What moves the Brazilian strength (issue 22 part 2, `make ch4-brazilian-study`): the chapter's test on
# three packings (each with its own bond strengths), each variant changing one thing: the loading rate (as a
# factor of the chapter's), the platens (planes, or the ISRM jaws), the disc's size in balls (radius and
# thickness scaled together, the ball radii kept), or how far past the peak the test runs (whether a split
# forms later: its T0 is the base's unless the load climbs past the first peak after the base has stopped).
class BrazilianVariant(typing.NamedTuple):
    what: str
    scale: float = 1.0        # disc radius and thickness over the chapter's
    rate: float = 1.0         # loading rate over the chapter's
    platens: str = "planes"   # "planes" or "jaws"
    post_peak: float = 0.7    # the test ends at this fraction of the peak


BRAZILIAN_SEEDS = [SEED, SEED + 1, SEED + 2]
BRAZILIAN_STUDY = {
    "base": BrazilianVariant("the chapter's test"),
    "rate_0.5": BrazilianVariant("half the loading rate", rate=0.5),
    "rate_0.25": BrazilianVariant("a quarter of the loading rate", rate=0.25),
    "jaws": BrazilianVariant("curved jaws (ISRM)", platens="jaws"),
    "disc_0.5": BrazilianVariant("disc 0.5 x", scale=0.5),
    "disc_0.7": BrazilianVariant("disc 0.7 x", scale=0.7),
    "disc_1.4": BrazilianVariant("disc 1.4 x", scale=1.4),
    "post_peak_0.3": BrazilianVariant("on to 30 % of the peak", post_peak=0.3),
}


TENSION = "tension"        # the direct tension test beside the study (brazilian_study.tension_line)
TENSION_STEPS = 60_000     # about 0.4 % strain at the chapter's rate: past the peak (0.22 % at full size)


def direct_tension(name, sample, r, h, v, steps, params):
    """Direct tension of the cylinder (issue 22, what the Brazilian discs could reach): the balls within 2 R_max of
    each end are grips pulled apart along z at +-v; no wall touches the sample, so the energy ledger's boundary
    work is the grips' alone and their force is P = (dW/dt) / (2 v)."""
    scene = tested_sample(sample, steps, params)
    grip = 2.0 * TABLE_4_3["rmax"]
    scene["groups"] = [{"name": n, "shape": "box", "lo": [-2 * r, -2 * r, lo], "hi": [2 * r, 2 * r, hi], "fixed": True,
                        "velocity": [0.0, 0.0, s * v]}
                       for n, s, lo, hi in (("top", 1.0, 0.5 * h - grip, h), ("bottom", -1.0, -h, -0.5 * h + grip))]
    scene["monitors"] = {"energy": True}
    scene["output"] = {"file": f"{name}.h5", "history_interval": 50, "progress_seconds": 30,
                       "history_groups": ["top", "bottom"]}
    return scene


def brazilian_disc(scale, seed):
    return f"genesis_brazil_{scale:g}_{seed}"


def brazilian_test(variant, seed):
    return f"brazil_{variant}_{seed}"


def brazilian_study(size, params):
    """{name: scene} of the Brazilian study: each disc's genesis (brazilian_disc), each test (brazilian_test), and
    the direct tension test of the chapter's cylinder (TENSION)."""
    g, m = SIZES[size], TABLE_4_3
    out = {}
    for seed in BRAZILIAN_SEEDS:
        for scale in dict.fromkeys(v.scale for v in BRAZILIAN_STUDY.values()):
            disc = brazilian_disc(scale, seed)
            out[disc] = genesis(disc, scale * g["disc_radius"], scale * g["disc_thickness"], m["rmin"], m["rmax"],
                                seed, f"sample_{disc}.h5")
        for v, var in BRAZILIAN_STUDY.items():
            r, t, name = var.scale * g["disc_radius"], var.scale * g["disc_thickness"], brazilian_test(v, seed)
            test = brazilian(name, f"sample_{brazilian_disc(var.scale, seed)}.h5", r, t,
                             var.rate * 0.5 * STRAIN_RATE * r, TEST_STEPS, CHECKPOINT, params, var.platens, var.post_peak)
            test["run"]["seed"] = seed  # the packing's own bond strengths
            out[name] = test
    out[TENSION] = direct_tension(TENSION, "sample.h5", g["radius"], g["height"], 0.5 * STRAIN_RATE * g["height"],
                                  TENSION_STEPS, params)
    return out


# Piceance sandstone (Senseny 1983), thesis 4.5: the unconfined row of Table 4.4 (reference/table_4_4.csv)
_LAB = next(r for r in report.read_ref("ch4", "table_4_4.csv") if r["confinement_MPa"] == "0")
TARGETS = dict(E=report.si(_LAB["E_GPa"], "GPa"), nu=report.si(_LAB["nu"], "-"), ucs=report.si(_LAB["peak_stress_MPa"], "MPa"))
TEST_STEPS = 2_000_000  # upper bound; the post-peak rule ends each test
CHECKPOINT = 50000

SIZES = {
    "small": dict(radius=2.87e-3, height=11.48e-3, sweep_radius=1.6e-3, sweep_height=6.4e-3,
                  disc_radius=2.87e-3, disc_thickness=2.87e-3),
    "full": dict(radius=5.0e-3, height=20.0e-3, sweep_radius=5.0e-3, sweep_height=20.0e-3,
                 disc_radius=5.0e-3, disc_thickness=5.0e-3),
}


def material(m):
    """The [material] table of micro-parameter set `m` (keys of TABLE_4_3)."""
    return {"density": m["density"], "Ec": m["Ec"], "kn_ks": m["kn_ks"], "mu": m["mu"], "damping": m["damping"],
            "parallel_bond": {"lambda": m["lam"], "Ec": m["Ec_bar"], "kn_ks": m["kn_ks_bar"],
                              "sigma_c_mean": m["sigma_c"], "sigma_c_sd": m["sigma_sd"],
                              "tau_c_mean": m["tau_c"], "tau_c_sd": m["tau_sd"]}}


def platen(name, z, normal, **extra):
    return {"name": name, "type": "plane", "point": [0.0, 0.0, z], "normal": [0.0, 0.0, normal], **extra}


def cylinder(r, **extra):
    return {"name": "cylinder", "type": "cylinder", "radius": r, "height_from_a": "top", "height_from_b": "bottom",
            **extra}


def genesis(name, r, h, rmin, rmax, seed, sample, reduction=None, m=TABLE_4_3):
    """Genesis steps 1-3 with material `m`; with `reduction` (keys of REDUCTION) step 4 after them."""
    packing = {"region": "cylinder", "radius": r, "height": h, "rmin": rmin, "rmax": rmax,
               "porosity": m["porosity"], "isotropic_stress": m["sigma0"]}
    if reduction:
        packing["porosity_reduction"] = dict(reduction)
    area = {"area_from": "cylinder"}
    output = {"file": f"{name}.h5", "progress_seconds": 30}
    if sample:
        output["sample"] = sample
    return {"run": {"seed": seed, "steps": 1}, "material": material(m),
            "balls": {"source": "packing", "packing": packing},
            "walls": [cylinder(r), platen("top", 0.5 * h, -1.0, **area), platen("bottom", -0.5 * h, 1.0, **area)],
            "output": output}


def tested_sample(sample, steps, params):
    """Run, material and balls of a test on a genesis sample, bonded where the balls touch."""
    return {"run": {"seed": SEED, "steps": steps}, "material": material(params),
            "balls": {"source": "file", "file": sample}, "bonds": {"install": "touching"}}


def compression(name, sample, r, h, sigma3, v, steps, checkpoint, params=TABLE_4_3):
    """Uniaxial (sigma3 = 0: no cylinder, gauge balls) or triaxial (servo cylinder) test."""
    ramp = 2000
    output = {"file": f"{name}.h5", "history_interval": 100, "checkpoint_interval": checkpoint,
              "progress_seconds": 30}
    scene = tested_sample(sample, steps, params)
    if sigma3 == 0:  # no radial wall (thesis 4.3)
        area = {"area": math.pi * r * r}
        scene["walls"] = [platen("top", 0.5 * h, -1.0, **area, velocity=[0.0, 0.0, -v], ramp_steps=ramp),
                          platen("bottom", -0.5 * h, 1.0, **area, velocity=[0.0, 0.0, v], ramp_steps=ramp)]
        # Gauge balls near the mid-height surface (thesis 4.3; physics.md 17 #26).
        scene["groups"] = [gauge_group(r, h, params)]
        output["history_groups"] = ["gauge"]
    else:
        servo = {"stress": sigma3, "vmax": 0.5, "steps": CONFINE_STEPS}
        scene["walls"] = [
            cylinder(r, servo={"stress": sigma3, "vmax": 0.5, "alpha": CYLINDER_SERVO_ALPHA}),
            platen("top", 0.5 * h, -1.0, area_from="cylinder", servo=servo, velocity=[0.0, 0.0, -v], ramp_steps=ramp),
            platen("bottom", -0.5 * h, 1.0, area_from="cylinder", servo=servo, velocity=[0.0, 0.0, v], ramp_steps=ramp)]
    scene["stop"] = [{"type": "post_peak", "wall": "top", "fraction": 0.8, "min_peak": sigma3 + 20e6}]
    scene["output"] = output
    return scene


JAW_RADIUS = 1.5  # ISRM (1978) Brazilian jaws: radius 1.5 x the disc's (physics.md 11.3)


def brazilian(name, sample, r, t, v, steps, checkpoint, params=TABLE_4_3, platens="planes", post_peak=0.7):
    """Diametral compression of a disc (axis z) along x (thesis 2.2.3, 4.3) between two planes, or between
    two curved jaws as the ISRM method (`platens` "jaws": cylinders of JAW_RADIUS x r whose inner faces
    touch the disc at x = +-r), until the load falls to `post_peak` of its peak."""
    scene = tested_sample(sample, steps, params)
    motion = {"ramp_steps": 2000, "area": 2 * r * t}
    if platens == "planes":
        scene["walls"] = [{"name": n, "type": "plane", "point": [s * r, 0.0, 0.0], "normal": [-s, 0.0, 0.0],
                           "velocity": [-s * v, 0.0, 0.0], **motion} for n, s in (("xplus", 1.0), ("xminus", -1.0))]
    else:
        scene["walls"] = [{"name": n, "type": "cylinder", "point": [s * (1.0 - JAW_RADIUS) * r, 0.0, 0.0],
                           "axis": [0.0, 0.0, 1.0], "radius": JAW_RADIUS * r, "height": t,
                           "velocity": [-s * v, 0.0, 0.0], **motion} for n, s in (("xplus", 1.0), ("xminus", -1.0))]
    # Load drops from the balls under the line loads settling break few bonds: the test ends at `post_peak`
    # of a peak above 8 MPa of F/(D t) once 20 bonds have broken, or (planes) at 2 % diametral strain;
    # between jaws, which that rule cannot measure, at `steps` at the latest.
    scene["stop"] = [{"type": "post_peak", "wall": "xplus", "fraction": post_peak, "min_peak": 8.0e6, "min_cracks": 20}]
    if platens == "planes":
        scene["stop"].append({"type": "axial_strain", "wall_a": "xplus", "wall_b": "xminus", "strain": 0.02})
    scene["output"] = {"file": f"{name}.h5", "history_interval": 100, "checkpoint_interval": checkpoint,
                       "progress_seconds": 30}
    return scene


def gauge_group(r, h, params):
    """Gauge balls near the mid-height surface (thesis 4.3; physics.md 17 #26)."""
    return {"name": "gauge", "shape": "cylinder_shell", "inner": r - 2.5 * params["rmax"], "outer": r,
            "z_lo": -0.1 * h, "z_hi": 0.1 * h}


def gauge_variant(scene, r, h, params):
    """A triaxial test that also records the radial strain of its gauge balls (they change nothing else), its
    history alone."""
    out = dict(scene, groups=[gauge_group(r, h, params)])
    out["output"] = dict(scene["output"], file=scene["output"]["file"].replace(".h5", "_gauge.h5"),
                         history_groups=["gauge"], end_snapshots=False)
    return out


def calibrated(rundir):
    """Table 4.3 with the micro-parameters the chapter's calibration found, if it ran."""
    return calibration.calibrated(rundir, TABLE_4_3)


def calibrations(size, rundir):
    """The chapter's calibration (thesis 4.5): Table 4.3 to the Piceance sandstone, uniaxial tests on the
    genesis sample at the production loading rate, in the run folder itself."""
    g = SIZES[size]
    r, h = g["radius"], g["height"]
    test = functools.partial(uniaxial_on, "sample.h5", r, h)
    return {"": calibration.Calibration(pathlib.Path(rundir), TABLE_4_3, TARGETS, test, r)}


def uniaxial_on(sample, r, h, name, params):
    """The chapter's uniaxial test `name` on `sample` (a cylinder r x h) with micro-parameters `params`."""
    return compression(name, sample, r, h, 0.0, 0.5 * STRAIN_RATE * h, TEST_STEPS, CHECKPOINT, params)


def sweep_run(size, ratio):
    """The run of Table 4.1's row `ratio`. Where the sweep's cylinder is the sample's (SIZE=full), the
    R_max/R_min = 2.8 row (Table 4.3's radii, the same seed) is the genesis sample itself."""
    g = SIZES[size]
    same = (g["sweep_radius"], g["sweep_height"]) == (g["radius"], g["height"])
    return "genesis" if same and ratio == RATIOS[0] else f"genesis_ratio_{ratio:g}"


def scenes(size, rundir):
    """Every scene of the chapter, keyed by run name: the geneses with Table 4.3, the laboratory tests
    with the calibrated set (`calibrated`)."""
    g = SIZES[size]
    m, params = TABLE_4_3, calibrated(rundir)
    r, h = g["radius"], g["height"]
    v = 0.5 * STRAIN_RATE * h  # per platen
    out = {"genesis": genesis("genesis", r, h, m["rmin"], m["rmax"], SEED, "sample.h5"),
           "genesis_disc": genesis("genesis_disc", g["disc_radius"], g["disc_thickness"], m["rmin"], m["rmax"],
                                   SEED, "sample_disc.h5")}
    for ratio in RATIOS:
        name = sweep_run(size, ratio)
        if name != "genesis":
            out[name] = genesis(name, g["sweep_radius"], g["sweep_height"], m["rmax"] / ratio, m["rmax"], SEED, None)
    out["uniaxial"] = uniaxial_on("sample.h5", r, h, "uniaxial", params)
    # quasi-static check (speed against error): the same test at half the loading rate
    out["uniaxial_half_rate"] = compression("uniaxial_half_rate", "sample.h5", r, h, 0.0, 0.5 * v, TEST_STEPS,
                                            CHECKPOINT, params)
    for s3 in CONFINEMENTS_MPA:
        out[f"triaxial_{s3}"] = compression(f"triaxial_{s3}", "sample.h5", r, h, s3 * 1e6, v, TEST_STEPS, CHECKPOINT,
                                            params)
        # Table 4.5's readings with gauge-ball radial strain (`make ch4-moduli`)
        out[f"triaxial_{s3}_gauge"] = gauge_variant(out[f"triaxial_{s3}"], r, h, params)
    # Table 4.2 / Fig 4.2: triaxial_10 on sample.h5 against the same test on the reduced sample.
    out["genesis_reduced"] = genesis("genesis_reduced", r, h, m["rmin"], m["rmax"], SEED, "sample_reduced.h5",
                                     REDUCTION)
    out["triaxial_10_reduced"] = compression("triaxial_10_reduced", "sample_reduced.h5", r, h, 10e6, v, TEST_STEPS,
                                             CHECKPOINT, params)
    out[LOWEST_GENESIS] = genesis(LOWEST_GENESIS, r, h, m["rmin"], m["rmax"], SEED, f"sample_reduced_{POROSITY_LOWEST}.h5",
                                  {**REDUCTION_AS_PRINTED, **POROSITY_STUDY[POROSITY_LOWEST][1]})
    out[LOWEST_TRIAXIAL] = compression(LOWEST_TRIAXIAL, f"sample_reduced_{POROSITY_LOWEST}.h5", r, h, 10e6, v, TEST_STEPS,
                                       CHECKPOINT, params)
    out["brazilian"] = brazilian("brazilian", "sample_disc.h5", g["disc_radius"], g["disc_thickness"],
                                 0.5 * STRAIN_RATE * g["disc_radius"], TEST_STEPS, CHECKPOINT, params)
    out.update(brazilian_study(size, params))
    for variant, (_, keys) in POROSITY_STUDY.items():
        name = porosity_study_run(variant)
        out[name] = genesis(name, r, h, m["rmin"], m["rmax"], SEED, None,
                            {**REDUCTION_AS_PRINTED, **keys, "max_iterations": POROSITY_STUDY_ROUNDS})
    return out


if __name__ == "__main__":
    scene.main("Chapter 4", SIZES, scenes)
