"""The scenes of chapter 7 (thesis 7.1: P and S waves, the radiation of a single-particle dislocation) as data.

Usage: python -m experiments.ch7.scenes SIZE RUNDIR [NAME ...] writes the named scene files (all by
default; experiments/common/scene.py). Sizes: `small` (CI) and `full`.

The sample (thesis HRS1: the Table 4.3 micro-parameters as chapter 4 calibrated them, damping 0.05236,
on a cylinder; the thesis gives no dimensions):
  small  chapter 4's own small sample (runs/ch4/small/sample.h5: 2,000 balls, r 2.87 mm, h 11.48 mm, the
         Table 4.3 radii, mean diameter about 0.5 mm), so that CI makes no sample of its own; its density,
         E and nu are those of chapter 4's last calibration test (the uniaxial test of the calibrated
         micro-parameters on this sample, damping 0.7). The thesis' frequencies then give wavelengths of
         about 5 mean diameters (the thesis: 10) and the receivers lie 1 to 3 P wavelengths from the source.
  full   HRS1 itself: about 80,000 balls of mean diameter 0.247 mm (R_min 0.065 mm, R_max 0.182 mm,
         R_max/R_min 2.8, thesis 7.1) in a cylinder r 3.5 mm, h 31 mm (the volume that holds 80,000 such
         balls, long enough for six receivers from 14 mm on), with its own uniaxial test at damping 0.05236.

Each wave run starts from rest on the unloaded sample, bonded where the balls touch, and records the receivers
its figures read: the P and S runs the axis line and their source ball, the radiation runs the ring and theirs
(recording every receiver in every run would add 69 to 144 % to each run's records). Each has a reference run, the same scene with the source's amplitude 0 (its ball held still for
the pulse's duration), to be subtracted from it: the unloaded sample moves as its locked-in genesis stress
relaxes (thesis Fig 7.5's "existing kinetic energies"), and the difference is the source's wave alone.
  axis_NNN  six receivers on the axis, at AXIS_DISTANCES from the P and S source (thesis Fig 7.4);
  ring_NNN  eight receivers counter-clockwise about the axis in the mid-plane, the first along the force of
            the radiation source (thesis Fig 7.6b);
  source_axis, source_centre  the two source balls themselves.
Sources (thesis 7.1): one period of a sine, velocity prescribed, after t0 = 0.015 ms; P at 1.8 MHz along the
axis, S at 1.1 MHz across it, both from the ball nearest the axis point SOURCE_OFFSET above the bottom; the
radiation source (the single-particle dislocation, Fig 7.6) at 1.8 MHz along y from the ball nearest the centre.
Every run is made twice: free faces, and with a quiet boundary on the sample's side, bottom and top
(docs/physics.md 18.3) of the sample's bulk density and its E, nu (eqs 2.33-2.34).
Speed against wavelength: sweep_K_X (K p or s, quiet faces) fires the same source with the frequency whose
wavelength at eqs 2.33-2.34's speed is X mean ball diameters (SIZES' sweep, SWEEP_DELAY), and records the axis.

Seismograms of a triaxial test (thesis Figs 7.1-7.3, 7.8): chapter 5's test TRIAXIAL_TEST (S7 at 20 MPa to
1 % axial strain, energy ledger and acoustic emission) with a 3 x 3 x 3 array of receivers inside the sample,
at a fixed time step (the smallest automatic step of chapter 5's run of it), once as chapter 5 loads it and
once with platens that slow down on abrupt failure (SLOW, thesis 7.2), so that events can be told apart; and
chapter 6's H1 (H1_RUN, to failure) with the same array and only its cracks' times.
"""
import json
import math
import os
import pathlib

import h5py
from bpm_analysis import lab, runs

from experiments.ch4 import scenes as ch4
from experiments.ch5 import scenes as ch5
from experiments.ch6 import scenes as ch6
from experiments.common import calibration, report, scene
from experiments.common.scene import override, rounded

NUMBERS = report.numbers("ch7")
TABLE_4_3 = ch4.TABLE_4_3
DAMPING = NUMBERS["HRS1_alpha"]
T0 = NUMBERS["source_t0"] * 1e-3               # [s]
F_P = NUMBERS["source_frequency_P"] * 1e6      # [Hz]
F_S = NUMBERS["source_frequency_S"] * 1e6
AMPLITUDE = 0.1   # source speed [m/s] (the thesis gives none): a strain of about 2e-5, elastic throughout
SOURCE_OFFSET = 1.0e-3  # the P and S source's height above the sample's bottom [m]
RUNS = report.EXPERIMENTS.parent / "runs"
# HRS1 (thesis 7.1): mean diameter 0.247 mm = (R_min + R_max), R_max/R_min = 2.8
HRS1_RMIN = NUMBERS["min_wavelength"] / 10 / (1 + 2.8)
# `wave_records`, `triaxial_records`: how the wave and triaxial runs record (output keys). At full the records are
# float32 and sampled every 4 steps (about 27 ns, 20 samples a period at 1.8 MHz) in the wave runs and every 16
# (214 ns, Nyquist 2.3 MHz) in the triaxial ones, so that the chapter's runs fit runs/README.md's size budget.
SIZES = {
    "small": dict(radius=ch4.SIZES["small"]["radius"], height=ch4.SIZES["small"]["height"], ring=2.0e-3,
                  axis=[3.0e-3 + 1.0e-3 * k for k in range(6)], sample="../../ch4/small/sample.h5",
                  wave_records={"receiver_interval": 1}, triaxial_records={"receiver_interval": 4}, sweep=[4, 6, 8]),
    "full": dict(radius=3.5e-3, height=31.0e-3, ring=2.5e-3,
                 axis=[NUMBERS["min_source_receiver_distance"] + 2.0e-3 * k for k in range(6)], sample="sample_hrs1.h5",
                 wave_records={"receiver_interval": 4, "receiver_dtype": "float32"},
                 triaxial_records={"receiver_interval": 16, "receiver_dtype": "float32"}, sweep=[5, 10, 20, 30]),
}
KINDS = {  # run kind: (source ball, frequency, direction)
    "p": ("axis", F_P, [0.0, 0.0, 1.0]),
    "s": ("axis", F_S, [1.0, 0.0, 0.0]),
    "radiation": ("centre", F_P, [0.0, 1.0, 0.0]),
}
BOUNDARIES = ["free", "quiet"]
EXPORTED = "p_quiet"  # the wave run written as seismological files, with its displacements and energy ledger
TRAVEL = 3.0  # each run lasts t0 + one period + the S travel to the farthest receiver, this many times over
# Speed against wavelength: P and S pulses, quiet faces, the axis receivers only, whose wavelength at the speed of
# eqs 2.33-2.34 is each of SIZES[size]["sweep"] times the mean ball diameter R_min + R_max. Each starts after
# SWEEP_DELAY (its reference run takes out the sample's relaxation, as for the others) and lasts until its wave
# has crossed the farthest receiver SWEEP_TRAVEL times over.
SWEEP_DELAY = 2.0e-6  # [s]
SWEEP_TRAVEL = 1.5


# Chapter 5's triaxial test and the slowdown of its platens: at a crack in a window of 100 steps (about 1.1 us)
# the platens fall to 2 % of their speed, then recover over 5,000 steps (55 us; at SIZE=small the test breaks
# about 600 bonds in 200,000 steps). At 3 cracks, 5 % and 2,000 steps the isolated events went from 12 to 11.
# SLOW_CRACKS is the number of cracks in a window that slows them, per size. At full (10,578 balls against 502)
# the cracks of chapter 5's loading would, at one crack, hold the platens slow for 78 % of its steps, against 57 % at
# small; at 8 cracks for 55 %. (One crack held them so long that the full run had reached 0.43 % axial strain, of
# 1 %, after 254,000 steps.)
TRIAXIAL_TEST = "s52_S7"
SLOW = {"window": 100, "factor": 0.02, "recover": 5000}
SLOW_CRACKS = {"small": 1, "full": 8}
TRIAXIAL_RUNS = {"triaxial": False, "triaxial_slowed": True}


def shortest_step(run):
    """The shortest time step [s] a run took: the fixed step at which a rerun of it records its receivers."""
    with h5py.File(run, "r") as f:
        return float(f["history/dt"][()].min())


def triaxial(name, size, slowed):
    """Chapter 5's TRIAXIAL_TEST with a receiver array, at the fixed step; its platens slowed if `slowed`."""
    ch5dir = RUNS / "ch5" / size
    dt = shortest_step(ch5dir / f"{TRIAXIAL_TEST}.h5")
    data = ch5.scenes(size, ch5dir)[TRIAXIAL_TEST]
    sample = data["balls"]["file"]
    r, h = ch5.geometry(size)["radius"], ch5.geometry(size)["height"]
    data = override(data, {"balls": {"file": f"../../ch5/{size}/{sample}"}, "timestep": {"mode": "fixed", "value": rounded(dt, ".6g")},
                           "output": {"file": f"{name}.h5", "end_snapshots": False, **SIZES[size]["triaxial_records"]}})
    data["receivers"] = receiver_array(r, h)
    if slowed:
        for w in data["walls"]:
            if w["name"] in ("top", "bottom"):
                w["slow"] = {"cracks": SLOW_CRACKS[size], **SLOW}
    return data


# Chapter 6's H1 (section 6.3: 72,551 balls at full, 20 MPa, to failure) with the same array, the thesis' "sample
# of the size of H1" (7.2). Its seismograms need only when the bonds broke: the cracks' times, no monitors (its
# energy ledger and events are chapter 6's run), so that it fits runs/README.md's size budget.
H1_RUN = "triaxial_h1"


def receiver_array(r, h):
    """The 3 x 3 x 3 array of receivers (thesis Fig 7.8) in a cylinder of radius r and height h."""
    return [{"name": "array", "grid": {"lo": [-0.5 * r, -0.5 * r, -0.3 * h], "hi": [0.5 * r, 0.5 * r, 0.3 * h],
                                       "count": [3, 3, 3]}}]


def triaxial_h1(size):
    """Chapter 6's triaxial_H1 with the receiver array, at the fixed step (its run's shortest)."""
    dt = shortest_step(RUNS / "ch6" / size / "triaxial_H1.h5")
    data = ch6.triaxial_63("H1", size, ch6.calibrated(size))
    g = ch6.TRIAXIAL_63[size]
    data = override(data, {"balls": {"file": os.path.normpath(f"../../ch6/{size}/{data['balls']['file']}")},
                           "timestep": {"mode": "fixed", "value": rounded(dt, ".6g")}, "monitors": None,
                           "output": {"file": f"{H1_RUN}.h5", "end_snapshots": False, "crack_columns": ["time"],
                                      **SIZES[size]["triaxial_records"]}})
    data["receivers"] = receiver_array(g["radius"], g["height"])
    return data


def wave_names():
    return [f"{kind}_{b}{ref}" for kind in KINDS for b in BOUNDARIES for ref in ("", "_reference")]


def sweep_names(size):
    return [f"sweep_{kind}_{ratio:g}{ref}" for kind in ("p", "s") for ratio in SIZES[size]["sweep"]
            for ref in ("", "_reference")]


def mean_diameter(size):
    rmin, rmax = radii(size)
    return rmin + rmax


def source_point(g, where):
    return [0.0, 0.0, -0.5 * g["height"] + SOURCE_OFFSET] if where == "axis" else [0.0, 0.0, 0.0]


def radii(size):
    """R_min, R_max of the sample [m]: Table 4.3's (chapter 4's sample) at small, HRS1's at full."""
    return (TABLE_4_3["rmin"], TABLE_4_3["rmax"]) if size == "small" else (HRS1_RMIN, 2.8 * HRS1_RMIN)


def calibrated(size):
    """Table 4.3 with the micro-parameters chapter 4's calibration found at this size, damping 0.05236."""
    return {**calibration.calibrated(RUNS / "ch4" / size, TABLE_4_3), "damping": DAMPING}


def medium(size, rundir):
    """The sample as the waves see it: bulk density [kg/m^3], E [Pa], nu, porosity, the fixed time step [s]
    and the measuring run: at small chapter 4's last calibration test, at full the uniaxial test here."""
    rundir = pathlib.Path(rundir)
    if size == "small":
        folder = RUNS / "ch4" / "small"
        last = json.loads((folder / "calibration.json").read_text())["iterations"][-1]
        test, genesis = folder / f"calibration_{last['iteration']}.h5", folder / "genesis.h5"
    else:
        test, genesis = rundir / "uniaxial_hrs1.h5", rundir / "genesis_hrs1.h5"
    res = lab.analyse(lab.read_curve(test, gauge="gauge", specimen_radius=SIZES[size]["radius"]))
    porosity = runs.genesis_attributes(genesis)["porosity"]
    with h5py.File(test, "r") as f:
        dt = float(f["history/dt"][0])  # the automatic step of the bonded sample, walls included
    return dict(density=TABLE_4_3["density"] * (1 - porosity), E=res.E, nu=res.nu, porosity=porosity, dt=dt,
                test=str(test))


def triaxial_medium(size):
    """The medium of the triaxial runs, chapter 5's own: its section 5.2 calibration's E and nu and the bulk
    density of TRIAXIAL_TEST's sample (ch5.wave_speeds), not the wave runs' (HRS1's at full)."""
    ch5dir = RUNS / "ch5" / size
    genesis = ch5dir / ch5.scenes(size, ch5dir)[TRIAXIAL_TEST]["balls"]["file"].removeprefix("sample_")
    vp, vs, m = ch5.wave_speeds(ch5dir / "cal52", genesis, TABLE_4_3["density"], ch5.TARGETS_5_2)
    return dict(density=m["rho_b"], E=m["E"], nu=m["nu"], porosity=m["porosity"], vp=vp, vs=vs, genesis=str(genesis))


def speeds(m):
    """V_P and V_S of eqs 2.33-2.34 [m/s] from medium m."""
    E, nu, rho = m["E"], m["nu"], m["density"]
    return math.sqrt(E * (1 - nu) / (rho * (1 + nu) * (1 - 2 * nu))), math.sqrt(E / (2 * rho * (1 + nu)))


def receivers(g):
    z0 = source_point(g, "axis")[2]
    return [{"name": "axis", "line": {"from": [0.0, 0.0, z0 + g["axis"][0]], "to": [0.0, 0.0, z0 + g["axis"][-1]],
                                      "count": len(g["axis"])}},
            {"name": "ring", "ring": {"centre": [0.0, 0.0, 0.0], "axis": [0.0, 0.0, 1.0], "radius": g["ring"],
                                      "count": 8, "start": list(KINDS["radiation"][2])}},
            {"name": "source_axis", "position": source_point(g, "axis")},
            {"name": "source_centre", "position": source_point(g, "centre")}]


def wave(name, size, kind, boundary, m, params, amplitude=AMPLITUDE, ratio=None):
    """Wave run `name`: source `kind` (KINDS) with free or quiet faces on the sample of `size`; with `ratio`, a
    sweep run whose wavelength is `ratio` mean diameters."""
    g = SIZES[size]
    vp, vs = speeds(m)
    where, f, direction = KINDS[kind]
    delay, duration = T0, T0 + 1.0 / F_S + TRAVEL * g["axis"][-1] / vs
    # Only the receivers its figures read: the axis line for a source on the axis, the ring about the centre's.
    arrays = [a for a in receivers(g) if a["name"] in (("axis", "source_axis") if where == "axis" else ("ring", "source_centre"))]
    if ratio is not None:
        v = vp if kind == "p" else vs
        f = rounded(v / (ratio * mean_diameter(size)), ".6g")
        delay, duration = SWEEP_DELAY, SWEEP_DELAY + 1.0 / f + SWEEP_TRAVEL * g["axis"][-1] / v
    steps = math.ceil(duration / m["dt"])
    data = ch4.tested_sample(g["sample"], steps, params)
    data["timestep"] = {"mode": "fixed", "value": rounded(m["dt"], ".6g")}
    # The waves are meant to crack no bond (/history/cracks counts any), and only EXPORTED's ledger and displacements
    # are read (the README's ledger line, its seismological files): the others keep velocities alone, for
    # runs/README.md's size budget.
    data["output"] = {"file": f"{name}.h5", "history_interval": 100, "progress_seconds": 30, "end_snapshots": False,
                      "crack_columns": [], **g["wave_records"]}
    data["receivers"] = [{**a, "displacement": True} if name == EXPORTED and a["name"] == "axis" else a for a in arrays]
    data["sources"] = [{"name": kind, "position": source_point(g, where), "wavelet": "sine", "frequency": f,
                        "delay": delay, "amplitude": amplitude, "direction": direction}]
    if boundary == "quiet":  # one layer of balls: those whose surface is within a mean radius of a face
        rmin, rmax = radii(size)
        data["quiet_boundaries"] = [{"shape": "cylinder", "faces": ["side", "bottom", "top"],
                                     "thickness": rounded(0.5 * (rmin + rmax), ".6g"),
                                     "density": rounded(m["density"], ".6g"), "p_wave_speed": rounded(vp, ".6g"),
                                     "s_wave_speed": rounded(vs, ".6g")}]
    if name == EXPORTED:
        data["monitors"] = {"energy": True}
    return data


def scenes(size, rundir):
    """Every scene of the chapter at `size`, keyed by run name (the wave runs once the medium is measured)."""
    params = calibrated(size)
    out = {}
    if size == "full":
        g = SIZES[size]
        rmin, rmax = radii(size)
        # The genesis keeps its sample file and histories, no snapshots (runs/README.md, "Size budget").
        # Its stress servo corrects at every check: corrected only outside the 1 % band, the 80,000 balls crept
        # out of it again and its first five floater rounds took 115 minutes (docs/benchmarks.md).
        genesis = ch4.genesis("genesis_hrs1", g["radius"], g["height"], rmin, rmax, ch4.SEED, g["sample"])
        out["genesis_hrs1"] = override(genesis, {"balls": {"packing": {"stress_servo": "every_check"}},
                                                 "output": {"end_snapshots": False}})
        uniaxial = ch4.uniaxial_on(g["sample"], g["radius"], g["height"], "uniaxial_hrs1", {**params, "rmin": rmin, "rmax": rmax})
        # Its curve is what is read (E and nu below the peak): no snapshots, the cracks' times and modes only, and
        # it ends at 90 % of its peak (chapter 4's tests at 80 %), which keeps fewer post-peak cracks.
        uniaxial["stop"][0]["fraction"] = 0.9
        out["uniaxial_hrs1"] = override(uniaxial, {"output": {"end_snapshots": False, "crack_columns": ["time", "mode"]}})
    try:
        for name, slowed in TRIAXIAL_RUNS.items():
            out[name] = triaxial(name, size, slowed)
    except OSError:
        pass  # chapter 5's run of the test has not run yet: these scenes follow it
    try:
        out[H1_RUN] = triaxial_h1(size)
    except OSError:
        pass  # nor chapter 6's H1
    try:
        m = medium(size, rundir)
    except (OSError, KeyError):
        return out  # the medium's runs have not run yet: the wave scenes follow them
    for kind in KINDS:
        for b in BOUNDARIES:
            out[f"{kind}_{b}"] = wave(f"{kind}_{b}", size, kind, b, m, params)
            out[f"{kind}_{b}_reference"] = wave(f"{kind}_{b}_reference", size, kind, b, m, params, amplitude=0.0)
    for kind in ("p", "s"):
        for ratio in SIZES[size]["sweep"]:
            name = f"sweep_{kind}_{ratio:g}"
            out[name] = wave(name, size, kind, "quiet", m, params, ratio=ratio)
            out[name + "_reference"] = wave(name + "_reference", size, kind, "quiet", m, params, amplitude=0.0,
                                            ratio=ratio)
    return out


if __name__ == "__main__":
    scene.main("Chapter 7", SIZES, scenes)
