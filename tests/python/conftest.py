# SPDX-License-Identifier: MIT
"""Fixtures for the end-to-end tests of the solver binary (built by `make test`)."""
import pytest

from bpm_run import BPM


@pytest.fixture(scope="session")
def bpm():
    if not BPM.exists():
        pytest.fail(f"solver binary {BPM} missing: run `make build` first")
    return BPM


