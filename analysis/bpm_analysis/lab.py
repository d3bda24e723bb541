"""Laboratory-test measurements from solver output (thesis 2.2, 4.3; physics.md 7.2).

Compression positive. Axial stress is the mean of the two platen stresses (the solver divides
each platen's normal force by its loaded area); axial strain is (h0 - h)/h0 from the platen
positions; radial strain is the change of the confining cylinder's radius (triaxial) or of the
gauge balls' mean distance from the axis (uniaxial), over the specimen radius.
Elastic constants: least-squares slopes between 30 % and 60 % of the peak deviatoric stress on
the loading branch (physics.md 7.2). Crack initiation: stress at which the crack count first
reaches 5 % of its value at the peak (thesis 5.1.2, physics.md 17 #33).
"""
from __future__ import annotations

from dataclasses import dataclass

import h5py
import numpy as np

from bpm_analysis.runs import check_complete


@dataclass
class Curve:
    """Stress-strain history of one test (SI units, compression positive)."""
    time: np.ndarray
    step: np.ndarray
    axial_stress: np.ndarray       # sigma_1 [Pa]
    confinement: np.ndarray        # sigma_3 [Pa] (0 for uniaxial)
    axial_strain: np.ndarray       # [-]
    radial_strain: np.ndarray      # [-], extension negative
    cracks: np.ndarray             # cumulative crack count
    tension_cracks: int = 0
    shear_cracks: int = 0

    @property
    def volumetric_strain(self):
        return self.axial_strain + 2.0 * self.radial_strain


@dataclass
class LabResult:
    peak_stress: float       # max sigma_1 [Pa]
    peak_strain: float       # axial strain at the peak [-]
    E: float                 # Young's modulus [Pa]
    nu: float                # Poisson's ratio [-]
    crack_initiation: float  # sigma_1 at f_ci x cracks at peak [Pa]
    cracks_at_peak: int
    confinement: float       # mean sigma_3 over the loading branch [Pa]


def read_curve(path, top="top", bottom="bottom", cylinder=None, gauge=None, specimen_radius=None,
               allow_incomplete=False) -> Curve:
    """Read a compression test: platens `top`/`bottom`, optional confining `cylinder` wall (sigma3, and the
    radial strain) and `gauge` group (the radial strain instead, as uniaxial tests and the gauge variants of
    the triaxial ones measure it). A run that has not completed is refused
    (runs.check_complete) unless `allow_incomplete`."""
    if not allow_incomplete:
        check_complete(path)
    with h5py.File(path, "r") as f:
        h = f["history"]
        t = h["time"][:]
        w = h["walls"]
        st, sb = w[top]["stress"][:], w[bottom]["stress"][:]
        zt, zb = w[top]["point"][:, 2], w[bottom]["point"][:, 2]
        gap = np.abs(zt - zb)
        axial_strain = (gap[0] - gap) / gap[0]
        conf = w[cylinder]["stress"][:] if cylinder is not None else np.zeros_like(t)
        if gauge is not None:  # gauge balls, also in a triaxial test that names both
            rho = h["groups"][gauge]["mean_radial_distance"][:]
            radius = specimen_radius if specimen_radius else rho[0]
            radial = -(rho - rho[0]) / radius  # extension (growing radius) negative
        elif cylinder is not None:
            r = w[cylinder]["radius"][:]
            radial = -(r - r[0]) / r[0]
        else:
            radial = np.zeros_like(t)
        mode = f["cracks/mode"][:] if "cracks/mode" in f else np.zeros(0)
        return Curve(t, h["step"][:], 0.5 * (st + sb), conf, axial_strain, radial, h["cracks"][:].astype(float),
                     int(np.sum(mode == 0)), int(np.sum(mode == 1)))


def _slope(x, y):
    A = np.vstack([x, np.ones_like(x)]).T
    return np.linalg.lstsq(A, y, rcond=None)[0][0]


def analyse(curve: Curve, lo=0.3, hi=0.6, f_ci=0.05, start=None) -> LabResult:
    """E, nu, peak and crack initiation of a compression test.

    `start` is the history row where axial loading begins (after confinement); by default the
    first row whose axial strain exceeds 1e-6 beyond the minimum."""
    s1, s3 = curve.axial_stress, curve.confinement
    if start is None:
        start = int(np.argmax(curve.axial_strain > curve.axial_strain.min() + 1e-6))
    ipk = start + int(np.argmax(s1[start:]))
    q = s1 - s3
    q0 = q[start]
    qpk = q[ipk] - q0
    branch = np.arange(start, ipk + 1)
    sel = branch[(q[branch] - q0 >= lo * qpk) & (q[branch] - q0 <= hi * qpk)]
    if len(sel) < 3:
        raise ValueError(f"only {len(sel)} points between {lo:.0%} and {hi:.0%} of the peak: record the history more often")
    ea, er = curve.axial_strain[sel], curve.radial_strain[sel]
    E = _slope(ea, q[sel])
    nu = _slope(ea, er)  # radial strain is negative in extension: nu = -d(er)/d(ea)
    nu = -nu
    nc = curve.cracks[ipk]
    ici = int(np.argmax(curve.cracks >= f_ci * nc)) if nc > 0 else ipk
    return LabResult(float(s1[ipk]), float(curve.axial_strain[ipk]), float(E), float(nu), float(s1[ici]), int(nc),
                     float(np.mean(s3[branch])))


def secant(curve: Curve, start, at=0.5, deviatoric=True, from_loading=True):
    """Secant E = sigma / eps_a and nu = -eps_r / eps_a (thesis eqs 2.21, 2.22) at the first row of the loading
    branch (from row `start`) where the stress reaches `at` of its peak on that branch. The stress is
    sigma1 - sigma3 (`deviatoric`) or sigma1; strains count from row `start` (`from_loading`) or from the first
    row of the test, before any confinement. Returns (E [Pa], nu)."""
    s = curve.axial_stress - (curve.confinement if deviatoric else 0.0)
    ipk = start + int(np.argmax(s[start:]))
    i = start + int(np.argmax(s[start:ipk + 1] >= at * s[ipk]))
    o = start if from_loading else 0
    ea = curve.axial_strain[i] - curve.axial_strain[o]
    er = curve.radial_strain[i] - curve.radial_strain[o]
    return float(s[i] / ea), float(-er / ea)


def read_brazilian(path, a="xplus", b="xminus"):
    """Peak platen load [N] of a Brazilian test (mean of the two platens' normal forces)."""
    with h5py.File(path, "r") as f:
        w = f["history/walls"]
        load = 0.5 * (np.linalg.norm(w[a]["force"][:], axis=1) + np.linalg.norm(w[b]["force"][:], axis=1))
        return float(load.max()), f["history/time"][:], load
