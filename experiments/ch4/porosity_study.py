"""Why the porosity reduction stops short of the thesis' (issue 22 part 3): the table and figure of the
chapter's genesis with step 4 in the variants of scenes.POROSITY_STUDY (`make ch4-porosity-study` runs
them), each rejected insertion counted by its reason.

`write` (called by experiments/ch4/figures.py once the runs are done) writes FIGDIR/table_4_2_insertion.
{csv,md} and FIGDIR/fig_4_2_insertion.png: attempts, balls inserted, the rejections by reason, porosity
before and after insertion and at the end, and the floaters; `line` is the README's sentence on them.
`lowest` writes FIGDIR/table_4_2_lowest.{csv,md} and FIGDIR/fig_4_2_lowest.png: the 10 MPa triaxial test on
the sample of the lowest porosity reached (scenes.LOWEST_GENESIS) beside the chapter's before and after
insertion; `lowest_line` is its sentence.
"""
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from bpm_analysis import plots, runs  # noqa: E402
from bpm_analysis.run import Run  # noqa: E402
from bpm_analysis.tables import write_table  # noqa: E402

from experiments.ch4 import scenes  # noqa: E402
from experiments.common import report  # noqa: E402
from experiments.common.compression import Compression  # noqa: E402

THESIS = {r["sample"]: r for r in report.read_ref("ch4", "table_4_2.csv")}
RMIN = scenes.TABLE_4_3["rmin"]
VARIANTS = scenes.POROSITY_STUDY
STUDY_ROUNDS = scenes.POROSITY_STUDY_ROUNDS
THESIS_POROSITY = scenes.THESIS_REDUCED_POROSITY
REASONS = [("rejected_near_contact", "near a contact"), ("rejected_inside_ball", "inside a ball"),
           ("rejected_beyond_wall", "beyond a wall"), ("rejected_too_small", "void too small"),
           ("rejected_too_large", "void too large")]


def rows_of(reports):
    rows = []
    for name, g in reports.items():
        red = {**scenes.REDUCTION_AS_PRINTED, **VARIANTS[name][1]}
        att = g["insertion_attempts"]
        rows.append([name, VARIANTS[name][0], red["target_porosity"], red["angle"],
                     f"{red['r_insert_min'] / RMIN:g}-{red['r_insert_max'] / RMIN:g}", red.get("directions", "eq_4_3"),
                     red.get("too_large", "reject"), int(att), int(g["inserted"]),
                     int(g.get("inserted_r_max_in_larger_voids", 0))]
                    + [100.0 * g[k] / att for k, _ in REASONS]
                    + [g["porosity_before_insertion"], g["porosity_after_insertion"], g["porosity"],
                       int(g["floaters_after_insertion"]), int(g["floaters_final"]), int(g["balls"])])
    return rows


HEADER = (["variant", "change", "target porosity", "angle [deg]", "r_insert / R_min", "directions", "too large",
           "attempts", "inserted", "of them r_max in larger voids"] + [f"{lab} [% of attempts]" for _, lab in REASONS]
          + ["porosity before", "after insertion", f"end of step 4 ({STUDY_ROUNDS} round)", "floaters after insertion",
             "floaters at the end", "balls"])


def figure(rows, figdir):
    """Rejections by reason and the porosity each variant reached, one bar per variant."""
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.8), constrained_layout=True)
    names = [r[0] for r in rows]
    y = np.arange(len(rows))
    left = np.zeros(len(rows))
    colours = [plots.PALETTE[c] for c in ("blue", "orange", "black", "vermillion", "green")]
    ins = np.array([100.0 * r[8] / r[7] for r in rows])
    ax.barh(y, ins, color=plots.PALETTE["sky"], label="inserted")
    left += ins
    for j, ((_, lab), c) in enumerate(zip(REASONS, colours)):
        w = np.array([r[10 + j] for r in rows])
        ax.barh(y, w, left=left, color=c, label=lab)
        left += w
    ax.set_yticks(y, names)
    ax.invert_yaxis()
    ax.set_xlabel("share of the attempts [%]")
    ax.set_xlim(0, 100)
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=3)  # below: the bars fill the axes
    ax.set_title("What became of each insertion attempt", fontsize=10)
    for k, (col, lab, mk) in enumerate(((15, "before insertion", "o"), (16, "after insertion", "s"),
                                        (17, f"end of step 4 ({STUDY_ROUNDS} round)", "^"))):
        bx.plot([r[col] for r in rows], y, mk, ls="none", color=colours[k], label=lab)
    bx.axvline(THESIS_POROSITY, color="0.4", ls="--", lw=1, label=f"thesis after step 4 ({THESIS_POROSITY:g})")
    bx.set_yticks(y, names)
    bx.invert_yaxis()
    bx.set_xlabel("porosity [-]")
    bx.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2)
    bx.set_title("Porosity each variant reached", fontsize=10)
    fig.savefig(figdir / "fig_4_2_insertion.png", dpi=150)
    plt.close(fig)


def write(size, rundir, figdir):
    """The study's table and figure from its runs in rundir, where all have run (else None): its rows."""
    paths = {name: pathlib.Path(rundir) / f"{scenes.porosity_study_run(name)}.h5" for name in VARIANTS}
    if not all(p.with_suffix(".done").exists() for p in paths.values()):
        return None
    rows = rows_of({name: runs.genesis_attributes(p) for name, p in paths.items()})
    write_table(figdir, "table_4_2_insertion", HEADER, rows,
                f"Porosity reduction (thesis 4.4): what stops the insertion, at SIZE={size}",
                [f"Each variant is the chapter's genesis with step 4 as the thesis prints it (scenes.REDUCTION_AS_PRINTED: "
                 f"eq 4.3's directions) changed as stated, run with {STUDY_ROUNDS} floater round (the chapter's: "
                 f"{scenes.REDUCTION['max_iterations']}). An attempt is "
                 "rejected for the first reason met (genesis/packing.hpp insert_balls). Thesis: "
                 f"{THESIS['before_insertion']['porosity']} -> {THESIS_POROSITY:g}, "
                 f"{THESIS['before_insertion']['n_balls']} -> {THESIS['after_insertion']['n_balls']} balls."])
    figure(rows, figdir)
    return rows


def line(rows):
    """The README's line on the study (experiments/ch4/figures.py)."""
    if rows is None:
        return ("- Why the insertion stops short of the thesis' porosity: `make ch4-porosity-study` (not every run done at this "
                "size) writes `table_4_2_insertion` and `fig_4_2_insertion`.")
    r = {row[0]: row for row in rows}
    return ("- Porosity-reduction study (`table_4_2_insertion`, `fig_4_2_insertion`, `make ch4-porosity-study`): "
            + "; ".join(f"{row[0]} ({row[1]}): {row[8]} of {row[7]} attempts inserted, porosity {row[15]:.3f} -> "
                        f"{row[16]:.3f} ({row[17]:.3f} at the end of step 4, {STUDY_ROUNDS} round: {row[20]} balls, "
                        f"{row[19]} of them floaters), most rejections "
                        + max(zip([row[10 + j] for j in range(len(REASONS))], [lab for _, lab in REASONS]))[1]
                        + f" ({max(row[10 + j] for j in range(len(REASONS))):.0f} % of the attempts)"
                        for row in r.values())
            + f". Thesis: {THESIS['before_insertion']['porosity']} -> {THESIS_POROSITY:g}, "
            f"{THESIS['before_insertion']['n_balls']} -> {THESIS['after_insertion']['n_balls']} balls.")


LOWEST_SAMPLES = [("before insertion", "genesis", "triaxial_10"),
                  (f"the chapter's step 4 (target {scenes.REDUCTION['target_porosity']:g}, directions "
                   f"{scenes.REDUCTION.get('directions', 'eq_4_3')})", "genesis_reduced", "triaxial_10_reduced"),
                  (f"{scenes.POROSITY_LOWEST}: {VARIANTS[scenes.POROSITY_LOWEST][0]}", scenes.LOWEST_GENESIS,
                   scenes.LOWEST_TRIAXIAL)]
LOWEST_HEADER = ["sample", "genesis", "balls", "floaters left", "porosity", "peak [MPa]", "peak change [%]",
                 "E [GPa]", "nu", "wall time of the test [s]", "bonds", "mean min(R_a, R_b) of a bond [mm]",
                 "bonds with a ball under R_min [%]", "cracks at the end"]


def bond_sizes(test):
    """The bonds a test installs on its sample (its first snapshot): their number, the mean of the smaller
    radius of their two balls (the bond radius over its multiplier), the share with a ball under the genesis'
    R_min (an inserted ball), and the cracks of the whole test."""
    run = Run(test)
    snap = run.snapshot(0)
    r, pairs = snap["radius"], snap["bonds"]["balls"]
    smaller = np.minimum(r[pairs[:, 0]], r[pairs[:, 1]])
    return [len(pairs), 1e3 * smaller.mean(), 100.0 * np.mean(smaller < RMIN * (1 - 1e-9)), len(run.cracks)]


def lowest(size, rundir, figdir, radius):
    """The 10 MPa triaxial test on scenes.LOWEST_GENESIS beside the chapter's tests before and after its own
    step 4 (specimen radius `radius`), where all have run (else None): its rows."""
    rundir = pathlib.Path(rundir)
    if not all((rundir / f"{t}.done").exists() for _, _, t in LOWEST_SAMPLES):
        return None
    rows, curves = [], []
    for label, gen, test in LOWEST_SAMPLES:
        g, t = runs.genesis_attributes(rundir / f"{gen}.h5"), Compression(rundir / f"{test}.h5", radius)
        peak0 = rows[0][5] if rows else t.res.peak_stress / 1e6
        rows.append([label, gen, int(g["balls"]), int(g.get("floaters_final", 0)), g["porosity"], t.res.peak_stress / 1e6,
                     100.0 * (t.res.peak_stress / 1e6 / peak0 - 1.0), t.res.E / 1e9, t.res.nu,
                     runs.run_info(t.path).wall_seconds] + bond_sizes(t.path))
        curves.append((f"{label}: porosity {g['porosity']:.3f}, {int(g['balls'])} balls", t))
    a, b = THESIS["before_insertion"], THESIS["after_insertion"]
    thesis_change = 100.0 * (float(b["peak_stress_MPa"]) / float(a["peak_stress_MPa"]) - 1.0)
    write_table(figdir, "table_4_2_lowest", LOWEST_HEADER, rows,
                f"Porosity reduction (thesis 4.4): the 10 MPa peak on the {scenes.POROSITY_LOWEST} sample, at SIZE={size}",
                [f"The last sample is the study's {scenes.POROSITY_LOWEST} variant (eq 4.3's directions, as the study's) "
                 f"with the chapter's {scenes.REDUCTION['max_iterations']} floater rounds; peak change against the test "
                 "before insertion. Bonds: those the test installs where balls touch; a bond's radius is its multiplier "
                 "times min(R_a, R_b); R_min is the genesis' (an inserted ball is smaller). "
                 f"Thesis: porosity {a['porosity']} -> {b['porosity']}, peak {float(a['peak_stress_MPa']):g} -> "
                 f"{float(b['peak_stress_MPa']):g} MPa ({thesis_change:+.1f} %), on an older parameter set."])
    fig, ax = plt.subplots(figsize=(7, 4.6), constrained_layout=True)
    for (label, t), c in zip(curves, ("black", "blue", "vermillion")):
        ax.plot(t.strain * 100, t.stress / 1e6, color=plots.PALETTE[c], label=label)
    ax.set_xlabel("axial strain [%] (from the start of axial loading)")
    ax.set_ylabel(r"axial stress $\sigma_1$ [MPa]")
    ax.legend(fontsize=8, loc="lower right")
    ax.set_title(f"10 MPa triaxial test at three porosities (SIZE={size}; thesis peak change {thesis_change:+.1f} %)",
                 fontsize=10)
    fig.savefig(figdir / "fig_4_2_lowest.png", dpi=150)
    plt.close(fig)
    return rows


def lowest_line(rows, study):
    """The README's line on `lowest`, with the study's rows (`write`) where they are made: which variant
    ended step 4 lowest at this size."""
    if rows is None:
        return (f"- The 10 MPa peak on the study's {scenes.POROSITY_LOWEST} sample: `make ch4-porosity-study` (not every "
                "run done at this size) writes `table_4_2_lowest` and `fig_4_2_lowest`.")
    a, b = THESIS["before_insertion"], THESIS["after_insertion"]
    low = min(study, key=lambda r: r[17])[0] if study else None
    which = ("" if low is None else f", the study's lowest porosity at the end of step 4 at this size" if
             low == scenes.POROSITY_LOWEST else f"; the study's lowest at this size is {low}")
    return (f"- The 10 MPa peak on the study's {scenes.POROSITY_LOWEST} sample (`table_4_2_lowest`, `fig_4_2_lowest`{which}): "
            + "; ".join(f"{r[0]}: porosity {r[4]:.4f}, {r[2]} balls ({r[3]} floaters), peak {r[5]:.1f} MPa"
                        + (f" ({r[6]:+.1f} %)" if i else "") + f", E {r[7]:.1f} GPa, nu {r[8]:.3f}, {r[10]} bonds of mean "
                        f"min(R_a, R_b) {r[11]:.3f} mm ({r[12]:.0f} % with a ball under R_min), {r[13]} cracks"
                        for i, r in enumerate(rows))
            + f". Thesis: porosity {a['porosity']} -> {b['porosity']}, peak {float(a['peak_stress_MPa']):g} -> "
            f"{float(b['peak_stress_MPa']):g} MPa.")
