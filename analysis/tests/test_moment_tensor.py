# SPDX-License-Identifier: MIT
"""bpm_analysis.moment_tensor: a known tensor recovered from synthetic far-field P pulse areas, the
ISO/DC/CLVD split of tensors of known kind, and Kagan angles of known rotations."""
import numpy as np
import pytest

from bpm_analysis import moment_tensor as mt


def rotation(axis, deg):
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    t = np.radians(deg)
    return np.eye(3) + np.sin(t) * k + (1 - np.cos(t)) * k @ k


DC = mt.components(np.array([[0, 1, 0], [1, 0, 0], [0, 0, 0]]) * 1e3)  # strike-slip, M0 1e3 N m


def test_a_known_tensor_is_recovered_from_p_pulse_areas():
    rng = np.random.default_rng(3)
    source = np.array([0.1e-3, -0.2e-3, 0.3e-3])
    receivers = source + rng.normal(size=(27, 3)) * 2e-3
    true = np.array([1.0, -2.0, 0.5, 0.7, -0.3, 1.2]) * 1e2
    G = mt.kernel(receivers, source, 2200.0, 4700.0)
    m, res = mt.invert(G @ true, G)
    assert np.allclose(m, true, rtol=1e-9) and res < 1e-12
    noisy = G @ true * (1 + 0.05 * rng.standard_normal(27))  # 5 % noise on every area
    m, res = mt.invert(noisy, G)
    assert mt.kagan(m, true) < 10.0 and res == pytest.approx(0.05, abs=0.03)


def test_the_kernel_is_the_far_field_p_term():
    # along x, a unit M_xx gives A = 1 / (4 pi rho alpha^3 r); M_yy nothing; M_xy nothing on the axis
    G = mt.kernel([[2e-3, 0, 0]], [0, 0, 0], 2000.0, 5000.0)
    assert G[0, 0] == pytest.approx(1 / (4 * np.pi * 2000.0 * 5000.0 ** 3 * 2e-3))
    assert np.all(G[0, 1:] == 0)


@pytest.mark.parametrize("tensor, split", [
    (DC, (0, 100, 0)),
    (mt.components(np.diag([2.0, -1.0, -1.0])), (0, 0, 100)),
    (mt.components(np.eye(3)), (100, 0, 0)),
    (mt.components(np.diag([1.0, 0.0, -1.0]) + np.eye(3)), (50, 50, 0)),
])
def test_iso_dc_clvd_split(tensor, split):
    assert mt.decompose(tensor) == pytest.approx(split, abs=1e-9)


@pytest.mark.parametrize("axis, deg", [([0, 0, 1], 30.0), ([1, 1, 0], 50.0), ([1, -2, 3], 75.0)])
def test_kagan_angle_of_a_rotated_double_couple(axis, deg):
    R = rotation(axis, deg)
    turned = mt.components(R @ mt.matrix(DC) @ R.T)
    assert mt.kagan(DC, DC) == pytest.approx(0, abs=1e-4)  # arccos near 1: about 1e-6 deg of rounding
    assert mt.kagan(DC, turned) == pytest.approx(deg, abs=1e-4)
    assert mt.kagan(DC, -mt.matrix(DC).ravel()[[0, 4, 8, 1, 2, 5]]) == pytest.approx(90.0, abs=1e-4)  # P and T swapped


def test_scalar_moment():
    assert mt.scalar_moment(DC) == pytest.approx(1e3)
