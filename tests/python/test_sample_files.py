# SPDX-License-Identifier: MIT
"""Crafted sample files (balls.source = "file") are refused by `bpm check` and `bpm run` alike with
exit 2, a message naming the file and what is wrong, and nothing written; none crashes the reader."""
import subprocess

import h5py
import numpy as np
import pytest

from bpm_run import write_scene

GOOD_X = np.array([[5e-4, 5e-4, 5e-4], [1e-3, 1e-3, 1e-3]])
GOOD_R = np.array([1e-4, 1e-4])


def sample(path, position=GOOD_X, radius=GOOD_R, declared=None):
    with h5py.File(path, "w") as f:
        f["balls/position"] = position
        if declared:  # chunked, a huge shape declared, nothing written
            f.create_dataset("balls/radius", shape=(declared,), chunks=(1024,), dtype="f8")
        else:
            f["balls/radius"] = radius
    return path


CASES = {
    "four columns": (dict(position=np.zeros((2, 4))), "/balls/position has shape (2, 4); (n, 3) expected"),
    "radius n x 2": (dict(radius=np.ones((2, 2)) * 1e-4), "/balls/radius has shape (2, 2); (n,) expected"),
    "rank 3": (dict(position=np.zeros((2, 3, 1))), "/balls/position has shape (2, 3, 1)"),
    "nan position": (dict(position=[[0, 0, 0], [np.nan, 0, 0]]), "ball 1 has a position that is not finite"),
    "inf position": (dict(position=[[0, 0, 0], [1e308 * 10, 0, 0]]), "ball 1 has a position that is not finite"),
    "zero radius": (dict(radius=[1e-4, 0.0]), "ball 1 has radius 0"),
    "nan radius": (dict(radius=[1e-4, np.nan]), "ball 1 has radius nan"),
    "counts differ": (dict(radius=[1e-4, 1e-4, 1e-4]), "/balls/position has 2 rows and /balls/radius 3"),
    "no balls": (dict(position=np.zeros((0, 3)), radius=np.zeros(0)), "holds no balls"),
    "strings": (dict(radius=np.array([b"a", b"b"])), "/balls/radius does not hold numbers"),
    "1e9 declared": (dict(declared=10 ** 9), "declares 1000000000 balls; at most 50000000"),
    "declared, unwritten": (dict(declared=5000), "declares 5000 rows but holds no data"),
}


@pytest.mark.parametrize("case", list(CASES))
def test_a_bad_sample_file_is_refused_by_check_and_run(bpm, tmp_path, case):
    kwargs, message = CASES[case]
    path = sample(tmp_path / "bad.h5", **kwargs)
    out = tmp_path / "out.h5"
    scene = write_scene(tmp_path / "s.toml", out, steps=10, balls=f'source = "file"\nfile = "{path}"')
    for command in ("check", "run"):
        r = subprocess.run([str(bpm), command, str(scene)], capture_output=True, text=True, timeout=60)
        assert r.returncode == 2, (command, r.returncode, r.stderr)
        assert f'balls.file = "{path}"' in r.stderr and message in r.stderr, (command, r.stderr)
        assert "HDF5-DIAG" not in r.stderr
    assert not out.exists()


def test_a_good_crafted_sample_runs(bpm, tmp_path):
    path = sample(tmp_path / "good.h5")
    out = tmp_path / "out.h5"
    scene = write_scene(tmp_path / "s.toml", out, steps=10, balls=f'source = "file"\nfile = "{path}"')
    assert subprocess.run([str(bpm), "check", str(scene)], capture_output=True).returncode == 0
    r = subprocess.run([str(bpm), "run", str(scene)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    with h5py.File(out, "r") as f:
        np.testing.assert_array_equal(f["snapshots/000000/position"][:], GOOD_X)
