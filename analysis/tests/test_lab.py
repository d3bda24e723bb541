"""Lab-test measurements on synthetic histories with known moduli."""
import h5py
import numpy as np
import pytest

from bpm_analysis import lab


def write_history(path, E, nu, sigma3, peak, n=400):
    """A linear-elastic loading branch up to `peak`, then a drop; platens and a cylinder."""
    ea = np.linspace(0, 1.2 * (peak - sigma3) / E, n)
    q = np.where(ea <= (peak - sigma3) / E, E * ea, (peak - sigma3) * (1 - 5 * (ea - (peak - sigma3) / E) / ea.max()))
    s1 = sigma3 + q
    h0, r0 = 0.02, 0.005
    with h5py.File(path, "w") as f:
        h = f.create_group("history")
        h["time"] = np.linspace(0, 1e-3, n)
        h["step"] = np.arange(n) * 100
        cr = np.floor(1000 * (q / q.max()) ** 4)
        h["cracks"] = cr
        for name, z in (("top", 0.5 * h0 * (1 - ea)), ("bottom", -0.5 * h0 * (1 - ea))):
            g = h.create_group(f"walls/{name}")
            g["stress"] = s1
            g["point"] = np.column_stack([np.zeros(n), np.zeros(n), z])
        g = h.create_group("walls/cylinder")
        g["radius"] = r0 * (1 + nu * ea)
        g["stress"] = np.full(n, sigma3)
        f["cracks/mode"] = np.zeros(10, dtype=np.int64)
    return s1, cr


def test_moduli_peak_and_crack_initiation_are_recovered(tmp_path):
    p = tmp_path / "t.h5"
    s1, cr = write_history(p, E=40e9, nu=0.25, sigma3=10e6, peak=250e6)
    c = lab.read_curve(p, cylinder="cylinder")
    r = lab.analyse(c)
    assert r.E == pytest.approx(40e9, rel=1e-6)
    assert r.nu == pytest.approx(0.25, rel=1e-3)
    assert r.peak_stress == pytest.approx(s1.max())
    assert r.confinement == pytest.approx(10e6)
    i = int(np.argmax(cr >= 0.05 * cr[np.argmax(s1)]))
    assert r.crack_initiation == pytest.approx(s1[i])
    assert 0 < r.crack_initiation < r.peak_stress


def test_too_sparse_history_is_refused(tmp_path):
    p = tmp_path / "t.h5"
    write_history(p, E=40e9, nu=0.25, sigma3=0.0, peak=150e6, n=6)
    with pytest.raises(ValueError, match="history"):
        lab.analyse(lab.read_curve(p, cylinder="cylinder"))


def test_secant_moduli_by_each_reading_of_eqs_2_21_and_2_22():
    # isotropic confinement to sigma3 over rows 0..99 (eps0 of compaction each way), then axial loading at
    # E, nu to 0.5 % axial strain; radial strain is compression positive, extension negative (read_curve)
    E, nu, s3, eps0 = 40e9, 0.25, 20e6, 2e-4
    n = 300
    conf = np.minimum(np.arange(n) / 99, 1.0)
    load = np.maximum(np.arange(n) - 99, 0) / 200 * 5e-3
    curve = lab.Curve(np.arange(n) * 1e-6, np.arange(n), s3 * conf + E * load, s3 * conf, eps0 * conf + load,
                      eps0 * conf - nu * load, np.zeros(n))
    dev = lab.secant(curve, 99)
    assert dev[0] == pytest.approx(E, rel=1e-9) and dev[1] == pytest.approx(nu, rel=1e-9)
    # total sigma1 from the start of loading: sigma1 / d(eps_a) at half sigma1's peak (rows 1/200 apart: 2 %)
    peak = s3 + E * 5e-3
    d_ea = (0.5 * peak - s3) / E
    assert lab.secant(curve, 99, deviatoric=False)[0] == pytest.approx(0.5 * peak / d_ea, rel=0.02)
    # strains from the test's start: the compaction of the confinement counts
    d = 0.5 * 5e-3
    E_w, nu_w = lab.secant(curve, 99, from_loading=False)
    assert E_w == pytest.approx(E * d / (eps0 + d), rel=1e-9)
    assert nu_w == pytest.approx((nu * d - eps0) / (eps0 + d), rel=1e-9)
