"""Tests for bpm_analysis.source (physics.md section 14)."""

import numpy as np
import pytest

from bpm_analysis import source


def random_rotations(rng, n):
    q, r = np.linalg.qr(rng.normal(size=(n, 3, 3)))
    q = q * np.sign(np.diagonal(r, axis1=1, axis2=2))[:, None, :]
    det = np.linalg.det(q)
    q[det < 0, :, 0] *= -1.0
    return q


# physics.md 14.4 check points: principal values -> (u, v)
CHECK_POINTS = [
    ("+iso", (1, 1, 1), (0.0, 1.0)),
    ("-iso", (-1, -1, -1), (0.0, -1.0)),
    ("DC", (1, 0, -1), (0.0, 0.0)),
    ("+CLVD", (2, -1, -1), (-1.0, 0.0)),
    ("-CLVD", (-2, 1, 1), (1.0, 0.0)),
    ("+dipole", (1, 0, 0), (-2 / 3, 1 / 3)),
    ("-dipole", (-1, 0, 0), (2 / 3, -1 / 3)),
    ("+crack", (1, 1, 3), (-4 / 9, 5 / 9)),
    ("-crack", (-1, -1, -3), (4 / 9, -5 / 9)),
    ("vertex", (1, 1, -1), (4 / 3, 1 / 3)),
    ("-vertex", (-1, -1, 1), (-4 / 3, -1 / 3)),
]


@pytest.mark.parametrize("name,lam,uv", CHECK_POINTS, ids=[c[0] for c in CHECK_POINTS])
def test_hudson_check_points(name, lam, uv):
    m = np.diag(np.asarray(lam, float))
    np.testing.assert_allclose(source.hudson_uv(m), uv, atol=1e-12)
    np.testing.assert_allclose(source.hudson_uv_direct(m), uv, atol=1e-12)
    # independent of orientation and scale (M0 = 3e-3 N*m is a typical single crack)
    rng = np.random.default_rng(7)
    R = random_rotations(rng, 5)
    mr = 3e-3 * R @ m @ np.swapaxes(R, 1, 2)
    u, v = source.hudson_uv(mr)
    np.testing.assert_allclose(u, uv[0], atol=1e-9)
    np.testing.assert_allclose(v, uv[1], atol=1e-9)


@pytest.mark.parametrize(
    "lam,k,T",
    [
        ((1, 1, 1), 1.0, 0.0),         # explosion
        ((-1, -1, -1), -1.0, 0.0),     # implosion
        ((1, 0, -1), 0.0, 0.0),        # double couple
        ((2, -1, -1), 0.0, -1.0),      # +CLVD
        ((3, 1, 1), 5 / 9, -1.0),      # tensile crack, nu = 0.25
        ((-3, -1, -1), -5 / 9, 1.0),   # closing crack
        ((1, 0, 0), 1 / 3, -1.0),      # +dipole (physics.md 13.4 unit test)
    ],
)
def test_hudson_k_T_of_mechanisms(lam, k, T):
    kk, TT = source.hudson_kT(np.diag(np.asarray(lam, float)))
    assert kk == pytest.approx(k, abs=1e-12)
    assert TT == pytest.approx(T, abs=1e-12)


def test_named_mechanisms_land_on_hudson_coordinates():
    expect = {"+ISO": (0, 1), "-ISO": (0, -1), "DC": (0, 0), "+CLVD": (-1, 0),
              "-CLVD": (1, 0), "+crack": (-4 / 9, 5 / 9), "-crack": (4 / 9, -5 / 9)}
    for name, uv in expect.items():
        np.testing.assert_allclose(source.hudson_uv(source.HUDSON_REFERENCE_TENSORS[name]), uv,
                                   atol=1e-12, err_msg=name)


def test_skewed_form_equals_direct_form_random():
    rng = np.random.default_rng(1)
    m = rng.normal(size=(3000, 6))
    u1, v1 = source.hudson_uv(m)
    u2, v2 = source.hudson_uv_direct(m)
    assert u1.shape == (3000,)
    np.testing.assert_allclose(u1, u2, atol=1e-10)
    np.testing.assert_allclose(v1, v2, atol=1e-10)
    k, T = source.hudson_kT(m)
    assert np.all(np.abs(k) <= 1) and np.all(np.abs(T) <= 1)


def test_hudson_kT_from_uv_grid_stays_inside_diamond():
    k, T = np.meshgrid(np.linspace(-1, 1, 41), np.linspace(-1, 1, 41))
    u, v = source.hudson_uv_from_kT(k, T)
    # the diamond: |v - u/4| stays within the T = +-1 edges; check against the vertices
    # by writing each point as a convex combination test via the four edge half-planes
    verts = np.array([(0, 1), (4 / 3, 1 / 3), (0, -1), (-4 / 3, -1 / 3)])
    inside = np.ones(u.shape, bool)
    for a, b in zip(verts, np.roll(verts, -1, axis=0)):
        cross = (b[0] - a[0]) * (v - a[1]) - (b[1] - a[1]) * (u - a[0])
        inside &= cross <= 1e-12  # clockwise polygon: interior on the right
    assert inside.all()


def test_six_component_layout():
    t = source.as_tensor([1, 2, 3, 4, 5, 6])
    np.testing.assert_array_equal(t, [[1, 4, 5], [4, 2, 6], [5, 6, 3]])
    rng = np.random.default_rng(2)
    c = rng.normal(size=(10, 6))
    np.testing.assert_allclose(source.to_components(c), c)
    # both layouts give the same answers
    np.testing.assert_allclose(source.scalar_moment(c), source.scalar_moment(source.as_tensor(c)))
    with pytest.raises(ValueError):
        source.as_tensor(np.zeros((4, 4)))


def test_as_tensor_symmetrises():
    m = np.array([[0, 2.0, 0], [0, 0, 0], [0, 0, 0]])
    np.testing.assert_allclose(source.as_tensor(m), [[0, 1, 0], [1, 0, 0], [0, 0, 0]])


def test_scalar_moment():
    assert source.scalar_moment(np.diag([1.0, 0.0, -1.0])) == pytest.approx(1.0, rel=1e-14)
    # physics.md 13.4: force pairs +-f n at +-d/2 n -> M = f d n n, M0 = f d / sqrt 2
    f, d = 2.0, 0.3
    n = np.array([1.0, 2.0, 2.0]) / 3.0
    m = f * d * np.outer(n, n)
    assert source.scalar_moment(m) == pytest.approx(f * d / np.sqrt(2), rel=1e-14)
    rng = np.random.default_rng(3)
    R = random_rotations(rng, 4)
    mr = R @ np.diag([3.0, -1.0, 0.5]) @ np.swapaxes(R, 1, 2)
    np.testing.assert_allclose(source.scalar_moment(mr), np.sqrt((9 + 1 + 0.25) / 2))


def test_moment_magnitude_and_inverse():
    assert source.moment_magnitude(1.0) == pytest.approx(-6.0, abs=1e-14)
    assert source.moment_magnitude(1.0, C=6.07) == pytest.approx(-6.07, abs=1e-14)
    assert source.moment_magnitude(1e3) == pytest.approx(-4.0)
    # a typical single-crack event M0 ~ 3e-3 N*m has Mw ~ -7.7 (physics.md 13.4)
    assert source.moment_magnitude(3e-3) == pytest.approx(-7.68, abs=0.01)
    mw = np.array([-9.0, -7.7, -6.3])
    np.testing.assert_allclose(source.moment_magnitude(source.moment_from_magnitude(mw)), mw)
    assert source.moment_magnitude(0.0) == -np.inf


def test_radiated_energy():
    assert source.radiated_energy_kanamori(-6.0) == pytest.approx(6.3e-5, rel=0.01)
    # physics.md 14.5 check: Mw = -7.7 -> 1.8e-7 J (Kanamori), 1.1e-6 J (thesis eq 5.6)
    assert source.radiated_energy_kanamori(-7.7) == pytest.approx(1.8e-7, rel=0.02)
    assert source.energy_thesis_eq56(-7.7) == pytest.approx(1.1e-6, rel=0.02)


def test_decomposition_pure_mechanisms():
    d = source.decompose(np.diag([1.0, 0.0, -1.0]))
    assert d.F == pytest.approx(0.0, abs=1e-14)
    assert d.dc_fraction == pytest.approx(1.0)
    assert d.m_iso == pytest.approx(0.0)
    np.testing.assert_allclose(d.m_dc, np.diag([1.0, 0.0, -1.0]), atol=1e-14)
    np.testing.assert_allclose(d.m_clvd, 0.0, atol=1e-14)

    d = source.decompose(np.diag([2.0, -1.0, -1.0]))
    assert d.F == pytest.approx(0.5)
    assert d.dc_fraction == pytest.approx(0.0, abs=1e-14)
    assert d.clvd_fraction == pytest.approx(1.0)
    assert d.epsilon == pytest.approx(0.5)  # = -T/2 with T = -1
    np.testing.assert_allclose(d.dev_eigenvalues, [2.0, -1.0, -1.0])

    d = source.decompose(np.diag([3.0, 1.0, 1.0]))  # crack: iso 5/3, dev (4/3, -2/3, -2/3)
    assert d.m_iso == pytest.approx(5 / 3)
    np.testing.assert_allclose(d.dev_eigenvalues, [4 / 3, -2 / 3, -2 / 3])
    assert d.F == pytest.approx(0.5)

    d = source.decompose(np.eye(3))
    assert np.isnan(d.F) and np.isnan(d.dc_fraction)
    assert d.m_iso == pytest.approx(1.0)


def test_decomposition_random_reconstructs_and_sorts():
    rng = np.random.default_rng(4)
    m = source.as_tensor(rng.normal(size=(500, 6)))
    d = source.decompose(m)
    rebuilt = d.m_iso[:, None, None] * np.eye(3) + d.m_dc + d.m_clvd
    np.testing.assert_allclose(rebuilt, m, atol=1e-12)
    a = np.abs(d.dev_eigenvalues)
    assert np.all(a[:, 0] >= a[:, 1]) and np.all(a[:, 1] >= a[:, 2])
    assert np.all((d.F >= 0) & (d.F <= 0.5))
    np.testing.assert_allclose(d.dev_eigenvalues.sum(axis=1), 0.0, atol=1e-12)
    # eigenvectors belong to the eigenvalues
    dev = m - d.m_iso[:, None, None] * np.eye(3)
    np.testing.assert_allclose(dev @ d.eigenvectors, d.eigenvectors * d.dev_eigenvalues[:, None, :],
                               atol=1e-12)
    _, T = source.hudson_kT(m)
    np.testing.assert_allclose(d.epsilon, -T / 2, atol=1e-12)


def test_feignier_young_and_bowers_hudson():
    assert source.feignier_young_ratio(np.eye(3)) == pytest.approx(100.0)
    assert source.feignier_young_ratio(-np.eye(3)) == pytest.approx(-100.0)
    assert source.feignier_young_ratio(np.diag([1.0, 0, -1.0])) == pytest.approx(0.0, abs=1e-12)
    assert source.total_moment_bowers_hudson(np.diag([3.0, 1, 1])) == pytest.approx(5 / 3 + 4 / 3)


def test_crack_tensor():
    np.testing.assert_allclose(source.crack_tensor(0.25), np.diag([3.0, 1.0, 1.0]))
    np.testing.assert_allclose(source.crack_tensor(0.0), np.diag([2.0, 0.0, 0.0]))
