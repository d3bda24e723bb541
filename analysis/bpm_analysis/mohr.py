"""Continuum rock-mechanics helpers (physics.md section 11, thesis chapter 2).

Pure functions, SI units (Pa, m, N, kg/m^3, rad). Stresses are **compression positive**
(physics.md 0). Angles are in radians unless a name ends in ``_deg``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .statistics import linear_fit

__all__ = [
    "stress_on_plane",
    "stress_on_plane_2d",
    "coulomb_shear_strength",
    "coulomb_q",
    "coulomb_from_s0_mu",
    "MohrCoulombFit",
    "mohr_coulomb_fit",
    "griffith_shear_strength",
    "von_mises_q",
    "platen_load",
    "brazilian_tensile_strength",
    "brazilian_thesis_eq224",
    "sliding_crack_modulus",
    "bulk_density",
    "wave_speeds",
]


def stress_on_plane(stress, normal):
    """Normal and shear stress on a plane (thesis eqs 2.4-2.7; physics.md 11.1).

    sigma = n . S n,  tau = sqrt(|S n|^2 - sigma^2).

    Parameters
    ----------
    stress : array_like
        Either the three principal stresses ``(s1, s2, s3)`` [Pa] (``normal`` then given
        in the principal frame, so sigma = sum s_i n_i^2) or a full ``(3, 3)`` tensor [Pa].
    normal : array_like, ``(..., 3)``
        Plane normal(s); normalised here.

    Returns
    -------
    sigma, tau : ndarray [Pa], tau >= 0.
    """
    s = np.asarray(stress, dtype=float)
    n = np.asarray(normal, dtype=float)
    n = n / np.linalg.norm(n, axis=-1, keepdims=True)
    if s.shape == (3,):
        t = s * n
    elif s.shape == (3, 3):
        t = np.einsum("ij,...j->...i", 0.5 * (s + s.T), n)
    else:
        raise ValueError("stress must be (3,) principal values or a (3, 3) tensor")
    sigma = np.sum(t * n, axis=-1)
    tau = np.sqrt(np.maximum(np.sum(t * t, axis=-1) - sigma**2, 0.0))
    return sigma, tau


def stress_on_plane_2d(sigma1, sigma3, theta):
    """2D normal and shear stress on a plane whose normal is at ``theta`` to sigma1.

    sigma = (s1 + s3)/2 + (s1 - s3)/2 cos 2theta,  |tau| = (s1 - s3)/2 |sin 2theta|
    (physics.md 11.1). Test: s1 = 37.26, s3 = 20 MPa, theta = 45 deg -> 28.63, 8.63 MPa.

    Parameters: sigma1, sigma3 [Pa]; theta [rad]. Returns (sigma, tau) [Pa].
    """
    s1 = np.asarray(sigma1, dtype=float)
    s3 = np.asarray(sigma3, dtype=float)
    th = np.asarray(theta, dtype=float)
    sigma = 0.5 * (s1 + s3) + 0.5 * (s1 - s3) * np.cos(2 * th)
    tau = 0.5 * np.abs((s1 - s3) * np.sin(2 * th))
    return sigma, tau


def coulomb_shear_strength(sigma_n, S0, mu):
    """Coulomb shear strength S0 + mu sigma_n [Pa] (physics.md 11.2); slip when |tau| >= it."""
    return S0 + mu * np.asarray(sigma_n, dtype=float)


def joint_slip_sigma1(sigma3, S0, mu, theta):
    """Axial stress sigma1 [Pa] at which a joint whose normal is at ``theta`` to sigma1 starts to slip under
    confinement sigma3: |tau| = S0 + mu sigma with the 2D stresses of stress_on_plane_2d, solved for sigma1,
    sigma1 = sigma3 + (S0 + mu sigma3) / (sin(theta) cos(theta) - mu cos(theta)^2) (inf where the joint never
    slips). Test (thesis 6.3): sigma3 20 MPa, S0 0.90 MPa, mu 0.27, theta 45 deg -> 37.26 MPa.
    """
    c, s = np.cos(theta), np.sin(theta)
    denom = abs(s * c) - mu * c * c
    return sigma3 + (S0 + mu * sigma3) / denom if denom > 0 else np.inf


def coulomb_q(mu):
    """Coulomb slope q = (sqrt(1 + mu^2) + mu)^2 = tan^2(pi/4 + phi/2) [-] (physics.md 11.2)."""
    mu = np.asarray(mu, dtype=float)
    return (np.sqrt(1.0 + mu**2) + mu) ** 2


def coulomb_from_s0_mu(S0, mu):
    """(C0, q) of sigma1 = C0 + q sigma3 from cohesion S0 [Pa] and friction mu [-].

    C0 = 2 S0 sqrt(q) [Pa] (physics.md 11.2).
    """
    q = coulomb_q(mu)
    return 2.0 * S0 * np.sqrt(q), q


class MohrCoulombFit(NamedTuple):
    """Least-squares Mohr-Coulomb envelope sigma1 = C0 + q sigma3 (compression positive).

    C0, C0_err : unconfined strength and its standard error [Pa].
    q, q_err : slope and its standard error [-].
    S0 : cohesion C0 / (2 sqrt q) [Pa].
    mu : internal friction coefficient (q - 1)/(2 sqrt q) = tan(phi) [-].
    phi : friction angle, sin(phi) = (q - 1)/(q + 1) [rad].
    theta_f : failure-plane normal angle from sigma1, pi/4 + phi/2 [rad].
    n : number of (sigma3, sigma1) pairs.
    """

    C0: float
    q: float
    C0_err: float
    q_err: float
    S0: float
    mu: float
    phi: float
    theta_f: float
    n: int


def mohr_coulomb_fit(sigma3, sigma1) -> MohrCoulombFit:
    """Fit C0 and q by OLS on (sigma3, peak sigma1) pairs (physics.md 11.2; Tables 4.4/4.5).

    Parameters
    ----------
    sigma3 : array_like, confining stresses [Pa].
    sigma1 : array_like, peak axial stresses [Pa].
    """
    fit = linear_fit(sigma3, sigma1)
    q, C0 = fit.slope, fit.intercept
    if q <= 0:
        raise ValueError("fitted slope q <= 0: not a Coulomb envelope")
    sq = np.sqrt(q)
    phi = float(np.arcsin((q - 1.0) / (q + 1.0)))
    return MohrCoulombFit(C0, q, fit.intercept_err, fit.slope_err, C0 / (2.0 * sq),
                          (q - 1.0) / (2.0 * sq), phi, np.pi / 4 + phi / 2, fit.n)


def griffith_shear_strength(sigma_n, T0):
    """Griffith envelope |tau| = sqrt(4 T0 (sigma_n + T0)) [Pa] (physics.md 11.2).

    sigma_n [Pa] compression positive, T0 tensile strength [Pa] > 0; NaN below -T0.
    """
    s = np.asarray(sigma_n, dtype=float)
    arg = 4.0 * T0 * (s + T0)
    with np.errstate(invalid="ignore"):
        return np.where(arg >= 0, np.sqrt(np.maximum(arg, 0.0)), np.nan)


def von_mises_q(sigma1, sigma2, sigma3):
    """Generalised shear stress sqrt(((s1-s2)^2 + (s2-s3)^2 + (s3-s1)^2)/2) [Pa] (eq 2.8)."""
    s1, s2, s3 = (np.asarray(a, dtype=float) for a in (sigma1, sigma2, sigma3))
    return np.sqrt(0.5 * ((s1 - s2) ** 2 + (s2 - s3) ** 2 + (s3 - s1) ** 2))


def platen_load(force_top, force_bottom):
    """Brazilian platen load P = mean of the two platen force magnitudes [N] (physics.md 11.3)."""
    return 0.5 * (np.abs(np.asarray(force_top, float)) + np.abs(np.asarray(force_bottom, float)))


def brazilian_tensile_strength(peak_load, diameter, thickness):
    """Brazilian tensile strength T0 = 2 P / (pi D t) = W/(pi R), W = P/t [Pa].

    Corrected thesis eq 2.24 (physics.md 11.3, 17 #4). Record D and t with the result:
    the thesis does not give the disc thickness.

    Parameters: peak_load P [N], diameter D [m], thickness t [m].
    """
    return 2.0 * np.asarray(peak_load, float) / (np.pi * diameter * thickness)


def brazilian_thesis_eq224(peak_load, diameter, thickness):
    """Thesis eq 2.24 taken literally: 3 W / (pi R) with W = P/t, R = D/2 [Pa].

    This is the compressive stress at the disc centre (eq 2.23), three times
    :func:`brazilian_tensile_strength`; the thesis' 49.9 MPa, if computed this way,
    corresponds to T0 = 16.6 MPa (physics.md 17 #4). Report both.
    """
    W = np.asarray(peak_load, float) / thickness
    return 3.0 * W / (np.pi * 0.5 * diameter)


def sliding_crack_modulus(theta, E_m, mu, L, b, c):
    """Effective Young's modulus of a thin plate with one closed sliding crack (eq 2.27 corrected).

    1/E = 1/E_m [1 + pi c^2/(2 b L) max(0, sin^2 2theta - 2 mu cos^2 theta |sin 2theta|)]
    (physics.md 11.4; the bracket is clamped at 0: no slip when tan(theta) <= mu).

    Parameters
    ----------
    theta : array_like, angle between crack normal and load [rad].
    E_m : matrix modulus [Pa].  mu : crack friction [-].
    L, b : plate length and width [m].  c : crack half-length [m].

    Returns E [Pa]. Test (thesis Fig 6.7): mu = 0.27, L = 0.02, b = 0.01, c = 0.0025 m,
    E_m = 39 GPa -> 39.00, 39.00, 38.25, 37.65, 37.82, 38.56, 39.00 GPa at 0..90 deg.
    """
    th = np.asarray(theta, dtype=float)
    s2 = np.sin(2 * th)
    slip = np.maximum(0.0, s2**2 - 2.0 * mu * np.cos(th) ** 2 * np.abs(s2))
    return E_m / (1.0 + np.pi * c**2 / (2.0 * b * L) * slip)


def bulk_density(grain_density, porosity):
    """Bulk density rho_b = rho_p (1 - n) [kg/m^3] (physics.md 0; e.g. 3400 (1 - 0.3505) = 2208)."""
    return np.asarray(grain_density, float) * (1.0 - np.asarray(porosity, float))


def wave_speeds(E, nu, rho_b):
    """Plane P and S wave speeds (thesis eqs 2.33-2.34, with bulk density; physics.md 11.5).

    VP = sqrt((1 - nu) E / ((1 + nu)(1 - 2 nu) rho_b)),  VS = sqrt(E / (2 (1 + nu) rho_b)).

    Parameters: E [Pa], nu [-], rho_b bulk density [kg/m^3]. Returns (VP, VS) [m/s].
    Test (thesis ch. 7): E = 40 GPa, nu = 0.253, rho_b = 2208 -> 4676, 2689 m/s.
    """
    E = np.asarray(E, float)
    nu = np.asarray(nu, float)
    vp = np.sqrt((1.0 - nu) * E / ((1.0 + nu) * (1.0 - 2.0 * nu) * rho_b))
    vs = np.sqrt(E / (2.0 * (1.0 + nu) * rho_b))
    return vp, vs
