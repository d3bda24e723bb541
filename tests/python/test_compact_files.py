# SPDX-License-Identifier: MIT
"""The compact, reproducible HDF5 layout (runs/README.md): two runs of one scene write the same
datasets and attributes, constants are stored once, and old files convert without a change of value."""
import os
import subprocess

import h5py
import numpy as np
import pytest

from bpm_analysis import compact
from bpm_run import differences, write_scene


def monitored_run(bpm, folder, threads):
    """The monitors scene (energy ledger, acoustic emission), fast platen, snapshots every 500 steps."""
    folder.mkdir()
    scene = write_scene(folder / "s.toml", "run.h5", steps=2000, platen_speed=0.5,
                        output="flush_seconds = 0.05\nsnapshot_interval = 500\n[monitors]\nenergy = true\n"
                               "[monitors.acoustic_emission]\nshear_wave_speed = 2660.0\np_wave_speed = 4500.0")
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    r = subprocess.run([str(bpm), "run", "s.toml"], cwd=folder, capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stderr
    return folder / "run.h5"


@pytest.fixture(scope="module")
def two_runs(bpm, tmp_path_factory):
    root = tmp_path_factory.mktemp("twice")
    return monitored_run(bpm, root / "one_thread", 1), monitored_run(bpm, root / "two_threads", 2)


def test_two_runs_of_one_scene_write_identical_datasets_and_attributes(two_runs):
    with h5py.File(two_runs[0], "r") as a, h5py.File(two_runs[1], "r") as b:
        assert a["cracks/step"].shape[0] > 5 and a["events/M0"].shape[0] > 0 and len(a["snapshots"]) == 5
        assert differences(a, b) == []
        assert a["provenance"].attrs["wall_seconds"] > 0 and "wall_seconds" not in a.attrs
        # and the comparison can fail: a changed value is found
        assert differences(a, a) == []
    changed = two_runs[1].with_name("changed.h5")
    changed.write_bytes(two_runs[1].read_bytes())
    with h5py.File(changed, "r+") as c:
        c["history/time"][3] *= 1 + 1e-15
        c["snapshots/000002"].attrs["step"] = 1
    with h5py.File(two_runs[0], "r") as a, h5py.File(changed, "r") as c:
        assert differences(a, c) == ["history/time", "snapshots/000002 (attributes)"]


def test_constants_are_stored_once_flags_are_int8_and_no_object_has_a_time(two_runs):
    with h5py.File(two_runs[0], "r") as f:
        s0, s4 = f["snapshots/000000"], f["snapshots/000004"]
        for name in ("radius", "group", "fixed", "bonds/balls"):
            assert s4[name].id == s0[name].id, name  # one object under two names
        for name in ("position", "velocity", "bonds/intact", "bonds/normal_force"):
            assert s4[name].id != s0[name].id, name
        assert not np.array_equal(s4["bonds/intact"][:], s0["bonds/intact"][:])  # bonds broke in between
        assert s0["fixed"].dtype == np.int8 and s0["bonds/intact"].dtype == np.int8
        for path in ("history/time", "cracks/position", "events/tensor"):
            assert f[path].compression == "gzip" and f[path].shuffle, path
        for path in ("history", "snapshots/000002", "snapshots/000002/position", "cracks/step", "provenance"):
            assert not f[path].id.get_create_plist().get_obj_track_times(), path


def old_layout_file(path, n=3000):
    """A file as the solver wrote before the compact layout: int64 flags, nothing compressed, every
    snapshot holding its own constants, object times on, wall_seconds at the root."""
    rng = np.random.default_rng(3)
    radius = rng.uniform(1e-4, 2e-4, n)
    bonds = rng.integers(0, n, (4000, 2))
    with h5py.File(path, "w") as f:
        f.attrs["status"] = np.bytes_(b"complete")
        f.attrs["wall_seconds"] = 12.5
        f.create_group("provenance").attrs["created_utc"] = np.bytes_(b"2026-01-01T00:00:00Z")
        f.create_dataset("history/time", data=np.linspace(0, 1, 20000), maxshape=(None,), chunks=(1024,))
        f.create_dataset("history/unbalanced_ratio", data=np.r_[np.nan, np.ones(99)], maxshape=(None,), chunks=(1024,))
        for k in range(3):
            s = f.create_group(f"snapshots/{k:06d}")
            s.attrs["step"] = 100 * k
            s["position"] = rng.normal(size=(n, 3))
            s["radius"] = radius
            s["fixed"] = (np.arange(n) < 10).astype(np.int64)
            s["group"] = np.arange(n, dtype=np.int64) % 4
            s["bonds/balls"] = bonds
            s["bonds/intact"] = (rng.uniform(size=4000) > 0.1 * k).astype(np.int64)


def test_an_old_file_converts_in_place_with_every_value_kept(tmp_path):
    path = tmp_path / "old.h5"
    old_layout_file(path)
    reference = tmp_path / "reference.h5"
    reference.write_bytes(path.read_bytes())
    before, after = compact.compact(path)
    assert after < 0.6 * before
    with h5py.File(reference, "r") as old, h5py.File(path, "r") as new:
        compact.check_same(old, new)
        assert new["provenance"].attrs["wall_seconds"] == 12.5 and "wall_seconds" not in new.attrs
        assert new["snapshots/000002/radius"].id == new["snapshots/000000/radius"].id
        assert new["snapshots/000002/position"].compression == "gzip"  # 72 kB: above the 64 KiB line
        assert new["snapshots/000002/fixed"].compression is None  # 3 kB: below it
        assert new["history/time"].maxshape == (None,) and new["history/time"].compression == "gzip"
        assert new["snapshots/000001/fixed"].dtype == np.int8
        assert not compact.needs_compacting(new) and compact.needs_compacting(old)
    assert compact.compact(path) == (after, after)  # already compact: untouched
    # The check finds a changed value.
    with h5py.File(path, "r+") as new:
        new["snapshots/000001/bonds/intact"][0] ^= 1
    with h5py.File(reference, "r") as old, h5py.File(path, "r") as new:
        with pytest.raises(ValueError, match="snapshots/000001/bonds/intact"):
            compact.check_same(old, new)
