"""Chapter 4 tables and figures (thesis 4.1-4.6) from the runs of one size.

Usage: python figures.py SIZE RUNDIR FIGDIR. Every table is written as CSV and Markdown beside
the thesis' numbers with relative differences; figures are PNG; FIGDIR/README.md summarises.
"""
import csv
import json
import pathlib
import re
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1] / "analysis"))
sys.path.insert(0, str(HERE))
from bpm_analysis import lab, mohr, runs  # noqa: E402
from bpm_analysis.tables import rel, write_table  # noqa: E402
from scenes import CONFINE_STEPS, CONFINEMENTS_MPA, RATIOS, SIZES, STRAIN_RATE, TABLE_4_3, sweep_run  # noqa: E402

REF = HERE / "reference"


def read_ref(name):
    with open(REF / name, newline="") as f:
        return list(csv.DictReader(f))


def wall_seconds(rundir, name):
    log = rundir / f"{name}.log"
    m = re.search(r"([0-9.]+) s wall", log.read_text()) if log.exists() else None
    return float(m.group(1)) if m else float("nan")


def genesis_attrs(path):
    with h5py.File(path, "r") as f:
        return {k: float(v) for k, v in f["genesis"].attrs.items()}


def table_4_1(size, rundir, figdir):
    """Table 4.1; a row whose genesis has not finished (figures.py run by hand while a full-size sweep
    goes on: Make runs it only when all have) is left empty and named in the README."""
    ref = {float(r["Rmax_over_Rmin"]): r for r in read_ref("table_4_1.csv")}
    rows = []
    for ratio in RATIOS:
        t = ref[ratio]
        ti, tf = float(t["initial_porosity"]), float(t["final_porosity"])
        path = rundir / f"{sweep_run(size, ratio)}.h5"
        if not runs.run_complete(path):
            rows.append([ratio, "", "", ti, "", "", tf, "", ""])
            continue
        g = genesis_attrs(path)
        rows.append([ratio, int(g["balls"]), g["porosity_packed"], ti, rel(g["porosity_packed"], ti), g["porosity"], tf,
                     rel(g["porosity"], tf), int(g["floaters_final"])])
    write_table(figdir, "table_4_1", ["Rmax/Rmin", "balls", "porosity after packing", "thesis initial", "rel. diff",
                                      "final porosity", "thesis final", "rel. diff", "floaters left"], rows,
                "Table 4.1: radius ratio against packing porosity (R_max = 0.392 mm fixed)")
    return rows


def table_4_3(rundir, figdir):
    """Thesis Table 4.3 beside the micro-parameters our calibration found, and its iterations."""
    cal = json.loads((rundir / "calibration.json").read_text())
    m, c = TABLE_4_3, {**TABLE_4_3, **cal["params"]}
    rows = [["rho_p [kg/m3]", m["density"], c["density"]], ["E_c [GPa]", m["Ec"] / 1e9, c["Ec"] / 1e9],
            ["k_n/k_s", m["kn_ks"], c["kn_ks"]], ["mu", m["mu"], c["mu"]], ["lambda_bar", m["lam"], c["lam"]],
            ["E_c_bar [GPa]", m["Ec_bar"] / 1e9, c["Ec_bar"] / 1e9], ["k_n_bar/k_s_bar", m["kn_ks_bar"], c["kn_ks_bar"]],
            ["sigma_c_bar mean [MPa]", m["sigma_c"] / 1e6, c["sigma_c"] / 1e6],
            ["sigma_c_bar sd [MPa]", m["sigma_sd"] / 1e6, c["sigma_sd"] / 1e6],
            ["tau_c_bar mean [MPa]", m["tau_c"] / 1e6, c["tau_c"] / 1e6], ["tau_c_bar sd [MPa]", m["tau_sd"] / 1e6, c["tau_sd"] / 1e6],
            ["R_min [mm]", m["rmin"] * 1e3, c["rmin"] * 1e3], ["R_max [mm]", m["rmax"] * 1e3, c["rmax"] * 1e3],
            ["sigma_0 [MPa]", m["sigma0"] / 1e6, c["sigma0"] / 1e6], ["damping alpha", m["damping"], c["damping"]]]
    rows = [[k, a, b, rel(b, a)] for k, a, b in rows]
    state = "converged" if cal["converged"] else "NOT converged"
    write_table(figdir, "table_4_3", ["micro-parameter", "thesis Table 4.3", "calibrated here", "rel. diff"], rows,
                f"Table 4.3: micro-parameters, thesis (PFC3D) and this work's calibration ({state}, "
                f"{len(cal['iterations'])} uniaxial tests, tolerance {100 * cal['tolerance']:g} %)")
    t = cal["targets"]
    it = [[i["iteration"], i["E"] / 1e9, 100 * i["error"]["E"], i["nu"], 100 * i["error"]["nu"], i["ucs"] / 1e6,
           100 * i["error"]["ucs"]] for i in cal["iterations"]]
    write_table(figdir, "table_4_3_calibration", ["test", "E [GPa]", "E error [%]", "nu", "nu error [%]", "UCS [MPa]",
                                                  "UCS error [%]"], it,
                f"Calibration to the Piceance sandstone (Senseny 1983): E {t['E'] / 1e9:g} GPa, nu {t['nu']:g}, "
                f"UCS {t['ucs'] / 1e6:g} MPa; test 1 uses thesis Table 4.3")
    return cal


def table_4_2(rundir, figdir, res):
    """Porosity reduction (thesis 4.4): the 10 MPa triaxial test before and after inserting balls.
    Written only when `make ch4-porosity` has run (None otherwise)."""
    out = rundir / "triaxial_10_reduced.h5"
    if not (rundir / "triaxial_10_reduced.done").exists():
        return None
    c = lab.read_curve(out, cylinder="cylinder")
    after = lab.analyse(c, start=loading_start(c, 10))
    (c0, before) = res[10]
    g0, g1 = genesis_attrs(rundir / "genesis.h5"), genesis_attrs(rundir / "genesis_reduced.h5")
    ref = {r["sample"]: r for r in read_ref("table_4_2.csv")}
    rows = []
    for label, g, r, t in (("before insertion", g0, before, ref["before_insertion"]), ("after insertion", g1, after, ref["after_insertion"])):
        rows.append([label, int(g["balls"]), g["porosity"], float(t["porosity"]), r.peak_stress / 1e6, float(t["peak_stress_MPa"]),
                     rel(r.peak_stress / 1e6, float(t["peak_stress_MPa"])), r.E / 1e9, float(t["E_GPa"]), r.nu, float(t["nu"]),
                     int(g.get("floaters_final", 0))])
    write_table(figdir, "table_4_2", ["sample", "balls", "porosity", "thesis porosity", "peak [MPa]", "thesis peak", "rel. diff",
                                      "E [GPa]", "thesis E", "nu", "thesis nu", "floaters left"], rows,
                "Table 4.2: 10 MPa triaxial test before and after the porosity-reduction insertion (thesis 4.4; the "
                "thesis used an older parameter set, E about 17-18 GPa, so compare the changes, not the values)")
    fig, axs = plt.subplots(1, 2, figsize=(10, 4.2), constrained_layout=True, sharey=True)
    for ax, (curve, label, g) in zip(axs, ((c0, "before", g0), (c, "after", g1))):
        i0 = loading_start(curve, 10)
        e = curve.axial_strain[i0:] - curve.axial_strain[i0]
        ax.plot(e * 100, curve.axial_stress[i0:] / 1e6)
        ax.set_title(f"{label} insertion: {int(g['balls'])} balls, porosity {g['porosity']:.3f}", fontsize=10)
        ax.set_xlabel("axial strain [%] (from the start of axial loading)")
    axs[0].set_ylabel("axial stress sigma_1 [MPa]")
    fig.suptitle("10 MPa triaxial test before and after porosity reduction (thesis Fig 4.2)")
    fig.savefig(figdir / "fig_4_2_porosity_reduction.png", dpi=150)
    plt.close(fig)
    return rows


def quasi_static(rundir, figdir, res, r0):
    """Speed against error: the uniaxial test at the production loading rate and at half of it."""
    half = lab.analyse(lab.read_curve(rundir / "uniaxial_half_rate.h5", gauge="gauge", specimen_radius=r0))
    full = res[0][1]
    rows = []
    for name, a, b, unit, scale in (("UCS", full.peak_stress, half.peak_stress, "MPa", 1e-6), ("E", full.E, half.E, "GPa", 1e-9),
                                    ("nu", full.nu, half.nu, "-", 1.0)):
        rows.append([f"{name} [{unit}]", a * scale, b * scale, rel(a, b)])
    rows.append(["run time [s]", wall_seconds(rundir, "uniaxial"), wall_seconds(rundir, "uniaxial_half_rate"),
                 rel(wall_seconds(rundir, "uniaxial"), wall_seconds(rundir, "uniaxial_half_rate"))])
    write_table(figdir, "quasi_static", ["quantity", "production rate", "half rate", "rel. diff"], rows,
                "Quasi-static check: uniaxial test at the production platen speed (strain rate "
                f"{STRAIN_RATE:g}/s) and at half of it (aim: UCS and E within 3 %)")
    return rows


def compression_results(rundir, r0):
    out = {0: lab.read_curve(rundir / "uniaxial.h5", gauge="gauge", specimen_radius=r0)}
    for s3 in CONFINEMENTS_MPA:
        out[s3] = lab.read_curve(rundir / f"triaxial_{s3}.h5", cylinder="cylinder")
    return {k: (c, lab.analyse(c, start=loading_start(c, k))) for k, c in out.items()}


def loading_start(curve, sigma3):
    """History row where axial loading starts: after the servo confinement of triaxial tests."""
    return int(np.searchsorted(curve.step, CONFINE_STEPS)) if sigma3 else 0


def confinement_error(curve, sigma3):
    """Largest relative error [%] of the servo cylinder's stress from the start of axial loading to the end."""
    if not sigma3:
        return np.nan
    return 100 * float(np.max(np.abs(curve.confinement[loading_start(curve, sigma3):] / (sigma3 * 1e6) - 1)))


def table_4_5(res, figdir):
    thesis = {int(float(r["confinement_MPa"])): r for r in read_ref("table_4_5.csv")}
    labv = {int(float(r["confinement_MPa"])): r for r in read_ref("table_4_4.csv")}
    rows = []
    for s3, (c, r) in res.items():
        t, L = thesis[s3], labv[s3]
        pk, E = r.peak_stress / 1e6, r.E / 1e9
        rows.append([s3, pk, float(t["peak_stress_MPa"]), rel(pk, float(t["peak_stress_MPa"])), float(L["peak_stress_MPa"]),
                     rel(pk, float(L["peak_stress_MPa"])), E, float(t["E_GPa"]), rel(E, float(t["E_GPa"])), r.nu,
                     float(t["nu"]), rel(r.nu, float(t["nu"])), r.crack_initiation / 1e6, r.cracks_at_peak,
                     r.confinement / 1e6, confinement_error(c, s3)])
    write_table(figdir, "table_4_5", ["sigma3 [MPa]", "peak [MPa]", "thesis peak", "rel. diff", "lab peak", "rel. diff (lab)",
                                      "E [GPa]", "thesis E", "rel. diff", "nu", "thesis nu", "rel. diff",
                                      "crack initiation [MPa]", "cracks at peak", "measured sigma3 [MPa]",
                                      "max sigma3 error [%]"], rows,
                "Tables 4.4 and 4.5: peak stress, E and nu against confinement (model, thesis PFC3D, laboratory)",
                ["max sigma3 error: the largest abs(sigma3 / target - 1) of the servo cylinder from the start of axial loading "
                 "to the end of the test (aim: 1 %)."])
    return rows, thesis, labv


def envelope(res, thesis, labv, figdir):
    s3 = np.array(sorted(res)) * 1.0
    fits = {"this work": (s3, np.array([res[k][1].peak_stress / 1e6 for k in sorted(res)])),
            "thesis (PFC3D)": (s3, np.array([float(thesis[int(k)]["peak_stress_MPa"]) for k in s3])),
            "laboratory (Senseny 1983)": (s3, np.array([float(labv[int(k)]["peak_stress_MPa"]) for k in s3]))}
    rows = []
    fig, ax = plt.subplots(figsize=(6, 4.5), constrained_layout=True)
    for (label, (x, y)), mk in zip(fits.items(), "osd"):
        f = mohr.mohr_coulomb_fit(x, y)
        rows.append([label, f.C0, f.q, f.S0, np.degrees(f.phi)])
        ax.plot(x, y, mk, label=f"{label}: C0 = {f.C0:.0f} MPa, phi = {np.degrees(f.phi):.1f} deg")
        xx = np.linspace(0, x.max() * 1.05, 50)
        ax.plot(xx, f.C0 + f.q * xx, "-", color=ax.lines[-1].get_color(), lw=1)
    ax.set_xlabel("confining stress sigma_3 [MPa]")
    ax.set_ylabel("peak axial stress sigma_1 [MPa]")
    ax.set_title("Failure envelope with Mohr-Coulomb fits")
    ax.legend(fontsize=8)
    fig.savefig(figdir / "fig_envelope.png", dpi=150)
    plt.close(fig)
    write_table(figdir, "mohr_coulomb", ["data", "C0 [MPa]", "q", "cohesion S0 [MPa]", "friction angle [deg]"], rows,
                "Mohr-Coulomb fit sigma_1 = C0 + q sigma_3 of the peak stresses")
    return rows


def fig_4_3(curve, r, figdir):
    fig, ax = plt.subplots(figsize=(6.5, 4.5), constrained_layout=True)
    s = curve.axial_stress / 1e6
    ax.plot(curve.axial_strain * 100, s, label="axial strain")
    ax.plot(curve.radial_strain * 100, s, label="radial strain (gauge balls)")
    ax.plot(curve.volumetric_strain * 100, s, label="volumetric strain", ls="--")
    ax.axhline(r.crack_initiation / 1e6, color="grey", lw=0.8, ls=":")
    ax.text(ax.get_xlim()[0], r.crack_initiation / 1e6, " crack initiation", va="bottom", fontsize=8, color="grey")
    ax.set_xlabel("strain [%]")
    ax.set_ylabel("axial stress [MPa]")
    ax.set_title(f"Uniaxial test: UCS {r.peak_stress / 1e6:.1f} MPa, E {r.E / 1e9:.1f} GPa, nu {r.nu:.3f}\n"
                 "(thesis Fig 4.3: 174.9 MPa, 39.0 GPa, 0.26)", fontsize=10)
    ax.legend(fontsize=8)
    fig.savefig(figdir / "fig_4_3_uniaxial.png", dpi=150)
    plt.close(fig)


def fig_4_4(res, figdir):
    fig, ax = plt.subplots(figsize=(6.5, 4.5), constrained_layout=True)
    for s3, (c, r) in sorted(res.items()):
        i0 = loading_start(c, s3)
        ax.plot((c.axial_strain[i0:] - c.axial_strain[i0]) * 100, c.axial_stress[i0:] / 1e6, label=f"{s3} MPa")
    ax.set_xlabel("axial strain [%] (from the start of axial loading)")
    ax.set_ylabel("axial stress sigma_1 [MPa]")
    ax.set_title("Stress against strain at different confinements (thesis Fig 4.4)")
    ax.legend(title="sigma_3", fontsize=8)
    ax.set_xlim(left=0)
    fig.savefig(figdir / "fig_4_4_triaxial.png", dpi=150)
    plt.close(fig)


def fig_sample(rundir, figdir):
    with h5py.File(rundir / "genesis.h5", "r") as f:
        s = f["snapshots/000000"]
        x, r = s["position"][:], s["radius"][:]
    fig = plt.figure(figsize=(5, 6.5), constrained_layout=True)
    ax = fig.add_subplot(projection="3d")
    front = x[:, 1] < 0.3 * x[:, 1].max()  # cut away the back half for a readable picture
    sc = ax.scatter(x[front, 0] * 1e3, x[front, 1] * 1e3, x[front, 2] * 1e3, s=(r[front] / r.max() * 9) ** 2,
                    c=r[front] * 1e3, cmap="viridis", depthshade=True, linewidths=0)
    ax.set_box_aspect(np.ptp(x, axis=0))
    ax.set_xlabel("x [mm]"), ax.set_ylabel("y [mm]"), ax.set_zlabel("z [mm]")
    ax.set_title(f"Sample after genesis: {len(r)} balls (thesis Fig 4.1b)", fontsize=10)
    fig.colorbar(sc, ax=ax, shrink=0.5, label="radius [mm]")
    fig.savefig(figdir / "fig_4_1_sample.png", dpi=150)
    plt.close(fig)


def fig_cracks(rundir, figdir):
    with h5py.File(rundir / "uniaxial.h5", "r") as f:
        p, mode = f["cracks/position"][:], f["cracks/mode"][:]
        x0 = f["snapshots/000000/position"][:]
    fig, axs = plt.subplots(1, 2, figsize=(8, 6), constrained_layout=True, sharey=True)
    for ax, (i, lab_) in zip(axs, ((0, "x"), (1, "y"))):
        ax.scatter(x0[:, i] * 1e3, x0[:, 2] * 1e3, s=1, c="0.85")
        for m, col, name in ((0, "tab:red", "tension"), (1, "tab:blue", "shear")):
            sel = mode == m
            ax.scatter(p[sel, i] * 1e3, p[sel, 2] * 1e3, s=4, c=col, label=f"{name} ({sel.sum()})")
        ax.set_aspect("equal")
        ax.set_xlabel(f"{lab_} [mm]")
    axs[0].set_ylabel("z [mm]")
    axs[0].legend(fontsize=8, loc="lower left")
    fig.suptitle(f"Cracks after the uniaxial test: {len(mode)} broken bonds (side views)")
    fig.savefig(figdir / "fig_cracks_uniaxial.png", dpi=150)
    plt.close(fig)


def brazilian(rundir, figdir, size):
    g = SIZES[size]
    D, t = 2 * g["disc_radius"], g["disc_thickness"]
    P, _, _ = lab.read_brazilian(rundir / "brazilian.h5")
    T0 = mohr.brazilian_tensile_strength(P, D, t) / 1e6
    T224 = mohr.brazilian_thesis_eq224(P, D, t) / 1e6
    rows = [["peak load [N]", P, "", ""], ["2P/(pi D t) [MPa]", T0, 49.9 / 3, rel(T0, 49.9 / 3)],
            ["thesis eq 2.24, 3W/(pi R) [MPa]", T224, 49.9, rel(T224, 49.9)], ["laboratory [MPa]", 13.77, "", ""]]
    write_table(figdir, "brazilian", ["quantity", "this work", "thesis", "rel. diff"], rows,
                f"Brazilian test: disc D = {D * 1e3:g} mm, t = {t * 1e3:g} mm (thesis geometry not stated)")
    return T0, T224


def main(size, rundir, figdir):
    rundir, figdir = pathlib.Path(rundir), pathlib.Path(figdir)
    figdir.mkdir(parents=True, exist_ok=True)
    g = SIZES[size]
    t41 = table_4_1(size, rundir, figdir)
    cal = table_4_3(rundir, figdir)
    res = compression_results(rundir, g["radius"])
    qs = quasi_static(rundir, figdir, res, g["radius"])
    t42 = table_4_2(rundir, figdir, res)
    t45, thesis, labv = table_4_5(res, figdir)
    mc = envelope(res, thesis, labv, figdir)
    fig_4_3(*res[0], figdir)
    fig_4_4(res, figdir)
    fig_sample(rundir, figdir)
    fig_cracks(rundir, figdir)
    T0, T224 = brazilian(rundir, figdir, size)
    gen = genesis_attrs(rundir / "genesis.h5")
    u = res[0][1]
    names = ["genesis", "genesis_disc"] + [sweep_run(size, r) for r in RATIOS if sweep_run(size, r) != "genesis"] + \
            [f"calibration_{i['iteration']}" for i in cal["iterations"]] + ["uniaxial", "uniaxial_half_rate"] + \
            [f"triaxial_{s}" for s in CONFINEMENTS_MPA] + ["brazilian"] + \
            (["genesis_reduced", "triaxial_10_reduced"] if t42 else [])
    times = {n: wall_seconds(rundir, n) for n in names}
    pending = [r[0] for r in t41 if r[1] == ""]
    lines = [f"# Chapter 4 reproduction, SIZE={size}", "",
             f"Generated by `make ch4 SIZE={size}` from the runs in `{rundir}`; thesis values from "
             "`experiments/ch4/reference/`. The laboratory tests use the micro-parameters the calibration found.", "",
             *([f"**Partial**: Table 4.1's R_max/R_min = {', '.join(f'{r:g}' for r in pending)}: "
                f"{'these geneses were' if len(pending) > 1 else 'this genesis was'} still running "
                "when this file was written (by `experiments/ch4/figures.py`); `make ch4 SIZE=" + size + "` continues it "
                "and writes it again.", ""] if pending else []),
             f"- Calibration to the Piceance sandstone (E 39.6 GPa, nu 0.26, UCS 175.6 MPa): "
             f"{'converged' if cal['converged'] else 'not converged'} in {len(cal['iterations'])} uniaxial tests; thesis "
             f"Table 4.3 gave E {cal['iterations'][0]['E'] / 1e9:.1f} GPa, nu {cal['iterations'][0]['nu']:.3f}, UCS "
             f"{cal['iterations'][0]['ucs'] / 1e6:.1f} MPa here; the calibrated set scales E_c by "
             f"{cal['params']['Ec'] / TABLE_4_3['Ec']:.3f}, k_n/k_s by {cal['params']['kn_ks'] / TABLE_4_3['kn_ks']:.3f} and "
             f"the bond strengths by {cal['params']['sigma_c'] / TABLE_4_3['sigma_c']:.3f} (table_4_3).",
             f"- Sample: {int(gen['balls'])} balls in a cylinder r = {g['radius'] * 1e3:g} mm, h = {g['height'] * 1e3:g} mm; "
             f"porosity {gen['porosity_packed']:.4f} after packing and {gen['porosity']:.4f} after installing "
             f"{gen['mean_stress'] / 1e6:.3f} MPa of isotropic stress (target 1 MPa) with {int(gen['floaters_final'])} floaters left "
             f"(thesis: about 10,000 balls, final porosity 0.359).",
             f"- Uniaxial: UCS {u.peak_stress / 1e6:.1f} MPa, E {u.E / 1e9:.1f} GPa, nu {u.nu:.3f} "
             f"(laboratory 175.6 MPa, 39.6 GPa, 0.26: {100 * rel(u.peak_stress / 1e6, 175.6):+.1f} %, "
             f"{100 * rel(u.E / 1e9, 39.6):+.1f} %, {100 * rel(u.nu, 0.26):+.1f} %; thesis 174.9 MPa, 39.0 GPa, 0.26); crack initiation "
             f"{u.crack_initiation / 1e6:.1f} MPa ({u.crack_initiation / u.peak_stress:.2f} of the peak).",
             f"- Quasi-static check: UCS, E and nu at the production loading rate differ from those at half of it by "
             f"{100 * qs[0][3]:+.1f} %, {100 * qs[1][3]:+.1f} % and {100 * qs[2][3]:+.1f} % (aim: 3 %); the production rate runs in "
             f"{qs[3][1]:.0f} s against {qs[3][2]:.0f} s.",
             "- Triaxial peaks: " + ", ".join(f"{r[0]} MPa: {r[1]:.1f} MPa (thesis {r[2]:.1f}, {100 * r[3]:+.0f} %)" for r in t45[1:]) +
             "; the servo cylinder's largest sigma3 error from the start of loading to the end: " +
             ", ".join(f"{r[-1]:.2f} %" for r in t45[1:]) + " (aim: 1 %).",
             f"- Mohr-Coulomb fit: this work C0 = {mc[0][1]:.0f} MPa, friction angle {mc[0][4]:.1f} deg; thesis "
             f"{mc[1][1]:.0f} MPa, {mc[1][4]:.1f} deg; laboratory {mc[2][1]:.0f} MPa, {mc[2][4]:.1f} deg.",
             f"- Brazilian: 2P/(pi D t) = {T0:.1f} MPa; the thesis' eq 2.24 (3W/(pi R), three times larger) gives "
             f"{T224:.1f} MPa against its 49.9 MPa; laboratory 13.77 MPa.",
             "- Table 4.1 porosities: " + ", ".join(f"{r[0]:g}: {r[2]:.3f} -> {r[5]:.3f} (thesis {r[3]:.3f} -> {r[6]:.3f})"
                                                  if r[1] != "" else f"{r[0]:g}: genesis not finished yet" for r in t41) + ".",
             "", "Method: E and nu are least-squares slopes between 30 % and 60 % of the peak deviatoric stress; "
             "radial strain from gauge balls (uniaxial) or the servo cylinder (triaxial); crack initiation where the "
             "crack count reaches 5 % of its value at the peak; platen speed 0.5 x 5/s x h per platen.", "",
             (f"- Porosity reduction (Table 4.2, {'part of `make ch4`' if size == 'full' else '`make ch4-porosity`'}): " + "; ".join(
                 f"{r[0]}: {r[1]} balls, porosity {r[2]:.3f}, 10 MPa peak {r[4]:.1f} MPa, E {r[7]:.1f} GPa, nu {r[9]:.3f}, "
                 f"{r[11]} floaters" for r in t42) + " (thesis: 0.3748 -> 0.2457, peak 175.2 -> 191.1 MPa, E 17.9 -> 17.1 GPa, "
                 "nu 0.257 -> 0.174, on another parameter set)." if t42 else
              "- Table 4.2 / Fig 4.2 (porosity reduction) are made by `make ch4-porosity`, not run at this size."),
             "- Also: `make ch4-timestep` (time-step safety against error) and `make ch4-resolution` (sample size against "
             "error) write their tables beside these; the time-step study predates the calibration (Table 4.3 as printed).", "",
             "Wall time of each run (s, on 2 cores shared by the runs Make starts together): " + ", ".join(f"{n} {t:.0f}" if np.isfinite(t) else f"{n} (running)" for n, t in times.items()) +
             f"; total {np.nansum(list(times.values())) / 60:.1f} min.", "",
             "Files: " + ", ".join(sorted(p.name for p in figdir.iterdir() if p.suffix in (".csv", ".png"))) + "."]
    (figdir / "README.md").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(f"usage: {sys.argv[0]} SIZE RUNDIR FIGDIR")
    main(*sys.argv[1:])
