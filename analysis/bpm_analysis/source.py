"""Moment-tensor source parameters (physics.md section 14).

Every function accepts moment tensors in one of two layouts and is vectorised over the
leading axes:

* ``(..., 3, 3)`` full tensors, e.g. ``(3, 3)`` or ``(N, 3, 3)``;
* ``(..., 6)`` components in the order ``xx, yy, zz, xy, xz, yz``, e.g. ``(N, 6)``.

Tensors are symmetrised, M <- (M + M^T)/2, before use (physics.md 13.3). Moment
components are in N*m. Outputs have the leading shape of the input (a single tensor
gives 0-d arrays).

Conventions (physics.md 14): eigenvalues of the deviatoric part are labelled by absolute
size, |m'_L| >= |m'_M| >= |m'_S|. A positive trace means volume increase (opening
crack, explosion).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

__all__ = [
    "as_tensor",
    "to_components",
    "Decomposition",
    "decompose",
    "scalar_moment",
    "total_moment_bowers_hudson",
    "moment_magnitude",
    "moment_from_magnitude",
    "radiated_energy_kanamori",
    "energy_thesis_eq56",
    "feignier_young_ratio",
    "hudson_kT",
    "hudson_uv_from_kT",
    "hudson_uv",
    "hudson_uv_direct",
    "HUDSON_REFERENCE_TENSORS",
    "crack_tensor",
]

MW_CONSTANT_DEFAULT = 6.0
"""Constant C in Mw = 2/3 log10(M0) - C with M0 in N*m (physics.md 14.3)."""

# Relative size below which the deviatoric part counts as zero (pure isotropic source).
_ZERO_TOL = 1e-12

# index pairs for the six-component layout xx, yy, zz, xy, xz, yz
_SIX = ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))


def as_tensor(m) -> np.ndarray:
    """Return symmetric moment tensors of shape ``(..., 3, 3)`` [N*m].

    Parameters
    ----------
    m : array_like
        ``(..., 3, 3)`` tensors or ``(..., 6)`` components ``xx, yy, zz, xy, xz, yz``.
    """
    a = np.asarray(m, dtype=float)
    if a.ndim >= 2 and a.shape[-2:] == (3, 3):
        return 0.5 * (a + np.swapaxes(a, -1, -2))
    if a.ndim >= 1 and a.shape[-1] == 6:
        t = np.empty(a.shape[:-1] + (3, 3))
        for c, (i, j) in enumerate(_SIX):
            t[..., i, j] = a[..., c]
            t[..., j, i] = a[..., c]
        return t
    raise ValueError(f"expected shape (..., 3, 3) or (..., 6), got {a.shape}")


def to_components(m) -> np.ndarray:
    """Six components ``xx, yy, zz, xy, xz, yz`` of (symmetrised) tensors, shape ``(..., 6)``."""
    t = as_tensor(m)
    return np.stack([t[..., i, j] for i, j in _SIX], axis=-1)


class Decomposition(NamedTuple):
    """Result of :func:`decompose`; arrays with the input's leading shape.

    m_iso : isotropic moment tr(M)/3 [N*m].
    dev_eigenvalues : ``(..., 3)`` deviatoric eigenvalues (m'_L, m'_M, m'_S), sorted by
        decreasing absolute value [N*m].
    eigenvectors : ``(..., 3, 3)``; column ``i`` is the unit eigenvector of
        ``dev_eigenvalues[..., i]``.
    F : Jost & Herrmann (1989) F = -m'_S/m'_L in [0, 1/2] [-]; NaN for a purely
        isotropic tensor (no deviatoric part).
    dc_fraction : 1 - 2F [-] (NaN where F is).
    clvd_fraction : 2F [-] (NaN where F is).
    epsilon : signed CLVD parameter -m'_S/|m'_L| in [-1/2, 1/2] (= -T/2) [-].
    m_dc : ``(..., 3, 3)`` double-couple part m'_L (1-2F)(e_L e_L - e_M e_M) [N*m].
    m_clvd : ``(..., 3, 3)`` CLVD part m'_L F (2 e_L e_L - e_M e_M - e_S e_S) [N*m].
    """

    m_iso: np.ndarray
    dev_eigenvalues: np.ndarray
    eigenvectors: np.ndarray
    F: np.ndarray
    dc_fraction: np.ndarray
    clvd_fraction: np.ndarray
    epsilon: np.ndarray
    m_dc: np.ndarray
    m_clvd: np.ndarray


def _eig_dev(t: np.ndarray):
    """Isotropic part and deviatoric eigen-pairs sorted by |value| (descending)."""
    m_iso = np.trace(t, axis1=-2, axis2=-1) / 3.0
    dev = t - m_iso[..., None, None] * np.eye(3)
    w, v = np.linalg.eigh(dev)  # symmetric solver, ascending values
    order = np.argsort(-np.abs(w), axis=-1, kind="stable")
    w = np.take_along_axis(w, order, axis=-1)
    v = np.take_along_axis(v, order[..., None, :], axis=-1)
    scale = np.max(np.abs(np.linalg.eigvalsh(t)), axis=-1)
    return m_iso, w, v, scale


def decompose(m) -> Decomposition:
    """Isotropic + double-couple + CLVD decomposition (physics.md 14.1; Jost & Herrmann 1989).

    M = M_iso I + M_dc + M_clvd, with F = -m'_S/m'_L and DC fraction 1 - 2F.

    Parameters
    ----------
    m : array_like
        Moment tensors ``(..., 3, 3)`` or ``(..., 6)`` [N*m].
    """
    t = as_tensor(m)
    m_iso, w, v, scale = _eig_dev(t)
    mL, mS = w[..., 0], w[..., 2]
    has_dev = np.abs(mL) > _ZERO_TOL * np.where(scale > 0, scale, 1.0)
    safe_L = np.where(has_dev, mL, 1.0)
    F = np.where(has_dev, -mS / safe_L, np.nan)
    eps = np.where(has_dev, -mS / np.abs(safe_L), 0.0)
    eL, eM, eS = v[..., :, 0], v[..., :, 1], v[..., :, 2]

    def outer(a):
        return a[..., :, None] * a[..., None, :]

    Fz = np.where(has_dev, F, 0.0)[..., None, None]
    mLz = np.where(has_dev, mL, 0.0)[..., None, None]
    m_dc = mLz * (1.0 - 2.0 * Fz) * (outer(eL) - outer(eM))
    m_clvd = mLz * Fz * (2.0 * outer(eL) - outer(eM) - outer(eS))
    return Decomposition(m_iso, w, v, F, 1.0 - 2.0 * F, 2.0 * F, eps, m_dc, m_clvd)


def scalar_moment(m) -> np.ndarray:
    """Scalar seismic moment M0 = sqrt(sum_ij M_ij^2 / 2) [N*m].

    Silver & Jordan (1982); physics.md 14.2 (corrects thesis eq 2.39). A pure double
    couple diag(M, 0, -M) gives M0 = M.
    """
    t = as_tensor(m)
    return np.sqrt(0.5 * np.sum(t * t, axis=(-2, -1)))


def total_moment_bowers_hudson(m) -> np.ndarray:
    """Alternative total moment |M_iso| + |m'_L| (Bowers & Hudson 1999) [N*m]."""
    m_iso, w, _, _ = _eig_dev(as_tensor(m))
    return np.abs(m_iso) + np.abs(w[..., 0])


def moment_magnitude(m0, C: float = MW_CONSTANT_DEFAULT) -> np.ndarray:
    """Moment magnitude Mw = 2/3 log10(M0) - C (Hanks & Kanamori 1979; physics.md 14.3).

    Parameters
    ----------
    m0 : array_like
        Scalar moment [N*m]. M0 = 0 gives -inf.
    C : float
        Constant for M0 in N*m: 6.0 (default, DEM-AE convention), 6.03 (H&K 10.7 in
        dyn*cm), 6.07 (IASPEI).
    """
    with np.errstate(divide="ignore"):
        return (2.0 / 3.0) * np.log10(np.asarray(m0, dtype=float)) - C


def moment_from_magnitude(mw, C: float = MW_CONSTANT_DEFAULT) -> np.ndarray:
    """Inverse of :func:`moment_magnitude`: M0 = 10**(1.5 (Mw + C)) [N*m]."""
    return 10.0 ** (1.5 * (np.asarray(mw, dtype=float) + C))


def radiated_energy_kanamori(mw) -> np.ndarray:
    """Radiated energy from magnitude, log10 E[J] = 1.5 Mw + 4.8 (Kanamori 1977) [J].

    Equivalent to 1.5 Mw + 11.8 with E in erg; thesis eqs 5.1/5.5 print the erg constant
    (physics.md 14.5, 17 #5). Mw = -6 gives 6.3e-5 J.
    """
    return 10.0 ** (1.5 * np.asarray(mw, dtype=float) + 4.8)


def energy_thesis_eq56(mw, slope: float = 1.86, intercept: float = 8.36) -> np.ndarray:
    """Thesis empirical kinetic-energy relation log10 E_K[J] = 1.86 Mw + 8.36 (eq 5.6) [J]."""
    return 10.0 ** (slope * np.asarray(mw, dtype=float) + intercept)


def feignier_young_ratio(m) -> np.ndarray:
    """Feignier & Young ratio R = 100 tr(M) / (|tr(M)| + sum|m'_i|) in [-100, 100] [%].

    physics.md 14.1 (optional); R > 30 tensile, R < -30 implosive, otherwise shear.
    """
    t = as_tensor(m)
    tr = np.trace(t, axis1=-2, axis2=-1)
    _, w, _, _ = _eig_dev(t)
    den = np.abs(tr) + np.sum(np.abs(w), axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(den > 0, 100.0 * tr / np.where(den > 0, den, 1.0), 0.0)


def hudson_kT(m):
    """Hudson et al. (1989) source-type parameters (k, T), each in [-1, 1] (physics.md 14.4).

    k = M_iso / (|M_iso| + |m'_L|),  T = 2 m'_S / |m'_L|  (T = 0 if m'_L = 0).

    k = +1 explosion, -1 implosion; T = -1 is the +CLVD side (deviatoric eigenvalues
    (2, -1, -1)), T = +1 the -CLVD side, T = 0 a pure double couple.

    Returns
    -------
    k, T : ndarray
        Dimensionless, shape = leading shape of ``m``. A zero tensor gives (0, 0).
    """
    m_iso, w, _, scale = _eig_dev(as_tensor(m))
    mL, mS = w[..., 0], w[..., 2]
    has_dev = np.abs(mL) > _ZERO_TOL * np.where(scale > 0, scale, 1.0)
    aL = np.where(has_dev, np.abs(mL), 0.0)
    den = np.abs(m_iso) + aL
    k = np.where(den > 0, m_iso / np.where(den > 0, den, 1.0), 0.0)
    T = np.where(has_dev, 2.0 * mS / np.where(has_dev, aL, 1.0), 0.0)
    return k, np.clip(T, -1.0, 1.0)


def hudson_uv_from_kT(k, T):
    """Skewed Hudson-plot coordinates (u, v) from (k, T) (Hudson et al. 1989; physics.md 14.4).

    tau = T (1 - |k|); if tau and k have opposite signs (or either is 0): (u, v) = (tau, k);
    both > 0: (tau, k)/(1 - tau/2) if tau <= 4k else (tau, k)/(1 - 2k);
    both < 0: (tau, k)/(1 + tau/2) if tau >= 4k else (tau, k)/(1 + 2k).

    The diamond outline has vertices (0, 1), (4/3, 1/3), (0, -1), (-4/3, -1/3).
    """
    k = np.asarray(k, dtype=float)
    T = np.asarray(T, dtype=float)
    k, T = np.broadcast_arrays(k, T)
    tau = T * (1.0 - np.abs(k))
    den = np.ones_like(tau)
    pos = (tau > 0) & (k > 0)
    neg = (tau < 0) & (k < 0)
    den = np.where(pos & (tau <= 4 * k), 1.0 - tau / 2.0, den)
    den = np.where(pos & (tau > 4 * k), 1.0 - 2.0 * k, den)
    den = np.where(neg & (tau >= 4 * k), 1.0 + tau / 2.0, den)
    den = np.where(neg & (tau < 4 * k), 1.0 + 2.0 * k, den)
    return tau / den, k / den


def hudson_uv(m):
    """Hudson-plot coordinates (u, v) of moment tensors via (k, T) (physics.md 14.4).

    Check points: +ISO (0, 1), DC (0, 0), +CLVD (-1, 0), +dipole (-2/3, 1/3),
    +crack (1, 1, 3) -> (-4/9, 5/9), -crack (4/9, -5/9), (1, 1, -1) -> (4/3, 1/3).
    """
    return hudson_uv_from_kT(*hudson_kT(m))


def hudson_uv_direct(m):
    """Hudson (u, v) by the equivalent direct eigenvalue form (physics.md 14.4).

    With eigenvalues l1 >= l2 >= l3 of M normalised by max|l|:
    u = -2/3 (l1 + l3 - 2 l2), v = (l1 + l2 + l3)/3. Used as a cross-check of
    :func:`hudson_uv`.
    """
    lam = np.linalg.eigvalsh(as_tensor(m))[..., ::-1]  # descending
    s = np.max(np.abs(lam), axis=-1, keepdims=True)
    lam = lam / np.where(s > 0, s, 1.0)
    l1, l2, l3 = lam[..., 0], lam[..., 1], lam[..., 2]
    return -2.0 / 3.0 * (l1 + l3 - 2.0 * l2), (l1 + l2 + l3) / 3.0


def crack_tensor(poisson: float = 0.25, sign: float = 1.0) -> np.ndarray:
    """Principal moment tensor of a tensile crack with normal along x [relative units].

    diag(lambda + 2 mu, lambda, lambda) with lambda/mu = 2 nu / (1 - 2 nu); nu = 0.25
    gives (3, 1, 1) (physics.md 14.4). ``sign=-1`` gives a closing crack.
    """
    lam = 2.0 * poisson / (1.0 - 2.0 * poisson)
    return sign * np.diag([lam + 2.0, lam, lam])


HUDSON_REFERENCE_TENSORS = {
    "+ISO": np.diag([1.0, 1.0, 1.0]),
    "-ISO": np.diag([-1.0, -1.0, -1.0]),
    "DC": np.diag([1.0, 0.0, -1.0]),
    "+CLVD": np.diag([2.0, -1.0, -1.0]),
    "-CLVD": np.diag([-2.0, 1.0, 1.0]),
    "+dipole": np.diag([1.0, 0.0, 0.0]),
    "-dipole": np.diag([-1.0, 0.0, 0.0]),
    "+crack": crack_tensor(0.25, +1.0),
    "-crack": crack_tensor(0.25, -1.0),
}
"""Principal tensors of the labelled reference mechanisms of thesis Fig 2.5 (crack: nu = 0.25)."""
