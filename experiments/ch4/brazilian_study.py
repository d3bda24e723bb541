"""What moves the Brazilian strength (issue 22 part 2): the table and figures of the chapter's Brazilian test on
three packings in the variants of scenes.BRAZILIAN_STUDY (`make ch4-brazilian-study` runs them).

`write` (called by experiments/ch4/figures.py once the runs are done) writes FIGDIR/table_4_brazilian_study.
{csv,md}, FIGDIR/fig_4_brazilian_study.png (strength of each variant and packing) and
FIGDIR/fig_4_brazilian_cracks.png (the cracks of the first packing's test in each variant) and
FIGDIR/fig_4_brazilian_load.png (that test's stress against diametral strain); `line` is the
README's sentence on them. The failure pattern is measured by where the cracks lie: the share at the
centre, within 0.1 D of the loaded diameter and 0.5 R of the disc's centre (which a splitting fracture
crosses), and the share within 0.2 R of the platens (crushing under them).
"""
import pathlib

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from bpm_analysis import lab, mohr, plots, runs  # noqa: E402
from bpm_analysis.tables import rel, write_table  # noqa: E402

from experiments.ch4 import scenes  # noqa: E402
from experiments.common import report  # noqa: E402

VARIANTS, SEEDS = scenes.BRAZILIAN_STUDY, scenes.BRAZILIAN_SEEDS
STRIP, CENTRE = 0.1, 0.5  # splitting: cracks with |y| < STRIP x D about the loaded diameter (y = 0), |x| < CENTRE x R
PLATEN_ZONE = 0.2         # crushing: cracks with |x| > (1 - PLATEN_ZONE) x R, under the platens
T = 7                     # the table's first T0 column: the seeds' T0, then mean, sd, vs base, vs base / s.e., ...


def thesis_brazilian():
    """The thesis' Brazilian strength by its eq 2.24, that over the formula's factor 3, and the laboratory's [MPa]."""
    n = report.numbers("ch4")
    t224 = n["model_brazilian_tensile_strength"]
    return t224, t224 / n["brazilian_formula_eq2.24_factor"], n["lab_tensile_strength_Senseny1983"]


def measure(rundir, size, variant, seed):
    """T0 [MPa], cracks, the splitting and platen shares of them, and the disc's balls, of one test."""
    scale = VARIANTS[variant].scale
    g = scenes.SIZES[size]
    r, t = scale * g["disc_radius"], scale * g["disc_thickness"]
    path = pathlib.Path(rundir) / f"{scenes.brazilian_test(variant, seed)}.h5"
    P, time, load = lab.read_brazilian(path)
    with h5py.File(path, "r") as f:
        p = f["cracks/position"][:] if "cracks/position" in f else np.zeros((0, 3))
    balls = int(runs.genesis_attributes(pathlib.Path(rundir) / f"{scenes.brazilian_disc(scale, seed)}.h5")["balls"])
    n = len(p)
    split = float(np.mean((np.abs(p[:, 1]) < STRIP * 2 * r) & (np.abs(p[:, 0]) < CENTRE * r))) if n else np.nan
    platen = float(np.mean(np.abs(p[:, 0]) > (1 - PLATEN_ZONE) * r)) if n else np.nan
    # the stress 2P/(pi D t) against the diametral strain the two platens' speed gives (ramp neglected)
    strain = VARIANTS[variant].rate * 0.5 * scenes.STRAIN_RATE * time
    return dict(T0=mohr.brazilian_tensile_strength(P, 2 * r, t) / 1e6, cracks=n, split=split, platen=platen,
                balls=balls, positions=p, r=r, strain=strain, stress=mohr.brazilian_tensile_strength(load, 2 * r, t) / 1e6)


def direct_tension(rundir, size):
    """The direct tension test (scenes.direct_tension), if it has run: its peak stress T [MPa] (the grips' force
    P = (dW/dt)/(2v) over the cross-section), the strain there [%] from the grips' separation, and its cracks."""
    path = pathlib.Path(rundir) / f"{scenes.TENSION}.h5"
    if not path.with_suffix(".done").exists():
        return None
    scene = runs.run_info(path).scene  # the grips' speed and the cylinder as the run had them
    v = next(gr["velocity"][2] for gr in scene["groups"] if gr["name"] == "top")
    g = scenes.SIZES[size]
    r, h = g["radius"], g["height"]
    with h5py.File(path, "r") as f:
        hist = f["history"]
        t, work = hist["time"][:], hist["energy/boundary_work"][:]
        gap = hist["groups/top/mean_position"][:, 2] - hist["groups/bottom/mean_position"][:, 2]
        cracks = len(f["cracks/time"]) if "cracks/time" in f else 0
    stress = np.gradient(work, t) / (2.0 * v) / (np.pi * r * r)
    k = int(np.argmax(stress))
    return dict(T=stress[k] / 1e6, strain=100.0 * (gap[k] - gap[0]) / h, cracks=cracks, after=stress[-1] / 1e6)


def tension_line(rows, tension):
    """The README's sentence on the direct tension test beside the discs' T0."""
    if tension is None:
        return ("- Direct tension of the chapter's cylinder (`make ch4-brazilian-study` runs it): not run at this "
                "size.")
    n = len(SEEDS)
    text = (f"- Direct tension of the chapter's cylinder (grips of 2 R_max at each end pulled apart at the chapter's "
            f"rate, `{scenes.TENSION}`): T = {tension['T']:.1f} MPa at {tension['strain']:.3f} % strain, "
            f"{tension['cracks']} cracks, {tension['after']:.1f} MPa left at the end")
    if rows is not None:
        text += "; the discs' mean T0 over it: " + ", ".join(f"{r[0]} {r[T + n] / tension['T']:.2f}" for r in rows)
    return text + "."


def run_names():
    """The study's tests, variant by variant."""
    return [scenes.brazilian_test(v, s) for v in VARIANTS for s in SEEDS]


def write(size, rundir, figdir):
    """The study's table and figures from its runs in rundir, where all have run (else None): its rows."""
    if not all((pathlib.Path(rundir) / f"{n}.done").exists() for n in run_names()):
        return None
    m = {(v, s): measure(rundir, size, v, s) for v in VARIANTS for s in SEEDS}
    _, t0_thesis, t0_lab = thesis_brazilian()
    base = [m[("base", s)]["T0"] for s in SEEDS]
    rows = []
    for v, var in VARIANTS.items():
        t0 = [m[(v, s)]["T0"] for s in SEEDS]
        mean, sd = float(np.mean(t0)), float(np.std(t0, ddof=1))
        se = float(np.sqrt(np.var(t0, ddof=1) / len(t0) + np.var(base, ddof=1) / len(base)))
        d = mean - float(np.mean(base))
        rows.append([v, var.what, int(np.mean([m[(v, s)]["balls"] for s in SEEDS])),
                     2e3 * var.scale * scenes.SIZES[size]["disc_radius"], var.rate, var.platens, var.post_peak,
                     *t0, mean, sd, d,
                     d / se if v != "base" and se > 0 else np.nan,
                     100 * np.mean([m[(v, s)]["split"] for s in SEEDS]), 100 * np.mean([m[(v, s)]["platen"] for s in SEEDS]),
                     float(np.mean([m[(v, s)]["cracks"] for s in SEEDS])), t0_thesis, rel(mean, t0_thesis), t0_lab,
                     rel(mean, t0_lab)])
    write_table(figdir, "table_4_brazilian_study",
                ["variant", "change", "balls", "D [mm]", "rate factor", "platens", "post-peak stop [of peak]"] + [f"T0 seed {s} [MPa]" for s in SEEDS]
                + ["mean [MPa]", "sd", "vs base [MPa]", "vs base / s.e.", "cracks at the centre [%]",
                   f"cracks within {PLATEN_ZONE:g} R of the platens [%]", "cracks", "thesis [MPa]", "rel. diff",
                   "laboratory [MPa]", "rel. diff"], rows,
                f"Brazilian study at SIZE={size}: T0 = 2P/(pi D t) of the chapter's test varied one thing at a time, "
                f"{len(SEEDS)} packings each",
                ["Rate factor: of the chapter's platen speed (0.5 x 5/s x R each). Jaws: cylinders of radius "
                 f"{scenes.JAW_RADIUS:g} R (ISRM 1978). Disc size: radius and thickness scaled, ball radii kept. "
                 "vs base / s.e.: the difference of the means over its standard error from the packings' spread. "
                 f"At the centre: within {STRIP:g} D of the loaded diameter and {CENTRE:g} R of the disc's centre, "
                 "which a splitting fracture crosses. Post-peak stop: the fraction of its peak the load falls to "
                 "before the test ends (planes also end at 2 % diametral strain); run on past 0.7, a test keeps "
                 "the base's T0 unless its load climbs past the first peak. "
                 "Thesis: its eq 2.24 value over the formula's factor 3 (physics.md 11.3)."])
    fig_strength(rows, figdir)
    fig_cracks(m, figdir)
    fig_load(m, figdir)
    return rows


def fig_strength(rows, figdir):
    fig, ax = plt.subplots(figsize=(7.5, 4.6), constrained_layout=True)
    y = np.arange(len(rows))
    n = len(SEEDS)
    for i, row in enumerate(rows):
        ax.plot(row[T:T + n], [i] * n, "o", ls="none", color=plots.PALETTE["blue"], ms=5, alpha=0.7,
                label="each packing" if i == 0 else None)
        ax.errorbar(row[T + n], i, xerr=row[T + 1 + n], fmt="s", color="black", ms=6, capsize=3,
                    label="mean ± sd" if i == 0 else None)
    t0_thesis, t0_lab = rows[0][-4], rows[0][-2]
    ax.axvline(t0_thesis, color=plots.PALETTE["vermillion"], ls="--", lw=1.2, label=f"thesis ({t0_thesis:.1f} MPa)")
    ax.axvline(t0_lab, color=plots.PALETTE["green"], ls=":", lw=1.5, label=f"laboratory ({t0_lab:.2f} MPa)")
    ax.set_yticks(y, [f"{r[0]} ({r[2]} balls)" for r in rows])
    ax.invert_yaxis()
    ax.set_xlabel(r"tensile strength $T_0 = 2P/(\pi D t)$ [MPa]")
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=4)  # below: points reach every edge
    ax.set_title("Brazilian strength, one change at a time", fontsize=10)
    fig.savefig(figdir / "fig_4_brazilian_study.png", dpi=150)
    plt.close(fig)


def fig_load(m, figdir):
    """The first packing's stress 2P/(pi D t) against diametral strain in each variant."""
    fig, ax = plt.subplots(figsize=(7.5, 4.4), constrained_layout=True)
    colours = plots.PALETTE
    # the variant that runs the base test on is the base's colour, dashed where it goes on
    colour = {"base": "black", "rate_0.5": "sky", "rate_0.25": "blue", "jaws": "vermillion", "disc_0.5": "orange",
              "disc_0.7": "purple", "disc_1.4": "green", "post_peak_0.3": "black"}
    for v in VARIANTS:
        d = m[(v, SEEDS[0])]
        ax.plot(100 * d["strain"], d["stress"], color=colours[colour.get(v, "sky")], lw=1.2, label=v,
                ls=(0, (4, 2)) if v.startswith("post_peak") else "-", zorder=3 if v == "base" else 2)
    ax.set_xlabel("diametral strain from the platens' speed [%]")
    ax.set_ylabel(r"$2P/(\pi D t)$ [MPa]")
    ax.set_xlim(left=0), ax.set_ylim(bottom=0)
    ax.legend(fontsize=8, ncol=2, loc="lower right")
    ax.set_title(f"Load of each Brazilian test (packing {SEEDS[0]}); its highest point is T0", fontsize=10)
    fig.savefig(figdir / "fig_4_brazilian_load.png", dpi=150)
    plt.close(fig)


def fig_cracks(m, figdir):
    """The cracks of the first packing's test in each variant, seen along the disc axis (loaded along x)."""
    nrow = -(-len(VARIANTS) // 4)
    fig, axs = plt.subplots(nrow, 4, figsize=(11, 2.8 * nrow), constrained_layout=True, squeeze=False)
    for ax in axs.flat[len(VARIANTS):]:
        ax.axis("off")
    for ax, v in zip(axs.flat, VARIANTS):
        d = m[(v, SEEDS[0])]
        r = d["r"] * 1e3
        ax.add_patch(plt.Circle((0, 0), r, fill=False, color="0.6", lw=0.8))
        ax.plot(d["positions"][:, 0] * 1e3, d["positions"][:, 1] * 1e3, ".", ms=3, color=plots.PALETTE["vermillion"])
        ax.set_xlim(-1.1 * r, 1.1 * r), ax.set_ylim(-1.1 * r, 1.1 * r)
        ax.set_aspect("equal")
        ax.set_title(f"{v}: {d['cracks']} cracks", fontsize=9)
        ax.set_xlabel("x [mm] (load axis)", fontsize=8)
    for ax in axs[:, 0]:
        ax.set_ylabel("y [mm]", fontsize=8)
    fig.suptitle(f"Cracks at the end of each Brazilian test (packing {SEEDS[0]}), seen along the disc axis", fontsize=10)
    fig.savefig(figdir / "fig_4_brazilian_cracks.png", dpi=150)
    plt.close(fig)


def line(rows):
    """The README's sentence: each variant's mean beside the base's, and what moves it beyond the seed spread."""
    if rows is None:
        return ("- What moves the Brazilian strength: `make ch4-brazilian-study` (not every run done at this size) writes "
                "`table_4_brazilian_study`, `fig_4_brazilian_study`, `fig_4_brazilian_cracks` and `fig_4_brazilian_load`.")
    n = len(SEEDS)
    base = rows[0]
    moved = [r[0] for r in rows[1:] if abs(r[T + 3 + n]) > 2]
    return ("- Brazilian study (`table_4_brazilian_study`, `make ch4-brazilian-study`, "
            f"{n} packings each): base T0 {base[T + n]:.2f} ± {base[T + 1 + n]:.2f} MPa (thesis {base[-4]:.1f}, laboratory "
            f"{base[-2]:.2f}); " + "; ".join(f"{r[0]} {r[T + n]:.2f} ± {r[T + 1 + n]:.2f} ({r[T + 2 + n]:+.2f} MPa, "
                                              f"{r[T + 3 + n]:+.1f} s.e.)" for r in rows[1:])
            + ". Beyond two standard errors of the packings' spread: " + (", ".join(moved) if moved else "none")
            + ". Where the cracks lie (at the centre, which a split crosses / under the platens): "
            + ", ".join(f"{r[0]} {r[T + 4 + n]:.0f} / {r[T + 5 + n]:.0f} %" for r in rows) + "."
            + "".join(run_on(r, base, n) for r in rows if VARIANTS[r[0]]._replace(what="", post_peak=0)
                      == VARIANTS["base"]._replace(what="", post_peak=0) and r is not base)
            + paired(rows))


def paired(rows):
    """The README's sentence on the variants loaded on the base test's own discs (same size, so the same packings):
    the per-packing difference from the base, whose spread leaves out the packings' own."""
    n, base = len(SEEDS), rows[0]
    same = [r for r in rows[1:] if VARIANTS[r[0]].scale == VARIANTS["base"].scale]
    if not same:
        return ""
    parts, moved = [], []
    for r in same:
        d = np.array(r[T:T + n]) - np.array(base[T:T + n])
        se = float(np.std(d, ddof=1) / np.sqrt(n))
        parts.append(f"{r[0]} {d.mean():+.2f} ± {se:.2f} MPa ({', '.join(f'{x:+.1f}' for x in d)})")
        if se > 0 and abs(d.mean()) > 2 * se:
            moved.append(r[0])
    return (" Packing by packing (the variants on the base's own discs; mean ± s.e. of the differences, then each): "
            + "; ".join(parts) + ". Beyond two standard errors of the differences: "
            + (", ".join(moved) if moved else "none") + ".")


def run_on(row, base, n):
    """The README's sentence on a variant that only runs the base test further past its peak."""
    rise = [t / b - 1.0 for t, b in zip(row[T:T + n], base[T:T + n])]
    higher = [x for x in rise if x > 1e-3]
    return (f" Run on to {row[T - 1]:g} of the peak ({row[0]}), the load climbs past the first peak in {len(higher)} of "
            f"{n} packings" + (f", by {100 * min(higher):.0f} to {100 * max(higher):.0f} %: there the base test's T0 "
                               "is that of a first peak the disc outlasts." if higher else
                               ": the base test's T0 is the disc's highest load."))
