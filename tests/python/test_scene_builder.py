# SPDX-License-Identifier: MIT
"""bpm_analysis.scene: a scene as a dict, written, checked and run by the solver."""
import pytest

from bpm_analysis import scene
from bpm_run import write_scene


def test_dict_to_toml_to_run(bpm, sample, tmp_path, monkeypatch):
    monkeypatch.setenv("BPM_BINARY", str(bpm))
    base = scene.load(write_scene(tmp_path / "base.toml", "base.h5", steps=30, balls=f'source = "file"\nfile = "{sample}"'))
    mine = scene.override(base, {"run": {"steps": 12}, "output": {"file": "mine.h5"}, "monitors": {"energy": True}})
    assert base["run"]["steps"] == 30 and mine["material"] == base["material"]
    path = scene.write(tmp_path / "sub" / "mine.toml", mine, "a test scene")
    assert path.read_text().startswith("# a test scene\n")
    assert "valid scene" in scene.check(path)
    run = scene.run(path)
    assert run.complete and run.path == tmp_path / "sub" / "mine.h5"  # beside its scene
    assert run.history["step"].iloc[-1] == 12 and "energy.residual" in run.history


def test_refusals_carry_the_solvers_message(bpm, sample, tmp_path, monkeypatch):
    monkeypatch.setenv("BPM_BINARY", str(bpm))
    base = scene.load(write_scene(tmp_path / "base.toml", "base.h5", steps=30, balls=f'source = "file"\nfile = "{sample}"'))
    bad = scene.write(tmp_path / "bad.toml", scene.override(base, {"material": {"mu": -0.5}}))
    with pytest.raises(scene.SceneError, match=r"material.mu = -0.5 is out of range: allowed >= 0"):
        scene.check(bad)
    with pytest.raises(scene.SceneError, match="run.steps"):
        scene.run(tmp_path / "base.toml", settings=["run.steps=-3"])
    assert not (tmp_path / "bad.h5").exists()
