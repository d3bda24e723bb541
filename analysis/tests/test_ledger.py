"""Tests for bpm_analysis.ledger."""
import h5py
import numpy as np
import pytest
from bpm_analysis import ledger


def write_run(path, zone=True):
    n = 5
    with h5py.File(path, "w") as f:
        f.attrs["status"] = "complete"
        h = f.create_group("history")
        h["step"] = np.arange(n) * 100
        h["cracks"] = np.array([0, 0, 1, 3, 3])
        e = h.create_group("energy")
        e["boundary_work"] = np.array([0.0, 1.0, 2.0, 4.0, 4.0])
        for k in ("friction", "damping", "bond_break", "residual"):
            e[k] = np.array([0.0, 0.1, 0.2, 0.3, 0.4])
        if zone:
            z = e.create_group("joint_zone")
            for k in ("friction", "slip", "rolling"):
                z[k] = np.linspace(0.0, 1.0, n)
            z["contacts"] = np.full(n, 10)
            z["slipping"] = np.array([0, 1, 2, 5, 1])


def test_read_gives_the_ledger_and_its_zone(tmp_path):
    write_run(tmp_path / "z.h5")
    e = ledger.read(tmp_path / "z.h5")
    assert e.boundary[3] == 4.0 and e.cracks[3] == 3 and e.zone.slipping[3] == 5
    write_run(tmp_path / "plain.h5", zone=False)
    assert ledger.read(tmp_path / "plain.h5").zone is None
    with h5py.File(tmp_path / "none.h5", "w") as f:
        f.attrs["status"] = "complete"
        f.create_group("history")["step"] = [0]
    with pytest.raises(ValueError, match="energy = true"):
        ledger.read(tmp_path / "none.h5")


def test_at_work_interpolates_at_the_first_crossing():
    work = np.array([0.0, 1.0, 2.0, 4.0, 3.0, 5.0])
    vals = np.array([0.0, 10.0, 20.0, 40.0, 30.0, 50.0])
    assert ledger.at_work(work, vals, 3.0) == pytest.approx(30.0)   # between rows 2 and 3, not row 4
    assert ledger.at_work(work, vals, 0.0) == 0.0
    assert np.isnan(ledger.at_work(work, vals, 6.0))


def test_first_at_least():
    assert ledger.first_at_least([0, 1, 3, 1, 5], 3) == 2
    assert ledger.first_at_least([0, 1, 3, 1, 5], 3, start=3) == 4
    assert ledger.first_at_least([0, 1], 3) is None


def test_departure_finds_where_a_curve_stays_below_its_reference():
    strain = np.linspace(0.0, 1.0, 101)
    ref = 100.0 * strain
    soft = np.where(strain < 0.5, 0.97, 0.97 - 0.1 * (strain - 0.5)) * ref   # 3 % softer, then softening from 0.5
    noisy = soft * (1 + 0.002 * np.sin(40 * strain))
    row, r0 = ledger.departure(strain, noisy, strain, ref, base=(5.0, 30.0), drop=0.005)
    assert r0 == pytest.approx(0.97, abs=0.002)
    assert 0.5 < strain[row] < 0.6   # 0.5 % below the baseline 5 % of strain after the softening starts
    row, _ = ledger.departure(strain, 0.97 * ref, strain, ref, base=(5.0, 30.0), drop=0.005)
    assert row is None
    with pytest.raises(ValueError, match="baseline"):
        ledger.departure(strain, soft, strain, ref, base=(500.0, 600.0), drop=0.005)
