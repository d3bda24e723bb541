"""Chapter 5 tables and figures (thesis 5.1 intact and jointed, 5.2) from the runs of one size.

Usage: python -m experiments.ch5.figures SIZE RUNDIR FIGDIR. Every table is written as CSV and Markdown beside
the thesis' numbers (experiments/ch5/reference/) with relative differences; figures are PNG;
FIGDIR/README.md states how the reproduction compares. Event statistics, source types, energies
and plots come from analysis/bpm_analysis. Each table and figure is one function of the runs it uses.
"""
import pathlib
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402
import numpy as np  # noqa: E402
from bpm_analysis import ledger, lab, mohr, plots, runs, source, statistics  # noqa: E402
from bpm_analysis.tables import rel, write_table  # noqa: E402

from experiments.ch5 import scenes as S  # noqa: E402
from experiments.common import report  # noqa: E402
from experiments.common.compression import Compression  # noqa: E402

NUMBERS = report.numbers("ch5")
THESIS_43 = report.micro_parameters("ch4", "table_4_3.csv")
# Table 5.1 leaves out the radii and the calibration damping: chapter 4's (scenes.TABLE_5_1)
THESIS_51 = {**{k: THESIS_43[k] for k in ("rmin", "rmax", "damping")}, **report.micro_parameters("ch5", "table_5_1.csv")}
SEED_COLOURS = dict(zip(S.SEEDS, [plots.PALETTE[c] for c in ("black", "vermillion", "blue", "green", "orange")]))  # thesis Figs 5.7-5.13
Q_COLOURS = {"Q2": "black", "Q30": plots.PALETTE["vermillion"], "Q200": plots.PALETTE["blue"]}                       # thesis Fig 5.7 right
B_RANGE = (NUMBERS["s52_GR_linear_range_Mw_min"], NUMBERS["s52_GR_linear_range_Mw_max"])  # 5.2.4: b by least squares
N_WINDOWS = 4           # Figs 5.9, 5.12: windows of equal event counts (thesis: "the same number of events")


# ----------------------------------------------------------------------------------------------
# helpers
def read_ref(name):
    return report.read_ref("ch5", name)


def mean_sd(x):
    x = np.asarray([v for v in x if np.isfinite(v)], float)
    return (float(x.mean()), float(x.std(ddof=1)) if x.size > 1 else float("nan")) if x.size else (np.nan, np.nan)


def pct(x):
    return 100.0 * x


def safe(f, *a, **k):
    try:
        return f(*a, **k)
    except (ValueError, np.linalg.LinAlgError):
        return None


# ----------------------------------------------------------------------------------------------
# one run
class Run(Compression):
    """A finished test of spec `t` (scenes.Test): the compression test, event catalogue, energy ledger."""

    def __init__(self, rundir, t, r0):
        super().__init__(rundir / f"{t.name}.h5", r0)
        self.t = t
        self.ev, self.en = {}, {}
        with h5py.File(self.path, "r") as f:
            if "events" in f:
                self.ev = {k: f["events"][k][:] for k in f["events"]}
            if "history/energy" in f:
                self.en = {k: float(f["history/energy"][k][-1]) for k in f["history/energy"]}
            self.n_cracks = len(f["cracks/mode"]) if "cracks/mode" in f else 0

    @property
    def platen_work(self):
        """Work of the two platens alone [J]: the ledger's boundary work less the confining cylinder's."""
        if not hasattr(self, "_platen_work"):
            self._platen_work = float(sum(ledger.wall_work(self.path, w)[-1] for w in ("top", "bottom")))
        return self._platen_work

    def platen_fractions(self):
        """Friction, whole-sample KE and E_K over the platen work."""
        pw = self.platen_work
        return [self.en["friction"] / pw, self.total("kinetic_energy") / pw, self.total("kinetic_energy_sphere") / pw]

    # event statistics
    @property
    def mw(self):
        return self.ev.get("Mw", np.zeros(0))

    @property
    def n_events(self):
        return len(self.mw)

    @property
    def single_fraction(self):
        return float(np.mean(self.ev["cracks"] == 1)) if self.n_events else np.nan

    def b_lsq(self):
        return safe(statistics.b_value_lsq, self.mw, *B_RANGE)

    def b_lsq_mc(self):
        """Least squares over [Mc, the thesis' upper end]: the fit window starts where the catalogue is complete."""
        return safe(statistics.b_value_lsq, self.mw, None, B_RANGE[1]) if self.n_events >= 10 else None

    def b_mle(self):
        if self.n_events < 10:
            return None
        return safe(statistics.b_value_mle, self.mw, statistics.completeness_magnitude(self.mw))

    def D(self):
        return safe(statistics.correlation_dimension, self.ev["location"]) if self.n_events >= 10 else None

    def total(self, key):
        return float(np.sum(self.ev[key])) if self.n_events else 0.0


def stage_of(run):
    """5.1 stages (Figs 5.4, 5.5; times not given in the thesis): I before the axial stress first
    reaches 80 % of its peak, II from there to the peak, III after the peak."""
    c, i0 = run.curve, run.i0
    s = c.axial_stress
    ipk = i0 + int(np.argmax(s[i0:]))
    i80 = i0 + int(np.argmax(s[i0:] >= 0.8 * s[ipk]))
    t80, tpk = c.time[i80], c.time[ipk]
    t = run.ev["t_start"]
    return np.where(t < t80, 0, np.where(t <= tpk, 1, 2)), (t80, tpk)


def windows(n, k=N_WINDOWS):
    """k consecutive index ranges of (nearly) equal size over n time-sorted events."""
    edges = np.linspace(0, n, k + 1).round().astype(int)
    return [slice(edges[i], edges[i + 1]) for i in range(k)]


# ----------------------------------------------------------------------------------------------
# section 5.1
def calibration_tables(figdir, cal, thesis, start, thesis_column, stem, title):
    """The thesis' micro-parameters beside the calibrated ones (`start`: the set the calibration began
    from) and the calibration's iterations."""
    c = {**start, **cal["params"]}
    keys = ["Ec", "kn_ks", "Ec_bar", "kn_ks_bar", "sigma_c", "sigma_sd", "tau_c", "tau_sd", "density", "mu", "lam",
            "rmin", "rmax", "damping"]
    label = {**{k: v[0] for k, v in report.PARAMETERS.items()}, "damping": "damping (calibration)"}
    rows = [[label[k], thesis[k] * report.PARAMETERS[k][1], c[k] * report.PARAMETERS[k][1], rel(c[k], thesis[k])]
            for k in keys]
    report.micro_parameter_table(figdir, stem, rows, thesis_column, title, cal)
    t = cal["targets"]
    report.calibration_iterations_table(figdir, f"{stem}_calibration", cal,
                                        f"Calibration iterations (experiments/common/calibration.py) to E "
                                        f"{t['E'] / 1e9:g} GPa, nu {t['nu']:g}, UCS {t['ucs'] / 1e6:g} MPa; test 1 uses "
                                        "the thesis' micro-parameters")


def table_5_2(res, genesis, density, figdir):
    """Table 5.2 from the analysis of the last calibration test and the genesis run of its sample (bulk
    density from the grain `density`)."""
    rho_b = density * (1 - runs.genesis_attributes(genesis)["porosity"])
    ref = {r["property"]: float(r["value"]) for r in read_ref("table_5_2.csv")}
    rows = [["E [GPa]", res.E / 1e9, ref["E"]], ["nu", res.nu, ref["nu"]], ["sigma_f [MPa]", res.peak_stress / 1e6,
                                                                             ref["sigma_f"]],
            ["sigma_ci [MPa]", res.crack_initiation / 1e6, ref["sigma_ci"]], ["rho (bulk) [kg/m3]", rho_b, ref["rho"]]]
    rows = [[a, b, c, rel(b, c)] for a, b, c in rows]
    write_table(figdir, "table_5_2", ["property", "this work (last calibration test)", "thesis Table 5.2", "rel. diff"],
                rows, f"Table 5.2: macro-properties of the section-5.1 sample from its uniaxial test (damping "
                f"{S.ALPHA_CAL:g})",
                [f"sigma_ci: axial stress where the crack count reaches {100 * NUMBERS['s51_crack_initiation_fraction']:g} "
                 "% of its value at the peak (thesis 5.1.2). rho: bulk density rho_p (1 - n) after genesis."])
    return rows


def joint_plane():
    """The thesis' smooth joint (5.1.4): its angle to the axis [deg] as read here (the plane), the dip, mu_j."""
    a = NUMBERS["s51_joint_angle_from_vertical_axis"]
    return a, 90 - a, NUMBERS["s51_joint_friction"]


def table_5_3(R, J, r_specimen, figdir):
    """Table 5.3 from the intact 5.1 tests {sigma3 [MPa]: Run} and the jointed ones {(joint radius [mm],
    sigma3): Run} of a specimen of radius r_specimen [m]."""
    scale = r_specimen / S.THESIS_RADIUS_51
    t53 = {(float(r["confinement_MPa"]), r["joint"], r["joint_radius_mm"]): float(r["absolute_peak_stress_MPa"])
           for r in read_ref("table_5_3.csv")}
    radii = sorted({int(k[2]) for k in t53 if k[2]}, reverse=True)

    def joint_cell(s3, j):
        th = t53.get((s3, "smooth_joint", str(j)))
        if (j, s3) in J:
            pk = J[(j, s3)].res.peak_stress / 1e6
            cell = f"{pk:.1f} (thesis {th:g}, {pct(rel(pk, th)):+.0f} %)" if th else f"{pk:.1f}"
            return cell + ("" if J[(j, s3)].loaded else "; ended while confining, before axial loading")
        return f"not run at this size (thesis {th:g})" if th else ""
    rows = []
    for s3, r in sorted(R.items()):
        th = t53.get((s3, "none", ""), np.nan)
        rows.append([f"{s3:g}", r.res.peak_stress / 1e6, th, rel(r.res.peak_stress / 1e6, th),
                     (r.res.peak_stress - r.res.confinement) / 1e6] + [joint_cell(s3, j) for j in radii])
    angle, dip, mu = joint_plane()
    write_table(figdir, "table_5_3", ["sigma3 [MPa]", "no joint: peak [MPa]", "thesis", "rel. diff", "differential [MPa]"] +
                [f"joint {j} mm" for j in radii], rows,
                "Table 5.3: absolute peak axial stress, intact and with a circular smooth joint",
                [f"Joint columns: the thesis' radius ({S.THESIS_RADIUS_51 * 1e3:g} mm specimen); the joint run here has "
                 f"radius x r_specimen / {S.THESIS_RADIUS_51 * 1e3:g} mm = x {scale:.3f} (r_specimen {r_specimen * 1e3:g} "
                 f"mm), plane at {angle:g} deg to the axis (dip {dip:g}), through the centre, mu_j {mu:g} (physics.md 17 "
                 "#28). Jointed cells: measured peak (thesis, rel. diff)."])
    return rows


def monitored(R, J):
    """(sigma3, jointed "no"/"yes", Run) of the intact 5.1 tests and the jointed ones with the monitors."""
    return [(s3, "no", r) for s3, r in sorted(R.items())] + [(s3, "yes", r) for (j, s3), r in sorted(J.items())
                                                             if r.t.monitors]


def open_ledgers(tests):
    """Notes on the jointed runs whose energy ledger does not close (residual above 5 % of the boundary work)."""
    return [f"{r.t.label}: closure residual {r.en['residual']:.3g} J against boundary work {r.en['boundary_work']:.3g} J "
            "(the ledger does not close: its energy columns are not usable)" for _, jn, r in tests
            if jn == "yes" and abs(r.en["residual"]) > 0.05 * abs(r.en["boundary_work"])]


def monitor_joint():
    """The thesis' joint radius [mm] of the monitored jointed runs (Tables 5.4, 5.5)."""
    return NUMBERS["s51_joint_radius"] * 1e3


PLATEN_NOTE = ("Boundary work (BW) is the ledger's, net of the work the confining cylinder takes back as the sample "
               "dilates; platen work is the two platens' alone, integrated from the history (bpm_analysis.ledger."
               "wall_work; with the cylinder's it sums to the ledger's within 1e-3).")


def table_5_4(tests, figdir):
    """Table 5.4 from monitored(R, J)."""
    t54 = {(float(r["confinement_MPa"]), r["jointed"]): r for r in read_ref("table_5_4.csv")}
    rows = []
    for s3, jn, r in tests:
        bw, ke = r.en["boundary_work"], r.total("kinetic_energy")
        a = t54[(s3, jn)]
        rows.append([r.t.label, ke, float(a["kinetic_energy_bond_breakages_J"]), bw, float(a["boundary_work_J"]),
                     pct(ke / bw), float(a["brittle_failure_pct"]), rel(pct(ke / bw), float(a["brittle_failure_pct"])),
                     r.total("kinetic_energy_sphere"), r.en["friction"], r.en["damping"], r.en["residual"],
                     r.total("kinetic_energy_per_crack"), r.platen_work, pct(ke / r.platen_work),
                     pct(r.en["friction"] / bw), pct(r.en["friction"] / r.platen_work)])
    write_table(figdir, "table_5_4", ["experiment", "KE from bond breakages [J]", "thesis", "boundary work [J]", "thesis",
                                      "brittle [%]", "thesis", "rel. diff", "measurement-sphere KE [J]", "friction [J]",
                                      "damping [J]", "closure residual [J]", "KE per breakage [J]", "platen work [J]",
                                      "brittle, of platen work [%]", "friction / BW [%]", "friction / platen work [%]"],
                rows,
                f"Table 5.4: energy content at the end of the simulations (stop at "
                f"{100 * NUMBERS['s51_stop_post_peak_fraction']:g} % of the peak after it; jointed: {monitor_joint():g} mm "
                "joint, scaled to the specimen)",
                ["KE from bond breakages: sum over events of the whole-sample kinetic-energy rise (physics.md 13.4a); "
                 "brittle % = that / boundary work. Absolute energies scale with the sample volume: compare the "
                 "percentages at SIZE=small.", PLATEN_NOTE] + open_ledgers(tests))
    return rows


def table_5_5(tests, figdir):
    """Table 5.5 from monitored(R, J)."""
    t55 = {(float(r["confinement_MPa"]), r["jointed"]): r for r in read_ref("table_5_5.csv")}
    rows = []
    for s3, jn, r in tests:
        bw = r.en["boundary_work"]
        b, D = r.b_lsq(), r.D()
        er = r.total("kanamori_energy")
        c = t55[(s3, jn)]
        rows.append([r.t.label, r.n_events, int(c["n_events"]), pct(r.single_fraction), float(c["single_bond_event_pct"]),
                     er, float(c["radiated_energy_J"]), pct(er / bw), float(c["radiated_over_boundary_work_pct"]),
                     b.b if b else np.nan, b.b_err if b else np.nan, float(c["b_value"]),
                     D.D if D else np.nan, D.D_err if D else np.nan, float(c["D_value"])])
    write_table(figdir, "table_5_5", ["sample", "events", "thesis", "single-bond [%]", "thesis", "radiated E_s [J]", "thesis",
                                      "E_s / boundary work [%]", "thesis", "b", "b err", "thesis b", "D", "D err",
                                      "thesis D"], rows,
                f"Table 5.5: microseismicity (jointed: {monitor_joint():g} mm joint, scaled to the specimen)",
                [f"E_s: Kanamori, log10 E[J] = 1.5 Mw + 4.8 (thesis eq 5.1 prints the erg constant, physics.md 17 #5). "
                 f"b: least squares on cumulative counts over Mw {B_RANGE[0]} to {B_RANGE[1]}; D: correlation "
                 "dimension of the event locations (bpm_analysis.statistics, automatic fit range)."])
    return rows


def section_51(rundir, figdir, size, out):
    g = S.geometry(size)
    cal = report.read_calibration(rundir / "cal51")
    calibration_tables(figdir, cal, THESIS_51, S.TABLE_5_1, "thesis Table 5.1", "table_5_1",
                       "Table 5.1: micro-parameters of the section-5.1 sandstone, thesis (PFC3D) and this work's "
                       "calibration")
    out["cal51"] = cal
    last = list(report.calibration_runs(rundir / "cal51", cal).values())[-1]
    res = lab.analyse(lab.read_curve(last, gauge="gauge", specimen_radius=g["radius"]))
    out["t52"] = table_5_2(res, rundir / "s51_genesis.h5", S.TABLE_5_1["density"], figdir)
    R = {t.sigma3 / 1e6: Run(rundir, t, g["radius"]) for t in S.runs() if t.section == "5.1"}
    # jointed runs (scenes.jointed: Table 5.3's thesis radius, scaled by r_specimen / THESIS_RADIUS_51 in the scene)
    J = {(round(t.joint["radius"] * 1e3), t.sigma3 / 1e6): Run(rundir, t, g["radius"]) for t in S.jointed(size)}
    out["r51"], out["r51j"] = R, J
    out["t53"] = table_5_3(R, J, g["radius"], figdir)
    out["t54"], out["t55"] = table_5_4(monitored(R, J), figdir), table_5_5(monitored(R, J), figdir)
    fig_5_2(R, figdir)
    fig_5_2b(R, J, figdir, g["radius"] / S.THESIS_RADIUS_51)
    jm = J.get((round(monitor_joint()), float(S.CONFINEMENTS_51[-1])))
    shown = located_runs(R, jm)
    for r, _, tag, what in shown:
        fig_5_4(r, tag, what, g, figdir)
    fig_5_5([(r, title) for r, title, _, _ in shown], figdir)
    out["tstat"] = thesis_statistics(out["r52"], R, figdir)
    out["tonce"] = table_kinetic_once(out["r52"], R, figdir)
    out["tdyn"] = table_dynamic_damping(rundir, R, g["radius"], figdir)
    out["tdyn_runs"] = [rundir / f"{t.name}.h5" for t in S.DYNAMIC_51] + [rundir / f"s51_triax_{S.SIGMA3_DYNAMIC}.h5"]
    out["treadings"] = table_joint_readings(rundir, R, g["radius"], figdir)
    out["treadings_runs"] = [rundir / f"{t.name}.h5" for ts in S.joint_readings().values() for t in ts]
    fig_5_1(rundir / "s51_triax_40.h5", figdir, g)
    if jm is not None:
        fig_5_3(jm.path, figdir, g)

def mean_radius(sample):
    with h5py.File(sample, "r") as f:
        return float(np.mean(f["balls/radius"][:]))


def overlap_fraction(run):
    """Fraction of a run's events that begin while an earlier event is still open."""
    o = np.argsort(run.ev["t_start"], kind="stable")
    ts, te = run.ev["t_start"][o], run.ev["t_end"][o]
    return float(np.mean(ts[1:] <= np.maximum.accumulate(te)[:-1])) if len(ts) > 1 else np.nan


def fig_5_2(R, figdir):
    fig, ax = plt.subplots(figsize=(6.5, 4.5), constrained_layout=True)
    for s3, r in sorted(R.items()):
        ax.plot(100 * r.strain, (r.stress - r.curve.confinement[r.i0:]) / 1e6, label=f"{s3:g} MPa")
    ax.set_xlabel("axial strain [%] (from the start of axial loading)")
    ax.set_ylabel(r"differential stress $\sigma_1 - \sigma_3$ [MPa]")
    ax.set_title("Intact section-5.1 sandstone", fontsize=10)
    ax.legend(title=r"$\sigma_3$")
    ax.set_xlim(left=0)
    fig.savefig(figdir / "fig_5_2a_stress_strain.png", dpi=150)
    plt.close(fig)


def draw_jointed(ax, R, J):
    """Jointed samples {(joint radius [mm], sigma3): Run} (a line style per joint), the intact ones {sigma3: Run} at the
    same confinement (thin, dotted): one colour per confinement, so that one joint at two confinements is a pair
    of one style."""
    confinements = sorted({s for _, s in J})
    colour = dict(zip(confinements, [plots.PALETTE[c] for c in ("blue", "vermillion", "green", "orange")]))
    style = dict(zip(sorted({j for j, _ in J}, reverse=True), ("-", "--", "-.", (0, (1, 1)))))
    for s3 in confinements:
        if s3 in R:
            r = R[s3]
            ax.plot(100 * r.strain, (r.stress - r.curve.confinement[r.i0:]) / 1e6, color=colour[s3], ls=":", lw=1,
                    alpha=0.7, label=f"{s3:g} MPa, no joint")
    for (j, s3), r in sorted(J.items()):
        ax.plot(100 * r.strain, (r.stress - r.curve.confinement[r.i0:]) / 1e6, color=colour[s3], ls=style[j], lw=1.4,
                label=f"{s3:g} MPa, joint {j} mm" + ("" if r.loaded else " (ended while confining: from step 0)"))
    ax.set_xlabel("axial strain [%] (from the start of axial loading)")
    ax.set_xlim(left=0)


def fig_5_2b(R, J, figdir, scale):
    fig, ax = plt.subplots(figsize=(6.5, 4.5), constrained_layout=True)
    draw_jointed(ax, R, J)
    ax.set_ylabel(r"differential stress $\sigma_1 - \sigma_3$ [MPa]")
    angle, _, mu = joint_plane()
    ax.set_title(f"Circular smooth joint, {angle:g}$^\\circ$ to the axis, $\\mu_j$ = {mu:g}\n(thesis radius; run with "
                 f"radius × {scale:.3f} = $r_\\mathrm{{specimen}}$ / {S.THESIS_RADIUS_51 * 1e3:g} mm)", fontsize=10)
    ax.legend(fontsize=8)
    fig.savefig(figdir / "fig_5_2b_stress_strain_jointed.png", dpi=150)
    plt.close(fig)


STAGES = ("stage I (< 80 % of peak)", "stage II (80 % to peak)", "stage III (post-peak)")
STAGE_COLOURS = tuple(plots.PALETTE[c] for c in ("blue", "green", "vermillion"))


def located_runs(R, jointed=None):
    """(Run, Hudson-plot title, file tag, Fig 5.4 caption) of Figs 5.4 and 5.5: the intact 5.1 tests {sigma3:
    Run} at the lowest and highest confinement and, when it ran with the monitors, the jointed Run (6 mm joint)."""
    ends = map(float, (S.CONFINEMENTS_51[0], S.CONFINEMENTS_51[-1]))
    show = [(R[s], f"{s:g} MPa, no joint", f"{s:g}MPa", f"{s:g} MPa intact") for s in ends if s in R]
    if jointed is not None and jointed.n_events:
        s, j = jointed.t.sigma3 / 1e6, monitor_joint()
        show.append((jointed, f"{s:g} MPa, smooth joint {j:g} mm", f"{s:g}MPa_joint{j:g}mm",
                     f"{s:g} MPa, {j:g} mm smooth joint"))
    return show


def fig_5_4(r, tag, what, g, figdir):
    """Event locations of Run r by stage (stage_of), in three views."""
    st, (t80, tpk) = stage_of(r)
    fig = plt.figure(figsize=(8.5, 10), constrained_layout=True)
    axs = fig.subplots(3, 3)
    for i in range(3):
        sel = st == i
        plots.event_locations_plot(r.ev["location"][sel], radius=g["radius"], height=g["height"], axes=axs[i],
                                   color=STAGE_COLOURS[i], s=8)
        axs[i][0].set_title(f"{STAGES[i]}: {sel.sum()} events\nmap view", fontsize=9)
    fig.suptitle(f"Event locations, {what} (stage II from {1e3 * t80:.2f} ms, peak at "
                 f"{1e3 * tpk:.2f} ms)")
    fig.savefig(figdir / f"fig_5_4_locations_{tag}.png", dpi=110)
    plt.close(fig)


def fig_5_5(shown, figdir):
    """Source types by stage on Hudson plots, one per (Run, title) of shown."""
    fig, axs = plt.subplots(1, len(shown), figsize=(6 * len(shown), 5), constrained_layout=True, squeeze=False)
    for ax, (r, title) in zip(axs[0], shown):
        st, _ = stage_of(r)
        plots.hudson_grid(ax)
        u, v = source.hudson_uv(r.ev["tensor"])
        for i in range(3):  # stage I (the fewest events) on top, a little larger, so II and III do not hide it
            sel = st == i
            ax.scatter(u[sel], v[sel], s=14 if i == 0 else 10, color=STAGE_COLOURS[i], alpha=0.9 if i == 0 else 0.6,
                       lw=0, zorder=3.3 - 0.1 * i, label=f"{STAGES[i]} ({sel.sum()})")
        ax.set_title(f"Source types by stage: {title}", pad=14)
        ax.legend(fontsize=7, loc="upper right", frameon=False)
    fig.savefig(figdir / "fig_5_5_hudson.png", dpi=130)
    plt.close(fig)


# ----------------------------------------------------------------------------------------------
# section 5.2
def section_52(rundir, figdir, size, out):
    g = S.geometry(size)
    cal = report.read_calibration(rundir / "cal52")
    calibration_tables(figdir, cal, THESIS_43, S.TABLE_4_3, "thesis Table 4.3", "table_4_3_s52",
                       f"Section 5.2 micro-parameters (thesis: Table 4.3, calibrated to the Piceance sandstone on the "
                       f"seed-{S.DEFAULT_SEED} sample)")
    out["cal52"] = cal
    R = {t.name: Run(rundir, t, g["radius"]) for t in S.runs() if t.section == "5.2"}
    out["r52"] = R
    out["t56"] = table_5_6(R, figdir)
    out["t56low"] = table_5_6_low_damping(R, *out["t56"], figdir)
    out["t57"], out["t57f"] = table_5_7(R, figdir)
    out["t58"] = table_5_8(R, figdir)
    out["tq"] = table_damping(R, figdir)
    out["emw"] = energy_magnitude(R, figdir)
    out["trate"], out["trate_runs"] = table_rate(rundir, R, g["radius"], figdir)
    fig_5_6(R[f"s52_S{S.SEEDS[0]}w"].path, figdir, g)
    fig_5_7(R, figdir)
    fig_5_8(R, figdir)
    first = f"S{S.SEEDS[0]}"
    fig_5_9(R[f"s52_{first}"], "a", first, g, figdir)
    fig_5_9(R[f"s52_{first}w"], "b", f"{first}w", g, figdir)
    fig_5_12(R[f"s52_{first}"], first, figdir)
    fig_5_10(R, figdir)
    fig_5_11(R, figdir)


def table_5_6(R, figdir):
    """Table 5.6 from the uniaxial tests at the calibration damping; returns our and the thesis' means and sds."""
    ref = {int(r["seed"]): r for r in read_ref("table_5_6.csv")}
    rows, cols = [], {"E": [], "nu": [], "UCS": []}
    for s in S.SEEDS:
        r = R[f"s52_ucs_{s}_a{S.ALPHA_CAL:g}"].res
        t = ref[s]
        E, nu, ucs = r.E / 1e9, r.nu, r.peak_stress / 1e6
        cols["E"].append(E), cols["nu"].append(nu), cols["UCS"].append(ucs)
        rows.append([f"S{s}", E, float(t["E_GPa"]), rel(E, float(t["E_GPa"])), nu, float(t["nu"]), rel(nu, float(t["nu"])),
                     ucs, float(t["UCS_MPa"]), rel(ucs, float(t["UCS_MPa"]))])
    th = {k: mean_sd([float(ref[s][c]) for s in S.SEEDS]) for k, c in (("E", "E_GPa"), ("nu", "nu"), ("UCS", "UCS_MPa"))}
    me = {k: mean_sd(v) for k, v in cols.items()}
    rows.append(["mean", me["E"][0], th["E"][0], rel(me["E"][0], th["E"][0]), me["nu"][0], th["nu"][0],
                 rel(me["nu"][0], th["nu"][0]), me["UCS"][0], th["UCS"][0], rel(me["UCS"][0], th["UCS"][0])])
    rows.append(["sd", me["E"][1], th["E"][1], rel(me["E"][1], th["E"][1]), me["nu"][1], th["nu"][1],
                 rel(me["nu"][1], th["nu"][1]), me["UCS"][1], th["UCS"][1], rel(me["UCS"][1], th["UCS"][1])])
    write_table(figdir, "table_5_6", ["sample", "E [GPa]", "thesis", "rel. diff", "nu", "thesis", "rel. diff", "UCS [MPa]",
                                      "thesis", "rel. diff"], rows,
                f"Table 5.6: uniaxial tests on the five packings, damping {S.ALPHA_CAL:g} (identical micro-parameters)",
                ["Our packings are not PFC's even with the same seeds: compare the mean and the spread (sd, n - 1), "
                 "not the rows."])
    return me, th


def table_5_6_low_damping(R, me, th, figdir):
    """The five samples at the AE runs' damping (5.2.3 prints only the means) beside table_5_6's means `me`
    and the thesis' `th`."""
    low = {"E": [], "nu": [], "UCS": []}
    for s in S.SEEDS:
        r = R[f"s52_ucs_{s}_a{S.ALPHA_RUN:g}"].res
        low["E"].append(r.E / 1e9), low["nu"].append(r.nu), low["UCS"].append(r.peak_stress / 1e6)
    ml = {k: mean_sd(v) for k, v in low.items()}
    rows = []
    for k, unit, key in (("UCS", "MPa", "UCS"), ("E", "GPa", "E"), ("nu", "-", "nu")):
        tm, ts = NUMBERS[f"s52_{key}_mean_alpha{S.ALPHA_RUN:g}"], NUMBERS[f"s52_{key}_sd_alpha{S.ALPHA_RUN:g}"]
        rows.append([f"{k} [{unit}]", ml[k][0], tm, rel(ml[k][0], tm), ml[k][1], ts, me[k][0], rel(ml[k][0], me[k][0]),
                     rel(tm, th[k][0])])
    a, b = f"{S.ALPHA_CAL:g}", f"{S.ALPHA_RUN:g}"
    write_table(figdir, "table_5_6_low_damping", ["quantity", f"mean, alpha {b}", "thesis mean", "rel. diff", "sd",
                                                  "thesis sd", f"mean, alpha {a}", f"change {a} -> {b}",
                                                  "thesis change"], rows,
                f"Section 5.2.3: the five samples at damping {b} (the thesis prints only the means and spreads)")
    return rows


def table_5_7(R, figdir):
    """Table 5.7 and its fractions of the boundary work from the 20 MPa triaxial runs."""
    ref = {r["sample"]: r for r in read_ref("table_5_7.csv")}
    cols = [("peak [MPa]", "peak_stress_MPa"), ("boundary work [J]", "boundary_work_J"),
            ("friction [J]", "frictional_work_J"), ("total KE [J]", "total_kinetic_energy_J"), ("E_K [J]", "E_K_J"),
            ("E_R [J]", "E_R_J")]
    rows, frac_rows, vals = [], [], {}
    for lab_ in [f"S{s}" for s in S.SEEDS] + [f"S{s}w" for s in S.SEEDS]:
        r = R[f"s52_{lab_}"]
        bw = r.en["boundary_work"]
        v = [r.res.peak_stress / 1e6, bw, r.en["friction"], r.total("kinetic_energy"), r.total("kinetic_energy_sphere"),
             r.total("kanamori_energy")]
        vals[lab_] = v
        t = [float(ref[lab_][c]) for _, c in cols]
        row = [lab_]
        for a, b in zip(v, t):
            row += [a, b, rel(a, b)]
        ke_pc = r.total("kinetic_energy_per_crack")
        rows.append(row + [r.en["damping"], r.en["contact_strain"] + r.en["bond_strain"], r.en["residual"],
                           r.en["residual"] / bw, ke_pc])
        frac_rows.append([lab_] + sum(([a / bw, b / t[1], rel(a / bw, b / t[1])] for a, b in zip(v[2:], t[2:])), []) +
                         [r.en["damping"] / bw, (r.en["contact_strain"] + r.en["bond_strain"]) / bw, r.en["residual"] / bw,
                          ke_pc / bw, r.platen_work] + r.platen_fractions())
    for grp, keys in (("intact", [f"S{s}" for s in S.SEEDS]), ("weak", [f"S{s}w" for s in S.SEEDS])):
        for stat in (0, 1):
            name = f"{grp} {'mean' if stat == 0 else 'sd'}"
            row = [name]
            for j, (_, c) in enumerate(cols):
                a = mean_sd([vals[k][j] for k in keys])[stat]
                b = mean_sd([float(ref[k][c]) for k in keys])[stat]
                row += [a, b, rel(a, b)]
            ex = [mean_sd([R[f"s52_{k}"].en[e] for k in keys])[stat] for e in ("damping",)]
            ex.append(mean_sd([R[f"s52_{k}"].en["contact_strain"] + R[f"s52_{k}"].en["bond_strain"] for k in keys])[stat])
            ex.append(mean_sd([R[f"s52_{k}"].en["residual"] for k in keys])[stat])
            ex.append(mean_sd([R[f"s52_{k}"].en["residual"] / R[f"s52_{k}"].en["boundary_work"] for k in keys])[stat])
            ex.append(mean_sd([R[f"s52_{k}"].total("kinetic_energy_per_crack") for k in keys])[stat])
            rows.append(row + ex)
            fr = [name]
            for j, (_, c) in enumerate(cols[2:], start=2):
                a = mean_sd([vals[k][j] / vals[k][1] for k in keys])[stat]
                b = mean_sd([float(ref[k][c]) / float(ref[k]["boundary_work_J"]) for k in keys])[stat]
                fr += [a, b, rel(a, b)]
            fr += [mean_sd([R[f"s52_{k}"].en[e] / R[f"s52_{k}"].en["boundary_work"] for k in keys])[stat]
                   for e in ("damping",)]
            fr += [mean_sd([(R[f"s52_{k}"].en["contact_strain"] + R[f"s52_{k}"].en["bond_strain"]) /
                            R[f"s52_{k}"].en["boundary_work"] for k in keys])[stat]]
            fr += [mean_sd([R[f"s52_{k}"].en["residual"] / R[f"s52_{k}"].en["boundary_work"] for k in keys])[stat]]
            fr += [mean_sd([R[f"s52_{k}"].total("kinetic_energy_per_crack") / R[f"s52_{k}"].en["boundary_work"]
                            for k in keys])[stat]]
            fr += [mean_sd([R[f"s52_{k}"].platen_work for k in keys])[stat]]
            fr += [mean_sd([R[f"s52_{k}"].platen_fractions()[j] for k in keys])[stat] for j in range(3)]
            frac_rows.append(fr)
    head = ["sample"]
    for name, _ in cols:
        head += [name, "thesis", "rel. diff"]
    write_table(figdir, "table_5_7", head + ["damping [J]", "strain energy at end [J]", "closure residual [J]",
                                             "residual / boundary work", "total KE per breakage [J]"], rows,
                f"Table 5.7: peak stress and energies, {S.SIGMA3_52 / 1e6:g} MPa triaxial to "
                f"{100 * S.STRAIN_STOP_52:g} % axial strain, damping {S.ALPHA_RUN:g}, "
                "extended with the damping work and the energy ledger's closure residual",
                ["total KE: sum over events of the whole-sample kinetic-energy rise; total KE per breakage: the same "
                 "rise summed over each crack's own window [t_c, t_c + T_ev], as the thesis summed it (overlapping "
                 "windows count the same motion again; physics.md 13.4a); E_K: measurement-sphere estimate "
                 "(radius min(N_cracks V_P T_ev, 2 V_P T_ev)); E_R: Kanamori 10^(1.5 Mw + 4.8) J summed over events "
                 "(physics.md 13.4, 14.5). Absolute energies scale with the sample volume: at SIZE=small compare "
                 "table_5_7_fractions."])
    head = ["sample"]
    for name, _ in cols[2:]:
        head += [name.split(" [")[0] + " / BW", "thesis", "rel. diff"]
    write_table(figdir, "table_5_7_fractions", head + ["damping / BW", "strain energy / BW", "residual / BW",
                                                       "total KE per breakage / BW", "platen work [J]",
                                                       "friction / platen work", "total KE / platen work",
                                                       "E_K / platen work"], frac_rows,
                "Table 5.7 as fractions of the boundary work (BW), the comparison that holds at any sample size, and of "
                "the platen work", [PLATEN_NOTE])
    return rows, frac_rows


def table_5_8(R, figdir):
    """Table 5.8 from the 20 MPa triaxial runs; returns the b-values (LSQ), the thesis' means and the MLE b."""
    ref = {r["simulation"]: r for r in read_ref("table_5_8.csv")}
    rows, bs, mles = [], {"intact": [], "weak": []}, {"intact": [], "weak": []}
    for lab_ in [f"S{s}" for s in S.SEEDS] + [f"S{s}w" for s in S.SEEDS]:
        r = R[f"s52_{lab_}"]
        b, m, bc = r.b_lsq(), r.b_mle(), r.b_lsq_mc()
        t = ref[lab_]
        bs["weak" if lab_.endswith("w") else "intact"].append(b.b if b else np.nan)
        mles["weak" if lab_.endswith("w") else "intact"].append(m.b if m else np.nan)
        rows.append([lab_, r.n_events, pct(r.single_fraction), b.b if b else np.nan, b.b_err if b else np.nan,
                     float(t["b_value"]), float(t["b_err"]), rel(b.b if b else np.nan, float(t["b_value"])),
                     m.b if m else np.nan, m.b_err if m else np.nan, m.mc if m else np.nan,
                     bc.b if bc else np.nan, bc.b_err if bc else np.nan])
    th = {"intact": mean_sd([float(ref[f"S{s}"]["b_value"]) for s in S.SEEDS]),
          "weak": mean_sd([float(ref[f"S{s}w"]["b_value"]) for s in S.SEEDS])}
    for grp in ("intact", "weak"):
        m = mean_sd(bs[grp])
        rows.append([f"{grp} mean (sd)", "", "", m[0], m[1], th[grp][0], th[grp][1], rel(m[0], th[grp][0]), "", "", "",
                     "", ""])
    write_table(figdir, "table_5_8", ["simulation", "events", "single-bond [%]", "b (LSQ)", "b err", "thesis b",
                                      "thesis err", "rel. diff", "b (MLE)", "MLE err", "Mc", "b (LSQ from Mc)",
                                      "its err"], rows,
                f"Table 5.8: b-values, least squares on cumulative counts over Mw {B_RANGE[0]} to {B_RANGE[1]} "
                "(thesis 5.2.4), Bender's maximum likelihood for binned magnitudes above Mc (max curvature + 0.2), and "
                f"least squares from Mc to {B_RANGE[1]}",
                ["Least-squares errors: the standard deviation over 200 bootstrap resamples of the catalogue (the line's "
                 "own error is about 3.5 times too small, physics.md 15.1)."])
    return bs, th, mles


def thesis_statistics(R52, R51, figdir):
    """Four statistics the thesis states in 5.2.3-5.2.4 and 5.1.2, measured: eq 5.6 applied back to each
    catalogue, the zero-E_K events and their single-bond share, the single-bond share against damping, and
    the crack-initiation stress against confinement."""
    n = NUMBERS
    rows = []
    intact = [R52[f"s52_S{s}"] for s in S.SEEDS]
    eq56 = [np.sum(10 ** (n["eq5.6_slope"] * r.mw + n["eq5.6_intercept"])) / r.en["boundary_work"] for r in intact]
    rows.append(["eq 5.6 energy summed over events / boundary work [%] (intact S runs)", pct(np.mean(eq56)),
                 pct(np.std(eq56, ddof=1)), n["s52_E_K_over_boundary_work"]])
    zero = [np.mean(r.ev["kinetic_energy_sphere"] <= 0) for r in intact]
    rows.append(["events with E_K = 0 [%]", pct(np.mean(zero)), pct(np.std(zero, ddof=1)), n["s52_zero_KE_event_fraction"]])
    single0 = [np.mean(r.ev["cracks"][r.ev["kinetic_energy_sphere"] <= 0] == 1) for r in intact]
    rows.append(["of them, single-bond [%]", pct(np.mean(single0)), pct(np.std(single0, ddof=1)),
                 n["s52_zero_KE_events_single_bond_fraction"]])
    for q, thesis in (("Q2", n["s52_single_bond_fraction_high_damping"]), ("Q30", n["s52_single_bond_fraction_low_damping"]),
                      ("Q200", np.nan)):
        rows.append([f"single-bond events, {q} (20 MPa triaxial) [%]", pct(R52[f"s52_{q}"].single_fraction), np.nan,
                     thesis])
    for s3, r in sorted(R51.items()):
        rows.append([f"crack-initiation stress, 5.1 intact at {s3:g} MPa [MPa]", r.res.crack_initiation / 1e6, np.nan,
                     np.nan])
    write_table(figdir, "table_5_thesis_statistics", ["statistic", "ours", "sd over seeds", "thesis"], rows,
                "Statistics the thesis states in 5.1.2 and 5.2.3-5.2.4, measured",
                ["eq 5.6: log10 E_K = 1.86 Mw + 8.36 applied to each event's Mw. Single-bond share against damping: the "
                 "thesis states it for the uniaxial calibration tests (75 % at alpha 0.7, 65 % at 0.05236), whose runs here "
                 f"have no acoustic-emission monitor; the damping runs Q2 (alpha {S.ALPHA_Q2:g}), Q30 ({S.ALPHA_RUN:g}) and "
                 f"Q200 ({S.ALPHA_Q200:g}) of the 20 MPa test stand in. Crack initiation: sigma1 when the cracks reach "
                 f"{100 * n['s51_crack_initiation_fraction']:g} % of those at the peak."])
    return rows


def thesis_statistics_line(rows):
    r = {row[0]: row for row in rows}
    e, z, s0 = (r[k] for k in list(r)[:3])
    ci = [row for row in rows if row[0].startswith("crack-initiation")]
    return (f"- Thesis statistics (`table_5_thesis_statistics`): eq 5.6 applied back to our catalogues gives "
            f"{e[1]:.2f} +/- {e[2]:.2f} % of the boundary work (thesis {e[3]:g} %); {z[1]:.1f} % of the events have E_K = 0 "
            f"(thesis {z[3]:g} %), {s0[1]:.0f} % of them single-bond (thesis {s0[3]:g} %); crack initiation of the 5.1 "
            "tests: " + ", ".join(f"{row[0].split(' at ')[1].split(' [')[0]} {row[1]:.1f} MPa" for row in ci) + ".")


def table_kinetic_once(R52, R51, figdir):
    """The kinetic-energy estimates credited once (physics.md 13.4c, d) beside the per-event ones and the
    thesis', as fractions of the boundary work, with the kinetic energy each run made (damping + friction +
    change of E_k), which neither may exceed summed over events; raises where one does. None where the
    runs predate these estimates (no /events/kinetic_energy_once)."""
    ref = {r["sample"]: r for r in read_ref("table_5_7.csv")}
    named = [(f"S{s}{w}", R52[f"s52_S{s}{w}"]) for w in ("", "w") for s in S.SEEDS]
    named += [(q, R52[f"s52_{q}"]) for q in ("Q2", "Q30", "Q200")] + [(r.t.label, r) for r in R51.values() if r.t.monitors]
    if not all("kinetic_energy_once" in r.ev or r.n_events == 0 for _, r in named):
        return None
    rows = []
    for name, r in named:
        bw = r.en["boundary_work"]
        with h5py.File(r.path, "r") as f:
            kinetic = f["history/energy/kinetic"]
            made = r.en["damping"] + r.en["friction"] + float(kinetic[-1]) - float(kinetic[0])
        once, sphere_once = r.total("kinetic_energy_once"), r.total("kinetic_energy_sphere_once")
        for what, v in (("whole sample", once), ("measurement sphere", sphere_once)):
            if v > made * (1 + 1e-9):
                raise SystemExit(f"{r.path}: the {what} kinetic energy credited once, summed over events, {v:.4g} J, "
                                 f"exceeds the {made:.4g} J the run made (damping + friction + change of E_k)")
        t = ref.get(name)
        rows.append([name, r.n_events, pct(overlap_fraction(r)), bw, pct(made / bw),
                     pct(r.total("kinetic_energy") / bw), pct(once / bw),
                     pct(float(t["total_kinetic_energy_J"]) / float(t["boundary_work_J"])) if t else np.nan,
                     pct(r.total("kinetic_energy_sphere") / bw), pct(sphere_once / bw),
                     pct(float(t["E_K_J"]) / float(t["boundary_work_J"])) if t else np.nan])
    write_table(figdir, "table_5_kinetic_once", ["run", "events", "starting while another is open [%]",
                                                 "boundary work [J]", "kinetic energy made / BW [%]",
                                                 "total KE / BW [%] (per event)", "total KE / BW [%] (credited once)",
                                                 "thesis total KE / BW [%]", "E_K / BW [%] (sphere, per event)",
                                                 "E_K / BW [%] (sphere, credited once)", "thesis E_K / BW [%]"], rows,
                "Radiated-energy estimates that credit each kinetic-energy rise to one event at most (physics.md 13.4c, d), "
                "beside the per-event estimates and the thesis' Table 5.7, as fractions of the boundary work (BW)",
                ["Kinetic energy made: damping work + friction work + final - initial kinetic energy (the energy ledger); "
                 "summed over events, the estimates credited once never exceed it (checked for every run here). Per event: "
                 "each event's own rise, which concurrent events each count (physics.md 13.4a, b)."])
    return rows


def kinetic_once_line(rows):
    if rows is None:
        return ("- Kinetic energy credited once (physics.md 13.4c, d): these runs predate the estimate "
                "(`/events/kinetic_energy_once`); `make ch5` runs them again with it.")
    intact = [r for r in rows if r[0] in [f"S{s}" for s in S.SEEDS]]
    m = lambda j: np.mean([r[j] for r in intact])  # noqa: E731
    return (f"- Kinetic energy credited once (`table_5_kinetic_once`, mean of S{S.SEEDS[0]}..S{S.SEEDS[-1]}): the "
            f"whole-sample estimate falls from {m(5):.1f} % of the boundary work per event to {m(6):.1f} % (thesis total "
            f"KE {m(7):.1f} %), the measurement sphere's from {m(8):.1f} % to {m(9):.1f} % (thesis E_K {m(10):.1f} %); the "
            f"runs made {m(4):.1f} % of it as kinetic energy, and {m(2):.0f} % of their events began while another was "
            "open. Summed over events, neither estimate credited once exceeds what its run made, in every run.")


def table_dynamic_damping(rundir, R51, r0, figdir):
    """5.1's 20 MPa test at alpha 0.7 without and with dynamic damping, beside the alpha 0.05236 run, where
    `make ch5-dynamic` has run them (else None)."""
    done = [t for t in S.DYNAMIC_51 if (rundir / f"{t.name}.done").exists()]
    if len(done) < len(S.DYNAMIC_51):
        return None
    runs_ = [Run(rundir, t, r0) for t in S.DYNAMIC_51] + [R51[float(S.SIGMA3_DYNAMIC)]]
    base = runs_[0].res.peak_stress
    rows = [[r.t.label or f"alpha {r.t.damping:g}", r.t.damping, "" if r.t.event_damping is None else r.t.event_damping,
             r.res.peak_stress / 1e6, rel(r.res.peak_stress, base), r.n_cracks, r.n_events, pct(r.single_fraction),
             runs.run_info(r.path).wall_seconds] for r in runs_]
    write_table(figdir, "table_5_dynamic_damping", ["run", "alpha", "alpha near events", "peak sigma1 [MPa]",
                                                    "rel. to alpha 0.7", "cracks", "events", "single-bond [%]",
                                                    "wall time [s]"], rows,
                f"Dynamic damping (thesis 5.1.3): 5.1's {S.SIGMA3_DYNAMIC} MPa test at alpha {S.ALPHA_CAL:g}, without "
                f"and with alpha {S.ALPHA_RUN:g} on the source balls of open events and their neighbours, and at "
                f"alpha {S.ALPHA_RUN:g} throughout",
                ["Thesis: 'a sample has been documented to have a ~15 % reduction in peak strength with the "
                 "introduction of dynamic damping (Hazzard et al., 2000)'; the thesis gives no damping value near "
                 "events, the AE runs' alpha is used."])
    return rows


def dynamic_damping_line(rows):
    if rows is None:
        return ("- Dynamic damping (thesis 5.1.3): not run at this size; `make ch5-dynamic` runs 5.1's "
                f"{S.SIGMA3_DYNAMIC} MPa test at alpha {S.ALPHA_CAL:g} without and with it (`table_5_dynamic_damping`).")
    plain, dyn, low = rows
    return (f"- Dynamic damping (`table_5_dynamic_damping`, 5.1 at {S.SIGMA3_DYNAMIC} MPa): at alpha {S.ALPHA_CAL:g} the "
            f"peak is {plain[3]:.1f} MPa; with alpha {S.ALPHA_RUN:g} near open events it is {dyn[3]:.1f} MPa "
            f"({100 * dyn[4]:+.1f} %; thesis, citing Hazzard et al. 2000: about -15 %), and at alpha {S.ALPHA_RUN:g} "
            f"throughout {low[3]:.1f} MPa ({100 * low[4]:+.1f} %). Events: {plain[6]}, {dyn[6]} and {low[6]}.")


def table_joint_readings(rundir, R51, r0, figdir):
    """The two readings of "27 degrees from the vertical axis" (scenes.joint_readings) for the 6 and 4 mm joints at
    20 and 40 MPa: Table 5.3's peaks and Table 5.5's statistics each way, and Fig 5.2b each way, where
    `make ch5-joint-readings` has run them (else None)."""
    tests = S.joint_readings()
    if not all((rundir / f"{t.name}.done").exists() for ts in tests.values() for t in ts):
        return None
    t53 = {(float(r["confinement_MPa"]), r["joint_radius_mm"]): float(r["absolute_peak_stress_MPa"])
           for r in read_ref("table_5_3.csv") if r["joint"] == "smooth_joint"}
    t55 = {float(r["confinement_MPa"]): r for r in read_ref("table_5_5.csv") if r["jointed"] == "yes"}
    rows, J = [], {}
    for reading, ts in tests.items():
        J[reading] = {}
        for t in ts:
            r = Run(rundir, t, r0)
            j, s3 = round(t.joint["radius"] * 1e3), t.sigma3 / 1e6
            J[reading][(j, s3)] = r
            th, c = t53[(s3, str(j))], t55.get(s3) if t.monitors else None
            b, D = (r.b_lsq(), r.D()) if t.monitors else (None, None)
            slip = mohr.joint_slip_sigma1(s3, 0.0, t.joint["friction"], np.radians(90 - t.joint["angle_from_axis_deg"]))
            rows.append([reading, t.joint["angle_from_axis_deg"], j, s3, r.res.peak_stress / 1e6, th,
                         rel(r.res.peak_stress / 1e6, th), (r.res.peak_stress - r.res.confinement) / 1e6, th - s3,
                         slip - s3,
                         r.n_cracks, r.n_events if t.monitors else np.nan, int(c["n_events"]) if c else np.nan,
                         b.b if b else np.nan, float(c["b_value"]) if c else np.nan, D.D if D else np.nan,
                         float(c["D_value"]) if c else np.nan])
    angle = S.JOINT_ANGLE_51
    write_table(figdir, "table_5_joint_readings", ["reading", "plane to axis [deg]", "joint [mm]", "sigma3 [MPa]",
                                                   "peak sigma1 [MPa]", "thesis", "rel. diff", "differential [MPa]",
                                                   "thesis", "free slip [MPa]", "cracks", "events", "thesis", "b", "thesis b", "D",
                                                   "thesis D"], rows,
                f"The joint of 5.1 read two ways: \"{angle:g} degrees from the vertical axis\" as the plane's angle "
                "(dip {:g}, the default) or as the normal's (dip {:g})".format(90 - angle, angle),
                ["Thesis columns: Table 5.3 (peaks; differential = peak - sigma3) and Table 5.5 (its jointed rows are the "
                 "6 mm joint's; the 4 mm runs have no AE monitor). b and D as in Table 5.5. Joint radii scaled by "
                 "r_specimen / 5 mm as in Table 5.3. Free slip: the differential stress at which a joint cutting the "
                 "whole specimen, cohesionless with the joint's friction, slips if nothing else resists "
                 "(bpm_analysis.mohr.joint_slip_sigma1, 2D stresses on the plane)."])
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), sharey=True, constrained_layout=True)
    for ax, (reading, Jr) in zip(axes, J.items()):
        draw_jointed(ax, R51, Jr)
        a = tests[reading][0].joint["angle_from_axis_deg"]
        ax.set_title(f"{reading.capitalize()} at {angle:g}$^\\circ$ to the axis"
                     + (f" (plane at {a:g}$^\\circ$)" if reading == "normal" else " (the default)")
                     + f": dip {90 - a:g}$^\\circ$", fontsize=10)
    axes[0].set_ylabel(r"differential stress $\sigma_1 - \sigma_3$ [MPa]")
    axes[1].legend(fontsize=8)
    fig.savefig(figdir / "fig_5_2b_joint_readings.png", dpi=150)
    plt.close(fig)
    return rows


def joint_readings_line(rows):
    """Which reading of the joint's angle comes closer to Table 5.3, by the mean |rel. diff| of its peaks."""
    if rows is None:
        return ("- Joint readings (physics.md 17 #28): not run at this size; `make ch5-joint-readings` runs the 6 and "
                "4 mm joints with the plane and with the normal at 27 deg to the axis (`table_5_joint_readings`).")
    by = {k: [r for r in rows if r[0] == k] for k in dict.fromkeys(r[0] for r in rows)}
    err = {k: float(np.mean([abs(r[6]) for r in v])) for k, v in by.items()}
    best = min(err, key=err.get)
    diff6 = {k: " -> ".join(f"{r[7]:.1f}" for r in v if r[2] == 6) for k, v in by.items()}
    th6 = " -> ".join(f"{r[8]:.2f}" for r in by[best] if r[2] == 6)
    ev6 = {k: " and ".join(f"{r[11]:.0f}" for r in v if r[2] == 6) for k, v in by.items()}
    slip6 = {k: " and ".join(f"{r[9]:.1f}" for r in v if r[2] == 6) for k, v in by.items()}
    return (f"- Joint readings (`table_5_joint_readings`, `fig_5_2b_joint_readings`; physics.md 17 #28): the peaks of "
            "the 6 and 4 mm joints at 20 and 40 MPa differ from Table 5.3 by "
            + " and ".join(f"{100 * e:.0f} % on average with the {k} at 27 deg" for k, e in err.items())
            + f"; the {best} reading comes closer. The 6 mm joint's differential stress from 20 to 40 MPa: "
            + ", ".join(f"{v} MPa ({k})" for k, v in diff6.items()) + f" against the thesis' {th6} MPa; its events: "
            + ", ".join(f"{v} ({k})" for k, v in ev6.items()) + " (thesis "
            + " and ".join(f"{r[12]:.0f}" for r in by[best] if r[2] == 6) + "). A cohesionless joint through the "
            "whole section, free to slide, would slip at a differential stress of "
            + ", ".join(f"{v} MPa ({k})" for k, v in slip6.items()) + ", rising with confinement either way. "
            + ("The default stays the plane reading." if best == "plane" else
               "The default (the plane reading) is not yet switched to it: Table 5.3 and Tables 5.4-5.5 above use "
               "the plane reading."))


def table_rate(rundir, R52, r0, figdir):
    """The loading-rate study (scenes.RATE_52): S7's 20 MPa test at each strain rate that has run (`make ch5-rate`),
    beside s52_S7 at the production rate: (rows, run files of the slower runs), or (None, []) where none has run."""
    done = [t for t in S.RATE_52 if (rundir / f"{t.name}.done").exists()]
    if not done:
        return None, []
    base = R52[f"s52_S{S.SEEDS[0]}"]
    rows = []
    for r in [base] + [Run(rundir, t, r0) for t in done]:
        c, bw = r.curve, r.en["boundary_work"]
        ipk = r.i0 + int(np.argmax(r.stress))
        b, m = r.b_lsq(), r.b_mle()
        once = ("kinetic_energy_once" in r.ev) or r.n_events == 0
        rows.append([r.t.label if r is not base else f"S{S.SEEDS[0]} at {S.STRAIN_RATE:g}/s", r.t.strain_rate,
                     1e3 * (c.time[ipk] - c.time[r.i0]), r.res.peak_stress / 1e6, rel(r.res.peak_stress, base.res.peak_stress),
                     r.n_cracks, r.n_events, pct(overlap_fraction(r)), pct(r.single_fraction), b.b if b else np.nan,
                     m.b if m else np.nan, pct(r.en["friction"] / bw), pct(r.total("kinetic_energy") / bw),
                     pct(r.total("kinetic_energy_once") / bw) if once else np.nan,
                     pct(r.total("kinetic_energy_sphere") / bw),
                     pct(r.total("kinetic_energy_sphere_once") / bw) if once else np.nan,
                     int(c.step[-1]), runs.run_info(r.path).wall_seconds])
    write_table(figdir, "table_5_rate", ["run", "strain rate [1/s]", "time to peak [ms]", "peak [MPa]", "vs 5/s",
                                         "cracks", "events", "starting while another is open [%]", "single-bond [%]",
                                         "b (LSQ)", "b (MLE)", "friction / BW [%]", "total KE / BW [%] (per event)",
                                         "total KE / BW [%] (credited once)", "E_K / BW [%] (per event)",
                                         "E_K / BW [%] (credited once)", "steps", "wall time [s]"], rows,
                f"Loading rate (issue 16): S{S.SEEDS[0]}'s {S.SIGMA3_52 / 1e6:g} MPa test of 5.2 at lower platen speeds",
                [f"Time to peak from the start of axial loading (thesis Fig 5.8: crack acceleration near "
                 f"{1e3 * NUMBERS['s52_crack_acceleration_time']:g} ms). b as in Table 5.8 (LSQ over Mw {B_RANGE[0]} "
                 f"to {B_RANGE[1]}; MLE above the completeness magnitude). Credited once: physics.md 13.4c, d (blank "
                 "where a run predates it). BW: boundary work."])
    return rows, [rundir / f"{t.name}.h5" for t in done]


def rate_line(rows):
    if rows is None:
        return (f"- Loading rate: `make ch5-rate` runs S{S.SEEDS[0]}'s 20 MPa test at "
                + ", ".join(f"{v:g}" for v in S.RATES_52) + "/s (not run at this size; `table_5_rate`).")
    base = rows[0]
    return (f"- Loading rate (`table_5_rate`, S{S.SEEDS[0]} at 20 MPa): at {base[1]:g}/s the peak is {base[3]:.1f} MPa "
            f"after {base[2]:.2f} ms, {base[6]} events, {base[7]:.0f} % starting while another is open, b {base[9]:.2f}; "
            + "; ".join(f"at {r[1]:g}/s {r[3]:.1f} MPa ({100 * r[4]:+.1f} %) after {r[2]:.2f} ms, {r[6]} events, "
                        f"{r[7]:.0f} % overlapping, b {r[9]:.2f}, wall time {r[17]:.0f} s" for r in rows[1:])
            + ". Not run: " + (", ".join(f"{v:g}/s" for v in S.RATES_52 if v not in [r[1] for r in rows[1:]]) or "none")
            + ". " + rate_cost(rows))


def rate_cost(rows):
    """What the slowest rate run changes against the production rate (scenes.STRAIN_RATE), and its cost: its
    steps over the production run's (the wall-time ratio holds the machine's load as well)."""
    base, slow = rows[0], min(rows[1:], key=lambda r: r[1])
    ratio = lambda a, b: f"{a / b:.1f}" if b and np.isfinite(a / b) else "n/a"  # noqa: E731
    events = f"{100 * (slow[6] / base[6] - 1):+.0f} %" if base[6] else "n/a"
    return (f"The chapter's tests load at {S.STRAIN_RATE:g}/s (scenes.STRAIN_RATE). At {slow[1]:g}/s the peak moves by "
            f"{100 * slow[4]:+.1f} %, the event count by {events}, the share of events starting while another is open "
            f"from {base[7]:.0f} to {slow[7]:.0f} %, b (LSQ) from {base[9]:.2f} to {slow[9]:.2f} and b (MLE) from "
            f"{base[10]:.2f} to {slow[10]:.2f}, for {ratio(slow[16], base[16])} times the steps "
            f"({ratio(slow[17], base[17])} times the wall time, on shared cores).")


def table_damping(R, figdir):
    """The damping runs Q2, Q30, Q200."""
    thesis = {"Q2": NUMBERS["s52_Q2.2_KE_over_boundary_work"], "Q200": NUMBERS["s52_Q200_KE_over_boundary_work"]}
    rows = []
    for q, a in (("Q2", S.ALPHA_Q2), ("Q30", S.ALPHA_RUN), ("Q200", S.ALPHA_Q200)):
        r = R[f"s52_{q}"]
        bw = r.en["boundary_work"]
        b = r.b_lsq()
        rows.append([q, a, np.pi / (2 * a), r.res.peak_stress / 1e6, bw, pct(r.total("kinetic_energy_sphere") / bw),
                     thesis.get(q, np.nan), pct(r.total("kinetic_energy") / bw), pct(r.en["damping"] / bw),
                     pct(r.en["friction"] / bw), r.n_events, pct(r.single_fraction), b.b if b else np.nan])
    write_table(figdir, "table_5_damping", ["sample", "alpha", "Q = pi/(2 alpha)", "peak [MPa]", "boundary work [J]",
                                            "E_K / BW [%]", "thesis as printed [%]", "total KE / BW [%]",
                                            "damping / BW [%]", "friction / BW [%]", "events", "single-bond [%]",
                                            "b (LSQ)"], rows,
                f"Damping runs on the seed-{S.DEFAULT_SEED} sample (thesis 5.2.3-5.2.4), {S.SIGMA3_52 / 1e6:g} MPa to "
                f"{100 * S.STRAIN_STOP_52:g} % strain",
                [f"Thesis: 'Q200 and Q2.2 ... {thesis['Q200']:g} % and {thesis['Q2']:g} %, respectively'; almost certainly "
                 "swapped (low damping must release more kinetic energy, physics.md 17 #21); Q2 has "
                 f"{NUMBERS['s52_Q2_single_bond_fraction']:g} % single-bond events. 'Q = "
                 f"{NUMBERS['Q_label_fig5.7_5.8_5.10_red']:g}' of the thesis figures is read as the alpha = "
                 f"{S.ALPHA_RUN:g} run, Q30."])
    return rows


def energy_magnitude(R, figdir):
    """The energy-magnitude fit over the events of the 20 MPa triaxial runs (table and Fig 5.13); returns the
    measurement-sphere fit, the whole-sample one and the fraction of events with E_K = 0."""
    mw, ek, sd, wk = [], [], [], []
    for s in S.SEEDS:
        for w in ("", "w"):
            r = R[f"s52_S{s}{w}"]
            mw.append(r.mw), ek.append(r.ev["kinetic_energy_sphere"]), sd.append(np.full(r.n_events, s))
            wk.append(np.full(r.n_events, w == "w"))
    mw, ek, sd, wk = map(np.concatenate, (mw, ek, sd, wk))
    fit = statistics.energy_magnitude_fit(mw, ek)
    fw = statistics.energy_magnitude_fit(mw, np.concatenate([R[f"s52_S{s}{w}"].ev["kinetic_energy"]
                                                             for s in S.SEEDS for w in ("", "w")]))
    ts, ti = NUMBERS["eq5.6_slope"], NUMBERS["eq5.6_intercept"]
    rows = [["slope", fit.slope, fit.slope_err, ts, rel(fit.slope, ts), fw.slope, 1.5],
            ["intercept", fit.intercept, fit.intercept_err, ti, rel(fit.intercept, ti), fw.intercept, 4.8],
            ["events with E_K > 0", fit.n, "", "", "", fw.n, ""], ["all events", len(mw), "", "", "", len(mw), ""],
            ["correlation r", fit.r, "", "", "", fw.r, ""]]
    write_table(figdir, "table_energy_magnitude", ["log10 E_K = intercept + slope Mw", "measurement sphere", "std. error",
                                                   "thesis eq 5.6", "rel. diff", "whole sample (per event)",
                                                   "Kanamori"], rows,
                "Energy-magnitude relation (thesis eq 5.6, Fig 5.13): least squares over all events of the ten "
                f"{S.SIGMA3_52 / 1e6:g} MPa runs with E_K > 0")
    fig_5_13(mw, ek, sd, wk, fit, figdir)
    return fit, fw, (ek <= 0).mean()


def fig_5_13(mw, ek, sd, wk, fit, figdir):
    """Event energy E_K against Mw (per event: seed sd, weak or not wk) with the fit, eq 5.6 and Kanamori's line."""
    ts, ti = NUMBERS["eq5.6_slope"], NUMBERS["eq5.6_intercept"]
    fig, ax = plt.subplots(figsize=(6.5, 5), constrained_layout=True)
    keep = ek > 0
    many = keep.sum() > 5000  # (full size) drawn seed by seed, the last seed's points would hide the others'
    for s in S.SEEDS:
        for w, mk in ((False, "o"), (True, "^")):
            sel = keep & (sd == s) & (wk == w)
            if not many:
                ax.scatter(mw[sel], ek[sel], s=9, marker=mk, color=SEED_COLOURS[s], alpha=0.55, lw=0,
                           label=f"S{s}{'w' if w else ''}")
    if many:  # (full size) too many points to see one by one: their density, on log bins
        hb = ax.hexbin(mw[keep], ek[keep], yscale="log", gridsize=50, bins="log", cmap="viridis", mincnt=1)
        fig.colorbar(hb, ax=ax, label="events per bin")
    x = np.linspace(np.nanmin(mw[keep]), np.nanmax(mw[keep]), 20)
    ax.plot(x, 10 ** (fit.intercept + fit.slope * x), "--", color="0.4", lw=1.6,
            label=f"LSQ: $\\log E$ = {fit.slope:.2f} $M_w$ + {fit.intercept:.2f}")
    ax.plot(x, source.energy_thesis_eq56(x, ts, ti), ":", color=plots.PALETTE["purple"], lw=1.5,
            label=f"thesis eq 5.6: $\\log E$ = {ts:g} $M_w$ + {ti:g}")
    ax.plot(x, source.radiated_energy_kanamori(x), "-.", color=plots.PALETTE["orange"], lw=1.2, label="Kanamori: $\\log E$ = 1.5 $M_w$ + 4.8")
    ax.set_yscale("log")
    ax.set_xlabel("moment magnitude $M_w$")
    ax.set_ylabel("event kinetic energy $E_K$ (measurement sphere) [J]")
    ax.set_title("Event energy against magnitude" + ("" if many else " (circles intact, triangles weak)"), fontsize=10)
    # keys clear of the points and lines: the lines' at upper left, the seeds' below the axes
    ax.legend(handles=ax.get_lines(), fontsize=7, loc="upper left", framealpha=1)
    if not many:
        fig.legend(handles=ax.collections, fontsize=7, ncol=5, loc="outside lower center", frameon=False,
                   markerscale=1.5)
    fig.savefig(figdir / "fig_5_13_energy_magnitude.png", dpi=150)
    plt.close(fig)


SLICE_HALF = 1.5 * S.TABLE_4_3["rmax"]  # half-thickness of the slices through the axis in the sample pictures


def slice_balls(ax, x, rad, g, i, groups, edge="0.35"):
    """Balls within SLICE_HALF of the plane through the axis that holds axis i (0: x-z, 1: y-z), drawn
    to scale, one colour per (mask, colour) group; returns the slice mask."""
    front = np.abs(x[:, 1 - i]) < SLICE_HALF
    for sel, col in groups:
        sel = front & sel
        ax.add_collection(EllipseCollection(2e3 * rad[sel], 2e3 * rad[sel], 0, units="xy",
                                            offsets=x[sel][:, [i, 2]] * 1e3, offset_transform=ax.transData,
                                            facecolors=col, edgecolors=edge, linewidths=0.3))
    ax.set_xlim(-g["radius"] * 1.05e3, g["radius"] * 1.05e3)
    ax.set_ylim(-g["height"] * 0.52e3, g["height"] * 0.52e3)
    ax.set_aspect("equal")
    ax.set_xlabel(f"{'xy'[i]} [mm] (balls with |{'yx'[i]}| < {SLICE_HALF * 1e3:.2f} mm)")
    return front


def snapshot(path, which):
    """Positions, radii and the crack table of a run's first (0) or last (-1) snapshot."""
    with h5py.File(path, "r") as f:
        snap = f["snapshots"][sorted(f["snapshots"])[which]]
        out = dict(x=snap["position"][:], rad=snap["radius"][:], step=int(snap.attrs["step"]))
        out["cracks"] = f["cracks/position"][:] if "cracks/position" in f else np.zeros((0, 3))
        out["mode"] = f["cracks/mode"][:] if "cracks/mode" in f else np.zeros(0, int)
    return out


def draw_cracks(ax, c, i):
    """All cracks projected on the view plane: tension vermilion, shear black (thesis Figs 5.1c, 5.3b)."""
    for m, col, name in ((0, plots.PALETTE["vermillion"], "tension"), (1, "black", "shear")):
        sel = c["mode"] == m
        ax.scatter(c["cracks"][sel, i] * 1e3, c["cracks"][sel, 2] * 1e3, s=6, c=col, lw=0, zorder=3,
                   label=f"{name} ({sel.sum()})")


def fig_5_1(path, figdir, g):
    """The 5.1 sample: (a) balls and the confining walls, (b) contact-force chains before loading (linear
    contacts, F_n = k_n U_n with k_n the series stiffness of 4 E_c R per ball, thesis eq 3.12; bonds carry no
    force yet), (c) the cracks after the 40 MPa test (its run file)."""
    from scipy.spatial import cKDTree
    a = snapshot(path, 0)
    c = snapshot(path, -1)
    x, rad = a["x"], a["rad"]
    fig, axs = plt.subplots(1, 3, figsize=(11, 6.5), constrained_layout=True, sharey=True)
    slice_balls(axs[0], x, rad, g, 0, [(np.ones(len(rad), bool), "0.75")])
    for sx in (-1, 1):  # the cylinder wall's trace and the platens
        axs[0].axvline(sx * g["radius"] * 1e3, color=plots.PALETTE["blue"], lw=2)
        axs[0].axhline(sx * g["height"] * 0.5e3, color="0.2", lw=3)
    axs[0].set_title("a) sample, cylinder wall (blue)\nand platens", fontsize=9)
    pairs = cKDTree(x).query_pairs(2 * rad.max(), output_type="ndarray")
    d = np.linalg.norm(x[pairs[:, 1]] - x[pairs[:, 0]], axis=1)
    un = rad[pairs[:, 0]] + rad[pairs[:, 1]] - d
    k1, k2 = rad[pairs[:, 0]], rad[pairs[:, 1]]
    F = k1 * k2 / (k1 + k2) * un  # proportional to the normal force (4 E_c cancels in the scaling)
    mid = 0.5 * (x[pairs[:, 0]] + x[pairs[:, 1]])
    sel = (un > 0) & (np.abs(mid[:, 1]) < SLICE_HALF)
    slice_balls(axs[1], x, rad, g, 0, [(np.ones(len(rad), bool), "none")], edge="0.8")
    for (p, q), f in zip(pairs[sel], F[sel]):
        axs[1].plot(x[[p, q], 0] * 1e3, x[[p, q], 2] * 1e3, color=plots.PALETTE["green"], lw=0.3 + 3.0 * f / F[sel].max())
    axs[1].set_title(f"b) contact-force chains before loading\n({sel.sum()} contacts in the slice, width $\\propto F_n$)",
                     fontsize=9)
    slice_balls(axs[2], c["x"], c["rad"], g, 0, [(np.ones(len(c["rad"]), bool), "0.9")], edge="0.75")
    draw_cracks(axs[2], c, 0)
    axs[2].set_title(f"c) cracks after the {S.CONFINEMENTS_51[-1]} MPa test\n(all, projected)", fontsize=9)
    # below the axes: inside, any corner covers cracks
    axs[2].legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.09), ncol=2, frameon=False,
                   markerscale=2)
    axs[0].set_ylabel("z [mm]")
    fig.suptitle(f"The section-5.1 sandstone sample ({len(rad)} balls)")
    fig.savefig(figdir / "fig_5_1_sample.png", dpi=150)
    plt.close(fig)


def fig_5_3(path, figdir, g):
    """The 40 MPa sample with the 6 mm smooth joint (its run file): (a) before the test, balls on either side
    of the joint plane in two shades, the joint disc's trace; (b) after it, with all cracks (thesis Fig 5.3)."""
    jt = runs.run_info(path).scene["joints"][0]
    dip, ddir = np.radians(jt["dip"]), np.radians(jt["dip_direction"])
    n = np.array([np.sin(dip) * np.sin(ddir), np.sin(dip) * np.cos(ddir), np.cos(dip)])  # physics.md 9
    a, c = snapshot(path, 0), snapshot(path, -1)
    t = np.array([-n[2], 0.0, n[0]]) / np.hypot(n[0], n[2])  # the disc's trace in the x-z plane
    fig, axs = plt.subplots(1, 2, figsize=(8.5, 7.5), constrained_layout=True, sharey=True)
    for ax, s_, title in ((axs[0], a, "a) before the test"), (axs[1], c, f"b) after the {S.CONFINEMENTS_51[-1]} MPa test")):
        side = s_["x"] @ n > 0  # the side the joint's normal points to: right of its trace in this view when n_x > 0
        shades = ("0.65", "0.85") if s_ is a else ("0.9", "0.97")
        slice_balls(ax, s_["x"], s_["rad"], g, 0, [(side, shades[0]), (~side, shades[1])], edge="0.6")
        for shade, where in zip(shades, ("right", "left") if n[0] > 0 else ("left", "right")):  # a key to the shades
            ax.scatter([], [], s=60, marker="o", c=shade, edgecolors="0.6", linewidths=0.3,
                       label=f"balls {where} of the joint's plane")
        ax.plot(np.array([-1, 1]) * jt["radius"] * t[0] * 1e3, np.array([-1, 1]) * jt["radius"] * t[2] * 1e3,
                color=plots.PALETTE["blue"], lw=2, label=f"joint (radius {jt['radius'] * 1e3:.2f} mm)")
        ax.set_title(title, fontsize=10)
    draw_cracks(axs[1], c, 0)
    for ax in axs:  # below the axes: inside, any corner covers balls or cracks
        ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.08), ncol=2, frameon=False)
    axs[0].set_ylabel("z [mm]")
    fig.suptitle(f"Circular smooth joint at {90 - jt['dip']:g}$^\\circ$ to the axis, $\\mu_j$ = {jt['mu']:g} "
                 f"\n(thesis: radius {monitor_joint():g} mm in a {S.THESIS_RADIUS_51 * 1e3:g} mm-radius sample; here "
                 f"{monitor_joint():g} mm × $r_\\mathrm{{specimen}}$ / {S.THESIS_RADIUS_51 * 1e3:g} mm)", fontsize=10)
    fig.savefig(figdir / "fig_5_3_joint_sample.png", dpi=150)
    plt.close(fig)


def fig_5_6(path, figdir, g):
    """The weakened sample S7w (its run file) before the test, the balls of the unbonded region in vermilion."""
    with h5py.File(path, "r") as f:
        s = f["snapshots/000000"]
        x, rad = s["position"][:], s["radius"][:]
        bb, intact = s["bonds/balls"][:], s["bonds/intact"][:].astype(bool)
    nb = np.bincount(bb[intact].ravel(), minlength=len(rad))
    centres, rs = S.weak_spheres(g["radius"])
    d = np.min(np.linalg.norm(x[:, None, :] - np.asarray(centres)[None], axis=2), axis=1)
    weak = d <= rs  # ball centre inside the unbonded region
    fig, axs = plt.subplots(1, 2, figsize=(8, 7.5), constrained_layout=True, sharey=True)
    for ax, i in zip(axs, (0, 1)):
        slice_balls(ax, x, rad, g, i, [(~weak, "0.8"), (weak, plots.PALETTE["vermillion"])])
    axs[0].set_ylabel("z [mm]")
    fig.suptitle(f"Sample S{S.SEEDS[0]}w, balls in the unbonded region in vermilion ({weak.sum()} of {len(rad)}; "
                 f"{int(np.sum(nb == 0))} balls have no bond)\nweak disc at {S.WEAK_DIP_DEG:g}° to the axis, radius "
                 f"{S.WEAK_RADIUS_FRACTION:g} × specimen radius, {S.WEAK_THICKNESS * 1e3:g} mm thick", fontsize=9)
    fig.savefig(figdir / "fig_5_6_weak_sample.png", dpi=150)
    plt.close(fig)


def fig_5_7(R, figdir):
    fig, axs = plt.subplots(1, 2, figsize=(12, 4.8), constrained_layout=True, sharey=True)
    for s in S.SEEDS:
        for w, ls in (("", "-"), ("w", "--")):
            r = R[f"s52_S{s}{w}"]
            axs[0].plot(100 * r.strain, r.stress / 1e6, ls, color=SEED_COLOURS[s], lw=1.1, label=f"S{s}{w}")
    for q, c in Q_COLOURS.items():
        r = R[f"s52_{q}"]
        axs[1].plot(100 * r.strain, r.stress / 1e6, color=c, lw=1.2, label=f"{q} ($\\alpha$ = {r.t.damping:g})")
    for ax, title in zip(axs, (f"{len(S.SEEDS)} intact (solid) and {len(S.SEEDS)} weakened (dashed) samples",
                               f"seed {S.DEFAULT_SEED}, three dampings")):
        ax.set_xlabel("axial strain [%] (from the start of axial loading)")
        ax.set_title(title, fontsize=10)
        ax.set_xlim(left=0)
    axs[0].legend(fontsize=7, ncol=2, loc="lower right")  # upper right, it cut the post-peak curves near 150 MPa
    axs[1].legend(fontsize=7, loc="lower right")  # upper right, it hid the Q2 peak at full size
    axs[0].set_ylabel(f"axial stress $\\sigma_1$ [MPa] ($\\sigma_3$ = {S.SIGMA3_52 / 1e6:g} MPa)")
    fig.suptitle("Stress-strain curves")
    fig.savefig(figdir / "fig_5_7_stress_strain.png", dpi=150)
    plt.close(fig)


def fig_5_8(R, figdir):
    fig, axs = plt.subplots(1, 2, figsize=(12, 4.6), constrained_layout=True)
    r = R[f"s52_S{S.SEEDS[0]}"]
    plots.events_stress_plot(r.ev["t_start"], r.curve.time, r.curve.axial_stress, ax=axs[0])
    axs[0].set_title(f"S{S.SEEDS[0]}: axial stress and cumulative events", fontsize=10)
    for q, c in Q_COLOURS.items():
        t = np.sort(R[f"s52_{q}"].ev["t_start"]) * 1e3
        axs[1].step(np.r_[0, t], np.r_[0, np.arange(1, t.size + 1)], where="post", color=c, label=q)
    axs[1].set_xlabel("time [ms]")
    axs[1].set_ylabel("cumulative number of events")
    axs[1].set_title(f"seed {S.DEFAULT_SEED} at three dampings", fontsize=10)
    axs[1].legend()
    fig.suptitle("Events against time")
    fig.savefig(figdir / "fig_5_8_events_time.png", dpi=150)
    plt.close(fig)


def fig_5_9(r, tag, label, g, figdir):
    """Event locations of Run r in N_WINDOWS windows of equal event counts."""
    order = np.argsort(r.ev["t_start"], kind="stable")
    fig = plt.figure(figsize=(8.5, 3.2 * N_WINDOWS), constrained_layout=True)
    axs = fig.subplots(N_WINDOWS, 3)
    for i, w in enumerate(windows(len(order))):
        idx = order[w]
        plots.event_locations_plot(r.ev["location"][idx], radius=g["radius"], height=g["height"], axes=axs[i], s=8)
        t = r.ev["t_start"][idx] * 1e3
        axs[i][0].set_title(f"{t.min():.2f}-{t.max():.2f} ms ({len(idx)} events)\nmap view", fontsize=9)
    fig.suptitle(f"Event locations of {label} in {N_WINDOWS} windows of equal event counts")
    fig.savefig(figdir / f"fig_5_9{tag}_locations_{label}.png", dpi=110)
    plt.close(fig)


def fig_5_12(r, label, figdir):
    """Source types of Run r on Hudson plots in N_WINDOWS windows of equal event counts."""
    order = np.argsort(r.ev["t_start"], kind="stable")
    ncol = 2
    fig = plt.figure(figsize=(11, 4.6 * ((N_WINDOWS + ncol - 1) // ncol)), constrained_layout=True)
    axs = fig.subplots((N_WINDOWS + ncol - 1) // ncol, ncol).ravel()
    for ax, w in zip(axs, windows(len(order))):
        idx = order[w]
        plots.hudson_plot(r.ev["tensor"][idx], ax=ax, s=10)
        t = r.ev["t_start"][idx] * 1e3
        ax.set_title(f"{t.min():.2f}-{t.max():.2f} ms ({len(idx)} events)", fontsize=10)
    fig.suptitle(f"Source types of {label} on Hudson plots, {N_WINDOWS} windows of equal event counts")
    fig.savefig(figdir / f"fig_5_12_hudson_{label}.png", dpi=120)
    plt.close(fig)


def fig_5_10(R, figdir):
    fig, axs = plt.subplots(1, 2, figsize=(12, 4.8), constrained_layout=True)
    for s in S.SEEDS:
        for w, mk in (("", "o"), ("w", "^")):
            r = R[f"s52_S{s}{w}"]
            plots.frequency_magnitude_plot(r.mw, fit=None, ax=axs[0], color=SEED_COLOURS[s], incremental=False)
            axs[0].lines[-1].set_marker(mk)
            axs[0].lines[-1].set_label(f"S{s}{w}")
    for k, (q, c) in enumerate(Q_COLOURS.items()):  # with each run's least-squares fit over the b-value range
        plots.frequency_magnitude_plot(R[f"s52_{q}"].mw, fit="lsq", m_range=B_RANGE, ax=axs[1], color=c,
                                       incremental=False, label=q, shade=k == 0)
    axs[0].axvspan(*B_RANGE, fc="0.93", ec="0.8", zorder=0, lw=0.8)
    # opaque frames, and the fits' key at upper right, clear of points and lines (at lower left the fits ran through it)
    axs[0].legend(fontsize=7, ncol=2, loc="lower left", framealpha=1)
    axs[1].legend(fontsize=7, loc="upper right", framealpha=1)
    axs[0].set_title("10 runs (circles intact, triangles weak); shaded: b-value range", fontsize=10)
    axs[1].set_title(f"seed {S.DEFAULT_SEED} at three dampings", fontsize=10)
    fig.suptitle("Frequency-magnitude distributions (cumulative)")
    fig.savefig(figdir / "fig_5_10_frequency_magnitude.png", dpi=150)
    plt.close(fig)


def temporal_window(n):
    """Events per window of the temporal b-value (Fig 5.11; the thesis gives no window): a fifth of
    the catalogue, at least 50, 50 % overlap."""
    return max(50, n // 5)


def fig_5_11(R, figdir):
    fig, ax = plt.subplots(figsize=(7.5, 4.8), constrained_layout=True)
    for s in S.SEEDS:
        for w, mk in (("", "o"), ("w", "^")):
            r = R[f"s52_S{s}{w}"]
            tb = statistics.b_value_temporal(r.ev["t_start"], r.mw, window=temporal_window(r.n_events), method="lsq",
                                             m_lo=B_RANGE[0], m_hi=B_RANGE[1])
            ax.plot(tb.t_mid * 1e3, tb.b, mk + "-", color=SEED_COLOURS[s], ms=4, lw=0.8, label=f"S{s}{w}")
    r = R[f"s52_S{S.SEEDS[0]}"]
    ax2 = ax.twinx()
    ax2.plot(r.curve.time * 1e3, r.curve.axial_stress / 1e6, color="0.6", lw=1,
             label=f"S{S.SEEDS[0]} axial stress (right axis)")
    ax2.set_ylabel(f"axial stress of S{S.SEEDS[0]} [MPa]")
    ax.set_zorder(ax2.get_zorder() + 1)  # b-values over the stress curve
    ax.patch.set_visible(False)
    ax.set_xlabel("time [ms] (window mean)")
    ax.set_ylabel(f"$b$ (LSQ, $M_w$ {B_RANGE[0]} to {B_RANGE[1]})")
    ax.set_title("Temporal b-value, windows of max(50, N/5) events with 50 % overlap", fontsize=10)
    handles = ax.get_legend_handles_labels()[0] + ax2.get_legend_handles_labels()[0]  # the grey curve in the key
    ax.legend(handles=handles, fontsize=7, ncol=2, loc="upper left")
    fig.savefig(figdir / "fig_5_11_temporal_b.png", dpi=150)
    plt.close(fig)


# ----------------------------------------------------------------------------------------------
def fmt_ms(m, s, f="{:.1f}"):
    return f"{f.format(m)} +/- {f.format(s)}"


def full_size_b_note(intact, b_lsq, b_thesis, mles):
    """At the thesis scale: how steep b is, by both estimators (Table 5.8's), and where the magnitudes lie."""
    mw = np.concatenate([r.mw for r in intact])
    mle = mean_sd(mles)[0]
    inside = np.mean((mw >= B_RANGE[0]) & (mw <= B_RANGE[1]))
    return (f"SIZE=full is the thesis scale, and b stays steeper than the thesis' (intact {b_lsq:.2f} against "
            f"{b_thesis:.2f}): not only in the least-squares window, since the maximum-likelihood b above the completeness "
            f"magnitude is {mle:.2f} (mean of the five). The median event has Mw {np.median(mw):.2f} and "
            f"{pct(inside):.0f} % of the events lie in the fit range Mw {B_RANGE[0]} to {B_RANGE[1]}. Our catalogues "
            "have relatively fewer large (multi-breakage) events than the thesis'; the clustering rule and the "
            "breakage moment tensor (physics.md 13, 14) are our readings of the thesis and the likely cause, not "
            "checked here.")


def ch4_lab_targets():
    """Senseny's (1983) E [GPa], nu and UCS [MPa], as chapter 4's Table 4.4 prints them."""
    t = next(r for r in report.read_ref("ch4", "table_4_4.csv") if float(r["confinement_MPa"]) == 0)
    return t["E_GPa"], t["nu"], t["peak_stress_MPa"]


def thesis_sample():
    """The thesis' sample: radius and height [mm], about how many balls, final porosity (Table 4.1's R_max/R_min
    = 2.8 row)."""
    ratio = next(float(r["value"]) for r in report.read_ref("ch4", "table_4_3.csv") if r["symbol"] == "Rmax/Rmin")
    final = next(r["final_porosity"] for r in report.read_ref("ch4", "table_4_1.csv") if float(r["Rmax_over_Rmin"]) == ratio)
    return (NUMBERS["s52_specimen_radius"] * 1e3, NUMBERS["s52_specimen_height"] * 1e3,
            report.numbers("ch4")["min_particle_count"], final)


def wave_speeds(rundir):
    """V_P, V_S and their inputs of both sections, and the default measurement-sphere cap of section 5.2 [m]."""
    _, vs51, w51 = S.wave_speeds(rundir / "cal51", rundir / "s51_genesis.h5", S.TABLE_5_1["density"], S.TARGETS_5_1)
    vp52, vs52, w52 = S.wave_speeds(rundir / "cal52", rundir / f"s52_genesis_{S.DEFAULT_SEED}.h5", S.TABLE_4_3["density"],
                                    S.TARGETS_5_2)
    rbar = mean_radius(rundir / f"sample_s52_genesis_{S.DEFAULT_SEED}.h5")
    cap52 = 2.0 * vp52 * 4.0 * rbar / vs52  # default sphere cap 2 V_P T_ev, T_ev = 4 r_mean / V_S (physics.md 13)
    return dict(vs51=vs51, w51=w51, vp52=vp52, vs52=vs52, w52=w52, cap52=cap52)


def samples_line(g, gens):
    nb = [int(a["balls"]) for k, a in gens.items() if k != "s51_genesis"]
    por = [a["porosity"] for k, a in gens.items() if k != "s51_genesis"]
    r, h, n, final = thesis_sample()
    return (f"- Samples: cylinders r = {g['radius'] * 1e3:g} mm, h = {g['height'] * 1e3:g} mm (thesis {r:g} x {h:g} mm), "
            f"radii {THESIS_43['rmin'] * 1e3:g}-{THESIS_43['rmax'] * 1e3:g} mm as the thesis; section 5.2: seeds "
            f"{', '.join(map(str, S.SEEDS))} and {S.DEFAULT_SEED} with "
            f"{f'{min(nb)} balls each' if min(nb) == max(nb) else f'{min(nb)}-{max(nb)} balls'}, "
            f"porosity {min(por):.3f}-{max(por):.3f} after genesis (thesis about {n:,.0f} balls, {final}); section 5.1: "
            f"{int(gens['s51_genesis']['balls'])} balls of the Table 5.1 sandstone (seed {S.DEFAULT_SEED}).")


def calibration_lines(cal51, cal52):
    E, nu, ucs = ch4_lab_targets()
    t52 = {r["property"]: r["value"] for r in read_ref("table_5_2.csv")}
    last = cal52["iterations"][-1]
    return [f"- Section 5.2 micro-parameters: thesis Table 4.3 calibrated here to the Piceance sandstone (E {E} GPa, "
            f"nu {nu}, UCS {ucs} MPa) on the seed-{S.DEFAULT_SEED} sample with `experiments/common/calibration.py` "
            f"({'converged' if cal52['converged'] else 'NOT converged'} in {len(cal52['iterations'])} tests; last: E "
            f"{last['E'] / 1e9:.1f} GPa, nu {last['nu']:.3f}, UCS {last['ucs'] / 1e6:.1f} MPa); the same set for all "
            "five packings (table_4_3_s52).",
            f"- Section 5.1 micro-parameters: thesis Table 5.1 calibrated to Table 5.2 (E {t52['E']} GPa, nu {t52['nu']}, "
            f"UCS {t52['sigma_f']} MPa) with the same command ({'converged' if cal51['converged'] else 'NOT converged'} "
            f"in {len(cal51['iterations'])} tests; table_5_1, table_5_2)."]


def acoustic_emission_line(w):
    return (f"- Acoustic emission (physics.md 13): V_S = sqrt(E / (2 (1 + nu) rho_b)) and V_P = sqrt((1 - nu) E / ((1 + nu)"
            f"(1 - 2 nu) rho_b)) (physics.md 11.5) from the E and nu of each section's last calibration test and the bulk "
            f"density rho_b = rho_p (1 - n) of its calibration sample: section 5.2 V_S = {w['vs52']:.0f} m/s, V_P = "
            f"{w['vp52']:.0f} m/s (E {w['w52']['E'] / 1e9:.1f} GPa, nu {w['w52']['nu']:.3f}, rho_b {w['w52']['rho_b']:.0f} "
            f"kg/m3); section 5.1 V_S = {w['vs51']:.0f} m/s (E {w['w51']['E'] / 1e9:.1f} GPa, nu {w['w51']['nu']:.3f}, "
            f"rho_b {w['w51']['rho_b']:.0f} kg/m3). Event duration 4 r_mean / V_S; Mw = 2/3 log10 M0 - "
            f"{S.MW_CONSTANT:g}; constant local damping (the monitor's optional dynamic damping, `event_damping`, is "
            "off: physics.md 17 #18).")


def tests_line():
    stop = f"to {100 * NUMBERS['s51_stop_post_peak_fraction']:g} % of the peak after it"
    s0, s1 = S.SEEDS[0], S.SEEDS[-1]
    return (f"- Tests: chapter 4's protocol (platens at {S.STRAIN_RATE:g}/s, servo cylinder, {S.CONFINE_STEPS:,} servo "
            f"steps before loading). Section 5.2: uniaxial tests of the five packings at damping {S.ALPHA_CAL:g} and "
            f"{S.ALPHA_RUN:g} ({stop}); {S.SIGMA3_52 / 1e6:g} MPa triaxial tests to {100 * S.STRAIN_STOP_52:g} % axial "
            f"strain at damping {S.ALPHA_RUN:g} on S{s0}..S{s1} and on S{s0}w..S{s1}w; Q2 ({S.ALPHA_Q2:g}), Q30 "
            f"({S.ALPHA_RUN:g}, the figures' 'Q = {NUMBERS['Q_label_fig5.7_5.8_5.10_red']:g}', physics.md 17 #21) and "
            f"Q200 ({S.ALPHA_Q200:g}) on the seed-{S.DEFAULT_SEED} sample. Section 5.1: triaxial at "
            f"{', '.join(map(str, S.CONFINEMENTS_51))} MPa {stop}, damping {S.ALPHA_RUN:g} (not stated in the thesis).")


def weak_region_line():
    return (f"- Weak region of S{S.SEEDS[0]}w..S{S.SEEDS[-1]}w (Fig 5.6 gives no geometry; our choice): an unbonded "
            f"disc-shaped band through the centre, plane at {S.WEAK_DIP_DEG:g} deg to the axis, radius "
            f"{S.WEAK_RADIUS_FRACTION:g} x the specimen radius, {S.WEAK_THICKNESS * 1e3:g} mm thick (overlapping "
            "`[[bonds.exclude]]` spheres).")


def jointed_lines(size, g, J):
    """The jointed runs of 5.1 {(joint radius [mm], sigma3): Run}: what was run, and one line per monitored run."""
    angle, dip, mu = joint_plane()
    r5, jm = S.THESIS_RADIUS_51 * 1e3, monitor_joint()
    scale = g["radius"] / S.THESIS_RADIUS_51
    others = sorted({int(r["joint_radius_mm"]) for r in read_ref("table_5_3.csv") if r["joint_radius_mm"]} - {jm},
                    reverse=True)
    confinements = [f"{NUMBERS[f's51_confinement_jointed_{i}']:g}" for i in (1, 2)]
    lines = [f"- Jointed runs of 5.1 (Table 5.3, Fig 5.2b): a circular smooth joint (`[[joints]]` type disc, unbonded, "
             f"stiffness the parallel bonds', no dilation) through the specimen centre, its plane at {angle:g} deg to the "
             f"axis (\"{angle:g} degrees from the vertical axis\" read as the plane: dip {dip:g} deg, dip direction "
             f"{S.JOINT_DIP_DIRECTION:g}, physics.md 17 #28), friction {mu:g}, at {' and '.join(confinements)} MPa like "
             f"the intact triaxial runs. The thesis' radii are for its {r5:g} mm specimen; here each is scaled by "
             f"r_specimen / {r5:g} mm = {scale:.3f}"
             + (f" (the {jm:g} mm joint is clipped by the specimen, as in the thesis). Run at this size: "
                + ", ".join(f"{j} mm ({j * g['radius'] / S.THESIS_RADIUS_51:.2f} mm here) at {s3:g} MPa"
                            for j, s3 in sorted(J))
                + (f"; Table 5.3's {', '.join(map(str, others[:-1]))} and {others[-1]} mm joints only at SIZE=full "
                   "(CI time)" if size != "full" else "")) +
             f". Energy and AE monitors on the {jm:g} mm runs (Tables 5.4, 5.5, Fig 5.5 right). Sample pictures: Fig 5.1 "
             f"(the 5.1 sample, its contact-force chains before loading, its cracks after the "
             f"{S.CONFINEMENTS_51[-1]} MPa test) and Fig 5.3 (the {jm:g} mm joint's sample before and after the "
             f"{S.CONFINEMENTS_51[-1]} MPa test), as slices through the axis."]
    for _, r in sorted(J.items()):
        if not r.en:
            continue
        start = runs.loading_start_step(runs.run_info(r.path).scene)
        lines.append(f"- **{r.t.label}**: " + ("" if r.loaded else "the post-peak stop rule ended it at step "
                                               f"{int(r.curve.step[-1])}, while confining (before axial loading, step "
                                               f"{start}), after a dynamic failure under the servo confinement; its "
                                               "'peak' is that transient, not a strength. ")
                     + f"Energy ledger: closure residual {r.en['residual']:.3g} J, boundary work {r.en['boundary_work']:.3g} J"
                     + (" (does not close: energy appears in the jointed sample, so its Table 5.4 row is not usable; a "
                        "smooth-joint solver issue to investigate, not a result)"
                        if abs(r.en["residual"]) > 0.05 * abs(r.en["boundary_work"]) else "") + ".")
    return lines


def table_5_6_lines(me, th, low):
    return [f"- Table 5.6 (damping {S.ALPHA_CAL:g}, five packings): UCS {fmt_ms(*me['UCS'])} MPa (thesis "
            f"{fmt_ms(*th['UCS'])}), E {fmt_ms(*me['E'], '{:.2f}')} GPa (thesis {fmt_ms(*th['E'], '{:.2f}')}), nu "
            f"{fmt_ms(*me['nu'], '{:.3f}')} (thesis {fmt_ms(*th['nu'], '{:.3f}')}). The mean UCS differs by "
            f"{pct(rel(me['UCS'][0], th['UCS'][0])):+.1f} % and our spread is {me['UCS'][1] / th['UCS'][1]:.1f}x the thesis'.",
            f"- Damping {S.ALPHA_RUN:g}: UCS {low[0][1]:.1f} +/- {low[0][4]:.1f} MPa (thesis {low[0][2]:g} +/- "
            f"{low[0][5]:g}), change from {S.ALPHA_CAL:g} {pct(low[0][7]):+.1f} % (thesis {pct(low[0][8]):+.1f} %); E "
            f"{low[1][1]:.1f} +/- {low[1][4]:.1f} GPa (thesis {low[1][2]:g} +/- {low[1][5]:g}), nu {low[2][1]:.3f} +/- "
            f"{low[2][4]:.3f} (thesis {low[2][2]:g} +/- {low[2][5]:g})."]


def table_5_7_lines(t57, f57, g):
    """t57, f57: Table 5.7's rows and its fractions' rows by their first cell."""
    i, w, fi = t57["intact mean"], t57["weak mean"], f57["intact mean"]
    volume = (g["radius"] / NUMBERS["s52_specimen_radius"]) ** 2 * g["height"] / NUMBERS["s52_specimen_height"]
    return [f"- Table 5.7 peaks ({S.SIGMA3_52 / 1e6:g} MPa): intact {i[1]:.1f} +/- {t57['intact sd'][1]:.1f} MPa (thesis "
            f"{i[2]:.1f} +/- {t57['intact sd'][2]:.1f}, {pct(i[3]):+.1f} %), weakened {w[1]:.1f} +/- "
            f"{t57['weak sd'][1]:.1f} MPa (thesis {w[2]:.1f} +/- {t57['weak sd'][2]:.1f}); the weak region lowers the "
            f"peak by {pct(1 - w[1] / i[1]):.1f} % (thesis {pct(1 - w[2] / i[2]):.1f} %).",
            f"- Energy budget, intact mean (fractions of the boundary work; thesis in brackets): friction "
            f"{pct(fi[1]):.1f} % ({pct(fi[2]):.1f} %), whole-sample KE {pct(fi[4]):.2f} % ({pct(fi[5]):.2f} %), E_K "
            f"(measurement sphere) {pct(fi[7]):.2f} % ({pct(fi[8]):.2f} %), E_R (Kanamori) {pct(fi[10]):.3f} % "
            f"({pct(fi[11]):.3f} %); damping {pct(fi[13]):.1f} %, strain energy left {pct(fi[14]):.1f} %, closure "
            f"residual {fi[15]:.1e} of the boundary work (the thesis did not track damping). E_K / E_R = "
            f"{fi[7] / fi[10]:.1f} (thesis {fi[8] / fi[11]:.1f}). Boundary work {i[4]:.3g} J against the thesis' "
            f"{i[5]:.3g} J (sample volume ratio {volume:.3f}). Of the platen work alone ({fi[17]:.3g} J; the boundary "
            f"work is net of what the cylinder takes back): friction {pct(fi[18]):.1f} % (thesis {pct(fi[2]):.1f} % of its "
            f"boundary work), whole-sample KE {pct(fi[19]):.2f} %, E_K {pct(fi[20]):.2f} %."]


def table_5_8_line(mb, bth):
    return (f"- Table 5.8 b (LSQ, Mw {B_RANGE[0]:g} to {B_RANGE[1]:g}): intact {mb['intact'][0]:.2f} +/- "
            f"{mb['intact'][1]:.2f} (thesis {bth['intact'][0]:.2f} +/- {bth['intact'][1]:.2f}), weakened "
            f"{mb['weak'][0]:.2f} +/- {mb['weak'][1]:.2f} (thesis {bth['weak'][0]:.2f} +/- {bth['weak'][1]:.2f}).")


def energy_magnitude_line(fit, fw, zero):
    return (f"- Energy-magnitude fit (Fig 5.13, measurement-sphere E_K of {fit.n} events with E_K > 0, "
            f"{pct(zero):.0f} % of events have E_K = 0): log10 E_K = {fit.slope:.2f} (+/- {fit.slope_err:.2f}) Mw + "
            f"{fit.intercept:.2f} (+/- {fit.intercept_err:.2f}), thesis {NUMBERS['eq5.6_slope']:g} Mw + "
            f"{NUMBERS['eq5.6_intercept']:g}; the whole-sample per-event estimate gives {fw.slope:.2f} Mw + "
            f"{fw.intercept:.2f}.")


def damping_line(q):
    """q: the damping table's rows by sample."""
    return (f"- Damping runs (E_K / boundary work): Q2 {q['Q2'][5]:.2f} %, Q30 {q['Q30'][5]:.2f} %, Q200 {q['Q200'][5]:.2f} % "
            f"(thesis as printed: Q200 {q['Q200'][6]:g} %, Q2.2 {q['Q2'][6]:g} %, probably swapped); single-bond events "
            f"Q2 {q['Q2'][11]:.0f} % (thesis {NUMBERS['s52_Q2_single_bond_fraction']:g} %), Q30 {q['Q30'][11]:.0f} %, "
            f"Q200 {q['Q200'][11]:.0f} %.")


def section_51_line(t52, t53, J, t54, t55):
    return ("- Section 5.1: Table 5.2 from the last calibration test: " +
            ", ".join(f"{r[0]} {r[1]:.3g} (thesis {r[2]:g}, {pct(r[3]):+.0f} %)" for r in t52) + "; Table 5.3 peaks: " +
            ", ".join(f"{r[0]} MPa {r[1]:.1f} MPa" + (f" (thesis {r[2]:.1f}, {pct(r[3]):+.0f} %)" if np.isfinite(r[2]) else "")
                      for r in t53) + "; jointed peaks (Table 5.3): " +
            ", ".join(f"{s3:g} MPa joint {j} mm {r.res.peak_stress / 1e6:.1f} MPa" for (j, s3), r in sorted(J.items()))
            + "; Table 5.4 brittle %: " + ", ".join(f"{r[0]} {r[5]:.2f} % (thesis {r[6]:.2f} %)" for r in t54) +
            "; Table 5.5: " +
            ", ".join(f"{r[0]}: {r[1]} events (thesis {r[2]}), {r[3]:.0f} % single (thesis {r[4]:g}), b {r[9]:.2f} "
                      f"(thesis {r[11]:g}), D {r[12]:.2f} (thesis {r[14]:g})" for r in t55) + ".")


def size_line(size, R52, gens, mb, bth, mles):
    """How the sample size shows in the numbers: at SIZE=small the scatter; at full the steep b."""
    intact = [R52[f"s52_S{sd}"] for sd in S.SEEDS]
    nb = [int(a["balls"]) for k, a in gens.items() if k != "s51_genesis"]
    head = ("- Our packings cannot be PFC's even with the same seeds, so rows are not compared one to one; the means and "
            "spreads over the five seeds are. ")
    if size == "full":
        return head + full_size_b_note(intact, mb["intact"][0], bth["intact"][0], mles["intact"])
    return head + (f"At SIZE={size} the samples hold about {int(np.mean(nb))} balls instead of about "
                   f"{thesis_sample()[2]:,.0f}: more of each sample lies within a ball or two of the walls (higher "
                   "porosity), strengths and moduli scatter more between seeds, and large events (which need many bonds) "
                   "are rarer, which steepens the magnitude distribution and makes b and the energy fit noisy. Absolute "
                   "energies scale with the volume; compare fractions of the boundary work.")


def kinetic_energy_line(size, R52, q, cap52, g):
    """Why the kinetic-energy sums overcount, and how large the measurement sphere is against the sample."""
    intact = [R52[f"s52_S{sd}"] for sd in S.SEEDS]
    first = R52[f"s52_S{S.SEEDS[0]}"]
    head = ("- The kinetic-energy estimates sum each event's kinetic-energy rise over its window. Summed per breakage "
            "instead, over each crack's own window as the thesis did, the intact samples' total is "
            f"{pct(np.mean([r.total('kinetic_energy_per_crack') / r.en['boundary_work'] for r in intact])):.1f} % of the "
            f"boundary work against {pct(np.mean([r.total('kinetic_energy') / r.en['boundary_work'] for r in intact])):.1f} "
            f"% per event (mean of S{S.SEEDS[0]}..S{S.SEEDS[-1]}, Table 5.7's last column). "
            f"{pct(overlap_fraction(first)):.0f} % of the events of S{S.SEEDS[0]} begin while another is active")
    if size == "full":
        return head + (", so concurrent events share (and count again) the same kinetic energy. The measurement "
                       f"sphere's cap, 2 V_P T_ev = {1e3 * cap52:.2f} mm, is still {cap52 / g['radius']:.2f}x the "
                       "specimen radius at this size, so a sphere often takes in much of the sample, and E_K (with the "
                       "E-Mw intercept) likely includes kinetic energy from elsewhere in it.")
    return head + (f" (Q2: {pct(overlap_fraction(R52['s52_Q2'])):.0f} %), and in Q200 the measurement-sphere sum "
                   f"({q['Q200'][5]:.1f} % of the boundary work) exceeds all the damping and friction work of the run "
                   f"({q['Q200'][8] + q['Q200'][9]:.1f} %): the sums count kinetic energy more than once (concurrent "
                   "events share it; kinetic energy that returns to strain energy is counted again). The measurement "
                   f"sphere's cap, 2 V_P T_ev = {1e3 * cap52:.2f} mm here, is {cap52 / g['radius']:.1f}x the specimen "
                   f"radius, so at this size most events see the whole sample, while in the thesis' "
                   f"{NUMBERS['s52_specimen_radius'] * 1e3:g} mm specimen the sphere is local; E_K, the whole-sample sum "
                   "and the E-Mw intercept are therefore likely to depend on the sample size (not checked: SIZE=full "
                   "was not run for this report).")


def readings_lines(cal51, cal52):
    tol = ", ".join(sorted({f"{100 * c['tolerance']:g}" for c in (cal51, cal52)}))
    return [f"- Calibration is automatic here (experiments/common/calibration.py: E, nu, UCS to {tol} %) and by hand in "
            "the thesis; where it did not converge the macro-properties carry its last error.",
            "- Event clustering, the measurement sphere (its cap, 2 V_P T_ev, is not stated in the thesis) and which "
            "kinetic energy fills which column of Table 5.7 are our readings of the thesis (physics.md 13, 17 #19, #21); "
            "E_R uses Kanamori's formula in joules (the thesis prints the erg constant, physics.md 17 #5)."]


def method_line():
    return ("E and nu: least-squares slopes between 30 % and 60 % of the peak deviatoric stress on the loading branch; "
            "radial strain from gauge balls (uniaxial) or the servo cylinder (triaxial); crack initiation where the crack "
            f"count reaches {100 * NUMBERS['s51_crack_initiation_fraction']:g} % of its value at the peak. Peaks are "
            "absolute axial stress. Energies from the solver's ledger ([monitors] energy = true) at the end of each run; "
            f"event energies summed over the /events catalogue. b: bpm_analysis.statistics.b_value_lsq over Mw "
            f"{B_RANGE[0]} to {B_RANGE[1]}; D: correlation_dimension; Hudson coordinates: bpm_analysis.source.hudson_uv.")


def readme(size, rundir, figdir, out, files, inputs):
    g = S.geometry(size)
    gens = {n: runs.genesis_attributes(rundir / f"{n}.h5")
            for n in ["s51_genesis"] + [f"s52_genesis_{s}" for s in S.SEEDS + [S.DEFAULT_SEED]]}
    w = wave_speeds(rundir)
    bs, bth, mles = out["t58"]
    mb = {k: mean_sd(v) for k, v in bs.items()}
    q = {r[0]: r for r in out["tq"]}
    L = [f"# Chapter 5 reproduction, SIZE={size}", "",
         f"Generated by `make ch5 SIZE={size}` from the runs in `{rundir}`; thesis values from "
         "`experiments/ch5/reference/`. Tables are CSV + Markdown beside the thesis' numbers; figures PNG.", "",
         "## What was run", "",
         samples_line(g, gens), *calibration_lines(out["cal51"], out["cal52"]), acoustic_emission_line(w), tests_line(),
         weak_region_line(), *jointed_lines(size, g, out["r51j"]), "",
         "## How it compares (numbers)", "",
         *table_5_6_lines(*out["t56"], out["t56low"]),
         *table_5_7_lines({r[0]: r for r in out["t57"]}, {r[0]: r for r in out["t57f"]}, g),
         table_5_8_line(mb, bth), energy_magnitude_line(*out["emw"]), damping_line(q),
         section_51_line(out["t52"], out["t53"], out["r51j"], out["t54"], out["t55"]),
         thesis_statistics_line(out["tstat"]), kinetic_once_line(out["tonce"]), dynamic_damping_line(out["tdyn"]),
         joint_readings_line(out["treadings"]), rate_line(out["trate"]), "",
         "## Where it differs and why (likely)", "",
         size_line(size, out["r52"], gens, mb, bth, mles), kinetic_energy_line(size, out["r52"], q, w["cap52"], g),
         *readings_lines(out["cal51"], out["cal52"]), "",
         "## Method", "", method_line(), "",
         *report.commits_note(inputs),
         report.wall_time_line("Wall time of each run (s, from its run file, or its log where the file predates the record; 2 cores shared, OMP_NUM_THREADS as set by "
                               "the caller)", files), "",
         "Files: " + ", ".join(sorted(p.name for p in figdir.iterdir() if p.suffix in (".csv", ".png"))) + "."]
    (figdir / "README.md").write_text("\n".join(L) + "\n")


def main(size, rundir, figdir):
    plots.use_style()
    rundir, figdir = pathlib.Path(rundir), pathlib.Path(figdir)
    figdir.mkdir(parents=True, exist_ok=True)
    out = {}
    section_52(rundir, figdir, size, out)
    section_51(rundir, figdir, size, out)
    files = {n: rundir / f"{n}.h5" for n in [g.name for g in S.geneses()] + [t.name for t in S.runs() + S.jointed(size)]}
    if out["tdyn"] is not None:
        files.update({t.name: rundir / f"{t.name}.h5" for t in S.DYNAMIC_51})
    if out["treadings"] is not None:
        files.update({p.stem: p for p in out["treadings_runs"]})
    files.update({p.stem: p for p in out["trate_runs"]})
    cal = {c: list(report.calibration_runs(rundir / c, out[c]).values()) for c in ("cal51", "cal52")}
    for c in cal:
        files.update({f"{c}/{p.stem}": p for p in cal[c]})
    readme(size, rundir, figdir, out, files, inputs(out, cal))


def inputs(out, cal):
    """The run files of each table and figure, for the README's note on solver commits."""
    R, R51, J = out["r52"], out["r51"], out["r51j"]
    paths = lambda names: [R[n].path for n in names]  # noqa: E731
    seeds = [f"s52_S{s}{w}" for s in S.SEEDS for w in ("", "w")]
    q = [f"s52_{k}" for k in Q_COLOURS]
    ucs = [f"s52_ucs_{s}_a{a:g}" for s in S.SEEDS for a in (S.ALPHA_CAL, S.ALPHA_RUN)]
    jm = [r.path for (j, s3), r in J.items() if j == round(monitor_joint()) and s3 == S.CONFINEMENTS_51[-1]]
    return {"table_5_1, table_5_1_calibration": cal["cal51"], "table_4_3_s52, table_4_3_s52_calibration": cal["cal52"],
            "table_5_3, fig_5_2b": [r.path for r in R51.values()] + [r.path for r in J.values()],
            "table_5_4, table_5_5": [r.path for _, _, r in monitored(R51, J)],
            "fig_5_4, fig_5_5": [R51[s].path for s in (S.CONFINEMENTS_51[0], S.CONFINEMENTS_51[-1])] + jm,
            "fig_5_2a": [r.path for r in R51.values()],
            "table_5_6, table_5_6_low_damping": paths(ucs),
            "table_5_7, table_5_7_fractions, table_5_8, table_energy_magnitude, fig_5_7 (left), fig_5_10 (left), "
            "fig_5_11, fig_5_13": paths(seeds),
            "table_5_damping, fig_5_7 (right), fig_5_8 (right), fig_5_10 (right)": paths(q),
            "table_5_thesis_statistics": paths(seeds[::2] + q) + [r.path for r in R51.values()],
            "fig_5_9, fig_5_12": paths([f"s52_S{S.SEEDS[0]}", f"s52_S{S.SEEDS[0]}w"]),
            **({"table_5_dynamic_damping": out["tdyn_runs"]} if out["tdyn"] is not None else {}),
            **({"table_5_joint_readings, fig_5_2b_joint_readings": out["treadings_runs"]}
               if out["treadings"] is not None else {}),
            **({"table_5_rate": [R[f"s52_S{S.SEEDS[0]}"].path] + out["trate_runs"]} if out["trate"] is not None else {})}


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit("usage: python -m experiments.ch5.figures SIZE RUNDIR FIGDIR")
    main(*sys.argv[1:])
