"""Matplotlib figures for AE catalogues (thesis Figs 2.5, 5.5, 5.8-5.10, 5.12).

Figures are built with :class:`matplotlib.figure.Figure` on an Agg canvas, so nothing
here touches pyplot's global state or needs a display; save with ``fig.savefig(path)``.
Every function returns the Figure and accepts an existing axes (``ax=``, or ``axes=``
for the three-panel location plot) to draw into instead.

Inputs are SI (m, s, Pa); the ``*_unit`` arguments only rescale the axes for display.
"""

from __future__ import annotations

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Rectangle

from . import source, statistics

__all__ = [
    "PALETTE",
    "use_style",
    "thin_3d_ticks",
    "hudson_grid",
    "hudson_plot",
    "frequency_magnitude_plot",
    "event_locations_plot",
    "events_stress_plot",
]

# Okabe & Ito (2008) colours, told apart with every common colour-vision deficiency.
PALETTE = {"black": "#000000", "orange": "#E69F00", "sky": "#56B4E9", "green": "#009E73", "yellow": "#F0E442",
           "blue": "#0072B2", "vermillion": "#D55E00", "purple": "#CC79A7"}


def use_style():
    """The project's figure style for pyplot figures: the Okabe-Ito colour cycle (PALETTE)."""
    import matplotlib
    from cycler import cycler
    order = ("blue", "vermillion", "green", "orange", "purple", "sky", "black", "yellow")
    matplotlib.rcParams["axes.prop_cycle"] = cycler(color=[PALETTE[k] for k in order])


def thin_3d_ticks(ax, nbins: int = 4):
    """At most ``nbins`` ticks on the horizontal axes of a 3-D view, so that their labels do not run together."""
    from matplotlib.ticker import MaxNLocator
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_locator(MaxNLocator(nbins))


_LENGTH = {"m": 1.0, "mm": 1e3, "um": 1e6}
_TIME = {"s": 1.0, "ms": 1e3, "us": 1e6}
_STRESS = {"Pa": 1.0, "kPa": 1e-3, "MPa": 1e-6, "GPa": 1e-9}


def _figure(figsize):
    fig = Figure(figsize=figsize, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _fig_ax(ax, figsize):
    if ax is not None:
        return ax.figure, ax
    fig = _figure(figsize)
    return fig, fig.add_subplot()


def _scale(table, unit, what):
    try:
        return table[unit]
    except KeyError:
        raise ValueError(f"unknown {what} unit {unit!r}; one of {sorted(table)}") from None


# --------------------------------------------------------------------------------------
# Hudson plot
# label offsets (points) that put each name outside the diamond or clear of the grid
_HUDSON_LABEL_OFFSETS = {
    "+ISO": (0, 7, "center", "bottom"),
    "-ISO": (0, -7, "center", "top"),
    "DC": (5, -5, "left", "top"),
    "+CLVD": (-6, 0, "right", "center"),
    "-CLVD": (6, 0, "left", "center"),
    "+dipole": (-6, 3, "right", "bottom"),
    "-dipole": (6, -3, "left", "top"),
    "+crack": (-6, 3, "right", "bottom"),
    "-crack": (6, -3, "left", "top"),
}
# names drawn off their point, at this (u, v), joined to it by a thin line: DC sits at the crowded centre;
# k > 0, T > 0 between it and the k = 0.25 line holds few events
_HUDSON_LEADERS = {"DC": (0.32, 0.2)}


def hudson_grid(ax, k_levels=(-0.75, -0.5, -0.25, 0.25, 0.5, 0.75), T_levels=(-0.5, 0.5),
                reference_points: bool = True, level_labels: bool = True):
    """Draw the Hudson et al. (1989) skewed-diamond reference grid on ``ax`` (thesis Fig 2.5).

    Draws the outline (vertices (0, 1), (4/3, 1/3), (0, -1), (-4/3, -1/3)), the k = 0 and
    T = 0 axes, dotted lines of constant k (``k_levels``) and constant T (``T_levels``),
    and labelled reference mechanisms (+/-ISO, DC, +/-CLVD, +/-dipole, +/-crack for
    Poisson's ratio 0.25). Coordinates are the (u, v) of :func:`source.hudson_uv_from_kT`.
    """
    grey = "0.55"
    outline = np.array([(0, 1), (4 / 3, 1 / 3), (0, -1), (-4 / 3, -1 / 3), (0, 1)])
    ax.plot(outline[:, 0], outline[:, 1], color="k", lw=1.2, zorder=2)
    s = np.linspace(-1.0, 1.0, 801)
    for k in (0.0, *k_levels):
        u, v = source.hudson_uv_from_kT(np.full_like(s, k), s)
        ax.plot(u, v, color=grey if k else "0.3", lw=0.8 if k == 0 else 0.6,
                ls="-" if k == 0 else ":", zorder=1)
        if level_labels and k:
            # k > 0 at the upper-right edge (T = +1), k < 0 at the lower-left edge (T = -1)
            ue, ve = source.hudson_uv_from_kT(k, 1.0 if k > 0 else -1.0)
            off, ha, va = ((4, 2), "left", "bottom") if k > 0 else ((-4, -2), "right", "top")
            ax.annotate(f"$k$ = {k:g}", (ue, ve), xytext=off, textcoords="offset points",
                        fontsize=6.5, color=grey, ha=ha, va=va)
    for T in (0.0, *T_levels):
        u, v = source.hudson_uv_from_kT(s, np.full_like(s, T))
        ax.plot(u, v, color=grey if T else "0.3", lw=0.8 if T == 0 else 0.6,
                ls="-" if T == 0 else ":", zorder=1)
        if level_labels and T:
            ue, ve = source.hudson_uv_from_kT(0.0, T)
            ax.annotate(f"$T$ = {T:g}", (ue, ve), xytext=(3, -3), textcoords="offset points",
                        fontsize=6.5, color=grey, ha="left", va="top", zorder=5,
                        bbox=dict(fc="w", ec="none", alpha=0.7, pad=0.3))
    if reference_points:
        for name, t in source.HUDSON_REFERENCE_TENSORS.items():
            u, v = source.hudson_uv(t)
            ax.plot(u, v, "o", ms=3.5, mfc="w", mec="k", mew=0.9, zorder=4)
            dx, dy, ha, va = _HUDSON_LABEL_OFFSETS[name]
            if name in _HUDSON_LEADERS:
                ax.annotate(name, (u, v), xytext=_HUDSON_LEADERS[name], textcoords="data", fontsize=8, ha="center",
                            va="center", zorder=5, bbox=dict(fc="w", ec="none", alpha=0.7, pad=0.4),
                            arrowprops=dict(arrowstyle="-", lw=0.6, color="0.3", shrinkA=0, shrinkB=2))
                continue
            ax.annotate(name, (u, v), xytext=(dx, dy), textcoords="offset points",
                        fontsize=8, ha=ha, va=va, zorder=5,
                        bbox=dict(fc="w", ec="none", alpha=0.7, pad=0.4))
    ax.set_aspect("equal")
    ax.set_xlim(-1.62, 1.62)
    ax.set_ylim(-1.2, 1.2)
    ax.set_axis_off()


def hudson_plot(tensors=None, *, uv=None, c=None, ax=None, c_label: str | None = None,
                cmap: str = "viridis", s: float = 14.0, color: str = "C3", alpha: float = 0.75,
                title: str | None = None, grid_kwargs: dict | None = None,
                figsize=(6.0, 4.9)) -> Figure:
    """Hudson source-type plot of moment tensors with its reference grid.

    Parameters
    ----------
    tensors : array_like, optional
        Moment tensors ``(N, 3, 3)`` or ``(N, 6)`` [N*m] (scale does not matter).
    uv : (u, v), optional
        Pre-computed Hudson coordinates instead of ``tensors``.
    c : array_like, optional
        Values to colour points by (e.g. time [s] or Mw); adds a colourbar labelled ``c_label``.
    ax : Axes, optional
        Draw into this axes.
    grid_kwargs : dict, optional
        Passed to :func:`hudson_grid`.
    """
    fig, ax = _fig_ax(ax, figsize)
    hudson_grid(ax, **(grid_kwargs or {}))
    if tensors is not None and uv is not None:
        raise ValueError("give tensors or uv, not both")
    if tensors is not None:
        uv = source.hudson_uv(tensors)
    if uv is not None:
        u, v = (np.atleast_1d(np.asarray(a, float)) for a in uv)
        if c is None:
            ax.scatter(u, v, s=s, color=color, alpha=alpha, lw=0, zorder=3,
                       label=f"{u.size} events")
        else:
            c = np.asarray(c, float)
            order = np.argsort(c, kind="stable")
            sc = ax.scatter(u[order], v[order], c=c[order], s=s, cmap=cmap, alpha=alpha,
                            lw=0, zorder=3)
            cb = fig.colorbar(sc, ax=ax, shrink=0.7, pad=0.0, fraction=0.05)
            if c_label:
                cb.set_label(c_label)
    if title:
        ax.set_title(title)
    return fig


# --------------------------------------------------------------------------------------
def frequency_magnitude_plot(mags, *, dm: float = 0.1, fit: str | None = "lsq",
                             m_range=(-7.4, -6.3), mc: float | None = None, ax=None,
                             color: str = "k", label: str | None = None,
                             incremental: bool = True, shade: bool = True, figsize=(6.0, 4.5)) -> Figure:
    """Frequency-magnitude distribution with a Gutenberg-Richter fit (thesis Fig 5.10).

    Filled circles: cumulative N(>= M); open squares: incremental counts per dm bin.
    ``fit``: "lsq" (least squares over ``m_range``, shaded), "mle" (Aki-Utsu above
    ``mc``; ``mc=None`` uses :func:`statistics.completeness_magnitude`), "both" or None.
    The legend shows b with its standard error; ``shade=False`` leaves the LSQ range unshaded (for a
    second distribution on the same axes).

    Parameters
    ----------
    mags : array_like, moment magnitudes [-].
    """
    fig, ax = _fig_ax(ax, figsize)
    centres, inc, cum = statistics.magnitude_histogram(mags, dm)
    pre = f"{label}: " if label else ""
    ax.semilogy(centres, cum, "o", color=color, ms=4.5, label=f"{pre}cumulative N(≥M)")
    if incremental:
        nz = inc > 0
        ax.semilogy(centres[nz], inc[nz], "s", mfc="none", mec=color, ms=4.5, mew=0.9,
                    alpha=0.7, label=f"{pre}per {dm:g} bin")
    if fit not in (None, "lsq", "mle", "both"):
        raise ValueError(f"unknown fit {fit!r}")
    if fit in ("lsq", "both"):
        r = statistics.b_value_lsq(mags, m_range[0], m_range[1], dm)
        x = np.linspace(m_range[0], m_range[1], 50)
        if shade:
            ax.axvspan(m_range[0], m_range[1], fc="0.93", ec="0.8", zorder=0, lw=0.8,
                       label=f"LSQ range {m_range[0]:g} to {m_range[1]:g}")
        ax.semilogy(x, 10 ** (r.a - r.b * x), "-", color=color, lw=1.6,
                    label=f"{pre}LSQ b = {r.b:.2f} ± {r.b_err:.2f}")
    if fit in ("mle", "both"):
        mc_ = statistics.completeness_magnitude(mags, dm) if mc is None else mc
        r = statistics.b_value_mle(mags, mc_, dm)
        x = np.linspace(mc_, centres.max(), 50)
        ax.semilogy(x, 10 ** (r.a - r.b * x), "--", color=color, lw=1.6,
                    label=f"{pre}MLE b = {r.b:.2f} ± {r.b_err:.2f} ($M_c$ = {mc_:.1f})")
    ax.set_xlabel("moment magnitude $M_w$")
    ax.set_ylabel("number of events")
    ax.set_ylim(bottom=0.7)
    ax.grid(True, which="major", color="0.85", lw=0.6)
    ax.legend(fontsize=8, frameon=False)
    return fig


# --------------------------------------------------------------------------------------
def event_locations_plot(xyz, c=None, *, c_label: str | None = None, radius: float | None = None,
                         height: float | None = None, axes=None, length_unit: str = "mm",
                         cmap: str = "viridis", s=6.0, color: str = "C3", alpha: float = 0.8,
                         vmin=None, vmax=None, title: str | None = None,
                         figsize=(11.0, 5.2)) -> Figure:
    """Event locations in map view (x-y) and two side views (x-z, y-z) (thesis Fig 5.9).

    Parameters
    ----------
    xyz : (N, 3) array_like
        Locations [m], specimen frame (axis = z, origin at the specimen centre).
    c : array_like, optional
        Colour values, e.g. event time [s] or Mw; one colourbar for all panels.
    radius, height : float, optional
        Specimen cylinder radius and height [m], drawn as outlines (circle in map view,
        rectangle in side views; with only one given, the matching lines).
    axes : sequence of three Axes, optional
        Draw into these (map, x-z, y-z).
    length_unit : "m", "mm" or "um" for the axis labels.
    """
    f = _scale(_LENGTH, length_unit, "length")
    p = np.asarray(xyz, dtype=float).reshape(-1, 3) * f
    if axes is None:
        fig = _figure(figsize)
        axes = fig.subplots(1, 3)
    else:
        axes = list(axes)
        if len(axes) != 3:
            raise ValueError("axes must hold three Axes")
        fig = axes[0].figure
    if c is not None:
        c = np.asarray(c, float).ravel()
        order = np.argsort(c, kind="stable")
        p, c = p[order], c[order]
        if vmin is None:
            vmin = float(np.nanmin(c)) if c.size else None
        if vmax is None:
            vmax = float(np.nanmax(c)) if c.size else None
    views = ((0, 1, "map view"), (0, 2, "side view x-z"), (1, 2, "side view y-z"))
    sc = None
    for ax, (i, j, name) in zip(axes, views):
        if c is None:
            ax.scatter(p[:, i], p[:, j], s=s, color=color, alpha=alpha, lw=0)
        else:
            sc = ax.scatter(p[:, i], p[:, j], c=c, s=s, cmap=cmap, vmin=vmin, vmax=vmax,
                            alpha=alpha, lw=0)
        R = None if radius is None else radius * f
        H = None if height is None else height * f
        outline = dict(fill=False, ec="0.3", lw=1.0, zorder=0)
        if j == 1 and R is not None:
            ax.add_patch(Circle((0, 0), R, **outline))
        elif j == 2:
            if R is not None and H is not None:
                ax.add_patch(Rectangle((-R, -H / 2), 2 * R, H, **outline))
            elif R is not None:
                for x0 in (-R, R):
                    ax.axvline(x0, color="0.3", lw=1.0, zorder=0)
            elif H is not None:
                for z0 in (-H / 2, H / 2):
                    ax.axhline(z0, color="0.3", lw=1.0, zorder=0)
        names = "xyz"
        ax.set_xlabel(f"{names[i]} [{length_unit}]")
        ax.set_ylabel(f"{names[j]} [{length_unit}]")
        ax.set_title(name, fontsize=10)
        ax.set_aspect("equal", adjustable="box")
        if R is not None:
            pad = 0.08 * R
            ax.set_xlim(-R - pad, R + pad)
            if j == 1:
                ax.set_ylim(-R - pad, R + pad)
        if j == 2 and H is not None:
            ax.set_ylim(-H / 2 - 0.04 * H, H / 2 + 0.04 * H)
        ax.tick_params(labelsize=8)
    if sc is not None:
        cb = fig.colorbar(sc, ax=list(axes), shrink=0.85, pad=0.02)
        if c_label:
            cb.set_label(c_label)
    if title:
        fig.suptitle(title)
    return fig


# --------------------------------------------------------------------------------------
def events_stress_plot(event_times, stress_times=None, stress=None, *, ax=None,
                       time_unit: str = "ms", stress_unit: str = "MPa",
                       stress_label: str = "axial stress", figsize=(6.5, 4.2)) -> Figure:
    """Cumulative number of events and stress against time on twin axes (thesis Fig 5.8).

    Parameters
    ----------
    event_times : array_like, event times [s].
    stress_times, stress : array_like, optional
        Stress history: times [s] and stress [Pa] (compression positive).
    ax : Axes, optional
        Axes for the event count; the stress goes on its twin (right) axis.
    time_unit, stress_unit : display units ("s"/"ms"/"us", "Pa"/"kPa"/"MPa"/"GPa").
    """
    ft = _scale(_TIME, time_unit, "time")
    fs = _scale(_STRESS, stress_unit, "stress")
    fig, ax = _fig_ax(ax, figsize)
    t = np.sort(np.asarray(event_times, float).ravel()) * ft
    n = np.arange(1, t.size + 1)
    t0 = min(t[0], 0.0) if t.size else 0.0
    if stress_times is not None and len(stress_times):
        t0 = min(t0, float(np.min(stress_times)) * ft)
    h1 = ax.step(np.r_[t0, t], np.r_[0, n], where="post", color="k", lw=1.4,
                 label="cumulative events")
    ax.set_xlabel(f"time [{time_unit}]")
    ax.set_ylabel("cumulative number of events")
    ax.set_ylim(bottom=0)
    ax.grid(True, color="0.88", lw=0.6)
    handles = list(h1)
    if stress is not None:
        if stress_times is None:
            raise ValueError("stress needs stress_times")
        ax2 = ax.twinx()
        h2 = ax2.plot(np.asarray(stress_times, float) * ft, np.asarray(stress, float) * fs,
                      color="C0", lw=1.4, label=stress_label.lower())
        ax2.set_ylabel(f"{stress_label} [{stress_unit}]", color="C0")
        ax2.tick_params(axis="y", colors="C0")
        ax2.spines["right"].set_color("C0")
        ax2.set_ylim(bottom=0)
        handles += h2
    ax.legend(handles=handles, loc="upper left", fontsize=8, frameon=False)
    return fig
