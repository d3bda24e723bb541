"""Tests for bpm_analysis.statistics (physics.md section 15)."""

import numpy as np
import pytest

from bpm_analysis import statistics as st


def gr_catalogue(rng, b, n, mc=-7.4, dm=0.1):
    """Gutenberg-Richter magnitudes, continuous from the lower bin edge, rounded to dm."""
    m = (mc - dm / 2) - np.log10(rng.random(n)) / b
    return np.round(m / dm) * dm


@pytest.fixture(scope="module")
def gr15():
    return gr_catalogue(np.random.default_rng(20240601), 1.5, 5000)


def test_mle_recovers_b15(gr15):
    r = st.b_value_mle(gr15, mc=-7.4)
    assert r.n == 5000
    assert abs(r.b - 1.5) < 3 * r.b_err
    assert r.b_err == pytest.approx(1.5 / np.sqrt(5000), rel=0.1)
    # a is consistent with the count above Mc
    assert 10 ** (r.a - r.b * -7.4) == pytest.approx(5000)
    rb = st.b_value_mle(gr15, mc=-7.4, estimator="bender")
    assert abs(rb.b - 1.5) < 3 * rb.b_err


def test_lsq_recovers_b15(gr15):
    r = st.b_value_lsq(gr15)  # thesis range -7.4 .. -6.3
    assert r.method == "lsq" and r.n == 12
    assert abs(r.b - 1.5) < 0.15
    assert 0 < r.b_err < 0.1


def test_mle_physics_md_check_b1():
    # physics.md 15.2 notes: b = 1, N = 1e4 -> MLE within +-0.03, Shi-Bolt sigma ~ 0.01
    m = gr_catalogue(np.random.default_rng(11), 1.0, 10_000, mc=-8.0)
    r = st.b_value_mle(m, mc=-8.0)
    assert abs(r.b - 1.0) < 0.03
    assert r.b_err == pytest.approx(0.01, rel=0.1)


def test_mle_ignores_events_below_mc():
    rng = np.random.default_rng(5)
    m = gr_catalogue(rng, 1.2, 4000, mc=-7.0)
    junk = np.full(3000, -7.6)  # incomplete small events below Mc
    r1 = st.b_value_mle(m, -7.0)
    r2 = st.b_value_mle(np.r_[m, junk, np.nan], -7.0)
    assert r1.b == pytest.approx(r2.b) and r2.n == 4000


def test_truncated_mle_page():
    rng = np.random.default_rng(8)
    b, L, n = 1.2, 1.5, 20_000
    beta = b * np.log(10)
    x = -np.log1p(-rng.random(n) * (1 - np.exp(-beta * L))) / beta  # truncated exponential
    m = np.round((-7.45 + x) * 10) / 10
    r = st.b_value_mle_truncated(m, mc=-7.4, mmax=-6.0)
    assert abs(r.b - b) < 3 * r.b_err
    # the untruncated estimator is biased high on this catalogue
    assert st.b_value_mle(m, -7.4).b > r.b + 3 * r.b_err


def test_completeness_magnitude_rule():
    counts = {-7.5: 10, -7.4: 40, -7.3: 90, -7.2: 60, -7.1: 40, -7.0: 20}
    m = np.concatenate([np.full(c, k) for k, c in counts.items()])
    assert st.completeness_magnitude(m) == pytest.approx(-7.1)  # mode -7.3 + 0.2
    assert st.completeness_magnitude(m, correction=0.0) == pytest.approx(-7.3)
    centres, inc, cum = st.magnitude_histogram(m)
    np.testing.assert_allclose(centres, sorted(counts))
    np.testing.assert_array_equal(inc, [counts[k] for k in sorted(counts)])
    assert cum[0] == m.size and cum[-1] == 20


def test_temporal_b_detects_change():
    rng = np.random.default_rng(9)
    m = np.r_[gr_catalogue(rng, 1.0, 3000), gr_catalogue(rng, 2.0, 3000)]
    t = np.arange(m.size) * 1e-6
    perm = rng.permutation(m.size)  # input order must not matter
    r = st.b_value_temporal(t[perm], m[perm], window=500, overlap=0.5, mc=-7.4)
    assert len(r.b) == (6000 - 500) // 250 + 1
    assert np.all(np.diff(r.t_mid) > 0)
    assert r.t_start[0] == 0.0 and r.t_end[-1] == pytest.approx(t[-1])
    assert np.all(np.abs(r.b[:5] - 1.0) < 0.15)
    assert np.all(np.abs(r.b[-5:] - 2.0) < 0.3)
    assert np.all(r.n == 500)
    rl = st.b_value_temporal(t, m, window=1000, overlap=0.0, method="lsq")
    assert len(rl.b) == 6 and rl.b[0] < rl.b[-1]


def test_correlation_integral_exact():
    x = np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0]])
    # pair distances 1, 1, 1, 2, 2, 3
    np.testing.assert_allclose(st.correlation_integral(x, [0.5, 1.5, 2.5, 3.0]),
                               np.array([0, 3, 5, 6]) / 6.0)


@pytest.fixture(scope="module")
def rng_d():
    return np.random.default_rng(12345)


def test_dimension_line(rng_d):
    d = np.array([1.0, 2.0, 0.5]) / np.linalg.norm([1.0, 2.0, 0.5])
    pts = np.outer(rng_d.random(2000) * 0.02, d) + [0.001, -0.002, 0.003]
    r = st.correlation_dimension(pts)
    assert abs(r.D - 1.0) < 0.1
    assert 0 < r.D_err < 0.05
    assert r.extent == pytest.approx(0.02, rel=0.05)


def test_dimension_plane(rng_d):
    xy = rng_d.random((2000, 2))
    pts = np.c_[xy, np.zeros(2000)]
    # tilt the plane so the test does not depend on axis alignment
    c, s = np.cos(0.6), np.sin(0.6)
    pts = pts @ np.array([[1, 0, 0], [0, c, -s], [0, s, c]]).T
    r = st.correlation_dimension(pts)
    assert abs(r.D - 2.0) < 0.15


def test_dimension_cube(rng_d):
    r = st.correlation_dimension(rng_d.random((2000, 3)))
    assert abs(r.D - 3.0) < 0.25
    assert r.r_min == pytest.approx(2 * r.mean_nn)
    assert r.r_max == pytest.approx(0.25 * r.extent)


def test_dimension_explicit_range_and_errors(rng_d):
    pts = rng_d.random((500, 3))
    r = st.correlation_dimension(pts, r_min=0.1, r_max=0.2, n_r=5)
    assert r.r_min == 0.1 and r.r_max == 0.2 and len(r.r) == 5
    with pytest.raises(ValueError):
        st.correlation_dimension(pts, r_min=0.3, r_max=0.2)


def test_energy_magnitude_fit():
    rng = np.random.default_rng(13)
    mw = rng.uniform(-9.0, -6.0, 800)
    loge = 1.86 * mw + 8.36 + rng.normal(0, 0.25, mw.size)
    e = 10**loge
    e[:20] = 0.0  # zero-energy events are dropped
    f = st.energy_magnitude_fit(mw, e)
    assert f.n == 780
    assert abs(f.slope - 1.86) < 3 * f.slope_err
    assert abs(f.intercept - 8.36) < 3 * f.intercept_err
    assert 0 < f.slope_err < 0.05


def test_linear_fit_exact_line():
    f = st.linear_fit([0, 1, 2, 3], [1, 3, 5, 7])
    assert f.slope == pytest.approx(2.0) and f.intercept == pytest.approx(1.0)
    assert f.slope_err == pytest.approx(0.0, abs=1e-12) and f.r == pytest.approx(1.0)


def test_lsq_needs_points():
    with pytest.raises(ValueError):
        st.b_value_lsq(np.array([-7.4, -7.3]), -7.4, -6.3)


@pytest.mark.parametrize("mags, mc, dm, message", [
    ([-7.0] * 20, -7.4, 0.1, "all 20 magnitudes above Mc are equal"),
    ([-7.0] * 20, -7.0, 0.0, "all 20 magnitudes above Mc are equal"),
    ([-7.0, -6.9], -7.0, -0.1, "bin width must be >= 0"),
])
def test_b_value_of_a_degenerate_catalogue_is_refused(mags, mc, dm, message):
    with pytest.raises(ValueError, match=message):
        st.b_value_mle(mags, mc, dm)


def test_a_zero_bin_width_is_refused_where_bins_are_counted():
    with pytest.raises(ValueError, match="bin width must be > 0"):
        st.magnitude_histogram([-7.0, -6.9], dm=0.0)
    with pytest.raises(ValueError, match="bin width must be > 0"):
        st.b_value_lsq([-7.0, -6.9, -6.8], dm=0.0)


@pytest.mark.parametrize("b", [1.0, 2.0])
def test_estimators_are_unbiased_and_their_errors_cover_the_truth_in_about_68_percent(b):
    # 200 synthetic catalogues of 2,000 events binned at 0.1 (issue 16): before, the Utsu form read 1.965 for
    # b = 2, the continuous truncated form 0.986 / 1.955, and the least-squares error covered b in 20 %
    rng = np.random.default_rng(1)
    fits = {"bender": [], "truncated": [], "lsq": []}
    for _ in range(200):
        m = gr_catalogue(rng, b, 2000)
        fits["bender"].append(st.b_value_mle(m, -7.4))
        fits["truncated"].append(st.b_value_mle_truncated(m, -7.4, float(m.max())))
        fits["lsq"].append(st.b_value_lsq(m, -7.4, -7.4 + 1.1 / b))  # the thesis' width of range, scaled with 1/b
    for name, rs in fits.items():
        bs = np.array([r.b for r in rs])
        covered = np.mean([abs(r.b - b) <= r.b_err for r in rs])
        assert abs(bs.mean() / b - 1) < (0.01 if name != "lsq" else 0.02), name
        assert 0.60 <= covered <= 0.76, (name, covered)


def test_the_utsu_form_reads_low_on_binned_magnitudes():
    # kept for comparison only: -1.7 % at b = 2 on catalogues of 2,000 events binned at 0.1
    rng = np.random.default_rng(1)
    utsu = np.mean([st.b_value_mle(gr_catalogue(rng, 2.0, 2000), -7.4, estimator="utsu").b for _ in range(50)])
    assert utsu < 1.98


def test_lsq_refuses_a_catalogue_whose_counts_do_not_fall():
    with pytest.raises(ValueError, match="do not fall"):
        st.b_value_lsq([-6.3])
    with pytest.raises(ValueError, match="do not fall"):
        st.b_value_lsq([-6.5] * 50, -7.4, -6.5)
    r = st.b_value_lsq(gr_catalogue(np.random.default_rng(3), 1.5, 3000), m_lo=None)
    assert r.mc == st.completeness_magnitude(gr_catalogue(np.random.default_rng(3), 1.5, 3000))


def test_mle_rounds_continuous_magnitudes_to_the_grid_first():
    # The solver's magnitudes are continuous. Taken as they are above Mc while the formula assumes the bin
    # edge Mc - dm/2, the estimate read b 2.21 where it is 2.78 (S7 of chapter 5 at full size).
    m = gr_catalogue(np.random.default_rng(9), 2.0, 3000)
    jitter = np.random.default_rng(10).uniform(-0.0499, 0.0499, m.size)
    for estimator in ("bender", "utsu"):
        assert st.b_value_mle(m + jitter, -7.4, estimator=estimator).b == pytest.approx(
            st.b_value_mle(m, -7.4, estimator=estimator).b, rel=1e-12)
    assert st.b_value_mle_truncated(m + jitter, -7.4, -6.5).b == pytest.approx(st.b_value_mle_truncated(m, -7.4, -6.5).b)
