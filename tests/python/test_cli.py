# SPDX-License-Identifier: MIT
"""The `bpm` command line: help and version on stdout, `--set`, paths relative to the scene file,
and the summary of `bpm check`."""
import subprocess

import h5py

from bpm_run import SCENES, write_scene


def bpm_cmd(bpm, *args, **kw):
    return subprocess.run([str(bpm), *map(str, args)], capture_output=True, text=True, timeout=120, **kw)


def test_help_and_version_go_to_stdout_with_exit_0(bpm):
    r = bpm_cmd(bpm, "--help")
    assert r.returncode == 0 and "run" in r.stdout and "check" in r.stdout and r.stderr == ""
    r = bpm_cmd(bpm, "run", "--help")
    assert r.returncode == 0 and "--set" in r.stdout and "--fresh" in r.stdout
    r = bpm_cmd(bpm, "check", "-h")
    assert r.returncode == 0 and "--set" in r.stdout and "--fresh" not in r.stdout
    for args in (["--version"], ["version"]):
        r = bpm_cmd(bpm, *args)
        assert r.returncode == 0 and r.stdout.startswith("bpm 0.1.0 (git "), r.stdout


def test_usage_errors_exit_2_on_stderr(bpm, tmp_path):
    for args in ([], ["frobnicate"], ["run"], ["run", "a.toml", "--colour"]):
        r = bpm_cmd(bpm, *args)
        assert r.returncode == 2, (args, r.stdout, r.stderr)
        assert r.stderr.strip() and r.stdout == "", args


def test_set_overrides_a_key_and_is_recorded(bpm, sample, tmp_path):
    out = tmp_path / "o.h5"
    scene = write_scene(tmp_path / "s.toml", out, steps=50, balls=f'source = "file"\nfile = "{sample}"')
    r = bpm_cmd(bpm, "run", scene, "--set", "run.steps=7", "--set", "walls[1].velocity=[0.0, 0.0, -0.01]",
                "--set", "monitors.energy=true")
    assert r.returncode == 0, r.stderr
    with h5py.File(out, "r") as f:
        assert f["history/step"][-1] == 7
        assert "energy" in f["history"]  # a table the file did not have
        text = f["provenance"].attrs["scene_text"]
        text = text.decode() if isinstance(text, bytes) else text
    assert "--set run.steps=7" in text.splitlines()[0]
    assert "steps = 7" in text and "-0.01" in text
    # the same run given again with the same settings is already complete; without them it is another scene
    r = bpm_cmd(bpm, "run", scene, "--set", "run.steps=7", "--set", "walls[1].velocity=[0.0, 0.0, -0.01]",
                "--set", "monitors.energy=true")
    assert r.returncode == 0 and "already complete" in r.stderr, r.stderr


def test_set_values_are_validated_like_the_file(bpm, sample, tmp_path):
    scene = write_scene(tmp_path / "s.toml", tmp_path / "o.h5", steps=5, balls=f'source = "file"\nfile = "{sample}"')
    cases = {
        "material.mu=-1": "material.mu = -1 is out of range",
        "walls[9].area=1": "walls[9] does not exist: allowed indices 0 to",
        "run.steps": "has no '='",
        "run..steps=3": "an empty or malformed key",
        "material.mu.x=1": "material.mu is not a table",
        "timestep.mode=sometimes": 'timestep.mode = "sometimes" is not allowed',
    }
    for setting, message in cases.items():
        r = bpm_cmd(bpm, "check", scene, "--set", setting)
        assert r.returncode == 2 and message in r.stderr, (setting, r.stderr)
    assert not (tmp_path / "o.h5").exists()


def test_paths_are_relative_to_the_scene_file(bpm, sample, tmp_path):
    folder = tmp_path / "scenes"
    folder.mkdir()
    (folder / "sample.h5").write_bytes(sample.read_bytes())
    scene = write_scene(folder / "s.toml", "out.h5", steps=5, balls='source = "file"\nfile = "sample.h5"')
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    r = bpm_cmd(bpm, "run", scene.relative_to(tmp_path).as_posix().replace("scenes/", "../scenes/"), cwd=elsewhere)
    assert r.returncode == 0, r.stderr
    assert (folder / "out.h5").exists() and not list(elsewhere.iterdir())


def test_check_summarises_the_scene(bpm, sample, tmp_path):
    scene = write_scene(tmp_path / "s.toml", tmp_path / "o.h5", steps=1000, balls=f'source = "file"\nfile = "{sample}"')
    r = bpm_cmd(bpm, "check", scene)
    assert r.returncode == 0, r.stderr
    with h5py.File(sample, "r") as f:
        n = len(f["balls/radius"])
    lines = dict(ln.split(None, 1) for ln in r.stdout.splitlines()[1:])
    assert r.stdout.startswith(f"{scene}: valid scene")
    assert lines["balls"].startswith(f"{n} ")
    assert "parallel bonds" in lines["bonds"] and int(lines["bonds"].split()[0]) > 0
    assert lines["time"].startswith("step ") and "auto" in lines["time"]
    assert lines["run"].startswith("1000 steps")
    assert lines["wall"].startswith("time ")
    assert str(tmp_path / "o.h5") in lines["output"]
    assert not (tmp_path / "o.h5").exists()
    packed = write_scene(tmp_path / "p.toml", tmp_path / "p.h5", steps=1)
    r = bpm_cmd(bpm, "check", packed)
    assert r.returncode == 0 and "packed by genesis" in r.stdout, r.stdout


def test_a_genesis_reports_its_progress_within_a_stage(bpm, tmp_path):
    """The settling and the stress servo of a genesis print a line every output.progress_seconds, as a
    run's steps do, so that a genesis of hours is never silent for long; with progress off, none."""
    balls = (SCENES / "block_packing.toml.in").read_text().format(rmin=0.15e-3, rmax=0.25e-3).replace(
        "max_settle_steps = 2000", "max_settle_steps = 2000\nisotropic_stress = 1.0e6\nmax_iterations = 2\ncycle_steps = 100")
    for progress, expected in (("progress_seconds = 1.0e-4", True), ("progress = false", False)):
        scene = write_scene(tmp_path / "g.toml", "g.h5", steps=1, balls=balls, output=progress)
        r = bpm_cmd(bpm, "run", scene.name, "--fresh", cwd=tmp_path)
        assert r.returncode == 0, r.stderr
        lines = [x for x in r.stderr.splitlines() if x.startswith(("genesis: stress servo, step", "genesis: settling, step"))]
        assert bool(lines) == expected, r.stderr
        if expected:
            assert any("wanted" in x and "mean stress" in x for x in lines), lines
