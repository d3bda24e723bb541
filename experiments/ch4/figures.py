"""Chapter 4 tables and figures (thesis 4.1-4.6) from the runs of one size.

Usage: python figures.py SIZE RUNDIR FIGDIR. Every table is written as CSV and Markdown beside
the thesis' numbers with relative differences; figures are PNG; FIGDIR/README.md summarises.
"""
import csv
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
from bpm_analysis import lab, mohr  # noqa: E402
from scenes import CONFINE_STEPS, CONFINEMENTS_MPA, RATIOS, SIZES, TABLE_4_3  # noqa: E402

REF = HERE / "reference"


def read_ref(name):
    with open(REF / name, newline="") as f:
        return list(csv.DictReader(f))


def rel(a, b):
    return (a - b) / b if b else float("nan")


def write_table(figdir, stem, header, rows, title):
    with open(figdir / f"{stem}.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)

    def fmt(x):
        if isinstance(x, float):
            return "" if np.isnan(x) else f"{x:.4g}"
        return str(x)

    md = [f"# {title}", "", "| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    md += ["| " + " | ".join(fmt(x) for x in row) + " |" for row in rows]
    (figdir / f"{stem}.md").write_text("\n".join(md) + "\n")


def wall_seconds(rundir, name):
    log = rundir / f"{name}.log"
    m = re.search(r"([0-9.]+) s wall", log.read_text()) if log.exists() else None
    return float(m.group(1)) if m else float("nan")


def genesis_attrs(path):
    with h5py.File(path, "r") as f:
        return {k: float(v) for k, v in f["genesis"].attrs.items()}


def table_4_1(rundir, figdir):
    ref = {float(r["Rmax_over_Rmin"]): r for r in read_ref("table_4_1.csv")}
    rows = []
    for ratio in RATIOS:
        g = genesis_attrs(rundir / f"genesis_ratio_{ratio:g}.h5")
        t = ref[ratio]
        ti, tf = float(t["initial_porosity"]), float(t["final_porosity"])
        rows.append([ratio, int(g["balls"]), g["porosity_packed"], ti, rel(g["porosity_packed"], ti), g["porosity"], tf,
                     rel(g["porosity"], tf), int(g["floaters_final"])])
    write_table(figdir, "table_4_1", ["Rmax/Rmin", "balls", "porosity after packing", "thesis initial", "rel. diff",
                                      "final porosity", "thesis final", "rel. diff", "floaters left"], rows,
                "Table 4.1: radius ratio against packing porosity (R_max = 0.392 mm fixed)")
    return rows


def table_4_3(figdir):
    m = TABLE_4_3
    rows = [["rho_p [kg/m3]", m["density"]], ["E_c [GPa]", m["Ec"] / 1e9], ["k_n/k_s", m["kn_ks"]], ["mu", m["mu"]],
            ["lambda_bar", m["lam"]], ["E_c_bar [GPa]", m["Ec_bar"] / 1e9], ["k_n_bar/k_s_bar", m["kn_ks_bar"]],
            ["sigma_c_bar [MPa]", f"{m['sigma_c'] / 1e6:g} +/- {m['sigma_sd'] / 1e6:g}"],
            ["tau_c_bar [MPa]", f"{m['tau_c'] / 1e6:g} +/- {m['tau_sd'] / 1e6:g}"],
            ["R_min, R_max [mm]", f"{m['rmin'] * 1e3:g}, {m['rmax'] * 1e3:g}"], ["sigma_0 [MPa]", m["sigma0"] / 1e6],
            ["damping alpha", m["damping"]]]
    write_table(figdir, "table_4_3", ["micro-parameter", "used here (= thesis Table 4.3)"], rows,
                "Table 4.3: micro-parameters (thesis values, not yet re-calibrated)")


def compression_results(rundir, r0):
    out = {0: lab.read_curve(rundir / "uniaxial.h5", gauge="gauge", specimen_radius=r0)}
    for s3 in CONFINEMENTS_MPA:
        out[s3] = lab.read_curve(rundir / f"triaxial_{s3}.h5", cylinder="cylinder")
    return {k: (c, lab.analyse(c, start=loading_start(c, k))) for k, c in out.items()}


def loading_start(curve, sigma3):
    """History row where axial loading starts: after the servo confinement of triaxial tests."""
    return int(np.searchsorted(curve.step, CONFINE_STEPS)) if sigma3 else 0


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
                     r.confinement / 1e6])
    write_table(figdir, "table_4_5", ["sigma3 [MPa]", "peak [MPa]", "thesis peak", "rel. diff", "lab peak", "rel. diff (lab)",
                                      "E [GPa]", "thesis E", "rel. diff", "nu", "thesis nu", "rel. diff",
                                      "crack initiation [MPa]", "cracks at peak", "measured sigma3 [MPa]"], rows,
                "Tables 4.4 and 4.5: peak stress, E and nu against confinement (model, thesis PFC3D, laboratory)")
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
    t41 = table_4_1(rundir, figdir)
    table_4_3(figdir)
    res = compression_results(rundir, g["radius"])
    t45, thesis, labv = table_4_5(res, figdir)
    mc = envelope(res, thesis, labv, figdir)
    fig_4_3(*res[0], figdir)
    fig_4_4(res, figdir)
    fig_sample(rundir, figdir)
    fig_cracks(rundir, figdir)
    T0, T224 = brazilian(rundir, figdir, size)
    gen = genesis_attrs(rundir / "genesis.h5")
    u = res[0][1]
    names = ["genesis", "genesis_disc"] + [f"genesis_ratio_{r:g}" for r in RATIOS] + ["uniaxial"] + \
            [f"triaxial_{s}" for s in CONFINEMENTS_MPA] + ["brazilian"]
    times = {n: wall_seconds(rundir, n) for n in names}
    lines = [f"# Chapter 4 reproduction, SIZE={size}", "",
             f"Generated by `make ch4 SIZE={size}` from the runs in `{rundir}`; thesis values from "
             "`experiments/ch4/reference/`. Micro-parameters: thesis Table 4.3 as printed (no re-calibration yet).", "",
             f"- Sample: {int(gen['balls'])} balls in a cylinder r = {g['radius'] * 1e3:g} mm, h = {g['height'] * 1e3:g} mm; "
             f"porosity {gen['porosity_packed']:.4f} after packing and {gen['porosity']:.4f} after installing "
             f"{gen['mean_stress'] / 1e6:.3f} MPa of isotropic stress (target 1 MPa) with {int(gen['floaters_final'])} floaters left "
             f"(thesis: about 10,000 balls, final porosity 0.359).",
             f"- Uniaxial: UCS {u.peak_stress / 1e6:.1f} MPa, E {u.E / 1e9:.1f} GPa, nu {u.nu:.3f} "
             f"(thesis 174.9 MPa, 39.0 GPa, 0.26: {100 * rel(u.peak_stress / 1e6, 174.9):+.0f} %, "
             f"{100 * rel(u.E / 1e9, 39.0):+.0f} %, {100 * rel(u.nu, 0.26):+.0f} %); crack initiation "
             f"{u.crack_initiation / 1e6:.1f} MPa ({u.crack_initiation / u.peak_stress:.2f} of the peak).",
             "- Triaxial peaks: " + ", ".join(f"{r[0]} MPa: {r[1]:.1f} MPa (thesis {r[2]:.1f}, {100 * r[3]:+.0f} %)" for r in t45[1:]) + ".",
             f"- Mohr-Coulomb fit: this work C0 = {mc[0][1]:.0f} MPa, friction angle {mc[0][4]:.1f} deg; thesis "
             f"{mc[1][1]:.0f} MPa, {mc[1][4]:.1f} deg; laboratory {mc[2][1]:.0f} MPa, {mc[2][4]:.1f} deg.",
             f"- Brazilian: 2P/(pi D t) = {T0:.1f} MPa; the thesis' eq 2.24 (3W/(pi R), three times larger) gives "
             f"{T224:.1f} MPa against its 49.9 MPa; laboratory 13.77 MPa.",
             "- Table 4.1 porosities: " + ", ".join(f"{r[0]:g}: {r[2]:.3f} -> {r[5]:.3f} (thesis {r[3]:.3f} -> {r[6]:.3f})" for r in t41) + ".",
             "", "Method: E and nu are least-squares slopes between 30 % and 60 % of the peak deviatoric stress; "
             "radial strain from gauge balls (uniaxial) or the servo cylinder (triaxial); crack initiation where the "
             "crack count reaches 5 % of its value at the peak; platen speed 0.5 x 5/s x h per platen.", "",
             "Not yet here: a re-calibrated Table 4.3 (`experiments/ch4/calibrate.py` exists but has not been run to "
             "convergence), Table 4.2 / Fig 4.2 (porosity-reduction insertion), the loading-rate and resolution tables.", "",
             "Wall time of each run (s, 2 cores): " + ", ".join(f"{n} {t:.0f}" for n, t in times.items()) +
             f"; total {np.nansum(list(times.values())) / 60:.1f} min.", "",
             "Files: " + ", ".join(sorted(p.name for p in figdir.iterdir() if p.suffix in (".csv", ".png"))) + "."]
    (figdir / "README.md").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(f"usage: {sys.argv[0]} SIZE RUNDIR FIGDIR")
    main(*sys.argv[1:])
