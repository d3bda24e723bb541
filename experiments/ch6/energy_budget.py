"""Section 6.3 (thesis Figs 6.8, 6.9): the energy budget of stable sliding on a joint, from the triaxial tests
H1 (intact), J1 (slab joint) and J1s (smooth joint) of one size; tables, figures and README lines for
experiments/ch6/figures.py.

Rules, each stated in the README:
- The thesis' boundary works (5 J, 2 J) belong to its ~73,000-ball sample; ours are compared at the same
  work per ball, W = W_thesis N / 73,000.
- Slip onset, two ways. (1) Where a jointed test leaves H1: the ratio of its differential stress to H1's at
  the same axial strain is averaged while H1's is BASE_MPA, and the test has left H1 at the first row after
  which that ratio stays more than DROP below the average up to the peak (a joint that is there from the
  start makes the sample a little softer at once; slip makes it softer still), within H1's elastic part (up to
  ELASTIC of its peak differential stress, before its own stress drops). (2) From the ledger: the
  first row of the loading branch at which SLIP_FRACTION of the joint zone's touching contacts slip.
- Rolling: over the loading branch up to the peak, the zone's rolling distance over its slip distance.
- Slip events (docs/physics.md 13.5): the geometric moment of the zone's slip is mu A D, A the joint disc's
  area, D the net slip (slip vectors summed over the zone's contacts and the whole test) over their mean
  number, mu = E / 2(1 + nu) of H1 (the rock about the joint); its seismic part is the same of the net fast
  slip (at slips), the aseismic part the rest. Beside them, the Hazzard-Young moments of the slip events summed.
"""
import matplotlib.pyplot as plt
import numpy as np
from bpm_analysis import ledger, mohr, plots, run, runs
from bpm_analysis.tables import rel, write_table

from experiments.ch6 import scenes
from experiments.common import report
from experiments.common.compression import Compression

NUMBERS = report.numbers("ch6")
LABELS = {"H1": "H1, intact", "J1": f"J1, {scenes.SLAB_THICKNESS * 1e3:g} mm unbonded slab",
          "J1s": f"J1s, smooth joint μ_j = {scenes.SMOOTH_MU:g}"}


def tex(label):
    """A label of LABELS or theory() in math text, for the figures (the tables keep the plain text)."""
    for plain, math in (("μ_j", "mu_j"), ("mu_j", "$\\mu_j$"), ("mu ", "$\\mu$ "), ("S0", "$S_0$")):
        label = label.replace(plain, math)
    return label


COLOURS = {"H1": plots.PALETTE["black"], "J1": plots.PALETTE["blue"], "J1s": plots.PALETTE["green"]}
BASE_MPA = (1.0, 5.0)
DROP = 0.005
SLIP_FRACTION = 0.10
ELASTIC = 0.5
THETA = np.radians(scenes.JOINT_ANGLE_63)


class Test:
    """One triaxial test of 6.3: its stress-strain curve, its ledger, its ball count and wall time."""

    def __init__(self, path, size):
        self.comp = Compression(path, scenes.TRIAXIAL_63[size]["radius"])
        self.e = ledger.read(path)
        info = runs.run_info(path)
        self.wall = info.wall_seconds
        sample = path.parent / info.scene["balls"]["file"]
        self.balls = runs.ball_count(sample)
        self.i0 = self.comp.i0
        self.ipk = self.i0 + int(np.argmax(self.comp.stress))

    @property
    def differential(self):  # sigma1 - sigma3 on the loading branch [Pa]
        return self.comp.stress - scenes.SIGMA3_63

    def at(self, w, values):
        """`values` (ledger rows) when the boundary work first reaches w [J]."""
        return ledger.at_work(self.e.boundary, values, w)

    def slip_events(self):
        """The run's slip-event catalogue (empty without [monitors.slip_events])."""
        r = run.Run(self.comp.path)
        try:
            return r.slip_events
        except KeyError:
            return None

    def work(self, w_thesis):
        """The thesis' boundary work w_thesis [J] of its 73,000 balls, per ball as many here [J]."""
        return w_thesis * self.balls / NUMBERS["H1_J1_n_particles"]


def read_tests(h5, size):
    return {n: Test(h5(f"triaxial_{n}"), size) for n in scenes.RUNS_63}


def onsets(tests):
    """{jointed test: (sigma1 where it leaves H1, sigma1 where SLIP_FRACTION of its zone's contacts slip)} [Pa]."""
    h1 = tests["H1"]
    out = {}
    for n, t in tests.items():
        # within H1's elastic part, up to half its peak (its own stress drops come later)
        ref = np.interp(t.comp.strain, h1.comp.strain, h1.differential)
        end = int(np.argmax(ref >= ELASTIC * h1.differential.max()))
        row, _ = ledger.departure(t.comp.strain, t.differential, h1.comp.strain, h1.differential,
                                  (BASE_MPA[0] * 1e6, BASE_MPA[1] * 1e6), DROP, end=end)
        left = t.comp.stress[row] if (n != "H1" and row is not None) else np.nan
        z = t.e.zone
        frac = z.slipping / np.maximum(z.contacts, 1)
        i = ledger.first_at_least(frac, SLIP_FRACTION, start=t.i0)
        out[n] = (left, t.comp.curve.axial_stress[i] if i is not None else np.nan)
    return out


def mpa(s1, peak):
    """A theoretical onset for the README [MPa], or why there is none; `peak`: H1's peak sigma1 [MPa]."""
    if not np.isfinite(s1):
        return "never (mu >= tan 45 deg)"
    return f"{s1 / 1e6:.2f} MPa" + (f", above H1's peak {peak:.1f} MPa: the rock fails first" if s1 / 1e6 > peak else "")


def departure_mpa(s1):
    """A measured departure from H1 for the README [MPa], or that the rule found none."""
    return f"{s1:.1f} MPa" if np.isfinite(s1) else "none found"


def theory(fits):
    """Axial stress at which 6.3's joint slips (physics.md 11.1-11.2): {label: sigma1 [Pa]}."""
    s3 = scenes.SIGMA3_63
    ours = fits["slab"][2]  # the transmitted peaks: the joint's own strength, without the shear box's drag
    S0_t, mu_t = NUMBERS["J1_joint_S0"], NUMBERS["J1_joint_mu"]
    return {f"J1 with the thesis' S0 {S0_t:.2f} MPa, mu {mu_t:g}": mohr.joint_slip_sigma1(s3, S0_t * 1e6, mu_t, THETA),
            f"J1 with our slab joint's fit (transmitted), S0 {ours.S0 / 1e6:.2f} MPa, mu {ours.mu:.3f}": mohr.joint_slip_sigma1(
                s3, ours.S0, ours.mu, THETA),
            f"J1s, mu_j {scenes.SMOOTH_MU:g}, no cohesion": mohr.joint_slip_sigma1(s3, 0.0, scenes.SMOOTH_MU, THETA)}


def zone_to_peak(t):
    """The zone's friction share of all friction, and its rolling over its slip, on the loading branch to the peak."""
    z, e = t.e.zone, t.e
    a, b = t.i0, t.ipk
    friction = e.friction[b] - e.friction[a]
    share = (z.friction[b] - z.friction[a]) / friction if friction > 0 else np.nan
    slip = z.slip[b] - z.slip[a]
    return share, (z.rolling[b] - z.rolling[a]) / slip if slip > 0 else np.inf


def table_6_3_budget(tests, figdir):
    """Friction and cracks at the thesis' boundary works (per ball), beside its numbers."""
    ref = {("H1", 5): NUMBERS["fig6.8_frictional_work_H1_at_5J"], ("J1", 5): NUMBERS["fig6.8_frictional_work_J1_at_5J"],
           ("H1", 2): NUMBERS["frictional_work_H1_at_2J"], ("J1", 2): NUMBERS["frictional_work_J1_at_2J"]}
    rows = []
    for n, t in tests.items():
        for w_t in (5, 2):
            w = t.work(w_t)
            f = t.at(w, t.e.friction)
            thesis = ref.get((n, w_t), np.nan)
            rows.append([n, w_t, w, f, 100 * f / w, 100 * thesis / w_t, rel(f / w, thesis / w_t),
                         t.at(w, t.e.zone.friction), t.at(w, t.e.cracks)])
    write_table(figdir, "table_6_3_budget",
                ["run", "thesis W [J]", "W here [J]", "friction [J]", "friction / W [%]", "thesis friction / W [%]",
                 "rel. diff", "of it, joint zone [J]", "cracks"], rows,
                "Friction and cracks at the thesis' boundary works of 6.3 (Fig 6.8), per ball as many here",
                [f"W here = thesis W x {tests['H1'].balls} balls / {NUMBERS['H1_J1_n_particles']:.0f} (the thesis' count); "
                 "NaN: the test failed before it."])
    return rows


def table_6_3_slip(tests, ons, th, figdir):
    """Each test's peak, where its joint started to slip (two ways), the zone's share of friction and its rolling."""
    rows = []
    for n, t in tests.items():
        share, roll = zone_to_peak(t)
        left, slipped = ons[n]
        rows.append([n, LABELS[n], t.balls, t.comp.res.E / 1e9, t.comp.res.peak_stress / 1e6, int(t.e.cracks[t.ipk]),
                     t.e.boundary[t.ipk], left / 1e6, slipped / 1e6, 100 * share, roll, t.wall])
    write_table(figdir, "table_6_3_slip",
                ["run", "sample", "balls", "E [GPa]", "peak sigma1 [MPa]", "cracks at peak", "W at peak [J]",
                 "sigma1 leaving H1 [MPa]", f"sigma1 at {100 * SLIP_FRACTION:g} % of zone contacts slipping [MPa]",
                 "zone share of friction to peak [%]", "zone rolling / slip to peak", "wall time [s]"], rows,
                f"Triaxial tests of 6.3 at sigma3 = {scenes.SIGMA3_63 / 1e6:g} MPa: peak, slip onset, the joint zone",
                ["Theory (sigma1 at which the joint's stresses reach Coulomb, physics.md 11.1): " +
                 "; ".join(f"{k}: {mpa(v, tests['H1'].comp.res.peak_stress / 1e6)}" for k, v in th.items()) + ".",
                 f"Leaving H1: the differential-stress ratio to H1 at equal strain falls for good more than {100 * DROP:g} % "
                 f"below its mean while H1 is at {BASE_MPA[0]:g}-{BASE_MPA[1]:g} MPa, up to {100 * ELASTIC:g} % of H1's peak "
                 "(NaN: it does not). "
                 "H1's own row of the ledger rule is the "
                 "control: the same contacts, bonded."])
    return rows


def fig_6_8(tests, figdir):
    """Thesis Fig 6.8: friction (all contacts and the joint zone's) and cracks against boundary work."""
    fig, axs = plt.subplots(1, len(tests), figsize=(4.4 * len(tests), 4.2), sharex=True, sharey=True,
                            layout="constrained")
    top = max(tt.e.cracks.max() for tt in tests.values()) * 1.05
    for ax, (n, t) in zip(axs, tests.items()):
        e = t.e
        ax.plot(e.boundary, e.friction, color=plots.PALETTE["blue"], label="friction, all contacts")
        ax.plot(e.boundary, e.zone.friction, color=plots.PALETTE["blue"], ls="--", label="friction, joint zone")
        ax.set_xlabel("boundary work [J]")
        ax.set_title(tex(LABELS[n]))
        for w_t in (2, 5):  # labelled at the top, clear of the curves
            ax.axvline(t.work(w_t), color="0.45", lw=0.8, ls=":")
            ax.text(t.work(w_t), 0.98, f" {w_t} J*", transform=ax.get_xaxis_transform(), va="top", fontsize=8,
                    color="0.45")
        twin = ax.twinx()
        twin.plot(e.boundary, e.cracks, color=plots.PALETTE["green"])
        twin.set_ylim(0, top)
        twin.set_ylabel("cracks", color=plots.PALETTE["green"])
    axs[0].set_ylabel("friction work [J]", color=plots.PALETTE["blue"])
    axs[0].plot([], [], color=plots.PALETTE["green"], label="cracks (right axis)")
    axs[0].legend(loc="center left", fontsize=8)
    fig.text(0.5, 0, "* the thesis' 2 J and 5 J of boundary work scaled by the ratio of ball counts, "
             f"here over the thesis' {NUMBERS['H1_J1_n_particles']:,.0f}", ha="center", va="top", fontsize=8)
    fig.savefig(figdir / "fig_6_8_friction.png", dpi=150, bbox_inches="tight")
    plt.close(fig)


def fig_6_9(tests, ons, th, figdir):
    """Thesis Fig 6.9: (a) stress-strain to failure, (b) its elastic part with the theoretical and measured onsets,
    (c) the jointed tests' stress over H1's at equal strain, which the departure rule reads."""
    fig, (a, b, c) = plt.subplots(1, 3, figsize=(15, 4.4))
    h1 = tests["H1"]
    # (b) zooms on the theoretical onsets the tests reach; one above H1's peak is named, not drawn
    peak = float(np.max(h1.differential)) + scenes.SIGMA3_63
    reached = [v for v in th.values() if np.isfinite(v) and v < peak]
    top = min(3.0 * max(reached) - 2 * scenes.SIGMA3_63 if reached else 0.5 * (peak - scenes.SIGMA3_63),
              peak - scenes.SIGMA3_63)
    top_strain = 100 * float(np.interp(top, h1.differential, h1.comp.strain))
    for n, t in tests.items():
        for ax in (a, b):
            ax.plot(100 * t.comp.strain, t.differential / 1e6, color=COLOURS[n], label=tex(LABELS[n]))
        if n != "H1":
            ref = np.interp(t.comp.strain, h1.comp.strain, h1.differential)
            keep = ref >= BASE_MPA[0] * 1e6
            c.plot(100 * t.comp.strain[keep], t.differential[keep] / ref[keep], color=COLOURS[n], label=tex(LABELS[n]))
            left = ons[n][0]
            if np.isfinite(left):
                x = 100 * np.interp(left - scenes.SIGMA3_63, t.differential, t.comp.strain)
                c.plot(x, np.interp(x, 100 * t.comp.strain[keep], t.differential[keep] / ref[keep]), "o",
                       color=COLOURS[n], mfc="none", ms=8)
    b.set_xlim(0, top_strain)
    b.set_ylim(0, top / 1e6)
    c.set_xlim(0, 2 * top_strain)
    lows = [np.min(ln.get_ydata()[ln.get_xdata() <= 2 * top_strain]) for ln in c.get_lines() if len(ln.get_xdata()) > 1]
    c.set_ylim(min(lows) - 0.01, 1.0)
    styles = iter(["-", "--", ":"])
    for label, s1 in th.items():
        if np.isfinite(s1) and s1 < peak:
            b.axhline((s1 - scenes.SIGMA3_63) / 1e6, color="0.45", lw=0.9, ls=next(styles),
                      label=f"theory, {tex(label)}")
        elif np.isfinite(s1):
            b.plot([], [], color="0.45", lw=0.9, ls=next(styles),
                   label=f"theory, {tex(label)}:\n    {s1 / 1e6:.0f} MPa, above the peak (not drawn)")
    for n, (left, slipped) in ons.items():
        t = tests[n]
        if np.isfinite(left):
            b.plot(100 * np.interp(left - scenes.SIGMA3_63, t.differential, t.comp.strain),
                   (left - scenes.SIGMA3_63) / 1e6, "o", color=COLOURS[n], mfc="none", ms=8)
        if np.isfinite(slipped):
            b.plot(100 * np.interp(slipped - scenes.SIGMA3_63, t.differential, t.comp.strain),
                   (slipped - scenes.SIGMA3_63) / 1e6, "s", color=COLOURS[n], ms=5)
    b.plot([], [], "o", color="k", mfc="none", label="leaves H1")
    b.plot([], [], "s", color="k", ms=5, label=f"{100 * SLIP_FRACTION:g} % of zone contacts slip")
    c.plot([], [], "o", color="k", mfc="none", label="leaves H1")
    for ax, title in ((a, "a) to failure"), (b, "b) the elastic part")):
        ax.set_xlabel("axial strain [%]")
        ax.set_ylabel(r"$\sigma_1 - \sigma_3$ [MPa]")
        ax.set_title(title)
    c.set_xlabel("axial strain [%]")
    c.set_ylabel(r"$(\sigma_1 - \sigma_3)$ over H1's at the same strain")
    c.set_title("c) against H1")
    a.legend(fontsize=8)
    b.legend(fontsize=7, loc="upper left")
    c.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    fig.savefig(figdir / "fig_6_9_stress_strain.png", dpi=150)
    plt.close(fig)


def slip_moments(t, shear_modulus):
    """Geometric moment of the zone's slip over the whole test and its seismic part [N m], the slip events'
    count and summed Hazzard-Young M0 [N m]; NaN where the run has no slip events."""
    z, ev = t.e.zone, t.slip_events()
    if z.slip_vector is None or ev is None:
        return np.nan, np.nan, 0, np.nan
    a = t.i0
    n = float(np.mean(z.contacts[a:]))
    area = np.pi * scenes.J1_RADIUS ** 2
    total = shear_modulus * area * np.linalg.norm(z.slip_vector[-1] - z.slip_vector[a]) / n
    seismic = shear_modulus * area * np.linalg.norm(z.fast_slip_vector[-1] - z.fast_slip_vector[a]) / n
    return total, seismic, len(ev), float(ev["M0"].sum())


def table_6_3_slip_events(tests, figdir):
    """Seismic and aseismic moment of each test's joint zone, and its slip events."""
    h1 = tests["H1"].comp.res
    mu = h1.E / (2 * (1 + h1.nu))
    rows = []
    for n, t in tests.items():
        total, seismic, count, hy = slip_moments(t, mu)
        rows.append([n, LABELS[n], total, seismic, total - seismic, 100 * seismic / total if total > 0 else np.nan,
                     count, hy, hy / seismic if seismic > 0 else np.nan])
    rate = scenes.SLIP_RATE_FACTOR
    write_table(figdir, "table_6_3_slip_events",
                ["run", "sample", "M_geo, all slip [N m]", "M_geo, seismic [N m]", "M_geo, aseismic [N m]",
                 "seismic share [%]", "slip events", "sum of their M0 (Hazzard-Young) [N m]", "sum of M0 / M_geo seismic"],
                rows, "The moment released on 6.3's joint zone over the whole test, seismic and aseismic",
                [f"mu A D (docs/physics.md 13.5): A = pi ({scenes.J1_RADIUS * 1e3:g} mm)^2, D = the zone's net slip over its "
                 f"mean number of touching contacts (a contact's mean slip: the slab of J1 has several grain layers), mu = E / 2(1 + nu) of H1 = {mu / 1e9:.2f} GPa; seismic: the slip of contacts "
                 f"slipping faster than {rate:g} x the platen speed. The Hazzard-Young sum covers each event's source balls alone: "
                 "on a quiet clamped block it falls short of mu A D, and under load it also takes the loading's force "
                 "increments over each event's life (physics.md 13.5), so the two are not the same measure."])
    return rows


def readme_lines(tests, budget, slip, ons, th, slip_events=None):
    """The README's lines on 6.3."""
    g = {r[0]: r for r in slip}
    h1, j1, j1s = (g[n] for n in ("H1", "J1", "J1s"))
    b = {(r[0], r[1]): r for r in budget}
    lines = [
        f"- **6.3, energy budget of a sliding joint** (Figs 6.8, 6.9; tables `table_6_3_slip`, `table_6_3_budget`): "
        f"triaxial tests at {scenes.SIGMA3_63 / 1e6:g} MPa of {h1[2]} balls, damping {scenes.ALPHA_63:g}. Peak sigma1: "
        f"H1 {h1[4]:.1f}, J1 {j1[4]:.1f} ({100 * rel(j1[4], h1[4]):+.1f} %), J1s {j1s[4]:.1f} MPa "
        f"({100 * rel(j1s[4], h1[4]):+.1f} %); E {h1[3]:.2f}, {j1[3]:.2f}, {j1s[3]:.2f} GPa (thesis: {NUMBERS['H1_J1_E']:g} GPa).",
        "  - Slip onset, theory: " + "; ".join(f"{k}: {mpa(v, h1[4])}" for k, v in th.items()) +
        f" (the thesis: {NUMBERS['slip_onset_axial_stress']:g} MPa). Measured, where the test leaves H1: "
        f"J1 {departure_mpa(j1[7])}, J1s {departure_mpa(j1s[7])} (thesis: about "
        f"{NUMBERS['fig6.9b_divergence_axial_stress']:g} MPa for J1); when {100 * SLIP_FRACTION:g} % of the joint "
        f"zone's contacts slip: J1 {j1[8]:.1f}, J1s {j1s[8]:.1f} MPa, against H1's {h1[8]:.1f} MPa for the same contacts bonded.",
        f"  - Friction at the thesis' 5 J (per ball, {b['H1', 5][2]:.3g} J here): H1 {b['H1', 5][4]:.1f} % of the boundary work "
        f"(thesis {b['H1', 5][5]:.1f} %), J1 {b['J1', 5][4]:.1f} % (thesis {b['J1', 5][5]:.1f} %), J1s {b['J1s', 5][4]:.1f} %; "
        f"cracks H1 {b['H1', 5][8]:.0f}, J1 {b['J1', 5][8]:.0f}, J1s {b['J1s', 5][8]:.0f} (thesis: J1 about 1,000 more "
        f"than H1 of 73,000 balls, {100 * NUMBERS['fig6.8_extra_cracks_J1_vs_H1_at_5J'] / NUMBERS['H1_J1_n_particles']:.1f} % "
        "of them). At 2 J: H1 "
        f"{b['H1', 2][4]:.2f} %, J1 {b['J1', 2][4]:.2f} %, J1s {b['J1s', 2][4]:.2f} % (thesis {b['H1', 2][5]:.2f} and "
        f"{b['J1', 2][5]:.2f} %).",
        f"  - The joint zone up to the peak: {j1[9]:.1f} % of all friction in J1, {j1s[9]:.1f} % in J1s, {h1[9]:.1f} % in H1 "
        f"(the same contacts bonded); rolling over slip there: J1 {j1[10]:.2f}, J1s {j1s[10]:.2f}, H1 {h1[10]:.2f}. "
        "Rolling is a path length, to which the to-and-fro of vibration adds as much in H1 as in J1, so the runs are "
        "compared with each other, H1 the control; rolling does no friction work (physics.md 12.1).",
    ]
    if slip_events:
        g = {r[0]: r for r in slip_events}
        lines.append(
            "  - Slip events (table `table_6_3_slip_events`; beyond the thesis): the moment mu A D of the zone's slip over "
            "the whole test, and its seismic share (slip faster than "
            f"{scenes.SLIP_RATE_FACTOR:g} x the platen speed): " + "; ".join(
                f"{n} {g[n][2]:.3g} N m, {g[n][5]:.1f} % seismic, {g[n][6]} slip events of summed M0 {g[n][7]:.3g} N m "
                f"({g[n][8]:.2g} x the seismic mu A D)" for n in ("J1", "J1s", "H1")) + ".")
    return lines


def method_line(size):
    g = scenes.TRIAXIAL_63[size]
    return (f"H1, J1, J1s are triaxial tests of a {g['radius'] * 1e3:g} x {g['height'] * 1e3:g} mm cylinder (r x h) with "
            "chapter 4's calibration, the bottom platen fixed and the top one moving at chapter 4's strain rate, to 80 % "
            f"after the peak; J1's joint is every bond in a {scenes.SLAB_THICKNESS * 1e3:g} mm slab about a disc of radius "
            f"{scenes.J1_RADIUS * 1e3:g} mm at {scenes.JOINT_ANGLE_63:g} deg to the axis, J1s's a smooth joint on the same disc; "
            "the joint zone of the ledger is that slab in all three. Boundary works of the thesis' 73,000 balls are taken "
            f"per ball; onsets: the stress ratio to H1 falls for good {100 * DROP:g} % below its mean at "
            f"{BASE_MPA[0]:g}-{BASE_MPA[1]:g} MPa (up to {100 * ELASTIC:g} % of H1's peak), and {100 * SLIP_FRACTION:g} % of the zone's contacts slip "
            "(experiments/ch6/energy_budget.py). Slip events: a zone contact without an intact bond that slips faster than "
            f"{scenes.SLIP_RATE_FACTOR:g} x the platen speed in a step is a slip; slips are clustered as cracks are (shared "
            "ball, T_ev = 4 r/V_S, V_S from chapter 4's calibrated E, nu and density), each event with its Hazzard-Young "
            "tensor (docs/physics.md 13.5).")
