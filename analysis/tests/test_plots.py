"""Tests for bpm_analysis.plots: figures render to PNG with real content and correct data."""

import numpy as np
import pytest
from matplotlib.figure import Figure
from matplotlib.image import imread

from bpm_analysis import plots, source, statistics


def assert_png_has_content(path, min_bytes=15_000, min_colours=30):
    assert path.exists()
    assert path.stat().st_size > min_bytes
    img = imread(path)
    assert img.ndim == 3 and img.shape[0] > 200 and img.shape[1] > 200
    rgb = np.round(img[..., :3] * 255).astype(np.uint8).reshape(-1, 3)
    assert len(np.unique(rgb, axis=0)) >= min_colours
    # not a blank page: a reasonable share of non-white pixels
    assert np.mean(np.any(rgb < 240, axis=1)) > 0.02


@pytest.fixture(scope="module")
def rng():
    return np.random.default_rng(99)


def test_hudson_plot(tmp_path, rng):
    m = rng.normal(size=(300, 6))
    t = np.sort(rng.random(300)) * 8e-3
    fig = plots.hudson_plot(m, c=t * 1e3, c_label="time [ms]")
    assert isinstance(fig, Figure)
    ax = fig.axes[0]
    # the plotted offsets are exactly the Hudson coordinates (sorted by colour value)
    coll = [c for c in ax.collections if len(c.get_offsets()) == 300]
    assert len(coll) == 1
    u, v = source.hudson_uv(m)
    np.testing.assert_allclose(np.sort(coll[0].get_offsets()[:, 0]), np.sort(u))
    texts = {t.get_text() for t in ax.texts}
    for name in ("+ISO", "-ISO", "DC", "+CLVD", "-CLVD", "+dipole", "-dipole", "+crack", "-crack"):
        assert name in texts
    assert len(fig.axes) == 2  # plot + colourbar
    p = tmp_path / "hudson.png"
    fig.savefig(p, dpi=100)
    assert_png_has_content(p)


def test_hudson_plot_into_existing_axes(rng):
    fig0 = Figure()
    ax = fig0.add_subplot(121)
    fig = plots.hudson_plot(uv=([0.1, -0.2], [0.3, 0.4]), ax=ax)
    assert fig is fig0


def test_frequency_magnitude_plot(tmp_path, rng):
    mags = np.round((-7.45 - np.log10(rng.random(3000)) / 2.0) * 10) / 10
    fig = plots.frequency_magnitude_plot(mags, fit="both")
    ax = fig.axes[0]
    assert ax.get_yscale() == "log"
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    b = statistics.b_value_lsq(mags).b
    assert any(f"LSQ b = {b:.2f}" in s for s in labels)
    assert any(s.startswith("MLE b = ") for s in labels)
    p = tmp_path / "fmd.png"
    fig.savefig(p, dpi=100)
    assert_png_has_content(p)
    with pytest.raises(ValueError):
        plots.frequency_magnitude_plot(mags, fit="nonsense")


def test_event_locations_plot(tmp_path, rng):
    n, R, H = 800, 5e-3, 20e-3
    r = R * np.sqrt(rng.random(n))
    th = 2 * np.pi * rng.random(n)
    xyz = np.c_[r * np.cos(th), r * np.sin(th), H * (rng.random(n) - 0.5)]
    mw = rng.uniform(-8.5, -6.5, n)
    fig = plots.event_locations_plot(xyz, c=mw, c_label="$M_w$", radius=R, height=H)
    assert len(fig.axes) == 4  # three views + colourbar
    assert [a.get_xlabel() for a in fig.axes[:3]] == ["x [mm]", "x [mm]", "y [mm]"]
    assert fig.axes[1].get_ylim()[1] == pytest.approx((H / 2 + 0.04 * H) * 1e3)  # z up to 10.8 mm
    p = tmp_path / "loc.png"
    fig.savefig(p, dpi=80)
    assert_png_has_content(p)


def test_events_stress_plot(tmp_path, rng):
    et = np.sort(rng.random(1500)) ** 0.3 * 8e-3
    ts = np.linspace(0, 8e-3, 200)
    stress = 240e6 * np.sin(np.pi * ts / 12e-3)
    fig = plots.events_stress_plot(et, ts, stress)
    ax, ax2 = fig.axes
    assert ax.get_ylabel() == "cumulative number of events"
    assert ax2.get_ylabel() == "axial stress [MPa]"
    np.testing.assert_allclose(ax2.lines[0].get_ydata(), stress / 1e6)  # Pa -> MPa
    assert ax.lines[0].get_ydata()[-1] == 1500
    p = tmp_path / "ev.png"
    fig.savefig(p, dpi=100)
    assert_png_has_content(p)


def test_thin_3d_ticks():
    fig = Figure()
    ax = fig.add_subplot(projection="3d")
    ax.set_xlim(-2.7, 1.0), ax.set_ylim(-3.0, 3.0)
    plots.thin_3d_ticks(ax, 3)
    for axis in (ax.xaxis, ax.yaxis):
        lo, hi = axis.get_view_interval()
        assert sum(lo <= t <= hi for t in axis.get_majorticklocs()) <= 4
