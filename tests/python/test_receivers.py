# SPDX-License-Identifier: MIT
"""Receivers, sources and quiet boundaries end to end (docs/physics.md 18): the /receivers layout and
its uniform time base, the balls the receivers use, records that match the ball states of the
snapshots, a source ball that moves as its wavelet says, the quiet boundary's ledger term, and a
killed run that resumes to the same file."""
import math
import signal
import subprocess

import h5py
import numpy as np
import pytest

from bpm_run import differences, write_scene

DT = 5e-9  # fixed time step [s]
INTERVAL = 3
CENTRE = np.array([1.0e-3, 1.0e-3, 1.0e-3])
F = 2e6  # Ricker frequency [Hz]

WAVES = f"""receiver_interval = {INTERVAL}
progress_seconds = 0.05
flush_seconds = 0.05
{{checkpoint}}
[timestep]
mode = "fixed"
value = {DT}
[monitors]
energy = true
[[receivers]]
name = "axis"
line = {{{{ from = [0.4e-3, 1.0e-3, 1.0e-3], to = [1.6e-3, 1.0e-3, 1.0e-3], count = 4 }}}}
displacement = true
[[receivers]]
name = "ring"
ring = {{{{ centre = [1.0e-3, 1.0e-3, 1.0e-3], axis = [0.0, 0.0, 1.0], radius = 0.6e-3, count = 8 }}}}
[[receivers]]
name = "grid"
grid = {{{{ lo = [0.5e-3, 0.5e-3, 0.5e-3], hi = [1.5e-3, 1.5e-3, 1.5e-3], count = [2, 2, 2] }}}}
[[receivers]]
name = "source"
position = [1.0e-3, 1.0e-3, 1.0e-3]
[[sources]]
name = "pulse"
position = [1.0e-3, 1.0e-3, 1.0e-3]
wavelet = "ricker"
frequency = {F}
amplitude = 0.01
direction = [0.0, 0.0, 1.0]
[[quiet_boundaries]]
shape = "box"
faces = ["x-", "x+", "y-", "y+"]
thickness = 1.0e-4
density = 2200.0
p_wave_speed = 4000.0
s_wave_speed = 2500.0
"""


def wave_scene(folder, sample, steps, checkpoint="", output=""):
    folder.mkdir(exist_ok=True)
    balls = f'source = "file"\nfile = "{sample}"'
    return write_scene(folder / "s.toml", "run.h5", steps=steps, balls=balls,
                       output=output + WAVES.format(checkpoint=checkpoint))


@pytest.fixture(scope="module")
def wave_run(bpm, sample, tmp_path_factory):
    scene = wave_scene(tmp_path_factory.mktemp("waves"), sample, steps=600)
    r = subprocess.run([str(bpm), "run", "s.toml"], cwd=scene.parent, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    return scene.parent / "run.h5"


def test_receivers_layout_and_uniform_time_base(wave_run):
    with h5py.File(wave_run, "r") as f:
        g = f["receivers"]
        names = sorted(k for k in g if k != "time")
        assert names == sorted([f"axis_{k:03d}" for k in range(4)] + [f"ring_{k:03d}" for k in range(8)]
                               + [f"grid_{k:03d}" for k in range(8)] + ["source"])
        assert g.attrs["count"] == 21 and g.attrs["interval_steps"] == INTERVAL
        assert g.attrs["sample_interval"] == pytest.approx(INTERVAL * DT, rel=1e-12)
        t = g["time"][()]
        assert t.shape == (600 // INTERVAL,)
        assert t[0] == pytest.approx(INTERVAL * DT - DT / 2, rel=1e-9)
        assert np.allclose(np.diff(t), INTERVAL * DT, rtol=1e-9, atol=0)
        for n in names:
            assert g[n]["velocity"].shape == (t.size, 3) and g[n].attrs["units_velocity"] == "m/s"
            assert np.array_equal(g[n]["time"][()], t)  # a link to /receivers/time
        assert g["axis_000/displacement"].shape == (t.size, 3) and "displacement" not in g["ring_000"]


def test_receivers_use_the_nearest_ball_and_record_its_state(wave_run, sample):
    with h5py.File(sample, "r") as s:
        x0 = s["balls/position"][()]
    with h5py.File(wave_run, "r") as f:
        g = f["receivers"]
        last = f["snapshots"][sorted(f["snapshots"])[-1]]
        x_end, v_end = last["position"][()], last["velocity"][()]
        for n in [k for k in g if k != "time"]:
            r = g[n]
            want = r.attrs["requested_position"]
            ball = int(r.attrs["ball"])
            assert ball == int(np.argmin(np.linalg.norm(x0 - want, axis=1))), n
            assert np.array_equal(r.attrs["position"], x0[ball])
            assert np.array_equal(r["velocity"][-1], v_end[ball])  # step 600 is a sample step
        ring = np.array([g[f"ring_{k:03d}"].attrs["requested_position"] for k in range(8)])
        angles = np.degrees(np.arctan2(ring[:, 1] - CENTRE[1], ring[:, 0] - CENTRE[0])) % 360
        assert np.allclose(angles, np.arange(8) * 45.0) and np.allclose(np.linalg.norm(ring - CENTRE, axis=1), 0.6e-3)
        ax = g["axis_002"]
        want = x_end[int(ax.attrs["ball"])] - 0.5 * DT * v_end[int(ax.attrs["ball"])] - ax.attrs["position"]
        assert np.allclose(ax["displacement"][-1], want, rtol=1e-12, atol=1e-20)


def test_the_source_ball_moves_as_its_ricker_wavelet(wave_run):
    with h5py.File(wave_run, "r") as f:
        t = f["receivers/time"][()]
        v = f["receivers/source/velocity"][()]
        ball = int(f["receivers/source"].attrs["ball"])
        first, last = (f["snapshots"][k]["fixed"][()] for k in sorted(f["snapshots"]))
    t0 = 1.5 / F
    driven = t < 2 * t0
    a = (math.pi * F * (t[driven] - t0)) ** 2
    assert np.allclose(v[driven, 2], 0.01 * (1 - 2 * a) * np.exp(-a), rtol=0, atol=1e-15)
    assert np.all(v[driven, :2] == 0.0)
    # driven (fixed = 2) at the start, released at 2 t0: then it moves under its forces
    assert first[ball] == 2 and np.count_nonzero(first) == 1 and not last.any()
    assert np.abs(v[~driven][:, :2]).max() > 0


def test_the_quiet_boundary_has_its_own_ledger_term(wave_run):
    with h5py.File(wave_run, "r") as f:
        e = f["history/energy"]
        quiet, work, residual = e["quiet_boundary"][()], e["boundary_work"][()], e["residual"][()]
    assert quiet[-1] > 0 and np.all(np.diff(quiet) >= 0)  # a dashpot only takes energy out
    assert abs(residual[-1]) < 1e-3 * work[-1]


@pytest.mark.slow
def test_a_killed_wave_run_resumes_to_the_same_file(bpm, sample, tmp_path):
    ckpt = "checkpoint_interval = 1000"
    whole = wave_scene(tmp_path / "whole", sample, steps=3000, checkpoint=ckpt)
    assert subprocess.run([str(bpm), "run", "s.toml"], cwd=whole.parent, capture_output=True).returncode == 0
    part = wave_scene(tmp_path / "part", sample, steps=3000, checkpoint=ckpt)
    p = subprocess.Popen([str(bpm), "run", "s.toml"], cwd=part.parent, stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE, text=True)
    for line in p.stderr:  # between the checkpoints at 1000 and 2000 steps
        if line.startswith("step ") and 1100 < int(line.split()[1]) < 2500:
            break
    p.send_signal(signal.SIGTERM)
    p.stderr.read()
    assert p.wait() == 143
    r = subprocess.run([str(bpm), "run", "s.toml"], cwd=part.parent, capture_output=True, text=True)
    assert r.returncode == 0 and "resuming" in r.stderr, r.stderr
    with h5py.File(whole.parent / "run.h5", "r") as a, h5py.File(part.parent / "run.h5", "r") as b:
        assert differences(a, b) == []


def test_float32_records_are_the_float64_records_rounded(bpm, sample, wave_run, tmp_path):
    """output.receiver_dtype = "float32": velocity and displacement stored as float32, each the float64
    run's value rounded to float32; the time base stays float64 and equal."""
    scene = wave_scene(tmp_path, sample, steps=600, output='receiver_dtype = "float32"\n')
    r = subprocess.run([str(bpm), "run", "s.toml"], cwd=scene.parent, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    with h5py.File(wave_run, "r") as a, h5py.File(tmp_path / "run.h5", "r") as b:
        assert b["receivers/time"].dtype == np.float64
        assert np.array_equal(a["receivers/time"][()], b["receivers/time"][()])
        checked = 0
        for name in (k for k in a["receivers"] if k != "time"):
            for kind in ("velocity", "displacement"):
                if kind in a["receivers"][name]:
                    x, y = a["receivers"][name][kind][()], b["receivers"][name][kind][()]
                    assert y.dtype == np.float32 and np.array_equal(x.astype(np.float32), y), (name, kind)
                    checked += 1 + (np.abs(x).max() > 0)
        assert checked > 2 * 21  # every record, most of them moving


def test_obspy_reads_a_solver_run(wave_run, tmp_path):
    """bpm_analysis.seismo on a file the solver wrote: a Stream of every receiver's three channels with
    the HDF5 values, and files that obspy and pyasdf read back."""
    import obspy
    import pyasdf
    from bpm_analysis import seismo

    st = seismo.to_stream(wave_run)
    with h5py.File(wave_run, "r") as f:
        names = sorted(k for k in f["receivers"] if k != "time")
        v = {n: f["receivers"][n]["velocity"][()] for n in names}
        dt = f["receivers"].attrs["sample_interval"]
    assert len(st) == 3 * len(names)
    for tr in st:
        assert tr.stats.sampling_rate == pytest.approx(1 / dt, rel=1e-12)
        comp = "ENZ".index(tr.stats.channel[-1])
        assert np.array_equal(tr.data, v[tr.stats.bpm.name][:, comp])
    files = seismo.write_files(wave_run, tmp_path)
    displaced = 3 * sum(n.startswith("axis_") for n in names)  # the line asked for displacement too
    assert len(obspy.read(str(tmp_path / "*.mseed"))) == len(st) + displaced
    with pyasdf.ASDFDataSet(str(next(tmp_path.glob("*.h5"))), mode="r") as ds:
        assert len(ds.waveforms) == len(names)
    assert files
