"""Chapter 7's seismograms of a triaxial test (thesis 7.1-7.2, Figs 7.1-7.3 and 7.8), the platens that slow
down on abrupt failure, and the spectra of isolated events (which the thesis could not compute): tables
and figures written by experiments/ch7/figures.py, and the moment tensors of the isolated events inverted
from their far-field P pulse areas (bpm_analysis.moment_tensor), against Hazzard and Young's.

Events are isolated when no other event starts within ISOLATION of their start. The spectrum of an isolated
event at a receiver is that of its 3-component displacement (the velocity record integrated) in the window
[t_start - PRE, t_start + ISOLATION - PRE], Hann-tapered; a Brune omega-square model
Omega(f) = Omega_0 / (1 + (f/f_c)^2) is fitted to it in log amplitude between 2 / window and F_MAX or a quarter
of the sampling rate, whichever is lower (the records are sampled every few steps, unfiltered), and
Omega_0 turned into a spectral moment M0 = 4 pi rho V^3 r Omega_0 / R (Brune 1970; Aki & Richards 2002),
with the S speed and the S wave's mean radiation coefficient R = 0.63 (Boore & Boatwright 1984), since the
S wave carries most of the displacement. Each event's M0 and f_c are the medians over the receivers.
"""
import pathlib

import h5py
import matplotlib.pyplot as plt
import matplotlib.ticker
import numpy as np
import scipy.optimize
import scipy.signal
from bpm_analysis import moment_tensor, plots, runs, seismo
from bpm_analysis.tables import write_table

from experiments.ch7.scenes import H1_RUN, TRIAXIAL_RUNS, TRIAXIAL_TEST

ISOLATION = 10e-6   # [s]: about four S-wave crossings of chapter 5's small sample
PRE = 0.5e-6        # [s] of the window before the event's start
F_MAX = 5e6         # [Hz]: the fits' upper end, below a quarter of the small runs' sampling rate (4 steps a sample)
BURST = 2e-6        # [s]: the width of the window a burst's cracks fall in
BURST_BEFORE, BURST_AFTER = 5e-6, 20e-6  # [s] of record the burst figure draws before and after the burst
R_S = 0.63
CENTRE = 13         # array_013, the middle of the 3 x 3 x 3 array


class Triaxial:
    """One triaxial run with its receivers, cracks, events (None in a run without them) and platen speed."""

    def __init__(self, path):
        self.path = path
        self.rec = seismo.read_receivers(path)
        with h5py.File(path, "r") as f:
            self.cracks = f["cracks/time"][()]
            ev = f.get("events")
            self.events = {k: ev[k][()] for k in ("t_start", "t_end", "location", "M0", "Mw", "cracks", "tensor")} \
                if ev is not None else None
            h = f["history"]
            self.t_hist, self.stress = h["time"][()], h["walls/top/stress"][()]
            self.speed = h["walls/top/speed_factor"][()] if "speed_factor" in h["walls/top"] else None
            self.steps = int(h["step"][-1])
        info = runs.run_info(path)
        self.wall = info.wall_seconds
        self.slow = next((w["slow"] for w in info.scene["walls"] if "slow" in w), None)  # the platens' slowing rule
        self.monitor_vs = info.scene.get("monitors", {}).get("acoustic_emission", {}).get("shear_wave_speed", np.nan)

    def isolated(self):
        t = np.sort(self.events["t_start"])
        gaps = np.diff(t)
        before = np.concatenate([[np.inf], gaps])
        after = np.concatenate([gaps, [np.inf]])
        order = np.argsort(self.events["t_start"])
        iso = np.zeros(t.size, bool)
        iso[order] = (before >= ISOLATION) & (after >= ISOLATION) & (t - PRE >= self.rec.time[0]) & \
            (t + ISOLATION <= self.rec.time[-1])
        return iso


def table_triaxial(tri, figdir):
    rows, slow = [], tri["triaxial_slowed"].slow
    for name, t in tri.items():
        gaps = np.diff(np.sort(t.events["t_start"]))
        rows.append([name, t.steps, 1e3 * t.rec.time[-1], t.wall, t.cracks.size, t.events["t_start"].size,
                     int(t.isolated().sum()), 1e6 * float(np.median(gaps)) if gaps.size else np.nan])
    write_table(figdir, "table_7_triaxial", ["run", "steps", "simulated time [ms]", "wall time [s]", "cracks", "events",
                                             "isolated events", "median gap between events [us]"], rows,
                f"Chapter 5's {TRIAXIAL_TEST} at 20 MPa with receivers: as chapter 5 loads it, and with slowing platens",
                [f"Slowing platens: at {slow['cracks']} cracks or more in {slow['window']} steps the platens fall to "
                 f"{slow['factor']:g} of their speed and recover over {slow['recover']} steps. An event is isolated when "
                 f"no other starts within {ISOLATION * 1e6:g} us of it."])
    return rows


def fig_seismograms(t, figdir, name="fig_7_1_7_2_triaxial_seismogram", test="the 20 MPa triaxial test"):
    """Thesis Figs 7.1 and 7.2: the middle receiver's three components and the cracks over the test."""
    r = t.rec.receivers[CENTRE]
    time = 1e3 * t.rec.time
    fig, axs = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True)
    for c, label in enumerate("xyz"):
        axs[0].plot(time, r.velocity[:, c] + 0.0, lw=0.5, label=f"$v_{label}$")
    axs[0].set_ylabel("velocity [m/s]")
    axs[0].legend(fontsize=8, ncol=3)
    axs[0].set_title(f"Receiver {r.name} (the array's middle) through {test}")
    axs[1].plot(time, np.linalg.norm(r.velocity, axis=1), color="0.3", lw=0.5)
    axs[1].set_ylabel("|v| [m/s]")
    tw = axs[1].twinx()
    tw.plot(1e3 * np.sort(t.cracks), np.arange(1, t.cracks.size + 1), color=plots.PALETTE["vermillion"])
    tw.set_ylabel("cracks", color=plots.PALETTE["vermillion"])
    axs[1].set_xlabel("time [ms]")
    axs[1].set_title("Seismogram with the cumulative cracks")
    fig.tight_layout()
    fig.savefig(figdir / f"{name}.png", dpi=150)
    plt.close(fig)


def busiest(t, width, latest=np.inf):
    """Start [s] and crack count of the window of `width` holding the most cracks, among the windows that
    start by `latest` [s] (all of them when none does)."""
    c = np.sort(t.cracks)
    if c.size == 0:
        return np.nan, 0
    counts = np.searchsorted(c, c + width) - np.arange(c.size)
    if np.any(c <= latest):
        counts[c > latest] = 0
    return float(c[int(np.argmax(counts))]), int(counts.max())


def readable_burst(t):
    """The burst the burst figure draws: the largest within BURST, followed by BURST_AFTER of record."""
    return busiest(t, BURST, t.rec.time[-1] - BURST_AFTER)


def fig_burst(t, figdir, name="fig_7_3_burst"):
    """Thesis Fig 7.3: the largest burst of cracks and the seismogram just after it, with a spectrogram."""
    t0, n = readable_burst(t)
    lo, hi = t0 - BURST_BEFORE, t0 + BURST_AFTER
    win = (t.rec.time >= lo) & (t.rec.time <= hi)
    if n == 0 or win.sum() < 8:
        return  # no crack, or too short a record to draw
    fig, axs = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    c = np.sort(t.cracks)
    axs[0].step(1e6 * c, np.arange(1, c.size + 1), where="post", color=plots.PALETTE["vermillion"])
    axs[0].set_ylim(np.searchsorted(c, lo), np.searchsorted(c, hi) + 1)
    axs[0].set_ylabel("cracks")
    axs[0].set_title(f"The largest burst with {1e6 * BURST_AFTER:g} $\\mu$s of record after it: {n} cracks within "
                     f"{1e6 * BURST:g} $\\mu$s")
    r = t.rec.receivers[CENTRE]
    for k, label in enumerate("xyz"):
        axs[1].plot(1e6 * t.rec.time[win], r.velocity[win, k], lw=0.8, label=f"$v_{label}$")
    axs[1].set_ylabel("velocity [m/s]")
    axs[1].legend(fontsize=8, ncol=3)
    fs = 1.0 / t.rec.sample_interval
    # 64-sample segments, shorter (down to the 8 the window holds at least) where it holds under 256 samples
    seg = int(min(64, max(8, win.sum() // 4)))
    f, tt, S = scipy.signal.spectrogram(r.velocity[win, 2], fs=fs, nperseg=seg, noverlap=seg - seg // 8)
    mesh = axs[2].pcolormesh(1e6 * (t.rec.time[win][0] + tt), f / 1e6, 10 * np.log10(S + S.max() * 1e-8),
                             shading="auto", cmap="viridis")
    # beside the panel, which keeps the width of those above
    fig.colorbar(mesh, cax=axs[2].inset_axes([1.01, 0, 0.015, 1]), label="dB re 1 (m/s)$^2$/Hz")
    axs[2].set_ylim(0, 2 * fit_band(t.rec.sample_interval)[1] / 1e6)  # twice the fits' top: at most Nyquist
    axs[2].set_ylabel("frequency [MHz]")
    axs[2].set_xlabel("time [$\\mu$s]")
    axs[2].set_title("Spectrogram of $v_z$ (dB)")
    axs[2].set_xlim(1e6 * lo, 1e6 * hi)
    fig.tight_layout()
    fig.savefig(figdir / f"{name}.png", dpi=150)
    plt.close(fig)


def fig_array(t, figdir, radius, height):
    """Thesis Fig 7.8: the receiver array in the sample."""
    fig = plt.figure(figsize=(5, 6))
    ax = fig.add_subplot(projection="3d")
    x = np.array([r.position for r in t.rec.receivers]) * 1e3
    ax.scatter(x[:, 0], x[:, 1], x[:, 2], color=plots.PALETTE["blue"], s=20)
    phi = np.linspace(0, 2 * np.pi, 60)
    for z in (-0.5 * height, 0.5 * height):
        ax.plot(1e3 * radius * np.cos(phi), 1e3 * radius * np.sin(phi), 1e3 * z, color="0.5", lw=0.8)
    ax.set_xlabel("x [mm]"), ax.set_ylabel("y [mm]"), ax.set_zlabel("z [mm]")
    ax.set_box_aspect((1, 1, height / (2 * radius)))
    plots.thin_3d_ticks(ax, 3)
    ax.set_title("Receiver array (27 balls) in the sample")
    fig.tight_layout()
    fig.savefig(figdir / "fig_7_8_array.png", dpi=150)
    plt.close(fig)


RUN_LABELS = {"triaxial": "constant speed", "triaxial_slowed": "slowing platens"}


def fig_slowing(tri, figdir):
    fig, axs = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for k, (name, t) in enumerate(tri.items()):
        iso = t.isolated()
        ts = t.events["t_start"]
        axs[0].plot(1e3 * t.t_hist, t.stress / 1e6, label=RUN_LABELS[name])
        axs[1].eventplot([1e3 * ts[~iso], 1e3 * ts[iso]], lineoffsets=[2 * k, 2 * k + 0.8], linelengths=0.7,
                         colors=["0.6", plots.PALETTE["vermillion"]])
    axs[0].set_ylabel("axial stress [MPa]")
    axs[0].legend(fontsize=8)
    axs[1].set_yticks([2 * k + d for k in range(len(tri)) for d in (0, 0.8)],
                      [label for name in tri for label in (f"{RUN_LABELS[name]}: events", "isolated")], fontsize=7)
    axs[1].set_xlabel("time [ms]")
    axs[1].set_title("Event starts (isolated ones in vermilion)")
    fig.tight_layout()
    fig.savefig(figdir / "fig_7_slowing_platens.png", dpi=150)
    plt.close(fig)


def fit_band(dt):
    """The Brune fits' band [Hz] for records sampled every dt [s]: from 2 / ISOLATION to F_MAX or a quarter of the
    sampling rate, whichever is lower."""
    return 2.0 / ISOLATION, min(F_MAX, 0.25 / dt)


def brune(f, omega0, fc):
    return omega0 / (1 + (f / fc) ** 2)


def event_spectrum(t, k, density, vs):
    """M0 [N m] and f_c [Hz] of event k (medians over the receivers) and one receiver's spectrum and fit."""
    t_s, loc = t.events["t_start"][k], t.events["location"][k]
    dt = t.rec.sample_interval
    win = (t.rec.time >= t_s - PRE) & (t.rec.time < t_s - PRE + ISOLATION)
    n = int(win.sum())
    f = np.fft.rfftfreq(n, dt)
    lo, hi = fit_band(dt)
    band = (f >= lo) & (f <= hi)
    taper = np.hanning(n)[:, None]
    m0, fc, example = [], [], None
    for r in t.rec.receivers:
        u = np.cumsum(r.velocity[win] - r.velocity[win].mean(axis=0), axis=0) * dt  # displacement in the window
        spec = np.sqrt(np.sum(np.abs(np.fft.rfft((u - u.mean(axis=0)) * taper, axis=0)) ** 2, axis=1)) * dt
        try:
            p, _ = scipy.optimize.curve_fit(lambda x, a, b: np.log(brune(x, np.exp(a), np.exp(b))), f[band],
                                            np.log(spec[band]), p0=(np.log(spec[band][0]), np.log(1e6)), maxfev=2000)
        except RuntimeError:
            continue
        omega0, corner = np.exp(p)
        dist = float(np.linalg.norm(r.position - loc))
        m0.append(4 * np.pi * density * vs ** 3 * dist * omega0 / R_S)
        fc.append(corner)
        if r.name == t.rec.receivers[CENTRE].name:
            example = (f[band], spec[band], omega0, corner, dist)
    return (float(np.median(m0)), float(np.median(fc)), example) if m0 else (np.nan, np.nan, None)


def spectra(t, density, vs, figdir):
    """The isolated events of run t: spectral M0 and f_c against the Hazzard-Young M0."""
    iso = np.flatnonzero(t.isolated())
    rows, ex = [], None
    for k in iso:
        m0, fc, example = event_spectrum(t, k, density, vs)
        rows.append([k, 1e6 * t.events["t_start"][k], int(t.events["cracks"][k]), t.events["M0"][k], m0, fc / 1e6,
                     m0 / t.events["M0"][k]])
        if example is not None and (ex is None or t.events["M0"][k] > ex[0]):
            ex = (t.events["M0"][k], example)
    ratio = np.array([r[6] for r in rows if np.isfinite(r[6])])
    lo, hi = fit_band(t.rec.sample_interval)
    band = f"fitted from {lo / 1e6:.2g} to {hi / 1e6:.3g} MHz"
    notes = [f"{ratio.size} isolated events, {band}; spectral over Hazzard-Young M0: median {np.median(ratio):.3g}, "
             f"log10 spread (sd) {np.std(np.log10(ratio)):.2f}"] if ratio.size else ["no isolated event"]
    write_table(figdir, "table_7_spectra", ["event", "t_start [us]", "cracks", "Hazzard-Young M0 [N m]",
                                            "spectral M0 [N m]", "f_c [MHz]", "spectral / HY"], rows,
                f"Spectra of the isolated events of {t.path.stem}: Brune fits, median over the 27 receivers", notes)
    if rows:
        fig, axs = plt.subplots(1, 2, figsize=(11, 4.5))
        if ex:
            fb, sb, o0, corner, dist = ex[1]
            axs[0].loglog(fb / 1e6, sb, color="0.3", label="displacement spectrum")
            axs[0].loglog(fb / 1e6, brune(fb, o0, corner), color=plots.PALETTE["vermillion"],
                          label=f"Brune: $f_c$ = {corner / 1e6:.2f} MHz")
            axs[0].set_xlabel("frequency [MHz]")
            axs[0].set_ylabel("|U(f)| [m s]")
            axs[0].set_title(f"Largest isolated event at the middle receiver ({1e3 * dist:.1f} mm)", fontsize=10)
            axs[0].legend(fontsize=8)
            # numbers at 1, 2, 5 of each decade
            axs[0].xaxis.set_minor_locator(matplotlib.ticker.LogLocator(subs=(2, 5)))
            for fmt in (axs[0].xaxis.set_major_formatter, axs[0].xaxis.set_minor_formatter):
                fmt(matplotlib.ticker.FormatStrFormatter("%g"))
        hy = np.array([r[3] for r in rows])
        sp = np.array([r[4] for r in rows])
        axs[1].loglog(hy, sp, "o", color=plots.PALETTE["blue"])
        lim = [min(hy.min(), np.nanmin(sp)) / 2, max(hy.max(), np.nanmax(sp)) * 2]
        axs[1].loglog(lim, lim, color="k", lw=0.8, label="1:1")
        axs[1].set_xlabel("Hazzard-Young $M_0$ [N m]")
        axs[1].set_ylabel("spectral $M_0$ [N m]")
        axs[1].set_title("Isolated events of the slowed run", fontsize=10)
        axs[1].legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(figdir / "fig_7_spectra.png", dpi=150)
        plt.close(fig)
    return rows, ratio


def p_areas(t, k, vp, vs):
    """Far-field P pulse areas [m s] of event k at every receiver: the radial displacement (from the P
    arrival on) integrated from the P arrival to the S arrival."""
    t_s, loc = t.events["t_start"][k], t.events["location"][k]
    dt, out = t.rec.sample_interval, []
    for r in t.rec.receivers:
        d = r.position - loc
        dist = np.linalg.norm(d)
        win = (t.rec.time >= t_s + dist / vp) & (t.rec.time < t_s + dist / vs)
        u = np.cumsum(r.velocity[win] @ (d / dist)) * dt
        out.append(float(np.sum(u) * dt))
    return np.array(out)


def inversions(t, density, vp, vs, figdir):
    """Moment tensors of the isolated events of run t from their P pulse areas, against Hazzard-Young's."""
    rows = []
    positions = np.array([r.position for r in t.rec.receivers])
    for k in np.flatnonzero(t.isolated()):
        G = moment_tensor.kernel(positions, t.events["location"][k], density, vp)
        m, res = moment_tensor.invert(p_areas(t, k, vp, vs), G)
        hy = t.events["tensor"][k]
        rows.append([k, int(t.events["cracks"][k]), moment_tensor.scalar_moment(hy), moment_tensor.scalar_moment(m),
                     moment_tensor.scalar_moment(m) / moment_tensor.scalar_moment(hy), moment_tensor.kagan(hy, m),
                     *moment_tensor.decompose(hy), *moment_tensor.decompose(m), res])
    kag = np.array([r[5] for r in rows])
    write_table(figdir, "table_7_moment_tensors",
                ["event", "cracks", "HY M0 [N m]", "inverted M0 [N m]", "inverted / HY", "Kagan angle [deg]",
                 "HY ISO [%]", "HY DC [%]", "HY CLVD [%]", "inv ISO [%]", "inv DC [%]", "inv CLVD [%]", "residual"], rows,
                f"Moment tensors of the isolated events of {t.path.stem}: far-field P inversion against Hazzard-Young",
                [f"Kagan angle median {np.median(kag):.0f} deg; {int(np.sum(kag < 30))} of {kag.size} under 30 deg "
                 "(a random pair of double couples averages about 90)."] if kag.size else [])
    return rows


def report_h1(rundir, figdir):
    """Chapter 6's H1 with the array: its seismogram and largest burst; the README's lines."""
    t = Triaxial(rundir / f"{H1_RUN}.h5")
    fig_seismograms(t, figdir, "fig_7_h1_seismogram", "chapter 6's H1 (20 MPa)")
    fig_burst(t, figdir, "fig_7_h1_burst")
    t0, n = readable_burst(t)
    t1, n1 = busiest(t, BURST)
    info = runs.run_info(t.path)
    balls = runs.ball_count(t.path.parent / info.scene["balls"]["file"])
    return ["## Seismograms of H1 (fig_7_h1_seismogram, fig_7_h1_burst)", "",
            f"- Chapter 6's H1 ({balls} balls, 20 MPa, to 80 % of its peak after it) with the same 27 receivers: "
            f"{t.cracks.size} cracks, {t.steps} steps in {t.wall:.0f} s, peak memory {info.peak_memory_mib:.0f} MiB; its "
            f"largest burst with {1e6 * BURST_AFTER:g} us of record after it (the figure's) {n} cracks within "
            f"{1e6 * BURST:g} us from {1e3 * t0:.3f} ms"
            + ("" if t1 == t0 else f"; the run's largest, {n1} cracks from {1e3 * t1:.3f} ms, is "
               f"{1e6 * (t.rec.time[-1] - t1):.1f} us before the run ends") + ". The run keeps the cracks' times only; its "
            "events and energy ledger are chapter 6's run. The thesis (7.3) found H1's records too noisy to tie a signal "
            "to its event and drew none of them.", ""]


def report(rundir, figdir, medium, radius, height):
    """Every table and figure of the triaxial seismograms, the spectra and tensors in `medium`
    (scenes.triaxial_medium); the README's lines."""
    density, vp, vs = medium["density"], medium["vp"], medium["vs"]
    tri = {name: Triaxial(rundir / f"{name}.h5") for name in TRIAXIAL_RUNS}
    rows = table_triaxial(tri, figdir)
    fig_seismograms(tri["triaxial"], figdir)
    fig_burst(tri["triaxial"], figdir)
    fig_array(tri["triaxial"], figdir, radius, height)
    fig_slowing(tri, figdir)
    spec, ratio = spectra(tri["triaxial_slowed"], density, vs, figdir)
    inv = inversions(tri["triaxial_slowed"], density, vp, vs, figdir)
    fc = np.array([r[5] * 1e6 for r in spec if np.isfinite(r[5])])
    (a, b) = rows
    slowed = tri["triaxial_slowed"]  # how far its receivers lie from its isolated events, in P wavelengths at f_c
    pos = np.array([r.position for r in slowed.rec.receivers])
    dist = np.linalg.norm(slowed.events["location"][slowed.isolated()][:, None, :] - pos[None, :, :], axis=2)
    lam = vp / np.median(fc) if fc.size else np.nan
    where = (f"{1e3 * dist.min():.1f} to {1e3 * dist.max():.1f} mm from the events (median {1e3 * np.median(dist):.1f} "
             f"mm; a P wavelength at the median corner frequency is {1e3 * lam:.1f} mm)" if dist.size else "")
    near = dist.size and np.median(dist) < 2 * lam
    lines = ["## Seismograms of a triaxial test (table_7_triaxial, fig_7_1_7_2_triaxial_seismogram, fig_7_3_burst, "
             "fig_7_8_array, fig_7_slowing_platens)", "",
             f"- Chapter 5's {TRIAXIAL_TEST} (20 MPa, to 1 % axial strain) with 27 receivers: {a[4]} cracks, {a[5]} events, "
             f"{a[6]} isolated; {a[1]} steps in {a[3]:.0f} s.",
             f"- The medium of its spectra and tensors is chapter 5's sample: bulk density {density:.0f} kg/m^3 "
             f"(porosity {medium['porosity']:.4f}, `{pathlib.Path(medium['genesis']).name}`), E "
             f"{medium['E'] / 1e9:.2f} GPa and nu {medium['nu']:.3f} of chapter 5's section 5.2 calibration, V_P "
             f"{vp:.0f} m/s, V_S {vs:.0f} m/s (eqs 2.33-2.34). Chapter 5's acoustic-emission monitor, which sets the "
             f"events' durations, took V_S {tri['triaxial'].monitor_vs:.1f} m/s from its default-seed sample.",
             f"- With slowing platens: {b[4]} cracks, {b[5]} events, {b[6]} isolated (median gap {b[7]:.3g} us against "
             f"{a[7]:.3g}); {b[1]} steps in {b[3]:.0f} s, {b[1] / a[1]:.2f} times the steps ({b[3] / a[3]:.2f} times the "
             "wall time, which also depends on what else the machine ran). Slowing the platens "
             "separates the bursts but not the events within one: once a cascade starts, the sample's stored strain "
             "energy drives it, not the platens.", "",
             "## Spectra of isolated events (table_7_spectra, fig_7_spectra)", ""]
    if ratio.size:
        lines.append(f"- {ratio.size} isolated events of the slowed run: spectral M0 (Brune fit, S waves) over the "
                     f"Hazzard-Young M0, median {np.median(ratio):.3g}, log10 spread {np.std(np.log10(ratio)):.2f}. The "
                     f"receivers lie {where} and hear the sample's faces, and the corner "
                     f"frequencies (median {np.median(fc) / 1e6:.2f} MHz) lie near the window's lowest fitted frequency, "
                     f"{2e-6 / ISOLATION:.1f} MHz, so the plateau is poorly resolved: a rough measure at this size.")
    else:
        lines.append("- No isolated event in the slowed run.")
    if inv:
        kag = np.array([r[5] for r in inv])
        mr = np.array([r[4] for r in inv])
        dc_hy, dc_inv = np.median([r[7] for r in inv]), np.median([r[10] for r in inv])
        lines += ["", "## Moment-tensor inversion (table_7_moment_tensors)", "",
                  f"- Far-field P inversion of the {len(inv)} isolated events' pulse areas at 27 receivers (Aki & Richards "
                  f"eq 4.29, verified on synthetic areas in analysis/tests/test_moment_tensor.py): Kagan angle to the "
                  f"Hazzard-Young tensor median {np.median(kag):.0f} deg ({int(np.sum(kag < 30))} under 30 deg); scalar "
                  f"moment inverted / HY median {np.median(mr):.3g}; DC share median {dc_inv:.0f} % inverted against "
                  f"{dc_hy:.0f} % HY. The receivers lie {where}"
                  + (", most within two wavelengths, where the far field does not hold, and the faces reflect: what does "
                     "not agree says more about the set-up than about the tensors." if near else
                     ", most beyond two wavelengths; the faces reflect.")]
    return lines + [""]
