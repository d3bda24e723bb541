# SPDX-License-Identifier: MIT
"""Fixtures for the end-to-end tests of the solver binary (built by `make test`)."""
import pytest

from bpm_run import BPM, run, write_scene


@pytest.fixture(scope="session")
def bpm():
    if not BPM.exists():
        pytest.fail(f"solver binary {BPM} missing: run `make build` first")
    return BPM




@pytest.fixture(scope="session")
def sample(bpm, tmp_path_factory):
    """The test block's packed sample file, packed once for the tests that load one."""
    folder = tmp_path_factory.mktemp("sample")
    path = folder / "sample.h5"
    assert run(bpm, write_scene(folder / "g.toml", folder / "g.h5", steps=1, output=f'sample = "{path}"')).returncode == 0
    return path
