"""Tests for bpm_analysis.mohr (physics.md section 11)."""

import numpy as np
import pytest

from bpm_analysis import mohr

MPa = 1e6
GPa = 1e9


def test_stress_on_plane_thesis_6_3():
    # physics.md 11.1: s1 = 37.26, s3 = 20 MPa, theta = 45 deg -> 28.63, 8.63 MPa
    s, t = mohr.stress_on_plane_2d(37.26 * MPa, 20 * MPa, np.radians(45))
    assert s / MPa == pytest.approx(28.63, abs=1e-9)
    assert t / MPa == pytest.approx(8.63, abs=1e-9)
    # Coulomb slip onset S0 + mu sigma = 0.9 + 0.27 * 28.63 = 8.63 MPa
    assert mohr.coulomb_shear_strength(s, 0.9 * MPa, 0.27) / MPa == pytest.approx(8.63, abs=0.005)
    # 3D form with principal stresses and with a full rotated tensor
    s3, t3 = mohr.stress_on_plane([37.26 * MPa, 20 * MPa, 20 * MPa], [1.0, 0.0, 1.0])
    assert s3 / MPa == pytest.approx(28.63) and t3 / MPa == pytest.approx(8.63)


def test_joint_slip_sigma1_is_where_the_joint_stress_reaches_coulomb():
    # thesis 6.3: sigma3 20 MPa, S0 0.90 MPa, mu 0.27, normal at 45 deg -> 37.26 MPa
    assert mohr.joint_slip_sigma1(20 * MPa, 0.9 * MPa, 0.27, np.radians(45)) / MPa == pytest.approx(37.26, abs=0.005)
    for theta in np.radians([30.0, 45.0, 60.0]):  # at that sigma1 the plane's stresses sit on the Coulomb line
        s1 = mohr.joint_slip_sigma1(10 * MPa, 2 * MPa, 0.4, theta)
        sigma, tau = mohr.stress_on_plane_2d(s1, 10 * MPa, theta)
        assert tau == pytest.approx(mohr.coulomb_shear_strength(sigma, 2 * MPa, 0.4), rel=1e-12)
    assert mohr.joint_slip_sigma1(10 * MPa, 0.0, 1.0, np.radians(45)) == np.inf  # mu tan(45) = 1: it never slips


def test_stress_on_plane_tensor_matches_principal():
    rng = np.random.default_rng(3)
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    p = np.array([50.0, 30.0, 10.0]) * MPa
    S = q @ np.diag(p) @ q.T
    n_principal = rng.normal(size=(20, 3))
    s1, t1 = mohr.stress_on_plane(p, n_principal)
    s2, t2 = mohr.stress_on_plane(S, n_principal @ q.T)  # same planes in the global frame
    np.testing.assert_allclose(s1, s2, rtol=1e-12)
    np.testing.assert_allclose(t1, t2, rtol=1e-9, atol=1e-3)
    # 2D formula agrees with 3D for normals in the s1-s3 plane
    th = np.linspace(0, np.pi / 2, 7)
    n = np.c_[np.cos(th), np.zeros_like(th), np.sin(th)]
    s3d, t3d = mohr.stress_on_plane(p, n)
    s2d, t2d = mohr.stress_on_plane_2d(p[0], p[2], th)
    np.testing.assert_allclose(s3d, s2d, rtol=1e-12)
    np.testing.assert_allclose(t3d, t2d, atol=1e-3)


def test_mohr_coulomb_fit_recovers_exact_envelope():
    C0, q = 175.0 * MPa, 3.4
    s3 = np.array([0.0, 10.0, 20.0, 30.0, 50.0]) * MPa
    f = mohr.mohr_coulomb_fit(s3, C0 + q * s3)
    assert f.C0 == pytest.approx(C0, rel=1e-12)
    assert f.q == pytest.approx(q, rel=1e-12)
    assert f.C0_err == pytest.approx(0.0, abs=1e-3) and f.n == 5
    # consistency of the derived parameters (physics.md 11.2)
    assert f.S0 == pytest.approx(C0 / (2 * np.sqrt(q)))
    assert mohr.coulomb_q(f.mu) == pytest.approx(q)
    assert np.tan(np.pi / 4 + f.phi / 2) ** 2 == pytest.approx(q)
    assert f.theta_f == pytest.approx(np.pi / 4 + f.phi / 2)
    C0b, qb = mohr.coulomb_from_s0_mu(f.S0, f.mu)
    assert C0b == pytest.approx(C0) and qb == pytest.approx(q)


def test_mohr_coulomb_fit_thesis_triaxials():
    # thesis targets (physics.md 16): UCS 174.9 and peaks 225/253/278/329 at 10/20/30/50 MPa
    s3 = np.array([0, 10, 20, 30, 50]) * MPa
    s1 = np.array([174.9, 225, 253, 278, 329]) * MPa
    f = mohr.mohr_coulomb_fit(s3, s1)
    assert f.q == pytest.approx(2.961, abs=0.001)
    assert f.C0 / MPa == pytest.approx(186.84, abs=0.01)
    assert np.degrees(f.phi) == pytest.approx(29.67, abs=0.01)


def test_coulomb_q_known_value():
    # mu = 0.75 -> sqrt(1 + mu^2) + mu = 2 -> q = 4
    assert mohr.coulomb_q(0.75) == pytest.approx(4.0)


def test_brazilian():
    P, D, t = 10e3, 0.05, 0.025  # N, m, m
    T0 = mohr.brazilian_tensile_strength(P, D, t)
    assert T0 == pytest.approx(2 * P / (np.pi * D * t))
    assert T0 == pytest.approx((P / t) / (np.pi * D / 2))  # W / (pi R)
    lit = mohr.brazilian_thesis_eq224(P, D, t)
    assert lit == pytest.approx(3 * T0)
    # thesis 49.9 MPa read as eq 2.24 literally corresponds to T0 = 16.6 MPa
    P499 = 49.9 * MPa * np.pi * (D / 2) * t / 3
    assert mohr.brazilian_tensile_strength(P499, D, t) / MPa == pytest.approx(16.63, abs=0.01)
    assert mohr.platen_load(-9e3, 11e3) == pytest.approx(10e3)


def test_sliding_crack_compliance_fig_6_7():
    theta = np.radians([0, 15, 30, 45, 60, 75, 90])
    E = mohr.sliding_crack_modulus(theta, 39 * GPa, 0.27, 0.02, 0.01, 0.0025)
    expect = [39.00, 39.00, 38.25, 37.65, 37.82, 38.56, 39.00]
    np.testing.assert_allclose(E / GPa, expect, atol=0.01)
    # no slip (tan theta <= mu) -> no extra compliance
    assert mohr.sliding_crack_modulus(np.arctan(0.25), 39 * GPa, 0.27, 0.02, 0.01, 0.0025) == 39 * GPa


def test_wave_speeds_hrs1():
    rho_b = mohr.bulk_density(3400.0, 0.3505)
    assert rho_b == pytest.approx(2208.3)
    vp, vs = mohr.wave_speeds(40 * GPa, 0.253, rho_b)
    assert abs(vp - 4676) < 1.0
    assert abs(vs - 2689) < 1.0
    vp2, vs2 = mohr.wave_speeds(40 * GPa, 0.253, 2208.0)
    assert abs(vp2 - 4676) < 1.0 and abs(vs2 - 2689) < 1.0


def test_griffith_and_von_mises():
    T0 = 10 * MPa
    assert mohr.griffith_shear_strength(0.0, T0) == pytest.approx(2 * T0)
    assert mohr.griffith_shear_strength(-T0, T0) == pytest.approx(0.0)
    assert np.isnan(mohr.griffith_shear_strength(-2 * T0, T0))
    assert mohr.von_mises_q(100.0, 20.0, 20.0) == pytest.approx(80.0)
    assert mohr.von_mises_q(5.0, 5.0, 5.0) == 0.0
