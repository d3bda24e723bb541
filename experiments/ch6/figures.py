"""Chapter 6 tables and figures (thesis 6.1 joint calibration by direct shear, 6.2 jointed uniaxial tests, 6.3
the energy budget of a sliding joint, in experiments/ch6/energy_budget.py) from the runs of one size.

Usage: python -m experiments.ch6.figures SIZE RUNDIR FIGDIR. Tables as CSV and Markdown beside the thesis'
numbers (experiments/ch6/reference/), figures as PNG, FIGDIR/README.md summarising; each table and figure
is one function of the runs it uses.
"""
import pathlib
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from bpm_analysis import mohr, plots, runs, shear  # noqa: E402
from bpm_analysis.tables import rel, write_table  # noqa: E402

from experiments.ch5 import scenes as ch5  # noqa: E402
from experiments.ch6 import energy_budget, scenes  # noqa: E402
from experiments.ch6.scenes import SIZES, SLAB_THICKNESS, SMOOTH_MU, SNAPSHOT_STRESS_MPA, shear_name  # noqa: E402
from experiments.common import report  # noqa: E402
from experiments.common.compression import Compression  # noqa: E402

NUMBERS = report.numbers("ch6")
JOINTS = {"cut": "bonds crossing the plane removed",
          "slab": f"{SLAB_THICKNESS * 1e3:g} mm unbonded slab",
          "smooth": f"smooth joint, μ_j = {SMOOTH_MU:g} (not in the thesis)"}
TITLES = {**JOINTS, "smooth": f"smooth joint, $\\mu_j$ = {SMOOTH_MU:g} (not in the thesis)"}  # JOINTS in math text
THESIS_FIT = {"cut": (NUMBERS["shear_thin_mu_s"], NUMBERS["shear_thin_S0"] * 1e6),
              "slab": (NUMBERS["shear_thick_mu_s"], NUMBERS["shear_thick_S0"] * 1e6),
              "smooth": (SMOOTH_MU, 0.0)}
TRANSMITTED_NOTE = ("Shear stress is the panel's force over the area the slabs share (the thesis' measure); the "
                    "transmitted shear stress is the lower slab's push on its end walls over the same area, the force "
                    "the joint passes on; the drag is the plateaus' difference, what the upper slab's local damping "
                    "(and inertia) adds to the panel's force (bpm_analysis.shear).")
COLOURS = {"cut": plots.PALETTE["vermillion"], "slab": plots.PALETTE["blue"], "smooth": plots.PALETTE["green"]}


def curve(path):
    """A direct-shear run's curve and its result."""
    c = shear.read_curve(path)
    return c, shear.analyse(c)


def results(h5, size):
    """{(joint, sigma_n MPa): (curve, result)} of every production-speed test."""
    return {(kind, s): curve(h5(name)) for name, kind, s, half in scenes.shear_runs(size) if not half and kind in JOINTS}


def of(res, kind):
    """{sigma_n MPa: result} of one joint's tests."""
    return {s: r for (k, s), (_, r) in res.items() if k == kind}


def table_shear(res, figdir):
    """One row per test: peak and sliding strength, as the panel and as the joint meets them, the kind of sliding,
    cracks, dilation, sigma_n held."""
    rows = [[kind, s, r.normal_stress / 1e6, 100 * r.normal_stress_spread, 100 * r.normal_stress_held, r.peak / 1e6,
             100 * r.peak_strain,
             r.peak / r.normal_stress, r.plateau / 1e6, r.plateau / r.normal_stress, r.transmitted_peak / 1e6,
             r.transmitted_plateau / 1e6, r.drag / 1e6, r.drops, r.kind, r.cracks,
             r.dilation * 1e6, r.dilatancy, r.friction_less_dilatancy] for (kind, s), (_, r) in res.items()]
    write_table(figdir, "table_direct_shear",
                ["joint", "sigma_n target [MPa]", "sigma_n held [MPa]", "max |dev| [%]", "rows within 1 % [%]",
                 "peak tau [MPa]",
                 "wall strain at peak [%]", "tau_peak/sigma_n", "plateau tau [MPa]", "tau_plateau/sigma_n",
                 "transmitted peak [MPa]", "transmitted plateau [MPa]", "drag of the upper slab [MPa]",
                 "stress drops", "kind", "cracks", "dilation [um]", "dh/dx on the plateau",
                 "transmitted plateau / sigma_n - dh/dx"], rows,
                "Direct shear tests (thesis 6.1): peak and plateau (mean over the last third of the travel) shear stress",
                [kind_rule(), TRANSMITTED_NOTE, DILATANCY_NOTE])
    return rows


LONG_SMOOTHING = 0.05e-3  # running mean of fig_long_travel over this panel travel [m]
DILATANCY_NOTE = ("dh/dx: the slabs' opening over the panel's travel on the plateau (least squares); the joint spends "
                  "sigma_n dh/dx of its shear stress lifting the normal load, and the rest, transmitted plateau / "
                  "sigma_n - dh/dx, is dissipated (docs/physics.md 9.2).")


def dilatancy_line(res):
    """How much of the plateau's friction is work against the normal stress, per joint."""
    out = []
    for kind in ("cut", "slab"):
        rs = sorted(of(res, kind).items())
        (s_lo, lo), (s_hi, hi) = rs[0], rs[-1]
        out.append(f"{JOINTS[kind]}: transmitted plateau {lo.transmitted_plateau / lo.normal_stress:.2f} sigma_n at "
                   f"{s_lo:g} MPa, of which dh/dx {lo.dilatancy:.2f}, leaving {lo.friction_less_dilatancy:.2f}; "
                   f"{hi.transmitted_plateau / hi.normal_stress:.2f} at {s_hi:g} MPa, of which {hi.dilatancy:.2f}, "
                   f"leaving {hi.friction_less_dilatancy:.2f}")
    smooth = of(res, "smooth").values()
    dh = [unsigned_zero(r.dilatancy, 3) for r in smooth]
    rest = [r.friction_less_dilatancy for r in smooth]
    check = (f"the smooth joint, which cannot climb, the check: dh/dx {min(dh):+.3f} to {max(dh):+.3f}, leaving "
             f"{min(rest):.3f} to {max(rest):.3f} against its mu_j {SMOOTH_MU:g}")
    return ("- Dilatancy, the part of the plateau's friction spent lifting the normal load as the slabs open "
            "(docs/physics.md 9.2): " + "; ".join(out + [check]) + " (`table_direct_shear`).")


def kind_rule():
    return (f"Kind of sliding, read on the transmitted shear stress (the joint's, without the upper slab's ringing): "
            f"still rising where the stress grows by more than {100 * shear.DROP_FRACTION:g} % of the "
            f"peak over the last third of the travel (least-squares trend); else stick-slip with at least "
            f"{shear.STICK_SLIP_DROPS} stress drops of at least {100 * shear.DROP_FRACTION:g} % of the peak (on the "
            f"running mean over {100 * shear.SMOOTHING_STRAIN:g} % of wall strain, which removes the sliding slab's "
            f"elastic ringing); else strain softening where the plateau is below {100 * shear.SOFTENING_RATIO:g} % of "
            "the peak; else stable sliding.")


def coulomb(res, figdir):
    """Coulomb fits (thesis eq 2.25) of peak and plateau shear stress against normal stress, per joint, of the panel's
    stress and of the transmitted one: {joint: (peak, plateau, transmitted peak, transmitted plateau)}."""
    fits, rows = {}, []
    for kind in JOINTS:
        rs = of(res, kind).values()
        sn = [r.normal_stress for r in rs]
        fit = tuple(shear.coulomb_fit(sn, [getattr(r, q) for r in rs])
                    for q in ("peak", "plateau", "transmitted_peak", "transmitted_plateau"))
        fits[kind] = fit
        peak, dyn, t_peak, t_dyn = fit
        mu_t, S0_t = THESIS_FIT[kind]
        rows.append([kind, peak.mu, mu_t, rel(peak.mu, mu_t), peak.S0 / 1e6, S0_t / 1e6, rel(peak.S0, S0_t) if S0_t else
                     float("nan"), peak.r2, dyn.mu, dyn.S0 / 1e6, dyn.r2, t_peak.mu, t_peak.S0 / 1e6, t_dyn.mu,
                     t_dyn.S0 / 1e6])
    write_table(figdir, "table_coulomb", ["joint", "mu_s (peak)", "thesis mu_s", "rel. diff", "S0 [MPa]",
                                          "thesis S0 [MPa]", "rel. diff", "r2", "mu_d (plateau)", "S0_d [MPa]", "r2 (plateau)",
                                          "transmitted mu_s", "transmitted S0 [MPa]", "transmitted mu_d",
                                          "transmitted S0_d [MPa]"],
                rows, "Coulomb fits tau = S0 + mu sigma_n (thesis eq 2.25, Fig 6.6) of peak and plateau shear stress",
                ["The smooth joint's row has mu_j and zero cohesion, its input, in the thesis columns: the check of the test.",
                 TRANSMITTED_NOTE])
    return fits


def quasi_static(h5, size, figdir):
    """The tests at half the panel speed against the same at the production speed."""
    rows = []
    for kind, s in scenes.half_speed(size):
        a = shear.analyse(shear.read_curve(h5(shear_name(kind, s))))
        b = shear.analyse(shear.read_curve(h5(shear_name(kind, s, True))))
        rows.append([kind, s, a.peak / 1e6, b.peak / 1e6, 100 * rel(b.peak, a.peak), a.plateau / 1e6, b.plateau / 1e6,
                     100 * rel(b.plateau, a.plateau)])
    write_table(figdir, "table_quasi_static", ["joint", "sigma_n [MPa]", "peak tau [MPa]", "at half speed",
                                               "change [%]", "plateau tau [MPa]", "at half speed", "change [%]"],
                rows, "Quasi-static check: the panel at half speed (target: peak within 3 %)")
    return rows


def ringing(c):
    """Standard deviation of the panel's stress over its mean in the last third of the travel: the upper slab's ringing."""
    last = shear.tail_rows(c)
    return float(np.std(c.shear_stress[last]) / np.mean(c.shear_stress[last]))


def half_damping(h5, res, figdir):
    """The tests at half the damping against the same at the chapter's damping: the panel's excess over the transmitted
    stress (the drag, docs/physics.md 9.1) and the ringing, and the transmitted stress itself."""
    rows = []
    for name, kind, s in scenes.half_damping_runs():
        for path, (c, r) in ((h5(shear_name(kind, s)), res[kind, s]), (h5(name), curve(h5(name)))):
            alpha = runs.run_info(path).scene["material"]["damping"]
            rows.append([kind, s, alpha, r.plateau / 1e6, r.transmitted_plateau / 1e6,
                         r.drag / 1e6, r.transmitted_plateau / r.normal_stress,
                         100 * ringing(c)])
    write_table(figdir, "table_half_damping", ["joint", "sigma_n [MPa]", "damping", "plateau tau [MPa]",
                                               "transmitted plateau [MPa]", "drag [MPa]", "transmitted / sigma_n",
                                               "panel stress sd [%]"],
                rows, "The drag of local damping: the test at half the damping coefficient (docs/physics.md 9.1)",
                [TRANSMITTED_NOTE])
    return rows


def half_damping_line(rows):
    out = []
    for (kind, s, a0, _, _, d0, t0, sd0), (_, _, a1, _, _, d1, t1, sd1) in zip(rows[::2], rows[1::2]):
        out.append(f"{kind} at {s:g} MPa, drag {d0:.3f} MPa at damping {a0:g}, {d1:.3f} MPa at {a1:g}; panel "
                   f"stress sd {sd0:.1f} and {sd1:.1f} %; transmitted {t0:.4f} and {t1:.4f} sigma_n")
    return ("- The drag of local damping (docs/physics.md 9.1), tested at half the damping coefficient: " + "; ".join(out)
            + " (`table_half_damping`).")


def long_travel(h5, res, figdir):
    """The tests to scenes.LONG_TRAVEL beside the same tests to the chapter's travel: the transmitted tau / sigma_n and
    the opening rate where the chapter's tests end and over the last third of the long travel (docs/physics.md 9.2)."""
    rows, curves = [], {}
    for name, kind, s in scenes.long_runs():
        c, r = curve(h5(name))
        short_c, short = res[kind, s]
        curves[kind, s] = (c, short_c)
        mu_t, S0_t = THESIS_FIT[kind]
        rows.append([kind, s, 1e3 * short_c.wall_strain[-1] * short_c.length, short.transmitted_plateau / short.normal_stress,
                     short.dilatancy, 1e3 * c.wall_strain[-1] * c.length, r.transmitted_plateau / r.normal_stress,
                     r.dilatancy, r.friction_less_dilatancy, 1e6 * np.max(c.dilation),
                     1e3 * c.wall_strain[int(np.argmax(c.dilation))] * c.length, 1e6 * r.dilation, r.cracks,
                     *zone_out_of_box(h5(name), kind, c.length), mu_t + S0_t / (s * 1e6)])
    write_table(figdir, "table_long_travel",
                ["joint", "sigma_n [MPa]", "chapter's travel [mm]", "its transmitted plateau / sigma_n", "its dh/dx",
                 "long travel [mm]", "transmitted plateau / sigma_n", "dh/dx", "plateau / sigma_n - dh/dx",
                 "largest opening [um]", "at travel [mm]", "opening at the end [um]", "cracks",
                 "free zone balls out of the joint at the end", "free zone balls", "thesis' peak fit / sigma_n at sigma_n"], rows,
                "Direct shear to a long travel (docs/physics.md 9.2): plateau = mean over the last third of the travel",
                [TRANSMITTED_NOTE, DILATANCY_NOTE, "Free zone balls: those whose centre began within the unbonded "
                 "slab (the cut joint: within R_max of the plane) and that have no intact bond at the end; out of the "
                 "joint: their centre beyond the lower slab's ends, x = +-L/2, at the end."])
    fig_long_travel(curves, figdir)
    return rows


def zone_out_of_box(path, kind, length):
    """(free zone balls beyond the lower slab's ends, x = +-L/2, at the end; free zone balls) of a test with end
    snapshots. The zone is where the unbonded slab was (for the cut joint, within R_max of the plane) by where each
    ball began; free, a zone ball with no intact bond at the end, so that balls riding with a slab are left out."""
    with h5py.File(path, "r") as f:
        first, last = (f[f"snapshots/{k}"] for k in (min(f["snapshots"]), max(f["snapshots"])))
        z0, x1 = first["position"][:, 2], last["position"][:, 0]
        bonded = np.zeros(z0.size, bool)
        bonded[first["bonds/balls"][:][last["bonds/intact"][:].astype(bool)].ravel()] = True
    half = 0.5 * SLAB_THICKNESS if kind == "slab" else scenes.BOX_GAP
    zone = (np.abs(z0) < half) & ~bonded
    return int(np.count_nonzero(zone & (np.abs(x1) > 0.5 * length))), int(np.count_nonzero(zone))


def fig_long_travel(curves, figdir):
    """Transmitted tau / sigma_n and the slabs' opening against panel travel, the long test over the chapter's."""
    fig, axes = plt.subplots(1, len(curves), figsize=(5.2 * len(curves), 3.8), squeeze=False, layout="constrained")
    for ax, ((kind, s), (c, short)), letter in zip(axes.flat, curves.items(), "abcd"):
        mu_t, S0_t = THESIS_FIT[kind]
        window = LONG_SMOOTHING / c.length
        for cc, colour, lw, label in ((c, COLOURS[kind], 1.0, "to the long travel"),
                                      (short, "0.2", 0.8, "the chapter's test")):
            ax.plot(1e3 * cc.wall_strain * cc.length, shear.smoothed(cc, strain=window, tau=cc.transmitted / cc.normal_stress),
                    color=colour, lw=lw, label=f"transmitted $\\tau/\\sigma_n$, {label}")
        ax.axhline(mu_t + S0_t / (s * 1e6), color="k", ls="--", lw=0.8, label="thesis' peak fit at this $\\sigma_n$")
        ax.set_ylim(0, 1.5 * ax.get_ylim()[1])  # room for the legend above the curves
        ax.set_xlabel("panel travel [mm]")
        ax.set_ylabel("$\\tau/\\sigma_n$")
        ax.set_title(f"{letter}) {JOINTS[kind]}, $\\sigma_n$ = {s:g} MPa", fontsize=9)
        ax2 = ax.twinx()
        ax2.plot(1e3 * c.wall_strain * c.length, 1e6 * c.dilation, color="0.6", lw=0.8, label="opening (right axis)")
        lo, hi = ax2.get_ylim()
        ax2.set_ylim(lo, lo + 1.5 * (hi - lo))
        ax2.set_ylabel("opening [$\\mu$m]", color="0.4", fontsize=8)
        ax2.tick_params(labelsize=7, colors="0.4")
        ax.set_zorder(ax2.get_zorder() + 1)
        ax.patch.set_visible(False)
        handles, labels = ax.get_legend_handles_labels()
        h2, l2 = ax2.get_legend_handles_labels()
        ax.legend(handles + h2, labels + l2, loc="upper right", fontsize=7, ncol=2)
    fig.suptitle(f"Direct shear to {1e3 * scenes.LONG_TRAVEL:g} mm of travel: the friction once the joint zone has opened "
                 f"(running mean over {1e3 * LONG_SMOOTHING:g} mm)", fontsize=10)
    fig.savefig(figdir / "fig_long_travel.png", dpi=130)
    plt.close(fig)


def long_travel_line(rows):
    out = []
    for kind, s, d0, t0, _, d1, t1, dh1, less1, top, at, end, cracks, out_box, zone, thesis in rows:
        out.append(f"{JOINTS[kind]} at {s:g} MPa, transmitted plateau {t0:.2f} sigma_n over the last third of "
                   f"{d0:.2f} mm, {t1:.2f} over the last third of {d1:.2f} mm (dh/dx there {dh1:+.2f}, leaving {less1:.2f}); "
                   f"the zone opened by at most {top:.0f} um, at {at:.2f} mm, and ended at {end:.0f} um, with {cracks} "
                   f"cracks, and {out_box} of the zone's {zone} free balls out of the joint; the thesis' peak fit gives "
                   f"{thesis:.3f} here")
    return ("- Long travel (`table_long_travel`, `fig_long_travel`; docs/physics.md 9.2): " + "; ".join(out) + ".")


def thickness(h5, size, res, figdir):
    """Friction against the thickness of the unbonded zone: cut (none), slab, wide, at the wide joint's stresses."""
    rows = []
    for s in scenes.WIDE_STRESSES_MPA[size]:
        wide = shear.analyse(shear.read_curve(h5(shear_name("wide", s))))
        for kind, t, r in (("cut", 0.0, of(res, "cut").get(s)), ("slab", SLAB_THICKNESS, of(res, "slab").get(s)),
                           ("wide", scenes.WIDE_FACTOR * SLAB_THICKNESS, wide)):
            if r is not None:
                rows.append([s, kind, 1e3 * t, r.peak / r.normal_stress, r.plateau / r.normal_stress, r.cracks,
                             r.dilation * 1e6, r.kind])
    write_table(figdir, "table_thickness", ["sigma_n [MPa]", "joint", "unbonded thickness [mm]", "tau_peak/sigma_n",
                                            "tau_plateau/sigma_n", "cracks", "dilation [um]", "kind"], rows,
                "Friction against the thickness of the unbonded zone (thesis 6.1: 'inversely proportional')")
    return rows


def thickness_line(rows):
    by = {}
    for s, kind, t, peak, plateau, *_ in rows:
        by.setdefault(s, []).append(f"{t:g} mm {peak:.2f} ({plateau:.2f})")
    return ("- Thickness of the unbonded zone against friction, tau_peak/sigma_n (plateau): " +
            "; ".join(f"at {s:g} MPa " + ", ".join(v) for s, v in by.items()) +
            " (thesis 6.1 concludes that friction falls as the zone thickens; `table_thickness`).")


def fig_curves(res, kind, stem, title, figdir):
    """Shear stress (and dilation) against wall strain, one panel per normal stress."""
    stresses = sorted(of(res, kind))
    n = len(stresses)
    cols = n if n <= 3 else 2 if n == 4 else 3 if n <= 6 else 4
    rows = int(np.ceil(n / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(3.6 * cols, 2.9 * rows + 0.4), sharex=True, squeeze=False,
                             layout="constrained")
    for i, (ax, s, letter) in enumerate(zip(axes.flat, stresses, "abcdefgh")):
        c, r = res[kind, s]
        ax.plot(100 * c.wall_strain, c.shear_stress / 1e6, color=COLOURS[kind], lw=1, label="shear stress (panel)")
        ax.plot(100 * c.wall_strain, shear.smoothed(c, tau=c.transmitted) / 1e6, color="0.2", lw=0.7,
                label="transmitted (lower slab), running mean")
        ax.axhline(r.plateau / 1e6, color="0.5", ls=":", lw=0.6, zorder=1, label="plateau (mean of the last third)")
        ax.plot(100 * r.peak_strain, r.peak / 1e6, "k.", ms=5, label="peak")
        ax.set_title(f"{letter}) $\\sigma_n$ = {s:g} MPa: {r.kind}", fontsize=9)
        ax.set_ylim(bottom=0)
        ax2 = ax.twinx()
        ax2.plot(100 * c.wall_strain, c.dilation * 1e6, color="0.6", lw=0.8)
        ax2.tick_params(labelsize=7, colors="0.4")
        ax.set_zorder(ax2.get_zorder() + 1)  # the shear stress in front of the dilation
        ax.patch.set_visible(False)
        if i % cols == cols - 1 or i == n - 1:  # the last panel of each row
            ax2.set_ylabel("dilation [$\\mu$m]", color="0.4", fontsize=8)
        if i % cols == 0:
            ax.set_ylabel("shear stress [MPa]")
        if i + cols >= n:  # no panel below
            ax.xaxis.set_tick_params(labelbottom=True)
            ax.set_xlabel("wall strain [%]")
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    handles, labels = axes[0, 0].get_legend_handles_labels()
    handles.insert(1, plt.Line2D([], [], color="0.6", lw=0.8))
    labels.insert(1, "dilation (right axis)")
    fig.legend(handles, labels, loc="outside lower center", ncol=4, fontsize=8)
    fig.suptitle(title, fontsize=10)
    fig.savefig(figdir / f"{stem}.png", dpi=130)
    plt.close(fig)


def fig_6_6(res, fits, figdir):
    """Peak (filled) and plateau (open) shear stress against normal stress with their Coulomb lines, the
    transmitted peaks (crosses) with theirs, and the thesis' lines (dashed)."""
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.8), sharey=True)
    for ax, kind, letter in zip(axes, JOINTS, "abc"):
        pts = [(r.normal_stress, r.peak, r.plateau, r.transmitted_peak) for r in of(res, kind).values()]
        sn, pk, pl, tpk = (np.array(v) / 1e6 for v in zip(*pts))
        x = np.linspace(0, 1.05 * sn.max(), 50)
        peak, dyn, t_peak, _ = fits[kind]
        c = COLOURS[kind]
        y_pk, y_pl = peak.S0 / 1e6 + peak.mu * x, dyn.S0 / 1e6 + dyn.mu * x
        # wide pale peak line, plateau squares larger than the peak dots: both show where they coincide (smooth joint)
        ax.plot(sn, pk, "o", color=c, ms=5, label="peak")
        ax.plot(x, y_pk, "-", color=c, lw=3, alpha=0.35,
                label=f"$\\mu_s$ = {peak.mu:.2f}, $S_0$ = {peak.S0 / 1e6:.2f} MPa")
        ax.plot(sn, pl, "s", mfc="none", color=c, ms=9, label="plateau")
        on = " (on the peak line)" if np.max(np.abs(y_pl - y_pk)) < 0.03 * y_pk.max() else ""
        ax.plot(x, y_pl, ":", color=c, lw=1.2, label=f"$\\mu_d$ = {dyn.mu:.2f}, $S_0$ = {dyn.S0 / 1e6:.2f} MPa{on}")
        ax.plot(sn, tpk, "x", color="0.25", ms=6, label="transmitted peak (lower slab's reaction)")
        ax.plot(x, t_peak.S0 / 1e6 + t_peak.mu * x, "-", color="0.25", lw=0.7,
                label=f"$\\mu_s$ = {t_peak.mu:.3f}, $S_0$ = {t_peak.S0 / 1e6:.2f} MPa")
        mu_t, S0_t = THESIS_FIT[kind]
        ax.plot(x, S0_t / 1e6 + mu_t * x, "k--", lw=1,
                label=("input" if kind == "smooth" else "thesis") + f": $\\mu$ = {mu_t:g}, $S_0$ = {S0_t / 1e6:g} MPa")
        ax.set_title(f"{letter}) {TITLES[kind]}", fontsize=9)
        ax.set_xlabel("normal stress [MPa]")
        ax.legend(fontsize=7, loc="upper left")
        ax.set_xlim(0, x[-1])
        ax.set_ylim(bottom=0)
    axes[0].set_ylabel("shear stress [MPa]")
    fig.tight_layout()
    fig.savefig(figdir / "fig_6_6_coulomb.png", dpi=130)
    plt.close(fig)


def displacement_field(path):
    """Ball positions of the last snapshot and their displacement since the first [m]."""
    with h5py.File(path, "r") as f:
        snaps = sorted(f["snapshots"])
        x0, x1 = f[f"snapshots/{snaps[0]}/position"][:], f[f"snapshots/{snaps[-1]}/position"][:]
        radius = f[f"snapshots/{snaps[-1]}/radius"][:]
    return x1, x1 - x0, radius


def fig_joint_zone(h5, g, figdir):
    """Where the slabs slide: a slice |y| < W/6 of the slab joint's test at SNAPSHOT_STRESS_MPA coloured by
    the balls' displacement along the shear, and the mean displacement against height for every joint."""
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 4), gridspec_kw={"width_ratios": [2.2, 1]})
    fields = {kind: displacement_field(h5(shear_name(kind, SNAPSHOT_STRESS_MPA))) for kind in JOINTS}
    x, u, radius = fields["slab"]
    keep = np.abs(x[:, 1]) < g["W"] / 6
    sc = ax.scatter(1e3 * x[keep, 0], 1e3 * x[keep, 2], s=(radius[keep] / radius.max() * 9) ** 2,
                    c=-1e6 * u[keep, 0], cmap="viridis", edgecolors="none")
    band = dict(color="0.5", alpha=0.2, lw=0)
    ax.axhspan(-0.5e3 * SLAB_THICKNESS, 0.5e3 * SLAB_THICKNESS, **band)
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm] (the panel pushes toward -x)")
    ax.set_ylabel("z [mm]")
    ax.set_title(f"a) slab joint, $\\sigma_n$ = {SNAPSHOT_STRESS_MPA:g} MPa, at the end: the balls with |y| < W/6 = "
                 f"{1e3 * g['W'] / 6:.2g} mm\n(W = {1e3 * g['W']:g} mm, the block's width; grey band: the unbonded slab)",
                 fontsize=9)
    fig.colorbar(sc, ax=ax, label="displacement along the shear [$\\mu$m]", shrink=0.8)
    edges = np.linspace(-g["H"] / 2, g["H"] / 2, 25)
    mid = 0.5 * (edges[1:] + edges[:-1])
    for kind, (x, u, _) in fields.items():
        which = np.digitize(x[:, 2], edges) - 1
        prof = [np.mean(-u[which == k, 0]) if np.any(which == k) else np.nan for k in range(len(mid))]
        bx.plot(1e6 * np.array(prof), 1e3 * mid, "o-", ms=3, color=COLOURS[kind], label=kind)
    bx.axhspan(-0.5e3 * SLAB_THICKNESS, 0.5e3 * SLAB_THICKNESS, **band,
               label=f"the slab joint's unbonded slab ({SLAB_THICKNESS * 1e3:g} mm)")
    bx.set_xlabel("mean displacement along the shear [$\\mu$m]")
    bx.set_ylabel("z [mm]")
    bx.set_title(f"b) profile across the joint, $\\sigma_n$ = {SNAPSHOT_STRESS_MPA:g} MPa", fontsize=9)
    bx.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(figdir / "fig_6_4_joint_zone.png", dpi=130)
    plt.close(fig)


def jointed(size, h5):
    """{beta: [LabResult per packing]} of the jointed uniaxial tests, and [LabResult] of the same packings'
    intact uniaxial tests (chapter 5's, damping 0.7)."""
    r = ch5.geometry(size)["radius"]
    out = {}
    for name, _, beta in scenes.jointed_runs(size):
        out.setdefault(beta, []).append(Compression(h5(name), r).res)
    intact = [Compression(scenes.RUNS / "ch5" / size / f"s52_ucs_{s}_a0.7.h5", r).res for s in scenes.JOINTED_SEEDS]
    return out, intact


def paired_ratio(rs, intact):
    """Each packing's jointed E over its intact E (the lists are in the order of scenes.JOINTED_SEEDS)."""
    return np.array([r.E / i.E for r, i in zip(rs, intact)])


def theory_E(beta_deg, E_m):
    """Eq 2.27 (clamped, physics.md 11.4) with the thesis' inputs and the intact modulus E_m [Pa]."""
    n = NUMBERS
    return mohr.sliding_crack_modulus(np.radians(beta_deg), E_m, n["theory_mu"], n["theory_L"], n["theory_b"],
                                      n["theory_c"])


def table_6_1(tests, intact, figdir):
    """Table 6.1: E and UCS by beta, mean and spread over the packings, beside the thesis and eq 2.27."""
    ref = {float(r["beta_deg"]): r for r in report.read_ref("ch6", "table_6_1.csv")}
    E_m = np.mean([r.E for r in intact])
    rows = []
    for beta, rs in sorted(tests.items()):
        E, ucs = np.array([r.E for r in rs]), np.array([r.peak_stress for r in rs])
        paired = paired_ratio(rs, intact)
        t = ref[float(beta)]
        tE, tC = report.si(t["E_GPa"], "GPa"), report.si(t["C0_MPa"], "MPa")
        rows.append([beta, E.mean() / 1e9, E.std(ddof=1) / 1e9, tE / 1e9, rel(E.mean(), tE), paired.mean(),
                     paired.std(ddof=1), float(theory_E(beta, E_m)) / E_m, tE / (NUMBERS["theory_E_m"] * 1e9),
                     ucs.mean() / 1e6, ucs.std(ddof=1) / 1e6, tC / 1e6, rel(ucs.mean(), tC)])
    Ei = np.array([r.E for r in intact])
    Ci = np.array([r.peak_stress for r in intact])
    write_table(figdir, "table_6_1", ["beta [deg]", "E [GPa]", "sd", "thesis E", "rel. diff", "E / E_intact (paired)",
                                      "sd", "eq 2.27 E / E_m", "thesis E / 39.0 GPa", "UCS [MPa]", "sd", "thesis C0",
                                      "rel. diff"], rows,
                f"Table 6.1: E and UCS of the jointed sample against beta (axis to joint normal), mean and sample sd over "
                f"{len(intact)} packings",
                [f"E_m = {E_m / 1e9:.2f} GPa (sd {Ei.std(ddof=1) / 1e9:.2f}) and UCS {Ci.mean() / 1e6:.1f} MPa (sd "
                 f"{Ci.std(ddof=1) / 1e6:.1f}): the same packings intact (chapter 5's uniaxial tests at damping 0.7); eq 2.27 "
                 "with the thesis' mu, L, b and c. E / E_intact (paired): each packing's jointed E over its own intact E, "
                 "which takes out the packing-to-packing spread of E."])
    return rows, E_m


def fig_6_7(tests, intact, E_m, figdir):
    """Fig 6.7: E against beta, each packing, the mean, the thesis' points and eq 2.27; and the UCS."""
    ref = report.read_ref("ch6", "table_6_1.csv")
    fig, (ax, rx, bx) = plt.subplots(1, 3, figsize=(15, 5), layout="constrained")
    b = np.linspace(0, 90, 181)
    rx.plot(b, 100 * theory_E(b, 1.0), "-", color=plots.PALETTE["blue"], label="eq 2.27")
    rx.plot([float(r["beta_deg"]) for r in ref], [100 * float(r["E_GPa"]) / NUMBERS["theory_E_m"] for r in ref], "s",
            color=plots.PALETTE["orange"], label="thesis, $E$ / 39.0 GPa")
    ax.plot(b, theory_E(b, E_m) / 1e9, "-", color=plots.PALETTE["blue"], label=f"eq 2.27, $E_m$ = {E_m / 1e9:.2f} GPa (ours)")
    ax.plot(b, theory_E(b, NUMBERS["theory_E_m"] * 1e9) / 1e9, ":", color=plots.PALETTE["blue"], label="eq 2.27, $E_m$ = 39.0 GPa (thesis)")
    ax.plot([float(r["beta_deg"]) for r in ref], [float(r["E_GPa"]) for r in ref], "s", color=plots.PALETTE["orange"],
            label="thesis (Table 6.1)")
    bx.plot([float(r["beta_deg"]) for r in ref], [float(r["C0_MPa"]) for r in ref], "s", color=plots.PALETTE["orange"],
            label="thesis (Table 6.1)")
    betas = sorted(tests)
    for k in range(len(tests[betas[0]])):
        lab = "each packing" if k == 0 else None
        ax.plot(betas, [tests[x][k].E / 1e9 for x in betas], ".", color="0.5", label=lab)
        bx.plot(betas, [tests[x][k].peak_stress / 1e6 for x in betas], ".", color="0.5", label=lab)
    ratios = {x: 100 * paired_ratio(tests[x], intact) for x in betas}
    for k in range(len(intact)):
        rx.plot(betas, [ratios[x][k] for x in betas], ".", color="0.5", label="each packing" if k == 0 else None)
    rx.errorbar(betas, [ratios[x].mean() for x in betas], [ratios[x].std(ddof=1) for x in betas], fmt="o-", color="k",
                capsize=3, label="mean ± sd (ours)")
    rx.set_ylabel(r"$E$ / $E_\mathrm{intact}$ [%]")
    rx.set_title(r"b) $E$ over the same packing's intact $E$", fontsize=9)
    ax.errorbar(betas, [np.mean([r.E for r in tests[x]]) / 1e9 for x in betas],
                [np.std([r.E for r in tests[x]], ddof=1) / 1e9 for x in betas], fmt="o-", color="k", capsize=3,
                label="mean ± sd (ours)")
    bx.errorbar(betas, [np.mean([r.peak_stress for r in tests[x]]) / 1e6 for x in betas],
                [np.std([r.peak_stress for r in tests[x]], ddof=1) / 1e6 for x in betas], fmt="o-", color="k", capsize=3,
                label="mean ± sd (ours)")
    ax.set_ylabel("Young's modulus $E$ [GPa]")
    bx.set_ylabel("UCS [MPa]")
    for a in (ax, rx, bx):
        a.set_xlabel(r"$\beta$, axis to joint normal [$^\circ$]")
        a.set_xticks(range(0, 91, 15))
        a.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.15), ncol=2)  # below: clear of the data
    ax.set_title("a) $E$ against the joint's angle", fontsize=9)
    bx.set_title("c) strength against the joint's angle", fontsize=9)
    fig.savefig(figdir / "fig_6_7_jointed.png", dpi=130)
    plt.close(fig)


def jointed_line(rows, E_m):
    sd = max(r[2] for r in rows)
    ratio = [r[5] for r in rows]
    sd_paired = max(r[6] for r in rows)
    lo, hi = rows[int(np.argmin(ratio))], rows[int(np.argmax(ratio))]
    ucs_lo = rows[int(np.argmin([r[9] for r in rows]))]
    return (f"- Table 6.1: the packings' E differ by a sd of up to {sd:.2f} GPa ({100 * sd / E_m * 1e9:.1f} % of E_m "
            f"{E_m / 1e9:.2f} GPa), more than eq 2.27's largest effect ({100 * (1 - min(r[7] for r in rows)):.1f} %) and the "
            f"thesis' whole range (1.8 %); taken packing by packing, E over the same packing's intact E runs from "
            f"{100 * lo[5]:.1f} % (beta {lo[0]:g}) to {100 * hi[5]:.1f} % (beta {hi[0]:g}) with a sd of up to "
            f"{100 * sd_paired:.1f} %, so differences across beta smaller than about {200 * sd_paired:.1f} % of E are "
            f"not resolved. The lowest mean UCS is {ucs_lo[9]:.0f} MPa at beta {ucs_lo[0]:g} (thesis: 158 MPa at 45 deg), "
            f"with a sd of {ucs_lo[10]:.0f} MPa.")


def unsigned_zero(x, digits):
    """x rounded to `digits` decimals, a value that rounds to zero without a minus sign (+ 0.0 turns -0.0 into 0.0)."""
    return round(x, digits) + 0.0


def s0_mpa(x, digits=2):
    """A Coulomb fit's cohesion x [Pa] in MPa to `digits` decimals (unsigned_zero)."""
    return f"{unsigned_zero(x / 1e6, digits):.{digits}f}"


def fit_line(kind, fit):
    mu_t, S0_t = THESIS_FIT[kind]
    peak, dyn, t_peak, t_dyn = fit
    theirs = (f"input mu_j {mu_t:g}, no cohesion" if kind == "smooth" else
              f"thesis mu_s {mu_t:g}, S0 {S0_t / 1e6:g} MPa")
    return (f"- **{JOINTS[kind]}**: peak mu_s {peak.mu:.3f}, S0 {s0_mpa(peak.S0)} MPa (r2 {peak.r2:.3f}; {theirs}, "
            f"mu {100 * rel(peak.mu, mu_t):+.0f} %); plateau mu_d {dyn.mu:.3f}, S0 {s0_mpa(dyn.S0)} MPa; transmitted "
            f"across the joint: peak mu_s {t_peak.mu:.3f}, S0 {s0_mpa(t_peak.S0)} MPa, plateau mu_d {t_dyn.mu:.3f}, "
            f"S0 {s0_mpa(t_dyn.S0)} MPa." + ("" if kind == "smooth" else
            " Why the peaks are higher than the thesis': the dilatancy and long-travel lines below (docs/physics.md 9.2)."))


def smooth_check_line(res, fits):
    """The check of the test (issue: mu_j and zero cohesion within 5 %) on the transmitted shear stress, the joint's own;
    the panel's fit beside it, with the drag that lifts it."""
    peak, _, t_peak, _ = fits["smooth"]
    rs = of(res, "smooth").values()
    tau_max = max(r.transmitted_peak for r in rs)
    ok = abs(t_peak.mu / SMOOTH_MU - 1) <= 0.05 and abs(t_peak.S0) <= 0.05 * tau_max
    drag = [r.drag / 1e6 for r in rs]
    return (f"- Check of the test: the smooth joint's fit of the transmitted peaks gives mu {t_peak.mu:.4f} against its "
            f"input {SMOOTH_MU:g} ({100 * rel(t_peak.mu, SMOOTH_MU):+.1f} %) and S0 {t_peak.S0 / 1e6:.3f} MPa, "
            f"{100 * t_peak.S0 / tau_max:+.1f} % of the largest: {'within' if ok else 'NOT within'} the 5 % asked. The "
            f"panel's peaks fit mu {peak.mu:.3f} and S0 {peak.S0 / 1e6:.2f} MPa: on the plateaus the panel meets "
            f"{min(drag):.2f} to {max(drag):.2f} MPa more than the joint passes on, the drag of the upper slab's local "
            "damping (docs/physics.md 9.1; `table_direct_shear`).")


def cracks_line(res):
    slab = of(res, "slab")
    return (f"- Cracks of the {SLAB_THICKNESS * 1e3:g} mm slab joint: {sum(r.cracks for r in slab.values())} over its "
            f"{len(slab)} tests ({', '.join(f'{r.cracks} at {s:g}' for s, r in sorted(slab.items()))} MPa); "
            f"thesis: {NUMBERS['shear_thick_bond_breakages']:g} (whether per test or for the series is not stated).")


def kinds_line(res):
    out = []
    for kind in JOINTS:
        ks = [f"{s:g}: {r.kind} ({r.drops} drops)" for s, r in sorted(of(res, kind).items())]
        out.append(f"{kind}: " + "; ".join(ks))
    return "- Kind of sliding by normal stress [MPa]: " + ". ".join(out) + ". " + kind_rule()


def servo_line(res):
    worst = max(res.values(), key=lambda cr: cr[1].normal_stress_spread)[1]
    held = min(r.normal_stress_held for _, r in res.values())
    within = sum(r.normal_stress_spread <= 0.01 for _, r in res.values())
    return (f"- Normal stress: within 1 % of its mean for the whole of {within} of the {len(res)} tests, and for at least "
            f"{100 * held:.1f} % of the history rows of every test while shearing; the largest excursion "
            f"{100 * worst.normal_stress_spread:.1f} % (during a slip, when the slabs move faster than the servo can follow; "
            "`table_direct_shear`, column max |dev|).")


def quasi_static_line(qs):
    return "- Quasi-static check (panel at half speed): " + "; ".join(
        f"{k} at {s:g} MPa, peak {d:+.1f} %, plateau {p:+.1f} %" for k, s, _, _, d, _, _, p in qs) + \
        f" (target: peak within 3 %: {'met' if all(abs(r[4]) < 3 for r in qs) else 'NOT met'})."


def block_line(size, gen, g):
    return (f"- Block: {g['L'] * 1e3:g} x {g['W'] * 1e3:g} x {g['H'] * 1e3:g} mm (L x W x H, sheared along L; "
            f"`experiments/ch6/scenes.py` gives the reasons), {int(gen['balls'])} balls, porosity {gen['porosity']:.3f}, "
            f"chapter 4's Table 4.3 genesis and its SIZE={size} calibration (`runs/ch4/{size}/calibration.json`); "
            f"panel at {g['panel_speed']:g} m/s to a wall strain of {100 * g['travel']:g} %; the panel and the lower slab's "
            f"end walls stop {scenes.BOX_GAP * 1e3:g} mm (R_max) short of the joint plane, the box's gap.")


def main(size, rundir, figdir):
    plots.use_style()
    rundir, figdir = pathlib.Path(rundir), pathlib.Path(figdir)
    figdir.mkdir(parents=True, exist_ok=True)
    g = SIZES[size]
    h5 = lambda name: rundir / f"{name}.h5"  # noqa: E731
    res = results(h5, size)
    table_shear(res, figdir)
    fits = coulomb(res, figdir)
    qs = quasi_static(h5, size, figdir)
    th = thickness(h5, size, res, figdir)
    hd = half_damping(h5, res, figdir)
    lt = long_travel(h5, res, figdir)
    for kind, stem in (("cut", "fig_6_3_cut"), ("slab", "fig_6_5_slab"), ("smooth", "fig_smooth_joint")):
        fig_curves(res, kind, stem, "Shear stress against wall strain, " + TITLES[kind], figdir)
    fig_6_6(res, fits, figdir)
    fig_joint_zone(h5, g, figdir)
    tests, intact = jointed(size, h5)
    t61, E_m = table_6_1(tests, intact, figdir)
    fig_6_7(tests, intact, E_m, figdir)
    tri = energy_budget.read_tests(h5, size)
    ons, onset_theory = energy_budget.onsets(tri), energy_budget.theory(fits)
    budget = energy_budget.table_6_3_budget(tri, figdir)
    slip = energy_budget.table_6_3_slip(tri, ons, onset_theory, figdir)
    slip_events = energy_budget.table_6_3_slip_events(tri, figdir)
    energy_budget.fig_6_8(tri, figdir)
    energy_budget.fig_6_9(tri, ons, onset_theory, figdir)
    gen = runs.genesis_attributes(h5("genesis_block"))
    files = {n: h5(n) for n in scenes.run_names(size)}
    inputs = {"table_direct_shear, table_coulomb, fig_6_3, fig_6_5, fig_6_6, fig_6_4, fig_smooth_joint":
              [h5(n) for n, *_ in scenes.shear_runs(size)],
              "table_half_damping": [h5(n) for n, *_ in scenes.half_damping_runs()],
              "table_long_travel, fig_long_travel": [h5(n) for n, *_ in scenes.long_runs()],
              "table_6_1, fig_6_7": [h5(n) for n, *_ in scenes.jointed_runs(size)],
              "table_6_3_slip, table_6_3_budget, table_6_3_slip_events, fig_6_8, fig_6_9":
              [h5(n) for n in scenes.triaxial_runs()]}
    lines = [f"# Chapter 6 reproduction (6.1-6.3: joints, direct shear, the energy budget of sliding), SIZE={size}", "",
             f"Generated by `make ch6 SIZE={size}` from the runs in `{rundir}`; thesis values from "
             "`experiments/ch6/reference/`.", "",
             block_line(size, gen, g),
             *(fit_line(k, fits[k]) for k in JOINTS), smooth_check_line(res, fits), half_damping_line(hd), cracks_line(res),
             dilatancy_line(res), long_travel_line(lt), kinds_line(res), servo_line(res), quasi_static_line(qs),
             thickness_line(th), jointed_line(t61, E_m),
             *energy_budget.readme_lines(tri, budget, slip, ons, onset_theory, slip_events), "",
             "Method: shear stress = panel force / the area the slabs share, W (L - d); transmitted shear stress = the "
             "lower slab's force on its end walls / the same area; wall strain = panel travel d / L "
             "(the thesis' definition); peak = largest value of the shear stress's running mean over "
             f"{100 * shear.SMOOTHING_STRAIN:g} % of wall strain (the sliding slab's elastic ringing removed, as for the "
             "drops); plateau = mean over the last third of the travel; "
             "dilation = change of the top-bottom wall distance from the start of shearing. Table 6.1: chapter 5's uniaxial "
             "test of packings S7, S8, S9 with a disc of unbonded contacts (the slab joint) through the centre, radius "
             "2.5 mm x r / 5 mm, E and UCS as in chapter 4. 6.3: " + energy_budget.method_line(size), "",
             *report.commits_note(inputs),
             report.wall_time_line("Wall time of each run (s, from its run file; on a 2-core machine, on one or two threads, most runs beside another)", files),
             report.memory_line("Peak memory of the 6.3 tests (the process that finished each)",
                                {n: h5(n) for n in scenes.triaxial_runs()},
                                runs.ball_count(rundir / scenes.TRIAXIAL_63[size]["sample"])), "",
             "Files: " + ", ".join(sorted(p.name for p in figdir.iterdir() if p.suffix in (".csv", ".png"))) + "."]
    (figdir / "README.md").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit("usage: python -m experiments.ch6.figures SIZE RUNDIR FIGDIR")
    main(*sys.argv[1:])
