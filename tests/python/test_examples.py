# SPDX-License-Identifier: MIT
"""Every scene in examples/ runs, briefly: the geneses without their isotropic-stress stage, the tests
for 200 steps, each in a copy of the folder; examples/README.md lists every one of them."""
import shutil
import subprocess
from pathlib import Path

import h5py
import pytest

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"
GENESES = ["genesis.toml", "block_genesis.toml"]


def test_the_readme_lists_every_example():
    readme = (EXAMPLES / "README.md").read_text()
    for scene in EXAMPLES.glob("*.toml"):
        assert f"`{scene.name}`" in readme, scene.name


@pytest.fixture(scope="module")
def folder(bpm, tmp_path_factory):
    """A copy of examples/ with its two samples packed (quickly: no isotropic stress, no floater rounds)."""
    copy = tmp_path_factory.mktemp("examples")
    for scene in EXAMPLES.glob("*.toml"):
        shutil.copy(scene, copy)
    for name in GENESES:
        r = subprocess.run([str(bpm), "run", str(copy / name), "--set", "balls.packing.isotropic_stress=0"],
                           capture_output=True, text=True, timeout=300)
        assert r.returncode == 0, (name, r.stderr)
    return copy


@pytest.mark.parametrize("name", sorted(p.name for p in EXAMPLES.glob("*.toml") if p.name not in GENESES))
def test_example_runs(bpm, folder, name):
    r = subprocess.run([str(bpm), "run", str(folder / name), "--set", "run.steps=200", "--set", "run.time=0"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    out = folder / name.replace(".toml", ".h5")
    with h5py.File(out, "r") as f:
        assert f.attrs["status"] == "complete"
        assert 0 < f["history/step"][-1] <= 200  # or less at a stop rule (the brief samples hold no stress)
