"""Event statistics (physics.md section 15, thesis sections 2.5.4 and 5.2.3-5.2.4).

Magnitudes are moment magnitudes Mw [-]; locations in m; times in s; energies in J.

Rules chosen here (the thesis does not state them):

* Magnitude bin width dm = 0.1; magnitudes are treated as rounded to that grid.
* Completeness magnitude Mc (:func:`completeness_magnitude`): maximum curvature, i.e.
  the centre of the incremental 0.1 bin holding the most events, plus a correction of
  +0.2 (Wiemer & Wyss 2000; Woessner & Wiemer 2005 found maxc underestimates Mc by
  about 0.2).
* Correlation-dimension fit range (:func:`correlation_dimension`): r from twice the mean
  nearest-neighbour distance to 1/4 of the cloud extent, the extent being the length of
  a uniform segment with the variance of the cloud's major principal axis,
  sqrt(12 * lambda_max). For a 10 mm x 20 mm specimen-filling cloud that upper limit
  is 5 mm, i.e. the specimen radius (physics.md 15.2).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

__all__ = [
    "LinearFit",
    "BValue",
    "linear_fit",
    "b_value_lsq",
    "b_value_mle",
    "b_value_mle_truncated",
    "completeness_magnitude",
    "magnitude_histogram",
    "TemporalB",
    "b_value_temporal",
    "correlation_integral",
    "CorrelationDimension",
    "correlation_dimension",
    "energy_magnitude_fit",
]

LOG10_E = np.log10(np.e)
LN10 = np.log(10.0)


# --------------------------------------------------------------------------------------
# generic least squares
class LinearFit(NamedTuple):
    """Ordinary least-squares line y = intercept + slope * x with standard errors."""

    slope: float
    intercept: float
    slope_err: float
    intercept_err: float
    r: float  # Pearson correlation coefficient
    n: int


def linear_fit(x, y) -> LinearFit:
    """OLS fit y = a + s x; standard errors from the residual variance with n - 2 dof.

    sigma_s = sqrt(S_res/(n-2) / sum (x - xbar)^2),
    sigma_a = sigma_s * sqrt(sum x^2 / n). NaN errors when n < 3.
    """
    x = np.asarray(x, dtype=float).ravel()
    y = np.asarray(y, dtype=float).ravel()
    n = x.size
    if n < 2:
        raise ValueError("need at least two points for a line")
    xm, ym = x.mean(), y.mean()
    sxx = np.sum((x - xm) ** 2)
    if sxx == 0:
        raise ValueError("x values are all equal")
    slope = np.sum((x - xm) * (y - ym)) / sxx
    icpt = ym - slope * xm
    res = y - (icpt + slope * x)
    if n > 2:
        s2 = np.sum(res**2) / (n - 2)
        se_s = np.sqrt(s2 / sxx)
        se_a = se_s * np.sqrt(np.sum(x**2) / n)
    else:
        se_s = se_a = np.nan
    syy = np.sum((y - ym) ** 2)
    r = np.sum((x - xm) * (y - ym)) / np.sqrt(sxx * syy) if syy > 0 else np.nan
    return LinearFit(float(slope), float(icpt), float(se_s), float(se_a), float(r), int(n))


# --------------------------------------------------------------------------------------
# Gutenberg-Richter
class BValue(NamedTuple):
    """Gutenberg-Richter fit log10 N(>= M) = a - b M.

    b, b_err : b-value and its standard error [-].
    a : a-value [-], such that 10**(a - b M) is the number of events with magnitude >= M.
    n : number of events used (MLE) or number of cumulative points fitted (LSQ).
    mc : lower magnitude limit of the fit (Mc or the range start) [-].
    mmax : upper limit (LSQ range end or truncation magnitude; NaN for plain MLE) [-].
    method : "lsq", "mle-utsu", "mle-bender" or "mle-truncated".
    """

    b: float
    b_err: float
    a: float
    n: int
    mc: float
    mmax: float
    method: str


def _tol(dm: float) -> float:
    return 1e-6 * dm


def _binned(mags, dm: float):
    """Magnitudes rounded to the dm grid (the module's rule; unchanged for dm = 0)."""
    m = np.asarray(mags, dtype=float).ravel()
    return np.round(m / dm) * dm if dm > 0 else m


def _bin_width(dm: float):
    if not dm > 0:
        raise ValueError(f"dm = {dm!r}: the magnitude bin width must be > 0")


def magnitude_histogram(mags, dm: float = 0.1):
    """Incremental and cumulative counts on the dm grid.

    Returns
    -------
    centres : ndarray
        Bin centres k*dm covering all magnitudes (magnitudes are rounded to the grid) [-].
    incremental : ndarray of int
        Number of events in each bin.
    cumulative : ndarray of int
        N(M >= centre).
    """
    _bin_width(dm)
    m = np.asarray(mags, dtype=float).ravel()
    m = m[np.isfinite(m)]
    if m.size == 0:
        return np.array([]), np.array([], dtype=int), np.array([], dtype=int)
    idx = np.round(m / dm).astype(np.int64)
    lo, hi = idx.min(), idx.max()
    inc = np.bincount(idx - lo, minlength=hi - lo + 1)
    cum = np.cumsum(inc[::-1])[::-1]
    centres = np.round(np.arange(lo, hi + 1) * dm, 10)
    return centres, inc, cum


def _grid_classes(m, mk, dm):
    """For each magnitude, the highest grid point M_k it reaches (M >= M_k, within dm * 1e-6); -1 below M_0."""
    return np.searchsorted(mk - _tol(dm), m, side="right") - 1


def _cumulative_counts(class_counts):
    """N(M >= M_k) for every grid point from the counts of the classes -1, 0, .., nk - 1."""
    return np.cumsum(class_counts[::-1])[::-1][1:]


def _lsq_slope(mk, N):
    keep = N > 0
    return linear_fit(mk[keep], np.log10(N[keep]))


def b_value_lsq(mags, m_lo: float | None = -7.4, m_hi: float = -6.3, dm: float = 0.1, bootstrap: int = 200,
                seed: int = 0) -> BValue:
    """Least-squares b-value on cumulative counts (thesis method; physics.md 15.1).

    Fits log10 N_k = a - b M_k (OLS) with N_k = number of events with M >= M_k at the
    grid magnitudes M_k = m_lo, m_lo + dm, ..., m_hi; points with N_k = 0 are dropped.
    Default range -7.4..-6.3 is the thesis' (section 5.2.4); m_lo=None starts it at the completeness
    magnitude (:func:`completeness_magnitude`).

    b_err is the standard deviation of b over ``bootstrap`` resamples of the catalogue (drawn with a
    fixed ``seed``, so the same catalogue gives the same error): the OLS error of the line understates
    the true one about 3.5-fold, since cumulative counts are correlated (on synthetic catalogues of 2,000
    events it covered the true b in 20 % of them; the bootstrap error in about 68 %,
    analysis/tests/test_statistics.py). A catalogue whose counts in the range do not fall (one event,
    or one magnitude) is refused.
    """
    _bin_width(dm)
    m = np.asarray(mags, dtype=float).ravel()
    m = m[np.isfinite(m)]
    if m_lo is None:
        m_lo = completeness_magnitude(m, dm)
    nk = int(np.floor((m_hi - m_lo) / dm + 0.5)) + 1
    mk = m_lo + dm * np.arange(nk)
    counts = np.bincount(_grid_classes(m, mk, dm) + 1, minlength=nk + 1)
    N = _cumulative_counts(counts)
    keep = N > 0
    if keep.sum() < 3:
        raise ValueError("fewer than three non-empty cumulative points in the range")
    if np.unique(N[keep]).size < 2:
        raise ValueError(f"the cumulative counts in [{m_lo:g}, {m_hi:g}] do not fall ({N[keep][0]} events at every "
                         "magnitude): a catalogue of one event or one magnitude there has no b")
    fit = _lsq_slope(mk, N)
    b_err = np.nan
    if bootstrap:
        # A resample of the events is a multinomial redraw of how many reach each grid point.
        draws = np.random.default_rng(seed).multinomial(m.size, counts / m.size, size=bootstrap)
        bs = []
        for d in draws:
            Nb = _cumulative_counts(d)
            if (Nb > 0).sum() >= 3 and np.unique(Nb[Nb > 0]).size >= 2:
                bs.append(-_lsq_slope(mk, Nb).slope)
        b_err = float(np.std(bs, ddof=1)) if len(bs) > 1 else np.nan
    return BValue(-fit.slope, b_err, fit.intercept, int(keep.sum()), float(m_lo), m_hi, "lsq")


def b_value_mle(mags, mc: float, dm: float = 0.1, estimator: str = "bender") -> BValue:
    """Maximum-likelihood b-value above a completeness magnitude Mc (physics.md 15.1).

    estimator="bender" (default): exact MLE for magnitudes rounded to dm (Bender 1983),
        b = ln(1 + dm/(Mbar - Mc)) / (dm ln 10).
    estimator="utsu": Aki (1965) with Utsu's binning correction,
        b = log10(e) / (Mbar - (Mc - dm/2)), exact only for unbinned magnitudes (dm = 0): on catalogues
        of 2,000 events binned at 0.1 it gave 0.996 for b = 1 and 1.965 for b = 2 (-1.7 %, so that its
        error covered the truth in 53 % of them; Bender's in 71 %). Kept for comparison.

    Uncertainty (Shi & Bolt 1982): b_err = ln(10) b^2 sqrt(sum (M_i - Mbar)^2 / (N(N-1)))
    (~ b/sqrt(N)). a is chosen so that 10**(a - b Mc) = N.

    Parameters
    ----------
    mags : array_like
        Magnitudes, rounded to the dm grid here (dm > 0); only M >= Mc are used.
    mc : float
        Completeness magnitude, on the dm grid.
    """
    if dm < 0:
        raise ValueError(f"dm = {dm!r}: the magnitude bin width must be >= 0")
    m = _binned(mags, dm)
    m = m[np.isfinite(m) & (m >= mc - _tol(dm))]
    n = m.size
    if n < 2:
        raise ValueError("fewer than two events above Mc")
    if np.ptp(m) == 0:  # the estimators would give a number (8.69 at dm 0.1) or inf, with no spread
        raise ValueError(f"all {n} magnitudes above Mc are equal ({m[0]:g}): a catalogue of one magnitude has no b")
    mbar = m.mean()
    if mbar - (mc - dm / 2.0) <= 0:
        raise ValueError(f"the mean magnitude {mbar:g} does not exceed Mc - dm/2 = {mc - dm / 2:g}: b is not defined")
    if estimator == "utsu":
        b = LOG10_E / (mbar - (mc - dm / 2.0))  # (mbar - Mc + dm/2 > 0 checked above)
    elif estimator == "bender":
        if dm <= 0:
            raise ValueError("bender estimator needs dm > 0")
        b = np.log1p(dm / (mbar - mc)) / (dm * LN10)
    else:
        raise ValueError(f"unknown estimator {estimator!r}")
    b_err = LN10 * b**2 * np.sqrt(np.sum((m - mbar) ** 2) / (n * (n - 1)))
    a = np.log10(n) + b * mc
    return BValue(float(b), float(b_err), float(a), n, float(mc), np.nan, f"mle-{estimator}")


def b_value_mle_truncated(mags, mc: float, mmax: float, dm: float = 0.1) -> BValue:
    """Doubly truncated MLE b-value for magnitudes binned at dm (physics.md 15.1).

    The magnitudes Mc, Mc + dm, ..., Mmax are K bins k = 0 .. K-1, and Gutenberg-Richter truncated there
    gives them P(k) = q^k (1 - q)/(1 - q^K) with q = 10^(-b dm): a truncated geometric law. Its MLE matches
    the mean bin, kbar = q/(1 - q) - K q^K/(1 - q^K), solved for q; b = -log10(q)/dm. The error is the
    Cramer-Rao bound of that law, sigma_b = 1/(dm ln 10 sqrt(N Var(k))). (Page's 1968 form for continuous
    magnitudes, which this replaces, was biased low by 0.8 % at b = 1 and 2.1 % at b = 2 on catalogues of
    2,000 binned events; analysis/tests/test_statistics.py.) Uses events with Mc <= M <= Mmax.
    """
    _bin_width(dm)
    m = _binned(mags, dm)
    t = _tol(dm)
    m = m[np.isfinite(m) & (m >= mc - t) & (m <= mmax + t)]
    n = m.size
    if n < 2:
        raise ValueError("fewer than two events in [Mc, Mmax]")
    K = int(np.round((mmax - mc) / dm)) + 1
    if K < 2:
        raise ValueError(f"Mmax = {mmax:g} leaves one bin above Mc = {mc:g}: a truncated law of one bin has no b")
    k = np.round((m - mc) / dm)
    kbar = k.mean()
    if not 0 < kbar < (K - 1) / 2:
        raise ValueError(f"mean bin {kbar:g} not in (0, {(K - 1) / 2:g}): no positive b")
    bins = np.arange(K)

    def mean_bin(q):
        w = q ** bins
        return np.dot(bins, w) / w.sum()

    from scipy.optimize import brentq  # here, not at the top: scipy costs most of the module's import

    q = brentq(lambda q: mean_bin(q) - kbar, 1e-12, 1 - 1e-12, xtol=1e-15)
    w = q ** bins / np.sum(q ** bins)
    var = np.dot(bins ** 2, w) - np.dot(bins, w) ** 2
    b = -np.log10(q) / dm
    b_err = 1.0 / (dm * LN10 * np.sqrt(n * var))
    a = np.log10(n) + b * mc - np.log10(1 - q ** K)  # counts of the untruncated law at Mc
    return BValue(float(b), float(b_err), float(a), n, float(mc), float(mmax), "mle-truncated")


def completeness_magnitude(mags, dm: float = 0.1, correction: float = 0.2) -> float:
    """Completeness magnitude Mc by maximum curvature plus a correction.

    Rule: round magnitudes to the dm grid, take the centre of the incremental bin with
    the most events (the lowest such bin on a tie) and add ``correction`` (default +0.2,
    Woessner & Wiemer 2005). Result is on the dm grid.
    """
    centres, inc, _ = magnitude_histogram(mags, dm)
    if centres.size == 0:
        raise ValueError("no finite magnitudes")
    return float(np.round(centres[int(np.argmax(inc))] + correction, 10))


class TemporalB(NamedTuple):
    """Sliding-window b-values; arrays, one entry per window.

    t_start, t_end, t_mid : first, last and mean event time of the window [s].
    b, b_err : b-value and error (NaN where the fit failed) [-].
    n : events used by the fit in each window.
    mc : completeness magnitude used (MLE) or range start (LSQ) [-].
    """

    t_start: np.ndarray
    t_end: np.ndarray
    t_mid: np.ndarray
    b: np.ndarray
    b_err: np.ndarray
    n: np.ndarray
    mc: float


def b_value_temporal(times, mags, window: int = 200, overlap: float = 0.5,
                     method: str = "mle", mc: float | None = None, dm: float = 0.1,
                     m_lo: float = -7.4, m_hi: float = -6.3,
                     min_events: int = 20) -> TemporalB:
    """b-value in sliding windows of equal event counts (thesis Fig 5.11; physics.md 15.1).

    Events are sorted by time; each window holds ``window`` consecutive events and starts
    ``max(1, round(window*(1 - overlap)))`` events after the previous one. The last
    partial window is dropped.

    method="mle": :func:`b_value_mle` (Utsu) above ``mc``; ``mc=None`` means one Mc for
        the whole catalogue from :func:`completeness_magnitude`, so windows are
        comparable. Windows with fewer than ``min_events`` events above Mc give NaN.
    method="lsq": :func:`b_value_lsq` over [m_lo, m_hi].

    Parameters
    ----------
    times : array_like, event times [s].  mags : array_like, magnitudes [-].
    window : events per window.  overlap : fraction of a window shared with the next, in [0, 1).
    """
    t = np.asarray(times, dtype=float).ravel()
    m = np.asarray(mags, dtype=float).ravel()
    if t.shape != m.shape:
        raise ValueError("times and mags differ in length")
    if not 0 <= overlap < 1:
        raise ValueError("overlap must be in [0, 1)")
    order = np.argsort(t, kind="stable")
    t, m = t[order], m[order]
    step = max(1, int(round(window * (1.0 - overlap))))
    starts = np.arange(0, t.size - window + 1, step) if t.size >= window else np.array([], int)
    if method == "mle" and mc is None:
        mc = completeness_magnitude(m, dm)
    out = np.full((len(starts), 6), np.nan)
    for i, s in enumerate(starts):
        tw, mw = t[s:s + window], m[s:s + window]
        out[i, :3] = tw[0], tw[-1], tw.mean()
        try:
            if method == "mle":
                if np.count_nonzero(mw >= mc - _tol(dm)) < min_events:
                    continue
                r = b_value_mle(mw, mc, dm)
            elif method == "lsq":
                r = b_value_lsq(mw, m_lo, m_hi, dm)
            else:
                raise ValueError(f"unknown method {method!r}")
        except ValueError as e:
            if "unknown method" in str(e):
                raise
            continue
        out[i, 3:] = r.b, r.b_err, r.n
    n = np.nan_to_num(out[:, 5]).astype(int)
    return TemporalB(out[:, 0], out[:, 1], out[:, 2], out[:, 3], out[:, 4], n,
                     float(mc if method == "mle" else m_lo))


# --------------------------------------------------------------------------------------
# correlation dimension
def correlation_integral(points, r) -> np.ndarray:
    """Grassberger & Procaccia (1983) correlation integral (physics.md 15.2, corrects eq 2.41).

    C(r) = 2 N_pairs(|x_i - x_j| <= r) / (N (N - 1)).

    Parameters
    ----------
    points : (N, d) array_like, locations [m].
    r : array_like, radii [m].
    """
    x = np.asarray(points, dtype=float)
    if x.ndim != 2:
        raise ValueError("points must be (N, d)")
    n = x.shape[0]
    if n < 2:
        raise ValueError("need at least two points")
    r = np.asarray(r, dtype=float)
    from scipy.spatial import cKDTree

    tree = cKDTree(x)
    # count_neighbors of a tree with itself counts ordered pairs, including i == j
    cnt = tree.count_neighbors(tree, r.ravel()).astype(float)
    pairs = (cnt - n) / 2.0
    return (2.0 * pairs / (n * (n - 1.0))).reshape(r.shape)


class CorrelationDimension(NamedTuple):
    """Result of :func:`correlation_dimension`.

    D, D_err : fractal (correlation) dimension = slope of log10 C vs log10 r, and its OLS
        standard error (understates the error: C(r) values are correlated) [-].
    C1 : intercept of log10 C = C1 + D log10 r [-].
    r, C : radii used for the fit [m] and C(r) there [-].
    r_min, r_max : fit range [m].
    extent : cloud extent sqrt(12 lambda_max) used by the automatic rule [m].
    mean_nn : mean nearest-neighbour distance [m].
    """

    D: float
    D_err: float
    C1: float
    r: np.ndarray
    C: np.ndarray
    r_min: float
    r_max: float
    extent: float
    mean_nn: float


def correlation_dimension(points, r_min: float | None = None, r_max: float | None = None,
                          n_r: int = 20, nn_factor: float = 2.0,
                          extent_fraction: float = 0.25) -> CorrelationDimension:
    """Correlation dimension D from log10 C(r) = C1 + D log10 r (physics.md 15.2, thesis eq 2.42).

    Automatic fit range (used where ``r_min``/``r_max`` is None):
    r_min = ``nn_factor`` (2) x mean nearest-neighbour distance (ignoring coincident
    points); r_max = ``extent_fraction`` (1/4) x extent, with extent = sqrt(12 lambda_max)
    and lambda_max the largest eigenvalue of the coordinate covariance (the length of a
    uniform segment with that variance). ``n_r`` log-spaced radii in [r_min, r_max];
    radii with C = 0 are dropped. D is the OLS slope with its standard error.

    Finite-size bias makes D somewhat lower than the embedding dimension for uniform
    clouds (about 2.8-2.9 for a cube). Physics.md suggests 2 mean ball diameters to the
    specimen radius; pass them as r_min, r_max to use that instead.

    Parameters
    ----------
    points : (N, d) array_like, event locations [m].
    """
    x = np.asarray(points, dtype=float)
    if x.ndim != 2 or x.shape[0] < 3:
        raise ValueError("points must be (N, d) with N >= 3")
    from scipy.spatial import cKDTree

    tree = cKDTree(x)
    d, _ = tree.query(x, k=2)
    nn = d[:, 1]
    nn = nn[nn > 0]
    mean_nn = float(nn.mean()) if nn.size else 0.0
    cov = np.atleast_2d(np.cov(x, rowvar=False))
    extent = float(np.sqrt(12.0 * np.max(np.linalg.eigvalsh(cov))))
    lo = nn_factor * mean_nn if r_min is None else float(r_min)
    hi = extent_fraction * extent if r_max is None else float(r_max)
    if not (lo > 0 and hi > lo):
        raise ValueError(f"empty fit range r in [{lo:g}, {hi:g}] m; pass r_min/r_max")
    r = np.geomspace(lo, hi, n_r)
    C = correlation_integral(x, r)
    keep = C > 0
    if keep.sum() < 3:
        raise ValueError("fewer than three radii with C(r) > 0")
    fit = linear_fit(np.log10(r[keep]), np.log10(C[keep]))
    return CorrelationDimension(fit.slope, fit.slope_err, fit.intercept, r[keep], C[keep],
                                lo, hi, extent, mean_nn)


# --------------------------------------------------------------------------------------
def energy_magnitude_fit(mw, energy) -> LinearFit:
    """Fit log10 E = intercept + slope * Mw by OLS (thesis eq 5.6 found 1.86 and 8.36).

    Events with E <= 0 or non-finite values are dropped (the thesis sets negative
    measurement-sphere energies to zero; physics.md 13.4).

    Parameters
    ----------
    mw : array_like, moment magnitudes [-].
    energy : array_like, event kinetic (radiated) energies [J].
    """
    mw = np.asarray(mw, dtype=float).ravel()
    e = np.asarray(energy, dtype=float).ravel()
    if mw.shape != e.shape:
        raise ValueError("mw and energy differ in length")
    keep = np.isfinite(mw) & np.isfinite(e) & (e > 0)
    return linear_fit(mw[keep], np.log10(e[keep]))
