"""Chapter 7 tables and figures (thesis 7.1: wave speeds and the radiation of a single-particle dislocation)
from the runs of one size.

Usage: python -m experiments.ch7.figures SIZE RUNDIR FIGDIR. Tables as CSV and Markdown beside the thesis'
numbers (experiments/ch7/reference/), figures as PNG, FIGDIR/README.md summarising; the run p_quiet is also
written as MiniSEED, StationXML, QuakeML and ASDF into RUNDIR/obspy (bpm_analysis.seismo).

Every seismogram is a run with a source minus its reference run (the source's ball held still instead), so
that the motion of the unloaded sample as its locked-in genesis stress relaxes drops out. Arrival picks, each
a travel time from the source:
  peak      the thesis' method: first peak of the receiver trace (above half its maximum) minus the first
            peak of the source's velocity;
  sta_lta   the first sample where obspy's classic STA/LTA (windows of a quarter and four periods) reaches 4,
            minus t0 (the start of the sine);
  aic       the minimum of the AIC (Maeda 1985) between t0 and the peak pick, minus t0;
  xcorr     the lag of the cross-correlation with the source's velocity of the receiver trace up to a
            period after its peak pick (the direct wave; the coda would otherwise dominate).
STA/LTA and AIC are scale-free, and a difference of two runs holds tiny precursors from the explicit
scheme (an influence crosses one contact per step); both pick on the trace with a noise floor added:
Gaussian, 1e-3 of the trace's largest amplitude, a fixed seed. The speed of a picker is the mean of
distance / travel time over the six receivers with its standard deviation (the thesis' statistic), and
the slope of distance against travel time (moveout, which a common offset of the picks does not bias).
"""
import pathlib
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from bpm_analysis import plots, runs, seismo  # noqa: E402
from bpm_analysis.tables import rel, write_table  # noqa: E402

from experiments.ch5 import scenes as ch5  # noqa: E402
from experiments.ch7 import scenes, triaxial  # noqa: E402
from experiments.ch7.scenes import BOUNDARIES, KINDS, SIZES, T0  # noqa: E402
from experiments.common import report  # noqa: E402

NUMBERS = report.numbers("ch7")
WAVES = {"p": ("P", 2), "s": ("S", 0)}  # kind: (label, component along the source's direction)
PICKERS = ["peak", "sta_lta", "aic", "xcorr"]
PICKER_NAMES = {"peak": "peak", "sta_lta": "STA/LTA", "aic": "AIC", "xcorr": "cross-correlation"}
THESIS_SPEED = {"P": (NUMBERS["measured_V_P_mean"], NUMBERS["measured_V_P_sd"], NUMBERS["theory_V_P"]),
                "S": (NUMBERS["measured_V_S_mean"], NUMBERS["measured_V_S_sd"], NUMBERS["theory_V_S"])}
NOISE = 1e-3
COLOURS = {"free": "0.55", "quiet": plots.PALETTE["blue"]}


class Waves:
    """The receivers of `run` (a source of KINDS' `kind`) less those of its reference run: {name: velocity
    (n, 3)}, the source ball's prescribed velocity, and the source's frequency f and delay t0 from the scene."""

    def __init__(self, rundir, run, kind):
        path = rundir / f"{run}.h5"
        rec = seismo.read_receivers(path)
        ref = {r.name: r.velocity for r in seismo.read_receivers(rundir / f"{run}_reference.h5").receivers}
        source = runs.run_info(path).scene["sources"][0]
        self.f, self.t0 = source["frequency"], source["delay"]
        self.time, self.dt = rec.time, rec.sample_interval
        self.v = {r.name: r.velocity.astype(float) - ref[r.name] for r in rec.receivers}
        self.x = {r.name: r.position for r in rec.receivers}
        self.source = self.v[f"source_{KINDS[kind][0]}"]

    def names(self, array):
        return sorted(n for n in self.v if n.startswith(array + "_") and n[len(array) + 1:].isdigit())


def noisy(x, seed):
    return x + NOISE * np.abs(x).max() * np.random.default_rng(seed).standard_normal(x.size)


def picks(w, kind, onsets=True):
    """{picker: [travel time per axis receiver]} and the distances [m] from the source ball; without `onsets`
    no STA/LTA and AIC picks (their long-term window needs a quiet stretch of 4 periods before the pulse)."""
    label, c = WAVES[kind]
    f, t0 = w.f, w.t0
    src = w.source[:, c] * (w.time < t0 + 1.0 / f)  # the prescribed sine, before the ball's release
    t_src_peak = seismo.pick_peak(src, w.dt)
    i0 = int(np.searchsorted(w.time, t0))
    x_src = w.x[f"source_{KINDS[kind][0]}"]
    out, dist = {p: [] for p in PICKERS if onsets or p in ("peak", "xcorr")}, []
    per = 1.0 / f / w.dt  # samples per period
    for k, name in enumerate(w.names("axis")):
        tr = w.v[name][:, c]
        dist.append(float(np.linalg.norm(w.x[name] - x_src)))
        t_peak = seismo.pick_peak(tr, w.dt)
        out["peak"].append(t_peak - t_src_peak)  # both from the trace start
        if onsets:
            n = noisy(tr, k)
            out["sta_lta"].append(w.time[0] + seismo.pick_sta_lta(n, w.dt, nsta=max(2, round(per / 4)),
                                                                  nlta=round(4 * per), threshold=4.0) - t0)
            out["aic"].append(w.time[0] + seismo.pick_aic(n, w.dt, window=(i0 * w.dt, t_peak)) - t0)
        # the direct wave only: from t0 to a period after the peak pick
        direct = tr * (w.time <= w.time[0] + t_peak + 1.0 / f)
        out["xcorr"].append(seismo.pick_xcorr(direct, src, w.dt))
    return out, np.array(dist)


def speed_rows(rundir, vp, vs):
    """One row per wave, boundary and picker; and {(wave, boundary): (picks, distances, Waves)}."""
    rows, data = [], {}
    for kind, (label, _) in WAVES.items():
        theory = vp if label == "P" else vs
        for b in BOUNDARIES:
            w = Waves(rundir, f"{kind}_{b}", kind)
            p, d = picks(w, kind)
            data[kind, b] = (p, d, w)
            for name in PICKERS:
                t = np.array(p[name])
                v = d / t
                fit = seismo.fit_speed(d, t)
                thesis = THESIS_SPEED[label][:2] if name == "peak" else (np.nan, np.nan)
                rows.append([label, b, name, v.mean(), v.std(ddof=1), fit.speed, fit.spread, theory,
                             rel(v.mean(), theory), *thesis])
    return rows, data


def table_speeds(rows, figdir):
    write_table(figdir, "table_7_wave_speeds",
                ["wave", "faces", "picker", "V mean [m/s]", "V sd [m/s]", "moveout V [m/s]", "moveout spread [m/s]",
                 "eqs 2.33-2.34 [m/s]", "mean vs eqs", "thesis mean [m/s]", "thesis sd [m/s]"], rows,
                "Wave speeds along the axis: six receivers, four pickers, free faces and a quiet boundary",
                ["Thesis (HRS1, peak picks): P 4747 +- 73 m/s against 4676, S 2969 +- 88 against 2689 (7.1)."])


def table_picks(data, figdir):
    rows = []
    for (kind, b), (p, d, _) in data.items():
        for k in range(len(d)):
            rows.append([WAVES[kind][0], b, k + 1, 1e3 * d[k]] + [1e6 * p[name][k] for name in PICKERS])
    write_table(figdir, "table_7_picks", ["wave", "faces", "receiver", "distance [mm]"] +
                [f"{n} travel [us]" for n in PICKERS], rows, "Travel times of every receiver on the axis, per picker")


def reflection_rows(rows, data):
    """How much the reflections moved each picker's speed (free against quiet faces), and the energy that
    follows the direct wave at the nearest receiver (its coda), quiet over free."""
    v = {(r[0], r[1], r[2]): r[3] for r in rows}
    out = []
    for kind, (label, c) in WAVES.items():
        f = KINDS[kind][1]
        coda = {}
        for b in BOUNDARIES:
            p, d, w = data[kind, b]
            tr = w.v[w.names("axis")[0]][:, c]
            t_end = T0 + p["peak"][0] + 1.0 / (4 * f) + 1.0 / f  # a period after the first peak
            coda[b] = float(np.sum(tr[w.time > t_end] ** 2))
        for name in PICKERS:
            out.append([label, name, v[label, "free", name], v[label, "quiet", name],
                        rel(v[label, "free", name], v[label, "quiet", name]), coda["quiet"] / coda["free"]])
    return out


def radiation(rundir, vp):
    """Per ring receiver and boundary: azimuth from the force [deg], cos of it, first-motion amplitude."""
    out = {}
    f = KINDS["radiation"][1]
    force = np.array(KINDS["radiation"][2])
    for b in BOUNDARIES:
        w = Waves(rundir, f"radiation_{b}", kind="radiation")
        centre = w.x["source_centre"]
        rows = []
        for name in w.names("ring"):
            r = w.x[name] - centre
            r[2] = 0.0
            dist = np.linalg.norm(r)
            radial = w.v[name] @ (r / dist)
            phi = np.degrees(np.arctan2(np.cross(force, r / dist)[2], force @ (r / dist)))
            t_a = T0 + dist / vp  # the P wave's arrival: its first half period is the first motion
            win = (w.time >= t_a) & (w.time < t_a + 0.5 / f)
            k = np.flatnonzero(win)[np.argmax(np.abs(radial[win]))]
            rows.append(dict(name=name, phi=phi % 360, cos=np.cos(np.radians(phi)), amplitude=radial[k],
                             trace=radial, dist=dist))
        peak = max(abs(r["amplitude"]) for r in rows)
        for r in rows:
            r["normalised"] = r["amplitude"] / peak
        out[b] = (w.time, rows)
    return out


def table_radiation(rad, figdir):
    rows, summary = [], {}
    for b, (_, rs) in rad.items():
        misfit = float(np.sqrt(np.mean([(r["normalised"] - r["cos"]) ** 2 for r in rs])))
        strong = [r for r in rs if abs(r["cos"]) > 0.5]
        right = sum(np.sign(r["amplitude"]) == np.sign(r["cos"]) for r in strong)
        summary[b] = (misfit, right, len(strong))
        for k, r in enumerate(rs):
            rows.append([b, k + 1, 1e3 * r["dist"], r["phi"], r["cos"], r["normalised"],
                         "yes" if np.sign(r["amplitude"]) == np.sign(r["cos"]) else "no"])
    write_table(figdir, "table_7_radiation", ["faces", "receiver", "distance [mm]", "azimuth from the force [deg]",
                                              "cos (point force, far-field P)", "first motion / largest",
                                              "polarity as cos"], rows,
                "Radiation of a single-particle dislocation: first-motion radial amplitude against cos(azimuth)",
                [f"RMS misfit of the normalised amplitudes against cos: "
                 + ", ".join(f"{b} {m:.3f}" for b, (m, _, _) in summary.items())])
    return summary


def fig_source_receiver(data, figdir):
    """Thesis Fig 7.5: the P source's velocity and the nearest receiver's, with the picks."""
    fig, axs = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    p, d, w = data["p", "quiet"]
    t = 1e6 * w.time
    axs[0].plot(t, w.source[:, 2], color="k")
    axs[0].set_ylabel("source ball $v_z$ [m/s]")
    axs[0].text(0.99, 0.9, "prescribed for one period, then released", transform=axs[0].transAxes, ha="right", fontsize=8)
    axs[0].set_title(f"P source: one period of {KINDS['p'][1] / 1e6:g} MHz after $t_0$ = {T0 * 1e3:g} ms")
    for b in BOUNDARIES:
        _, _, wb = data["p", b]
        axs[1].plot(t, wb.v[wb.names("axis")[0]][:, 2], color=COLOURS[b], label=f"{b} faces")
    styles = {"peak": ":", "sta_lta": "--", "aic": "-.", "xcorr": "-"}
    # AIC wide and pale, so that it shows where it falls on the STA/LTA pick
    same = abs(p["aic"][0] - p["sta_lta"][0]) < 0.05 / KINDS["p"][1]
    for name in PICKERS:
        ref = T0 if name in ("sta_lta", "aic") else T0 + 0.25 / KINDS["p"][1]  # onset, or the source's peak
        wide = name == "aic"
        note = ", on the STA/LTA pick" if wide and same else ""
        axs[1].axvline(1e6 * (ref + p[name][0]), color=plots.PALETTE["vermillion"], ls=styles[name], lw=3 if wide else 1,
                       alpha=0.4 if wide else 1, label=f"{PICKER_NAMES[name]} pick (quiet){note}")
    axs[1].set_xlabel("time [$\\mu$s]")
    axs[1].set_ylabel("receiver $v_z$ [m/s]")
    axs[1].set_title(f"Receiver 1 on the axis, {1e3 * d[0]:.2f} mm from the source (run minus its reference run)")
    axs[1].legend(fontsize=7, ncol=2)
    axs[1].set_xlim(1e6 * T0 - 1, 1e6 * w.time[-1])
    fig.tight_layout()
    fig.savefig(figdir / "fig_7_5_source_receiver.png", dpi=150)
    plt.close(fig)


def fig_record_sections(data, vp, vs, figdir):
    fig, axs = plt.subplots(1, 2, figsize=(11, 5.5), sharey=True)
    for ax, (kind, (label, c)) in zip(axs, WAVES.items()):
        v_theory = vp if label == "P" else vs
        f = KINDS[kind][1]
        for b in BOUNDARIES:
            p, d, w = data[kind, b]
            names = w.names("axis")
            scale = 0.4e3 * (d[1] - d[0]) / max(np.abs(w.v[n][:, c]).max() for n in names)
            for k, n in enumerate(names):
                ax.plot(1e6 * w.time, 1e3 * d[k] + scale * w.v[n][:, c], color=COLOURS[b], lw=0.9,
                        label=f"{b} faces" if k == 0 else None)
        dd = np.linspace(0, d[-1] * 1.05, 10)
        ax.plot(1e6 * (T0 + 0.25 / f + dd / v_theory), 1e3 * dd, color=plots.PALETTE["vermillion"], ls="--", lw=1,
                label=f"source peak + d / {v_theory:.0f} m/s (eqs 2.33-2.34)")
        ax.set_xlabel("time [$\\mu$s]")
        ax.set_title(f"{label} waves, {f / 1e6:g} MHz, component along the source")
        ax.set_xlim(1e6 * T0 - 0.5, 1e6 * w.time[-1])
        ax.legend(fontsize=7, loc="lower right")
    axs[0].set_ylabel("distance from the source [mm]")
    fig.tight_layout()
    fig.savefig(figdir / "fig_7_record_sections.png", dpi=150)
    plt.close(fig)


def fig_radiation(rad, figdir):
    """Thesis Figs 7.6 and 7.7: radial seismograms of the ring and first motion against cos(azimuth)."""
    fig = plt.figure(figsize=(11, 5))
    ax = fig.add_subplot(1, 2, 1)
    time, rows = rad["quiet"]
    scale = 0.4 / max(np.abs(r["trace"]).max() for r in rows)
    for k, r in enumerate(rows):
        ax.plot(1e6 * time, k + 1 + scale * r["trace"], color=COLOURS["quiet"], lw=0.9)
        ax.text(1e6 * time[-1], k + 1, f" {r['phi']:.0f}$^\\circ$", fontsize=7, va="center")
    ax.set_xlim(1e6 * T0 - 0.5, 1e6 * time[-1])
    ax.set_xlabel("time [$\\mu$s]")
    ax.set_ylabel("receiver (azimuth from the force)")
    ax.set_title("Radial velocity around the dislocation (quiet faces)")
    pol = fig.add_subplot(1, 2, 2, projection="polar")
    phi = np.linspace(0, 2 * np.pi, 361)
    pol.plot(phi, np.abs(np.cos(phi)), color="k", lw=1, label="|cos| (point force, far-field P)")
    for b, (_, rows) in rad.items():
        a = np.radians([r["phi"] for r in rows])
        amp = np.array([r["normalised"] for r in rows])
        pol.scatter(a, np.abs(amp), c=[plots.PALETTE["vermillion"] if x > 0 else plots.PALETTE["blue"] for x in amp],
                    marker="o" if b == "quiet" else "s", s=30, alpha=0.9 if b == "quiet" else 0.5,
                    label=f"{b} faces (vermilion +, blue −)")
    pol.set_theta_zero_location("N")
    pol.set_theta_direction(1)  # counter-clockwise, as the receivers
    pol.set_title("Radial first-motion amplitude over the largest of the ring,\nforce towards 0$^\\circ$", fontsize=10)
    pol.legend(fontsize=7, loc="lower left", bbox_to_anchor=(-0.2, -0.15))
    fig.tight_layout()
    fig.savefig(figdir / "fig_7_7_radiation.png", dpi=150)
    plt.close(fig)


def sweep_rows(size, rundir, vp, vs):
    """Speed against wavelength, one row per sweep run: the peak picks' mean speed and moveout, and the
    cross-correlation moveout, against eqs 2.33-2.34; the wavelength at the measured (peak moveout) speed."""
    rows, d_bar = [], scenes.mean_diameter(size)
    for kind, (label, _) in WAVES.items():
        theory = vp if label == "P" else vs
        for ratio in SIZES[size]["sweep"]:
            w = Waves(rundir, f"sweep_{kind}_{ratio:g}", kind)
            p, d = picks(w, kind, onsets=False)
            mean = float(np.mean(d / np.array(p["peak"])))
            moveout = seismo.fit_speed(d, p["peak"])
            xcorr = seismo.fit_speed(d, p["xcorr"]).speed
            rows.append([label, ratio, w.f / 1e6, moveout.speed / w.f / d_bar, mean, moveout.speed, moveout.spread,
                         xcorr, theory, rel(mean, theory), rel(moveout.speed, theory), d[0] * w.f / theory])
    return rows


def table_sweep(rows, figdir, size):
    g = SIZES[size]
    write_table(figdir, "table_7_dispersion",
                ["wave", "lambda / d (eqs 2.33-2.34)", "f [MHz]", "lambda / d (measured)", "peak V mean [m/s]",
                 "peak moveout V [m/s]", "moveout spread [m/s]", "xcorr moveout V [m/s]", "eqs 2.33-2.34 [m/s]",
                 "peak mean vs eqs", "peak moveout vs eqs", "nearest receiver [wavelengths]"], rows,
                "Wave speed against wavelength: one sine period, quiet faces, six receivers on the axis",
                [f"d = R_min + R_max = {1e3 * scenes.mean_diameter(size):.3f} mm, the mean ball diameter; the sample's "
                 f"diameter is {2e3 * g['radius']:g} mm ({2 * g['radius'] / scenes.mean_diameter(size):.1f} d).",
                 "Thesis (HRS1, peak picks, about 10 d): P +1.5 %, S +10.4 % against eqs 2.33-2.34."])


def fig_sweep(rows, figdir, size):
    fig, ax = plt.subplots(figsize=(7.5, 4.8))
    colours = {"P": plots.PALETTE["blue"], "S": plots.PALETTE["vermillion"]}
    for label in ("P", "S"):
        r = [x for x in rows if x[0] == label]
        ratio = np.array([x[1] for x in r])
        ax.plot(ratio, [x[5] / x[8] for x in r], "o-", color=colours[label], label=f"{label}, peak moveout")
        ax.plot(ratio, [x[4] / x[8] for x in r], "s--", color=colours[label], mfc="none",
                label=f"{label}, peak mean of d / t (the thesis' statistic)")
        th = THESIS_SPEED[label]
        f = KINDS["p" if label == "P" else "s"][1]
        ax.plot(th[2] / f / NUMBERS["min_wavelength"] * 10, th[0] / th[2], "*", ms=12, color=colours[label],
                label=f"thesis {label} (HRS1)")
    ax.axhline(1.0, color="k", lw=0.8)
    ax.axvline(2 * SIZES[size]["radius"] / scenes.mean_diameter(size), color="0.5", ls=":", lw=1)
    ax.text(2 * SIZES[size]["radius"] / scenes.mean_diameter(size), ax.get_ylim()[0], "wavelength = sample diameter ",
            rotation=90, ha="right", va="bottom", fontsize=7, color="0.4")
    ax.set_xlabel("wavelength at the speed of eqs 2.33-2.34 / mean ball diameter")
    ax.set_ylabel("measured speed / eqs 2.33-2.34")
    ax.set_title("Speed against wavelength (quiet faces)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(figdir / "fig_7_dispersion.png", dpi=150)
    plt.close(fig)


def sweep_lines(rows, size):
    lines = ["## Speed against wavelength (table_7_dispersion, fig_7_dispersion)", ""]
    for label in ("P", "S"):
        r = [x for x in rows if x[0] == label]
        parts = ", ".join(f"{x[1]:g} d: {100 * x[10]:+.1f} %" for x in r)
        lines.append(f"- {label}, peak moveout against eqs 2.33-2.34, by wavelength in mean diameters: {parts}; "
                     f"the thesis' statistic (mean of d / t): "
                     + ", ".join(f"{100 * x[9]:+.1f} %" for x in r) + ".")
    near = [x[11] for x in rows]
    lines += [f"- The nearest axis receiver lies {min(near):.1f} to {max(near):.1f} wavelengths from the source (the longest "
              "waves nearest), the sample's diameter is "
              f"{2 * SIZES[size]['radius'] / scenes.mean_diameter(size):.1f} mean diameters: a long wave is measured in the "
              "source's near field and feels the sample's sides as well as its grains.", ""]
    return lines


def cost_lines(size, rundir):
    """What HRS1's runs cost (SIZE=full, where the chapter makes its own sample): wall time and peak memory."""
    if size != "full":
        return []
    info = {n: runs.run_info(rundir / f"{n}.h5") for n in ("genesis_hrs1", "uniaxial_hrs1")}
    waves = [runs.run_info(rundir / f"{n}.h5") for n in scenes.wave_names() + scenes.sweep_names(size)]
    wall = np.array([w.wall_seconds for w in waves])
    return [f"- Cost on the project's 2-core machine (runs beside one another): the genesis {info['genesis_hrs1'].wall_seconds:.0f} s "
            f"(peak memory {info['genesis_hrs1'].peak_memory_mib:.0f} MiB), the uniaxial test "
            f"{info['uniaxial_hrs1'].wall_seconds:.0f} s ({info['uniaxial_hrs1'].peak_memory_mib:.0f} MiB), the {wall.size} wave "
            f"runs {wall.sum():.0f} s together ({wall.min():.0f} to {wall.max():.0f} s each, up to "
            f"{max(w.peak_memory_mib for w in waves):.0f} MiB)."]


def ledger_line(rundir):
    with h5py.File(rundir / f"{scenes.EXPORTED}.h5", "r") as f:
        e = {k: v[-1] for k, v in f["history/energy"].items()}
    # the energy stored when the ledger started (the locked-in stress of the unloaded sample), from its closure
    initial = (e["residual"] - e["boundary_work"] - e["body_work"] + e["kinetic"] + e["contact_strain"] + e["bond_strain"]
               + e["friction"] + e["damping"] + e["bond_break"] + e["lost_contact"] + e["quiet_boundary"])
    return (f"- Energy ledger of `{scenes.EXPORTED}`: {initial:.3g} J stored at the start (the locked-in stress of the "
            f"unloaded sample), {e['boundary_work']:.3g} J of source work; the quiet boundary took "
            f"{e['quiet_boundary']:.3g} J; residual {abs(e['residual']):.2g} J, "
            f"{abs(e['residual']) / (initial + e['boundary_work']):.1e} of the energy in the budget.")


def readme(size, rundir, figdir, m, vp, vs, rows, refl, rad_summary, exported, triaxial_lines, sweep):
    g = SIZES[size]
    peak = {(r[0], r[1]): r for r in rows if r[2] == "peak"}
    lines = [f"# Chapter 7 at SIZE={size}: wave speeds and radiation (thesis 7.1)", "",
             "Generated by `make ch7 SIZE=" + size + "` (experiments/ch7/figures.py) from the runs in `" + str(rundir) +
             "`; the set-up is in the docstring of experiments/ch7/scenes.py.", "",
             "## The medium (thesis: HRS1)", "",
             f"- Sample: {'chapter 4' + chr(39) + 's small sample' if size == 'small' else 'HRS1'}, a cylinder r "
             f"{g['radius'] * 1e3:g} mm, h {g['height'] * 1e3:g} mm, porosity {m['porosity']:.4f}; bulk density "
             f"{m['density']:.0f} kg/m^3 (thesis 2208), E {m['E'] / 1e9:.2f} GPa (40.0), nu {m['nu']:.3f} (0.253), from "
             f"`{pathlib.Path(m['test']).name}`.",
             f"- Eqs 2.33-2.34: V_P {vp:.0f} m/s (thesis 4676), V_S {vs:.0f} m/s (2689). Time step {m['dt']:.4g} s, fixed; "
             + ("every step sampled." if g["wave_records"]["receiver_interval"] == 1 else
                f"a sample every {g['wave_records']['receiver_interval']} steps."),
             *cost_lines(size, rundir), "",
             "## Wave speeds (table_7_wave_speeds, table_7_picks, fig_7_5_source_receiver, fig_7_record_sections)", ""]
    for label in ("P", "S"):
        th = THESIS_SPEED[label]
        for b in BOUNDARIES:
            r = peak[label, b]
            lines.append(f"- {label}, {b} faces, peak picks: {r[3]:.0f} +- {r[4]:.0f} m/s ({100 * r[8]:+.1f} % against "
                         f"eqs 2.33-2.34); moveout {r[5]:.0f} m/s. Thesis: {th[0]:.0f} +- {th[1]:.0f} "
                         f"({100 * (th[0] / th[2] - 1):+.1f} %).")
    lines += ["- Every picker, with and without the quiet boundary, in `table_7_wave_speeds.md`.", "",
              "## What the reflections did (free faces against the quiet boundary)", "",
              "| wave | picker | V free [m/s] | V quiet [m/s] | free vs quiet | coda energy, quiet / free |",
              "|---|---|---|---|---|---|"]
    lines += [f"| {r[0]} | {r[1]} | {r[2]:.0f} | {r[3]:.0f} | {100 * r[4]:+.1f} % | {r[5]:.3f} |" for r in refl]
    lines.append("")
    for label in ("P", "S"):
        by = sorted((r for r in refl if r[0] == label), key=lambda r: -abs(r[4]))
        lines.append(f"- {label}: the reflections biased the {by[0][1]} picks most ({100 * by[0][4]:+.1f} % against the "
                     f"quiet faces) and the {by[-1][1]} picks least ({100 * by[-1][4]:+.1f} %).")
    onset = {r[0]: r[3] for r in rows if r[1] == "quiet" and r[2] == "sta_lta"}
    f_p = KINDS["p"][1]
    near, far = (d * f_p / vp for d in (g["axis"][0], g["axis"][-1]))  # in P wavelengths
    d_thesis = NUMBERS["min_source_receiver_distance"]
    lines += [f"- The onset pickers (STA/LTA, AIC) pick the first energy: STA/LTA gives {onset['P']:.0f} m/s on the P "
              f"records ({'above' if onset['P'] > vp else 'below'} V_P = {vp:.0f} m/s) and {onset['S']:.0f} m/s on the "
              f"S records ({'above' if onset['S'] > vp else 'below'} it) with quiet faces. The receivers lie "
              f"{near:.1f} to {far:.1f} P wavelengths from the source (the thesis' nearest, {d_thesis * 1e3:g} mm, "
              f"{d_thesis * f_p / THESIS_SPEED['P'][2]:.1f} at its {THESIS_SPEED['P'][2]:.0f} m/s)"
              + ("; in the source's near field the peak picks are the measure to set beside the thesis'." if near < 3
                 else ".")]
    lines += ["", "The coda energy is the sum of v^2 at the nearest axis receiver from a period after its first peak "
              "to the end of the run.", "",
              "## Radiation of a single-particle dislocation (table_7_radiation, fig_7_7_radiation)", ""]
    for b, (misfit, right, n) in rad_summary.items():
        lines.append(f"- {b} faces: first-motion polarity as cos(azimuth) at {right} of the {n} receivers with "
                     f"|cos| > 0.5; RMS misfit of the normalised amplitudes against cos {misfit:.3f}.")
    lines += ["- Thesis (Fig 7.7): receivers 1 and 5 largest with opposite polarity, 3 and 7 near zero.", ""]
    lines += sweep
    lines += triaxial_lines
    lines += ["## Other", "", ledger_line(rundir),
              f"- `{scenes.EXPORTED}` as seismological files (obspy reads them): {', '.join(exported)} in `{rundir}/obspy`.",
              "", "Files: " + ", ".join(sorted(p.name for p in figdir.iterdir() if p.suffix in (".csv", ".png"))) + "."]
    (figdir / "README.md").write_text("\n".join(lines) + "\n")


def main(size, rundir, figdir):
    plots.use_style()
    rundir, figdir = pathlib.Path(rundir), pathlib.Path(figdir)
    figdir.mkdir(parents=True, exist_ok=True)
    m = scenes.medium(size, rundir)
    vp, vs = scenes.speeds(m)
    rows, data = speed_rows(rundir, vp, vs)
    table_speeds(rows, figdir)
    table_picks(data, figdir)
    refl = reflection_rows(rows, data)
    rad = radiation(rundir, vp)
    summary = table_radiation(rad, figdir)
    fig_source_receiver(data, figdir)
    fig_record_sections(data, vp, vs, figdir)
    fig_radiation(rad, figdir)
    sweep = sweep_rows(size, rundir, vp, vs)
    table_sweep(sweep, figdir, size)
    fig_sweep(sweep, figdir, size)
    written = seismo.write_files(rundir / f"{scenes.EXPORTED}.h5", rundir / "obspy")
    exported = [pathlib.Path(written[k]).name for k in ("asdf", "stationxml", "quakeml")] + \
               [f"{len(written['mseed'])} MiniSEED files"]
    geo = ch5.geometry(size)
    tri = triaxial.report(rundir, figdir, scenes.triaxial_medium(size), geo["radius"], geo["height"])
    tri += triaxial.report_h1(rundir, figdir)
    readme(size, rundir, figdir, m, vp, vs, rows, refl, summary, exported, tri, sweep_lines(sweep, size))


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit("usage: python -m experiments.ch7.figures SIZE RUNDIR FIGDIR")
    main(*sys.argv[1:])
