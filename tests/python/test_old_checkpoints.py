# SPDX-License-Identifier: MIT
"""Checkpoints of earlier formats still resume, to the file an uninterrupted run of today's solver
writes: format 5 and format 4 run checkpoints (state layout 1, before receivers, sources and quiet
boundaries) and a format-2 genesis checkpoint, written by the solver of commit a9262c3; a format-6 run
checkpoint and a format-3 genesis checkpoint (state layout 2, before the joint zone's sums), written by
the solver of commit c930bd6; a format-7 run checkpoint and a format-4 genesis checkpoint (state layout
3, before the acoustic-emission clustering rule), written by the solver of commit 033863a
(tests/data/README.md)."""
import shutil
import subprocess

import h5py
import numpy as np
import pytest

from bpm_run import ROOT, differences

DATA = ROOT / "tests" / "data"
OLD = DATA / "checkpoint_v5"
# attributes a resumed file keeps from the solver that created it
CREATOR = {"git_commit", "solver_version"}


def copy(folder, old=OLD):
    shutil.copytree(old, folder)
    return folder


def run(bpm, folder):
    return subprocess.run([str(bpm), "run", "s.toml"], cwd=folder, capture_output=True, text=True, timeout=300)


@pytest.fixture(scope="module")
def uninterrupted(bpm, tmp_path_factory):
    folder = tmp_path_factory.mktemp("whole")
    shutil.copy(OLD / "s.toml", folder / "s.toml")
    assert run(bpm, folder).returncode == 0
    return folder / "run.h5"


def same_run(a_path, b_path, genesis_resumed=False):
    with h5py.File(a_path, "r") as a, h5py.File(b_path, "r") as b:
        # The datasets written before the checkpoint come from a solver that did not yet give them units
        # and descriptions; their values and every other attribute must agree.
        diff = differences(a, b, ignore_attrs={"units", "description"})
        allowed = {"provenance (attributes)"}  # checked below, but for the attributes of the solver that made it
        if genesis_resumed:
            # A genesis resumed after its last stage has not cycled since, and its pair forces (which the
            # unbalanced ratio needs) are not in checkpoints; today's checkpoints carry the ratio, format 2's
            # carried the value of an earlier stage. Every other value agrees.
            ga, gb = a["genesis"].attrs, b["genesis"].attrs
            assert gb["unbalanced_ratio"] != ga["unbalanced_ratio"] and np.isfinite(gb["unbalanced_ratio"])
            assert all(ga[k] == gb[k] for k in ga if k != "unbalanced_ratio")
            allowed.add("genesis (attributes)")
        assert [d for d in diff if d not in allowed] == []
        pa, pb = a["provenance"].attrs, b["provenance"].attrs
        run_dependent = {"created_utc", "wall_seconds", "peak_memory_MiB"}
        keep = set(pa) - CREATOR - run_dependent
        assert keep == set(pb) - CREATOR - run_dependent
        # the earlier solver wrote fixed-length byte strings, today's variable-length UTF-8
        as_text = lambda v: v.decode() if isinstance(v, bytes) else v  # noqa: E731
        assert all(as_text(pa[k]) == as_text(pb[k]) for k in keep)


@pytest.mark.parametrize("fmt", ["5", "4"])
def test_a_run_checkpoint_of_an_earlier_format_resumes(bpm, tmp_path, uninterrupted, fmt):
    folder = copy(tmp_path / "old")
    ckpt = folder / "run.h5.ckpt"
    assert ckpt.read_bytes()[:8] == b"BPMCKPT5"
    if fmt == "4":  # the same body without the checksum and the wall time that format 5 added
        body = bytearray(ckpt.read_bytes()[:-16])
        body[7:8] = b"4"
        ckpt.write_bytes(bytes(body))
    r = run(bpm, folder)
    assert r.returncode == 0 and "resuming" in r.stderr and "from step 1557" in r.stderr, r.stderr
    same_run(uninterrupted, folder / "run.h5")


def test_a_genesis_checkpoint_of_format_2_resumes(bpm, tmp_path, uninterrupted):
    folder = copy(tmp_path / "old")
    (folder / "run.h5.ckpt").unlink()
    assert (folder / "run.h5.genesis.ckpt").read_bytes()[:8] == b"BPMGENC2"
    r = run(bpm, folder)
    assert r.returncode == 0, r.stderr
    with h5py.File(folder / "run.h5", "r") as f:
        assert f.attrs["status"] == "complete"
    same_run(uninterrupted, folder / "run.h5", genesis_resumed=True)


@pytest.mark.parametrize("version,step,genesis", [("6", 2484, "3"), ("7", 2016, "4")])
def test_checkpoints_of_formats_6_and_7_and_their_genesis_formats_resume(bpm, tmp_path, uninterrupted, version, step,
                                                                         genesis):
    folder = copy(tmp_path / "run", DATA / f"checkpoint_v{version}")
    assert (folder / "run.h5.ckpt").read_bytes()[:8] == b"BPMCKPT" + version.encode()
    r = run(bpm, folder)
    assert r.returncode == 0 and f"from step {step}" in r.stderr, r.stderr
    same_run(uninterrupted, folder / "run.h5")
    folder = copy(tmp_path / "genesis", DATA / f"checkpoint_v{version}")
    (folder / "run.h5.ckpt").unlink()
    assert (folder / "run.h5.genesis.ckpt").read_bytes()[:8] == b"BPMGENC" + genesis.encode()
    assert run(bpm, folder).returncode == 0
    same_run(uninterrupted, folder / "run.h5")  # formats 3 on carry the unbalanced ratio too
