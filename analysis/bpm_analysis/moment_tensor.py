"""Moment tensors from receiver records, and their comparison: far-field P inversion, the ISO/DC/CLVD split
and the Kagan angle.

Components are (M_xx, M_yy, M_zz, M_xy, M_xz, M_yz) [N m], as the solver's /events/tensor.

Inversion (Aki & Richards 2002, eq 4.29, the far-field P term of a point moment-tensor source in a
homogeneous full space): the radial displacement at distance r in direction gamma is
    u_r(t) = gamma_p gamma_q dM_pq/dt (t - r/alpha) / (4 pi rho alpha^3 r),
so for a source whose moment grows to M and stays, the area of the P pulse is
    A = int u_r dt = gamma . M . gamma / (4 pi rho alpha^3 r),
linear in the six components. Areas at six or more receivers in different directions give M by least
squares (`invert`).

Decomposition (Knopoff & Randall 1970; Vavrycuk 2015, eqs 8-10 with the eigenvalues in decreasing order):
M_ISO = tr(M)/3; the deviatoric eigenvalues d1 >= d2 >= d3, epsilon = -d_min / |d_max| with d_min and
d_max those of least and largest magnitude; as percentages of |ISO| + |deviatoric|:
    ISO = 100 |M_ISO| / (|M_ISO| + |d_max|),  CLVD = 2 |epsilon| (100 - ISO),  DC = 100 - ISO - CLVD.

Kagan angle (Kagan 1991): the smallest rotation that takes the principal axes (P, B, T) of one double
couple to those of another, over the four rotations a double couple is symmetric under; 0 to 120 deg.
"""
import itertools

import numpy as np

INDEX = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)]


def matrix(m):
    """The symmetric 3 x 3 tensor of six components."""
    t = np.zeros((3, 3))
    for k, (i, j) in enumerate(INDEX):
        t[i, j] = t[j, i] = m[k]
    return t


def components(t):
    return np.array([t[i, j] for i, j in INDEX])


def kernel(receivers, source, density, p_speed):
    """Rows G_i with A_i = G_i . m (m the six components): the far-field P pulse area of a unit moment at each
    receiver position (n, 3) [m] from `source` (3,) [m]."""
    d = np.asarray(receivers, float) - np.asarray(source, float)
    r = np.linalg.norm(d, axis=1)
    g = d / r[:, None]
    cols = [g[:, i] * g[:, j] * (1 if i == j else 2) for i, j in INDEX]
    return np.stack(cols, axis=1) / (4 * np.pi * density * p_speed ** 3 * r)[:, None]


def invert(areas, G):
    """Least-squares moment tensor (six components) from P pulse areas and their kernel; with its relative
    residual |G m - A| / |A|."""
    m, *_ = np.linalg.lstsq(G, np.asarray(areas, float), rcond=None)
    return m, float(np.linalg.norm(G @ m - areas) / np.linalg.norm(areas))


def decompose(m):
    """ISO, DC and CLVD percentages (module docstring) of six components."""
    t = matrix(m)
    iso = np.trace(t) / 3
    dev = np.sort(np.linalg.eigvalsh(t - iso * np.eye(3)))[::-1]
    by_size = dev[np.argsort(np.abs(dev))]
    d_min, d_max = by_size[0], by_size[-1]
    if abs(iso) + abs(d_max) == 0:
        raise ValueError("a zero moment tensor has no decomposition")
    eps = -d_min / abs(d_max) if d_max != 0 else 0.0
    p_iso = 100 * abs(iso) / (abs(iso) + abs(d_max))
    p_clvd = 2 * abs(eps) * (100 - p_iso)
    return p_iso, 100 - p_iso - p_clvd, p_clvd


def _axes(m):
    """Principal axes of the deviatoric part as the columns (T, B, P): eigenvectors by decreasing eigenvalue."""
    t = matrix(m)
    w, v = np.linalg.eigh(t - np.trace(t) / 3 * np.eye(3))
    v = v[:, np.argsort(w)[::-1]]
    if np.linalg.det(v) < 0:
        v[:, 2] *= -1
    return v


def kagan(m1, m2):
    """Kagan angle [deg] between the double couples of two tensors."""
    a, b = _axes(m1), _axes(m2)
    best = 180.0
    for signs in itertools.product([1, -1], repeat=2):  # the four symmetries: rotations by pi about each axis
        s = np.diag([signs[0], signs[1], signs[0] * signs[1]])
        r = a @ s @ b.T
        best = min(best, np.degrees(np.arccos(np.clip((np.trace(r) - 1) / 2, -1, 1))))
    return float(best)


def scalar_moment(m):
    """M0 = sqrt(sum M_ij^2 / 2) (Silver & Jordan 1982), as the solver's events."""
    return float(np.sqrt(np.sum(matrix(m) ** 2) / 2))
