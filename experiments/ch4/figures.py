"""Chapter 4 tables and figures (thesis 4.1-4.6) from the runs of one size.

Usage: python -m experiments.ch4.figures SIZE RUNDIR FIGDIR. Every table is written as CSV and
Markdown beside the thesis' numbers (experiments/ch4/reference/) with relative differences; figures
are PNG; FIGDIR/README.md summarises. Each table and figure is one function of the runs it uses.
"""
import pathlib
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from bpm_analysis import lab, mohr, plots, runs  # noqa: E402
from bpm_analysis.tables import rel, write_table  # noqa: E402

from experiments.ch4 import brazilian_study, porosity_study, scenes  # noqa: E402
from experiments.ch4.brazilian_study import thesis_brazilian  # noqa: E402
from experiments.ch4.scenes import CONFINEMENTS_MPA, RATIOS, SIZES, STRAIN_RATE, TABLE_4_3, porosity_study_run, sweep_run  # noqa: E402
from experiments.common import report  # noqa: E402
from experiments.common.compression import Compression  # noqa: E402

THESIS = report.micro_parameters("ch4", "table_4_3.csv")


def read_ref(name):
    return report.read_ref("ch4", name)


def table_4_1(sweep, figdir):
    """Table 4.1 from the genesis runs of the radius-ratio sweep ({ratio: run file}); a row whose genesis
    has not finished (figures.py run by hand while a full-size sweep goes on: Make runs it only when all
    have) is left empty and named in the README."""
    ref = {float(r["Rmax_over_Rmin"]): r for r in read_ref("table_4_1.csv")}
    rows = []
    for ratio, path in sweep.items():
        t = ref[ratio]
        ti, tf = float(t["initial_porosity"]), float(t["final_porosity"])
        if not runs.run_complete(path):
            rows.append([ratio, "", "", ti, "", "", tf, "", ""])
            continue
        g = runs.genesis_attributes(path)
        rows.append([ratio, int(g["balls"]), g["porosity_packed"], ti, rel(g["porosity_packed"], ti), g["porosity"], tf,
                     rel(g["porosity"], tf), int(g["floaters_final"])])
    write_table(figdir, "table_4_1", ["Rmax/Rmin", "balls", "porosity after packing", "thesis initial", "rel. diff",
                                      "final porosity", "thesis final", "rel. diff", "floaters left"], rows,
                f"Table 4.1: radius ratio against packing porosity (R_max = {THESIS['rmax'] * 1e3:g} mm fixed)")
    return rows


def table_4_3(cal, figdir):
    """Thesis Table 4.3 beside the micro-parameters our calibration found, and its iterations."""
    m, c = THESIS, {**TABLE_4_3, **cal["params"]}
    keys = ["density", "Ec", "kn_ks", "mu", "lam", "Ec_bar", "kn_ks_bar", "sigma_c", "sigma_sd", "tau_c", "tau_sd",
            "rmin", "rmax", "sigma0", "damping"]
    # values in the table's units, the relative difference of those (as the committed tables have it)
    scale = {"Ec": 1e9, "Ec_bar": 1e9, "sigma_c": 1e6, "sigma_sd": 1e6, "tau_c": 1e6, "tau_sd": 1e6, "sigma0": 1e6}
    rows = []
    for k in keys:
        a, b = (m[k] * 1e3, c[k] * 1e3) if k in ("rmin", "rmax") else (m[k] / scale.get(k, 1), c[k] / scale.get(k, 1))
        rows.append([report.PARAMETERS[k][0], a, b, rel(b, a)])
    report.micro_parameter_table(figdir, "table_4_3", rows, "thesis Table 4.3",
                                 "Table 4.3: micro-parameters, thesis (PFC3D) and this work's calibration", cal)
    t = cal["targets"]
    report.calibration_iterations_table(figdir, "table_4_3_calibration", cal,
                                        f"Calibration to the Piceance sandstone (Senseny 1983): E {t['E'] / 1e9:g} GPa, "
                                        f"nu {t['nu']:g}, UCS {t['ucs'] / 1e6:g} MPa; test 1 uses thesis Table 4.3")


def reduction_confinement():
    """The confinement [MPa] of Table 4.2's triaxial tests."""
    return int(float(read_ref("table_4_2.csv")[0]["confinement_MPa"]))


def table_4_2(before, after, genesis_before, genesis_after, figdir):
    """Porosity reduction (thesis 4.4, Table 4.2): the triaxial test (Compression) before and after
    inserting balls, with the geneses' run files."""
    g0, g1 = runs.genesis_attributes(genesis_before), runs.genesis_attributes(genesis_after)
    ref = {r["sample"]: r for r in read_ref("table_4_2.csv")}
    rows = []
    for label, g, r, t in (("before insertion", g0, before.res, ref["before_insertion"]),
                           ("after insertion", g1, after.res, ref["after_insertion"])):
        rows.append([label, int(g["balls"]), g["porosity"], float(t["porosity"]), r.peak_stress / 1e6, float(t["peak_stress_MPa"]),
                     rel(r.peak_stress / 1e6, float(t["peak_stress_MPa"])), r.E / 1e9, float(t["E_GPa"]), r.nu, float(t["nu"]),
                     int(g.get("floaters_final", 0))])
    thesis_E = [float(t["E_GPa"]) for t in ref.values()]
    write_table(figdir, "table_4_2", ["sample", "balls", "porosity", "thesis porosity", "peak [MPa]", "thesis peak", "rel. diff",
                                      "E [GPa]", "thesis E", "nu", "thesis nu", "floaters left"], rows,
                f"Table 4.2: {reduction_confinement()} MPa triaxial test before and after the porosity-reduction "
                f"insertion (thesis 4.4; directions {scenes.REDUCTION.get('directions', 'eq_4_3')}; the thesis used an "
                f"older parameter set, E about {min(thesis_E):.0f}-{max(thesis_E):.0f} GPa, so compare the changes, not "
                "the values)")
    return rows


def fig_4_2(before, after, genesis_before, genesis_after, figdir):
    """Stress-strain curves of Table 4.2's tests before and after the insertion (genesis attributes beside)."""
    fig, axs = plt.subplots(1, 2, figsize=(10, 4.2), constrained_layout=True, sharey=True)
    for ax, (t, label, g) in zip(axs, ((before, "before", genesis_before), (after, "after", genesis_after))):
        ax.plot(t.strain * 100, t.stress / 1e6)
        ax.set_title(f"{label} insertion: {int(g['balls'])} balls, porosity {g['porosity']:.3f}", fontsize=10)
        ax.set_xlabel("axial strain [%] (from the start of axial loading)")
    axs[0].set_ylabel(r"axial stress $\sigma_1$ [MPa]")
    fig.suptitle(f"{reduction_confinement()} MPa triaxial test before and after porosity reduction")
    fig.savefig(figdir / "fig_4_2_porosity_reduction.png", dpi=150)
    plt.close(fig)


def quasi_static(production, half_rate, specimen_radius, figdir):
    """Speed against error: the uniaxial test (Compression) at the production loading rate and the run
    file of the one at half of it."""
    half = lab.analyse(lab.read_curve(half_rate, gauge="gauge", specimen_radius=specimen_radius))
    full = production.res
    rows = []
    for name, a, b, unit, scale in (("UCS", full.peak_stress, half.peak_stress, "MPa", 1e-6), ("E", full.E, half.E, "GPa", 1e-9),
                                    ("nu", full.nu, half.nu, "-", 1.0)):
        rows.append([f"{name} [{unit}]", a * scale, b * scale, rel(a, b)])
    wa, wb = runs.run_info(production.path).wall_seconds, runs.run_info(half_rate).wall_seconds
    rows.append(["run time [s]", wa, wb, rel(wa, wb)])
    write_table(figdir, "quasi_static", ["quantity", "production rate", "half rate", "rel. diff"], rows,
                "Quasi-static check: uniaxial test at the production platen speed (strain rate "
                f"{STRAIN_RATE:g}/s) and at half of it (aim: UCS and E within 3 %)")
    return rows


def confinement_error(test, sigma3):
    """Largest relative error [%] of the servo cylinder's stress from the start of axial loading to the end."""
    if not sigma3:
        return np.nan
    return 100 * float(np.max(np.abs(test.curve.confinement[test.i0:] / (sigma3 * 1e6) - 1)))


def table_4_5(tests, figdir):
    """Tables 4.4 and 4.5 from the compression tests {sigma3 [MPa]: Compression}."""
    thesis = {int(float(r["confinement_MPa"])): r for r in read_ref("table_4_5.csv")}
    labv = {int(float(r["confinement_MPa"])): r for r in read_ref("table_4_4.csv")}
    rows = []
    for s3, c in tests.items():
        r, t, L = c.res, thesis[s3], labv[s3]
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
    return rows


# The readings of eqs 2.21-2.22 that the thesis' words allow for its triaxial tests ("completely analogous
# with the unconfined simulations"): (name, secant?, deviatoric stress?, strains from the start of loading?).
# Ours, the first, is the headline: a tangent slope of sigma1 - sigma3 in the linear part measures the
# elastic response to the axial load alone, whatever the confinement did before.
READINGS = [("tangent 30-60 %, sigma1 - sigma3 (ours)", False, True, True),
            ("secant at 50 %, sigma1 - sigma3, strain from loading", True, True, True),
            ("secant at 50 %, sigma1, strain from loading", True, False, True),
            ("secant at 50 %, sigma1 - sigma3, strain from the test's start", True, True, False),
            ("secant at 50 %, sigma1, strain from the test's start", True, False, False)]
MATCH = 0.05  # a reading matches a confinement when E and nu are both within 5 % of Table 4.5


def table_4_5_readings(tests, gauge, figdir):
    """E and nu of the triaxial tests by every reading of eqs 2.21-2.22, against Table 4.5, with the radial
    strain of the cylinder (`tests`) and, where they ran (`make ch4-moduli`), of gauge balls (`gauge`, or
    None); per reading the mean and largest |relative difference| over 10-50 MPa."""
    thesis = {int(float(r["confinement_MPa"])): r for r in read_ref("table_4_5.csv")}
    rows, summary = [], []
    sources = [("cylinder", {s3: c for s3, c in tests.items() if s3})] + ([("gauge balls", gauge)] if gauge else [])
    for (reading, is_secant, deviatoric, from_loading), (radial, by_s3) in (
            (r, src) for src in sources for r in READINGS):
        name = f"{reading}; radial strain: {radial}"
        dE, dnu = [], []
        for s3, c in by_s3.items():
            if is_secant:
                E, nu = lab.secant(c.curve, c.i0, deviatoric=deviatoric, from_loading=from_loading)
            else:
                E, nu = c.res.E, c.res.nu
            tE, tnu = float(thesis[s3]["E_GPa"]), float(thesis[s3]["nu"])
            dE.append(rel(E / 1e9, tE)), dnu.append(rel(nu, tnu))
            rows.append([name, s3, E / 1e9, tE, dE[-1], nu, tnu, dnu[-1]])
        worst = max(max(map(abs, dE)), max(map(abs, dnu)))
        summary.append((name, float(np.mean(np.abs(dE))), float(np.mean(np.abs(dnu))), worst,
                        sum(abs(a) <= MATCH and abs(b) <= MATCH for a, b in zip(dE, dnu))))
    write_table(figdir, "table_4_5_readings", ["reading", "sigma3 [MPa]", "E [GPa]", "thesis E", "rel. diff", "nu",
                                               "thesis nu", "rel. diff"], rows,
                "E and nu of the triaxial tests by each reading of eqs 2.21-2.22 the thesis allows, against Table 4.5",
                ["Radial strain from the servo cylinder's radius, and from the gauge balls near the mid-height surface of the "
                 "same tests run again with a gauge group (`make ch4-moduli`; the group changes nothing else)" +
                 ("" if gauge else ": not run at this size") + ".",
                 "Secant values at the first row where the reading's stress reaches half its peak on the loading branch."])
    return summary


def readings_line(summary):
    best = min(summary, key=lambda r: r[1] + r[2])
    parts = [f"{n}: mean |diff| E {100 * e:.0f} %, nu {100 * v:.0f} %, {k} of 4 within {100 * MATCH:g} %"
             for n, e, v, _, k in summary]
    return ("- Triaxial E and nu by each reading of eqs 2.21-2.22 (`table_4_5_readings`): " + "; ".join(parts) + f". Closest to Table 4.5: {best[0]}. "
            + ("No single reading matches all four confinements" if all(r[4] < 4 for r in summary) else
               "A reading matches all four confinements") +
            ". The headline stays the tangent of sigma1 - sigma3: it is the response to the axial load alone; a secant "
            "through the test's start mixes in the confinement's compaction, and one of total sigma1 counts sigma3 "
            "as if the axial load had made it.")


def mohr_coulomb(tests, figdir):
    """Mohr-Coulomb fits of the peaks of the compression tests {sigma3: Compression}, the thesis' and the
    laboratory's; returns the table's rows and {data: (sigma3, peaks, fit)}."""
    thesis = {int(float(r["confinement_MPa"])): r for r in read_ref("table_4_5.csv")}
    labv = {int(float(r["confinement_MPa"])): r for r in read_ref("table_4_4.csv")}
    s3 = np.array(sorted(tests)) * 1.0
    data = {"this work": np.array([tests[k].res.peak_stress / 1e6 for k in sorted(tests)]),
            "thesis (PFC3D)": np.array([float(thesis[int(k)]["peak_stress_MPa"]) for k in s3]),
            "laboratory (Senseny 1983)": np.array([float(labv[int(k)]["peak_stress_MPa"]) for k in s3])}
    fits = {label: (s3, y, mohr.mohr_coulomb_fit(s3, y)) for label, y in data.items()}
    rows = [[label, f.C0, f.q, f.S0, np.degrees(f.phi)] for label, (_, _, f) in fits.items()]
    write_table(figdir, "mohr_coulomb", ["data", "C0 [MPa]", "q", "cohesion S0 [MPa]", "friction angle [deg]"], rows,
                "Mohr-Coulomb fit sigma_1 = C0 + q sigma_3 of the peak stresses")
    return rows, fits


def fig_envelope(fits, figdir):
    """The peaks and their Mohr-Coulomb lines, {data: (sigma3, peaks, fit)} from mohr_coulomb."""
    fig, ax = plt.subplots(figsize=(6, 4.5), constrained_layout=True)
    for (label, (x, y, f)), mk in zip(fits.items(), "osd"):
        ax.plot(x, y, mk, label=f"{label}: $C_0$ = {f.C0:.0f} MPa, $\\varphi$ = {np.degrees(f.phi):.1f}$^\\circ$")
        xx = np.linspace(0, x.max() * 1.05, 50)
        ax.plot(xx, f.C0 + f.q * xx, "-", color=ax.lines[-1].get_color(), lw=1)
    ax.set_xlabel(r"confining stress $\sigma_3$ [MPa]")
    ax.set_ylabel(r"peak axial stress $\sigma_1$ [MPa]")
    ax.set_title("Failure envelope with Mohr-Coulomb fits")
    ax.legend(fontsize=8)
    fig.savefig(figdir / "fig_envelope.png", dpi=150)
    plt.close(fig)


def thesis_uniaxial():
    """Thesis Table 4.5's 0 MPa row as printed: UCS [MPa], E [GPa], nu."""
    t = next(r for r in read_ref("table_4_5.csv") if float(r["confinement_MPa"]) == 0)
    return t["peak_stress_MPa"], t["E_GPa"], t["nu"]


def lab_uniaxial():
    """Senseny's (1983) laboratory UCS [MPa], E [GPa] and nu (Table 4.4's 0 MPa row) as printed."""
    t = next(r for r in read_ref("table_4_4.csv") if float(r["confinement_MPa"]) == 0)
    return t["peak_stress_MPa"], t["E_GPa"], t["nu"]


def fig_4_3(uniaxial, figdir):
    """Stress against the axial, radial and volumetric strain of the uniaxial test (Compression)."""
    curve, r = uniaxial.curve, uniaxial.res
    fig, ax = plt.subplots(figsize=(6.5, 4.5), constrained_layout=True)
    s = curve.axial_stress / 1e6
    ax.plot(curve.axial_strain * 100, s, label="axial strain")
    ax.plot(curve.radial_strain * 100, s, label="radial strain (gauge balls)")
    ax.plot(curve.volumetric_strain * 100, s, label="volumetric strain", ls="--")
    ax.axhline(r.crack_initiation / 1e6, color="grey", lw=0.8, ls=":")
    ax.text(ax.get_xlim()[0], r.crack_initiation / 1e6, " crack initiation", va="bottom", fontsize=8, color="grey")
    ax.set_xlabel("strain [%]")
    ax.set_ylabel("axial stress [MPa]")
    ucs, E, nu = thesis_uniaxial()
    ax.set_title(f"Uniaxial test: UCS {r.peak_stress / 1e6:.1f} MPa, $E$ = {r.E / 1e9:.1f} GPa, $\\nu$ = {r.nu:.3f}\n"
                 f"(thesis: {ucs} MPa, {E} GPa, {nu})", fontsize=10)
    ax.legend(fontsize=8)
    fig.savefig(figdir / "fig_4_3_uniaxial.png", dpi=150)
    plt.close(fig)


def fig_4_4(tests, figdir):
    """Stress-strain curves of the compression tests {sigma3: Compression} from the start of loading."""
    fig, ax = plt.subplots(figsize=(6.5, 4.5), constrained_layout=True)
    for s3, t in sorted(tests.items()):
        ax.plot(t.strain * 100, t.stress / 1e6, label=f"{s3} MPa")
    ax.set_xlabel("axial strain [%] (from the start of axial loading)")
    ax.set_ylabel(r"axial stress $\sigma_1$ [MPa]")
    ax.set_title("Stress against strain at different confinements")
    ax.legend(title=r"$\sigma_3$", fontsize=8)
    ax.set_xlim(left=0)
    fig.savefig(figdir / "fig_4_4_triaxial.png", dpi=150)
    plt.close(fig)


def fig_sample(genesis, figdir):
    """The genesis run's sample (Fig 4.1b), its front half."""
    with h5py.File(genesis, "r") as f:
        s = f["snapshots/000000"]
        x, r = s["position"][:], s["radius"][:]
    fig = plt.figure(figsize=(4.6, 6), constrained_layout=True)
    ax = fig.add_subplot(projection="3d")
    front = x[:, 1] < 0.3 * x[:, 1].max()  # cut away the back half for a readable picture
    sc = ax.scatter(x[front, 0] * 1e3, x[front, 1] * 1e3, x[front, 2] * 1e3, s=(r[front] / r.max() * 9) ** 2,
                    c=r[front] * 1e3, cmap="viridis", depthshade=True, linewidths=0)
    ax.set_box_aspect(np.ptp(x, axis=0))
    plots.thin_3d_ticks(ax, 3)
    ax.set_xlabel("x [mm]"), ax.set_ylabel("y [mm]"), ax.set_zlabel("z [mm]")
    ax.set_title(f"Sample after genesis: {len(r)} balls", fontsize=10)
    fig.colorbar(sc, ax=ax, shrink=0.5, label="radius [mm]")
    fig.savefig(figdir / "fig_4_1_sample.png", dpi=150, bbox_inches="tight")
    plt.close(fig)


def fig_cracks(uniaxial, figdir):
    """Side views of the cracks of the uniaxial test's run file."""
    with h5py.File(uniaxial, "r") as f:
        p, mode = f["cracks/position"][:], f["cracks/mode"][:]
        x0 = f["snapshots/000000/position"][:]
    fig, axs = plt.subplots(1, 2, figsize=(8, 6), constrained_layout=True, sharey=True)
    for ax, (i, lab_) in zip(axs, ((0, "x"), (1, "y"))):
        ax.scatter(x0[:, i] * 1e3, x0[:, 2] * 1e3, s=1, c="0.85", label="ball centres before the test")
        for m, col, name in ((0, plots.PALETTE["vermillion"], "tension"), (1, plots.PALETTE["blue"], "shear")):
            sel = mode == m
            ax.scatter(p[sel, i] * 1e3, p[sel, 2] * 1e3, s=4, c=col, label=f"{name} cracks ({sel.sum()})")
        ax.set_aspect("equal")
        ax.set_xlabel(f"{lab_} [mm]")
    axs[0].set_ylabel("z [mm]")
    # below the panels, clear of the cracks
    fig.legend(*axs[0].get_legend_handles_labels(), loc="outside lower center", ncol=3, fontsize=8, markerscale=2)
    fig.suptitle(f"Cracks after the uniaxial test: {len(mode)} broken bonds (side views)")
    fig.savefig(figdir / "fig_cracks_uniaxial.png", dpi=150)
    plt.close(fig)


def brazilian(path, diameter, thickness, figdir):
    """The Brazilian test's run file on a disc of the given diameter and thickness [m]."""
    P, _, _ = lab.read_brazilian(path)
    T0 = mohr.brazilian_tensile_strength(P, diameter, thickness) / 1e6
    T224 = mohr.brazilian_thesis_eq224(P, diameter, thickness) / 1e6
    th224, th0, lab_t = thesis_brazilian()
    rows = [["peak load [N]", P, "", ""], ["2P/(pi D t) [MPa]", T0, th0, rel(T0, th0)],
            ["thesis eq 2.24, 3W/(pi R) [MPa]", T224, th224, rel(T224, th224)], ["laboratory [MPa]", lab_t, "", ""]]
    write_table(figdir, "brazilian", ["quantity", "this work", "thesis", "rel. diff"], rows,
                f"Brazilian test: disc D = {diameter * 1e3:g} mm, t = {thickness * 1e3:g} mm (thesis geometry not stated)")
    return T0, T224


# ----------------------------------------------------------------------------------------------
# README: one function per part
def partial_note(size, t41):
    pending = [r[0] for r in t41 if r[1] == ""]
    if not pending:
        return []
    return [f"**Partial**: Table 4.1's R_max/R_min = {', '.join(f'{r:g}' for r in pending)}: "
            f"{'these geneses were' if len(pending) > 1 else 'this genesis was'} still running "
            "when this file was written (by `experiments/ch4/figures.py`); `make ch4 SIZE=" + size + "` continues it "
            "and writes it again.", ""]


def calibration_line(cal):
    ucs, E, nu = lab_uniaxial()
    first = cal["iterations"][0]
    return (f"- Calibration to the Piceance sandstone (E {E} GPa, nu {nu}, UCS {ucs} MPa): "
            f"{'converged' if cal['converged'] else 'not converged'} in {len(cal['iterations'])} uniaxial tests; thesis "
            f"Table 4.3 gave E {first['E'] / 1e9:.1f} GPa, nu {first['nu']:.3f}, UCS "
            f"{first['ucs'] / 1e6:.1f} MPa here; the calibrated set scales E_c by "
            f"{cal['params']['Ec'] / THESIS['Ec']:.3f}, k_n/k_s by {cal['params']['kn_ks'] / THESIS['kn_ks']:.3f} and "
            f"the bond strengths by {cal['params']['sigma_c'] / THESIS['sigma_c']:.3f} (table_4_3).")


def sample_line(gen, g):
    final = next(r["final_porosity"] for r in read_ref("table_4_1.csv") if float(r["Rmax_over_Rmin"]) == RATIOS[0])
    return (f"- Sample: {int(gen['balls'])} balls in a cylinder r = {g['radius'] * 1e3:g} mm, h = {g['height'] * 1e3:g} mm; "
            f"porosity {gen['porosity_packed']:.4f} after packing and {gen['porosity']:.4f} after installing "
            f"{gen['mean_stress'] / 1e6:.3f} MPa of isotropic stress (target {THESIS['sigma0'] / 1e6:g} MPa) with "
            f"{int(gen['floaters_final'])} floaters left (thesis: about {report.numbers('ch4')['min_particle_count']:,.0f} "
            f"balls, final porosity {final}).")


def uniaxial_line(u):
    (ucs, E, nu), (tu, tE, tnu) = lab_uniaxial(), thesis_uniaxial()
    return (f"- Uniaxial: UCS {u.peak_stress / 1e6:.1f} MPa, E {u.E / 1e9:.1f} GPa, nu {u.nu:.3f} "
            f"(laboratory {ucs} MPa, {E} GPa, {nu}: {100 * rel(u.peak_stress / 1e6, float(ucs)):+.1f} %, "
            f"{100 * rel(u.E / 1e9, float(E)):+.1f} %, {100 * rel(u.nu, float(nu)):+.1f} %; thesis {tu} MPa, {tE} GPa, "
            f"{tnu}); crack initiation {u.crack_initiation / 1e6:.1f} MPa ({u.crack_initiation / u.peak_stress:.2f} of the "
            "peak).")


def quasi_static_line(qs):
    if not qs:
        return ("- Quasi-static check (the uniaxial test at half the loading rate) is made by `make ch4-quasistatic`, "
                "not run at this size (CI time).")
    return (f"- Quasi-static check: UCS, E and nu at the production loading rate differ from those at half of it by "
            f"{100 * qs[0][3]:+.1f} %, {100 * qs[1][3]:+.1f} % and {100 * qs[2][3]:+.1f} % (aim: 3 %); the production rate "
            f"runs in {qs[3][1]:.0f} s against {qs[3][2]:.0f} s.")


def triaxial_line(t45):
    return ("- Triaxial peaks: " + ", ".join(f"{r[0]} MPa: {r[1]:.1f} MPa (thesis {r[2]:.1f}, {100 * r[3]:+.0f} %)"
                                             for r in t45[1:]) +
            "; the servo cylinder's largest sigma3 error from the start of loading to the end: " +
            ", ".join(f"{r[-1]:.2f} %" for r in t45[1:]) + " (aim: 1 %).")


def mohr_line(mc):
    return (f"- Mohr-Coulomb fit: this work C0 = {mc[0][1]:.0f} MPa, friction angle {mc[0][4]:.1f} deg; thesis "
            f"{mc[1][1]:.0f} MPa, {mc[1][4]:.1f} deg; laboratory {mc[2][1]:.0f} MPa, {mc[2][4]:.1f} deg.")


def brazilian_line(T0, T224):
    th224, _, lab_t = thesis_brazilian()
    return (f"- Brazilian: 2P/(pi D t) = {T0:.1f} MPa; the thesis' eq 2.24 (3W/(pi R), three times larger) gives "
            f"{T224:.1f} MPa against its {th224:g} MPa; laboratory {lab_t:g} MPa.")


def table_4_1_line(t41):
    return "- Table 4.1 porosities: " + ", ".join(f"{r[0]:g}: {r[2]:.3f} -> {r[5]:.3f} (thesis {r[3]:.3f} -> {r[6]:.3f})"
                                                if r[1] != "" else f"{r[0]:g}: genesis not finished yet" for r in t41) + "."


def porosity_line(size, t42):
    if not t42:
        return "- Table 4.2 / Fig 4.2 (porosity reduction) are made by `make ch4-porosity`, not run at this size."
    ref = {r["sample"]: r for r in read_ref("table_4_2.csv")}
    a, b = ref["before_insertion"], ref["after_insertion"]
    return (f"- Porosity reduction (Table 4.2, {'part of `make ch4`' if size == 'full' else '`make ch4-porosity`'}; "
            f"insertion directions {scenes.REDUCTION.get('directions', 'eq_4_3')}; `table_4_2_insertion` compares eq 4.3 "
            "as printed, which favours the axis, with uniform directions at the thesis' target): " +
            "; ".join(f"{r[0]}: {r[1]} balls, porosity {r[2]:.3f}, {reduction_confinement()} MPa peak {r[4]:.1f} MPa, E {r[7]:.1f} GPa, "
                      f"nu {r[9]:.3f}, {r[11]} floaters" for r in t42) +
            f" (thesis: {float(a['porosity']):.4f} -> {float(b['porosity']):.4f}, peak {float(a['peak_stress_MPa']):.1f} -> "
            f"{float(b['peak_stress_MPa']):.1f} MPa, E {float(a['E_GPa']):.1f} -> {float(b['E_GPa']):.1f} GPa, "
            f"nu {float(a['nu']):.3f} -> {float(b['nu']):.3f}, on another parameter set).")


def readme(size, rundir, figdir, lines, inputs, files):
    head = [f"# Chapter 4 reproduction, SIZE={size}", "",
            f"Generated by `make ch4 SIZE={size}` from the runs in `{rundir}`; thesis values from "
            "`experiments/ch4/reference/`. The laboratory tests use the micro-parameters the calibration found.", ""]
    method = ["", "Method: E and nu are least-squares slopes between 30 % and 60 % of the peak deviatoric stress; "
              "radial strain from gauge balls (uniaxial) or the servo cylinder (triaxial); crack initiation where the "
              f"crack count reaches 5 % of its value at the peak; platen speed 0.5 x {STRAIN_RATE:g}/s x h per platen.", ""]
    wall = report.wall_time_line("Wall time of each run (s, from its run file, or its log where the file predates the record; on 2 cores shared by the runs Make "
                                 "starts together)", files)
    out = head + lines[0] + lines[1] + method + lines[2] + report.commits_note(inputs) + [wall, "", "Files: " +
          ", ".join(sorted(p.name for p in figdir.iterdir() if p.suffix in (".csv", ".png"))) + "."]
    (figdir / "README.md").write_text("\n".join(out) + "\n")


def main(size, rundir, figdir):
    plots.use_style()
    rundir, figdir = pathlib.Path(rundir), pathlib.Path(figdir)
    figdir.mkdir(parents=True, exist_ok=True)
    g = SIZES[size]
    h5 = lambda name: rundir / f"{name}.h5"  # noqa: E731
    cal = report.read_calibration(rundir)
    sweep = {ratio: h5(sweep_run(size, ratio)) for ratio in RATIOS}
    names = ["uniaxial"] + [f"triaxial_{s}" for s in CONFINEMENTS_MPA]
    tests = {0: Compression(h5("uniaxial"), g["radius"])}
    tests.update({s3: Compression(h5(f"triaxial_{s3}"), g["radius"]) for s3 in CONFINEMENTS_MPA})
    reduced = (rundir / "triaxial_10_reduced.done").exists()  # `make ch4-porosity` has run
    t41 = table_4_1(sweep, figdir)
    table_4_3(cal, figdir)
    half_rate = (rundir / "uniaxial_half_rate.done").exists()  # part of ch4 at full size, else `make ch4-quasistatic`
    qs = quasi_static(tests[0], h5("uniaxial_half_rate"), g["radius"], figdir) if half_rate else None
    t42 = None
    if reduced:
        after = Compression(h5("triaxial_10_reduced"), g["radius"])
        before = tests[reduction_confinement()]
        t42 = table_4_2(before, after, h5("genesis"), h5("genesis_reduced"), figdir)
        fig_4_2(before, after, runs.genesis_attributes(h5("genesis")), runs.genesis_attributes(h5("genesis_reduced")),
                figdir)
    study = porosity_study.write(size, rundir, figdir)
    lowest = porosity_study.lowest(size, rundir, figdir, g["radius"])
    brazil = brazilian_study.write(size, rundir, figdir)
    t45 = table_4_5(tests, figdir)
    gauge_runs = {s3: h5(f"triaxial_{s3}_gauge") for s3 in CONFINEMENTS_MPA}
    gauge = ({s3: Compression(p, g["radius"], radial="gauge") for s3, p in gauge_runs.items()}
             if all(p.with_suffix(".done").exists() for p in gauge_runs.values()) else None)
    t45r = table_4_5_readings(tests, gauge, figdir)
    mc, fits = mohr_coulomb(tests, figdir)
    fig_envelope(fits, figdir)
    fig_4_3(tests[0], figdir)
    fig_4_4(tests, figdir)
    fig_sample(h5("genesis"), figdir)
    fig_cracks(h5("uniaxial"), figdir)
    T0, T224 = brazilian(h5("brazilian"), 2 * g["disc_radius"], g["disc_thickness"], figdir)
    cal_runs = report.calibration_runs(rundir, cal)
    inputs = {"table_4_1": list(sweep.values()), "table_4_3, table_4_3_calibration": list(cal_runs.values()),
              "table_4_5, table_4_5_readings, mohr_coulomb, fig_envelope, fig_4_4": [h5(n) for n in names]}
    if qs:
        inputs["quasi_static"] = [h5("uniaxial"), h5("uniaxial_half_rate")]
    if gauge:
        inputs["table_4_5_readings (gauge balls)"] = list(gauge_runs.values())
    if study:
        inputs["table_4_2_insertion, fig_4_2_insertion"] = [h5(porosity_study_run(v)) for v in porosity_study.VARIANTS]
    lowest_runs = [n for _, gen, test in porosity_study.LOWEST_SAMPLES for n in (gen, test)]
    if lowest:
        inputs["table_4_2_lowest, fig_4_2_lowest"] = [h5(n) for n in lowest_runs]
    brazil_runs = brazilian_study.run_names()
    tension = brazilian_study.direct_tension(rundir, size)
    if tension:
        inputs["direct tension"] = [h5(scenes.TENSION)]
    if brazil:
        inputs["table_4_brazilian_study, fig_4_brazilian_study, fig_4_brazilian_cracks, fig_4_brazilian_load"] = [h5(n) for n in brazil_runs]
    if t42:
        inputs["table_4_2, fig_4_2"] = [h5(n) for n in ("genesis", "genesis_reduced", "triaxial_10", "triaxial_10_reduced")]
    files = {n: h5(n) for n in ["genesis", "genesis_disc"] + [sweep_run(size, r) for r in RATIOS
                                                             if sweep_run(size, r) != "genesis"]}
    files.update(cal_runs)
    files.update({n: h5(n) for n in ["uniaxial"] + (["uniaxial_half_rate"] if qs else []) + names[1:] + ["brazilian"] +
                  (["genesis_reduced", "triaxial_10_reduced"] if t42 else [])})
    if gauge:
        files.update({p.stem: p for p in gauge_runs.values()})
    if study:
        files.update({n: h5(n) for n in map(porosity_study_run, porosity_study.VARIANTS)})
    if lowest:
        files.update({n: h5(n) for n in lowest_runs})
    if brazil:
        files.update({n: h5(n) for n in brazil_runs})
    if tension:
        files[scenes.TENSION] = h5(scenes.TENSION)
    gen = runs.genesis_attributes(h5("genesis"))
    lines = [partial_note(size, t41),
             [calibration_line(cal), sample_line(gen, g), uniaxial_line(tests[0].res), quasi_static_line(qs),
              triaxial_line(t45), readings_line(t45r), mohr_line(mc), brazilian_line(T0, T224), table_4_1_line(t41)],
             [porosity_line(size, t42), porosity_study.line(study), porosity_study.lowest_line(lowest, study),
              brazilian_study.line(brazil),
              brazilian_study.tension_line(brazil, tension),
              "- Also: `make ch4-timestep` (time-step safety against error) and `make ch4-resolution` (sample size "
              "against error) write their tables beside these; the time-step study predates the calibration (Table 4.3 "
              "as printed).", ""]]
    readme(size, rundir, figdir, lines, inputs, files)


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit("usage: python -m experiments.ch4.figures SIZE RUNDIR FIGDIR")
    main(*sys.argv[1:])
