# SPDX-License-Identifier: MIT
"""End-to-end checks of the solver's files: HDF5 layout read by h5py, flushing under SIGKILL,
progress line, ParaView files, samples written and read back."""
import re
import signal
import subprocess
import time

import h5py
import numpy as np
import pytest

from bpm_run import PACKING, run, write_scene


def test_completed_run_has_the_documented_layout(bpm, tmp_path):
    out = tmp_path / "run.h5"
    scene = write_scene(tmp_path / "s.toml", out, steps=400, output="snapshot_interval = 200\nsnapshot_times = [0.3e-6]")
    r = run(bpm, scene)
    assert r.returncode == 0, r.stderr
    with h5py.File(out, "r") as f:
        assert f.attrs["status"] == "complete"
        assert 0.0 < f["provenance"].attrs["wall_seconds"] < 600.0
        assert 1.0 < f["provenance"].attrs["peak_memory_MiB"] < 4096.0  # the process's peak resident set
        prov = f["provenance"].attrs
        assert prov["scene_text"] == scene.read_text()
        assert prov["seed"] == 5
        assert prov["solver_version"] and prov["git_commit"]
        # every dataset says what it holds (io/output_layout.cpp)
        datasets = []
        f.visititems(lambda name, item: datasets.append(item) if isinstance(item, h5py.Dataset) else None)
        assert len(datasets) > 20
        for d in datasets:
            assert d.attrs["units"] and d.attrs["description"], d.name
        assert f["history/walls/top/stress"].attrs["units"] == "Pa"
        assert f["snapshots/000000/spin"].attrs["units"] == "rad/s"
        h = f["history"]
        steps = h["step"][:]
        assert steps[0] == 0 and steps[-1] == 400 and np.all(np.diff(steps) == 20)
        for name in ("time", "dt", "kinetic_energy", "unbalanced_ratio", "contacts", "bonds", "cracks"):
            assert h[name].shape == steps.shape
        assert np.all(np.diff(h["time"][:]) > 0)
        top = h["walls/top"]
        assert top["point"].shape == (len(steps), 3) and top["force"].shape == (len(steps), 3)
        # The platen moves at 0.05 m/s after a 200-step ramp: its displacement is the integral of that.
        t, z = h["time"][:], top["point"][:, 2]
        dt = h["dt"][:]
        assert np.isclose(2e-3 - z[-1], 0.05 * (t[-1] - 100 * dt[0]), rtol=0.05)
        assert top["stress"][-1] > 0
        snaps = sorted(f["snapshots"])
        assert snaps == ["000000", "000001", "000002", "000003"]  # step 0, t = 0.3 us, steps 200 and 400
        t1 = f["snapshots/000001"].attrs["time"]
        assert 0.3e-6 <= t1 < 0.3e-6 + 2 * dt.max()
        assert f["snapshots/000002"].attrs["step"] == 200
        s = f["snapshots/000003"]
        n = s["radius"].shape[0]
        assert s["position"].shape == (n, 3) and s["velocity"].shape == (n, 3)
        assert s.attrs["step"] == 400
        assert s["bonds/balls"].shape[1] == 2 and s["bonds/intact"].shape[0] == s["bonds/balls"].shape[0]
        top_bit = f["groups"].attrs["top_layer"]
        in_top = (s["group"][:] & top_bit) != 0
        assert in_top.any() and np.all(f["snapshots/000000/position"][:][in_top, 2] >= 1.7e-3)
        assert set(f["cracks"]) >= {"time", "position", "balls", "mode", "sigma", "tau"}


def test_end_snapshots_false_writes_only_the_asked_snapshots(bpm, tmp_path):
    out = tmp_path / "run.h5"
    scene = write_scene(tmp_path / "s.toml", out, steps=400, output="snapshot_interval = 300\nend_snapshots = false")
    r = run(bpm, scene)
    assert r.returncode == 0, r.stderr
    with h5py.File(out, "r") as f:
        assert sorted(f["snapshots"]) == ["000000"] and f["snapshots/000000"].attrs["step"] == 300
        assert f["history/step"][-1] == 400


def test_a_killed_run_leaves_a_readable_file(bpm, tmp_path):
    out = tmp_path / "killed.h5"
    scene = write_scene(tmp_path / "k.toml", out, steps=10_000_000,
                        output="flush_seconds = 0.2\nprogress_seconds = 0.5")
    p = subprocess.Popen([str(bpm), "run", str(scene)], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    progress = 0
    for line in p.stderr:  # genesis first, then cycling: wait for the second progress line
        progress += line.startswith("step ")
        if progress == 2:
            break
    time.sleep(0.5)
    assert p.poll() is None
    p.send_signal(signal.SIGKILL)
    p.wait()
    with h5py.File(out, "r") as f:  # opens: everything up to the last flush is there
        assert f.attrs["status"] == "running"
        steps = f["history/step"][:]
        assert len(steps) > 5
        assert np.all(np.diff(steps) == 20)
        assert f["history/walls/top/stress"].shape == steps.shape
        assert "000000" in f["snapshots"]


def test_progress_line_and_paraview_files(bpm, tmp_path):
    out = tmp_path / "v.h5"
    scene = write_scene(tmp_path / "v.toml", out, steps=6000, output="snapshot_interval = 3000\nprogress_seconds = 0.2\n"
                        "[monitors.acoustic_emission]\nshear_wave_speed = 2660.0")
    r = run(bpm, scene)
    assert r.returncode == 0, r.stderr
    lines = [ln for ln in r.stderr.splitlines() if ln.startswith("step ")]
    assert lines, r.stderr
    assert "steps/s" in lines[-1] and "ETA" in lines[-1] and "%" in lines[-1]
    # The run's snapshots as ParaView files (bpm_analysis.paraview), every one read back by meshio.
    import meshio
    from bpm_analysis import paraview
    files = paraview.convert(out)
    assert sorted(p.name for p in files) == ["cracks.vtu", "events.vtu", "snapshot_000000.vtu", "snapshot_000001.vtu",
                                             "snapshot_000002.vtu", "v.pvd"]
    with h5py.File(out, "r") as f:
        cracks = meshio.read(tmp_path / "v_paraview" / "cracks.vtu")
        assert np.array_equal(cracks.points, f["cracks/position"][:])
        assert np.array_equal(np.squeeze(cracks.point_data["mode"]), f["cracks/mode"][:])
        events = meshio.read(tmp_path / "v_paraview" / "events.vtu")
        assert len(events.points) == len(f["events/M0"]) > 0
        assert np.array_equal(events.points, f["events/location"][:])
        for key in ("M0", "Mw", "cracks", "t_start"):
            assert np.array_equal(np.squeeze(events.point_data[key]), f[f"events/{key}"][:]), key
        t = np.squeeze(events.point_data["tensor"]).reshape(-1, 3, 3)
        m = f["events/tensor"][:]  # M_xx, M_yy, M_zz, M_xy, M_xz, M_yz
        assert np.array_equal(t[:, 0, 0], m[:, 0]) and np.array_equal(t[:, 1, 2], m[:, 5]) and np.array_equal(t[:, 2, 1], m[:, 5])
        for k in range(3):
            snap = f[f"snapshots/{k:06d}"]
            m = meshio.read(tmp_path / "v_paraview" / f"snapshot_{k:06d}.vtu")
            assert np.array_equal(m.points, snap["position"][:])
            cells = {c.type: c.data for c in m.cells}
            assert len(cells["vertex"]) == len(m.points)
            assert np.array_equal(cells["line"], snap["bonds/balls"][:])
            for key in ("radius", "velocity", "spin", "force", "group", "fixed"):
                assert np.array_equal(np.squeeze(m.point_data[key]), np.squeeze(snap[key][:])), key
            intact = np.concatenate([np.ravel(a) for a in m.cell_data["bond_intact"]])
            assert np.array_equal(intact[len(m.points):], snap["bonds/intact"][:])
        times = [float(f[f"snapshots/{k:06d}"].attrs["time"]) for k in range(3)]
    pvd = (tmp_path / "v_paraview" / "v.pvd").read_text()
    assert [float(t) for t in re.findall(r'timestep="([^"]+)"', pvd)] == times


def test_progress_line_counts_the_axial_strain_stop_rule(bpm, tmp_path):
    # A run bounded by 10^7 steps that an axial-strain rule ends after about 1,800: the line's
    # percentage is the platens' strain over the rule's strain (here the top platen's travel over
    # 2 mm), not the step count, and the post-peak rule's note gives the stress against its peak.
    out = tmp_path / "p.h5"
    stops = ('[[stop]]\ntype = "axial_strain"\nwall_a = "bottom"\nwall_b = "top"\nstrain = 3e-4\n'
             '[[stop]]\ntype = "post_peak"\nwall = "top"\nfraction = 0.01\n')
    scene = write_scene(tmp_path / "p.toml", out, steps=10_000_000, output="progress_seconds = 0.05")
    scene.write_text(scene.read_text().replace("[output]", stops + "[output]"))
    r = run(bpm, scene)
    assert r.returncode == 0, r.stderr
    lines = [ln for ln in r.stderr.splitlines() if ln.startswith("step ")]
    assert len(lines) >= 2, r.stderr
    with h5py.File(out, "r") as f:
        assert f.attrs["stop_reason"].startswith("axial_strain")
        steps, z = f["history/step"][:], f["history/walls/top/point"][:, 2]
    for ln in lines:
        step, percent = int(ln.split()[1]), float(ln.split("%")[0].split()[-1])
        strain = (2e-3 - np.interp(step, steps, z)) / 2e-3
        assert percent == pytest.approx(100 * strain / 3e-4, abs=0.15)  # %5.1f rounding + 20-step history
    assert "ETA" in lines[-1] and " h " not in lines[-1] and "at most" not in lines[-1]
    assert "top at " in lines[-1] and "% of its peak" in lines[-1]


def test_progress_line_calls_the_step_bound_a_bound_when_a_post_peak_rule_may_end_the_run(bpm, tmp_path):
    # A post-peak rule alone: its end cannot be foreseen, so the time left to the step bound is only an upper bound.
    out = tmp_path / "b.h5"
    stops = '[[stop]]\ntype = "post_peak"\nwall = "top"\nfraction = 0.01\n'
    scene = write_scene(tmp_path / "b.toml", out, steps=3000, output="progress_seconds = 0.05")
    scene.write_text(scene.read_text().replace("[output]", stops + "[output]"))
    r = run(bpm, scene)
    assert r.returncode == 0, r.stderr
    lines = [ln for ln in r.stderr.splitlines() if ln.startswith("step ")]
    assert lines, r.stderr
    assert all("ETA at most " in ln and "(step or time bound)" in ln for ln in lines)


def test_sample_written_then_loaded(bpm, tmp_path):
    sample = tmp_path / "sample.h5"
    scene = write_scene(tmp_path / "a.toml", tmp_path / "a.h5", steps=10, output=f'sample = "{sample}"')
    assert run(bpm, scene).returncode == 0
    with h5py.File(sample, "r") as f:
        x = f["balls/position"][:]
        r = f["balls/radius"][:]
        assert x.shape == (r.shape[0], 3) and np.all(r > 0)
        assert "scene_text" in f["provenance"].attrs
    scene2 = write_scene(tmp_path / "b.toml", tmp_path / "b.h5", steps=10, balls=f'source = "file"\nfile = "{sample}"')
    res = run(bpm, scene2)
    assert res.returncode == 0, res.stderr
    with h5py.File(tmp_path / "b.h5", "r") as f:
        np.testing.assert_array_equal(f["snapshots/000000/position"][:], x)
    bad = write_scene(tmp_path / "c.toml", tmp_path / "c.h5", steps=10, balls='source = "file"\nfile = "/nonexistent.h5"')
    res = run(bpm, bad)
    assert res.returncode == 2 and "balls.file" in res.stderr
    assert not (tmp_path / "c.h5").exists()


def test_a_fixed_time_step_too_long_to_be_stable_is_refused_with_a_message(bpm, tmp_path):
    # 2e-7 s is about 20 times the critical estimate: refused before the run (the blow-ups that happen
    # during a run: tests/python/test_blowup_guard.py and the Catch2 case "the blow-up guard ...")
    out = tmp_path / "u.h5"
    scene = write_scene(tmp_path / "u.toml", out, steps=3000)
    text = scene.read_text().replace("[material]", '[timestep]\nmode = "fixed"\nvalue = 2.0e-7\n[material]')
    scene.write_text(text)
    r = run(bpm, scene)
    assert r.returncode == 2 and "timestep.value = 2e-07 s is out of range: allowed at most" in r.stderr, r.stderr
    assert not out.exists()


def test_example_scenes_are_valid(bpm):
    import pathlib
    scenes = sorted((pathlib.Path(__file__).parents[1] / "scenes").glob("*.toml"))
    assert scenes
    for s in scenes:
        r = subprocess.run([str(bpm), "check", str(s)], capture_output=True, text=True)
        assert r.returncode == 0, (s, r.stderr)


def test_monitors_write_energy_history_and_event_catalogue(bpm, tmp_path):
    out = tmp_path / "m.h5"
    scene = write_scene(tmp_path / "m.toml", out, steps=6000, platen_speed=0.5,
                        output="[monitors]\nenergy = true\n[monitors.acoustic_emission]\nshear_wave_speed = 2660.0\n"
                               "p_wave_speed = 4500.0")
    r = run(bpm, scene)
    assert r.returncode == 0, r.stderr
    with h5py.File(out, "r") as f:
        e = f["history/energy"]
        w, res = e["boundary_work"][:], e["residual"][:]
        assert w[-1] > 0 and abs(res[-1]) < 0.01 * w[-1]
        ev = f["events"]
        n = ev["M0"].shape[0]
        assert n > 0 and ev["tensor"].shape == (n, 6) and ev["location"].shape == (n, 3)
        assert np.all(ev["t_end"][:] >= ev["t_start"][:])
        assert ev["cracks"][:].sum() == f["cracks/time"].shape[0]  # every crack belongs to one event
        m = ev["tensor"][:]
        m0 = np.sqrt(0.5 * (np.sum(m[:, :3] ** 2, axis=1) + 2 * np.sum(m[:, 3:] ** 2, axis=1)))
        np.testing.assert_allclose(ev["M0"][:], m0, rtol=1e-12)
        np.testing.assert_allclose(ev["kanamori_energy"][:], 10 ** (1.5 * ev["Mw"][:] + 4.8), rtol=1e-12)
        assert np.all(ev["kinetic_energy"][:] >= 0) and np.all(ev["kinetic_energy_sphere"][:] >= 0)
        assert ev["kinetic_energy_sphere"][:].max() > 0
    # Without the monitors the file has neither.
    out2 = tmp_path / "plain.h5"
    assert run(bpm, write_scene(tmp_path / "p.toml", out2, steps=100)).returncode == 0
    with h5py.File(out2, "r") as f:
        assert "energy" not in f["history"] and "events" not in f


def test_crack_columns_write_the_named_columns_only(bpm, tmp_path):
    """output.crack_columns: the named /cracks datasets, equal to those of a run that writes them all; []
    writes none while /history/cracks still counts the cracks. An unknown or repeated name is refused."""
    files = {}
    for name, columns in (("all", None), ("some", '["position", "time"]'), ("none", "[]")):
        files[name] = tmp_path / f"{name}.h5"
        scene = write_scene(tmp_path / f"{name}.toml", files[name], steps=6000, platen_speed=0.5,
                            output="" if columns is None else f"crack_columns = {columns}")
        r = run(bpm, scene)
        assert r.returncode == 0, r.stderr
    with h5py.File(files["all"], "r") as a, h5py.File(files["some"], "r") as s, h5py.File(files["none"], "r") as n:
        cracks = len(a["cracks/time"])
        assert cracks > 10 and len(a["cracks"]) == 14
        assert set(s["cracks"]) == {"time", "position"}
        for k in ("time", "position"):
            np.testing.assert_array_equal(s["cracks"][k][:], a["cracks"][k][:])
        assert len(n.get("cracks", {})) == 0
        assert n["history/cracks"][-1] == s["history/cracks"][-1] == a["history/cracks"][-1] == cracks
    # ParaView files: the cracks where their positions are kept (without their modes), none where they are not
    import meshio
    from bpm_analysis import paraview
    assert "cracks.vtu" in [p.name for p in paraview.convert(files["some"])]
    with h5py.File(files["some"], "r") as s:
        vtu = meshio.read(tmp_path / "some_paraview" / "cracks.vtu")
        assert np.array_equal(vtu.points, s["cracks/position"][:]) and "mode" not in vtu.point_data
    assert "cracks.vtu" not in [p.name for p in paraview.convert(files["none"])]
    for columns, said in (('["time", "colour"]', '"colour" is not allowed'), ('["time", "time"]', '"time" is given twice')):
        out = tmp_path / "bad.h5"
        r = run(bpm, write_scene(tmp_path / "bad.toml", out, steps=10, output=f"crack_columns = {columns}"))
        assert r.returncode != 0 and "output.crack_columns[1]" in r.stderr and said in r.stderr, r.stderr
        assert not out.exists()
