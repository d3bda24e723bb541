# SPDX-License-Identifier: MIT
"""Runs that blow up end with exit 3 and status "failed: ...", never "complete": the reliability
probe's cases where balls went through the walls (a platen far too fast, a time step far too large, a
ball shot at 1e9 m/s, gravity of 1e15 m/s^2) ended "complete" with exit 0."""
import h5py
import pytest

from bpm_run import run, write_scene


def blown(bpm, tmp_path, sample, edit, steps=2000):
    out = tmp_path / "run.h5"
    scene = write_scene(tmp_path / "s.toml", out, steps=steps, balls=f'source = "file"\nfile = "{sample}"')
    text = scene.read_text()
    scene.write_text(edit(text))
    assert scene.read_text() != text
    r = run(bpm, scene, timeout=300)
    with h5py.File(out, "r") as f:
        status = f.attrs["status"].decode()
    return r, status


# edit of the test block's scene, and what the failure names: the platen at 1e7 m/s jumps past every
# ball in one step, so no contact ever forms (at 1e4 m/s the overlap check already stopped it); a fixed
# time step 100 times the critical one makes the balls overlap more than their radius at once.
CASES = {
    "platen at 1e7 m/s": (lambda t: t.replace("velocity = [0.0, 0.0, -0.05]", "velocity = [0.0, 0.0, -1e7]"),
                          'passed through wall "top"'),
    "gravity 1e15": (lambda t: t.replace("steps = 2000\n", "steps = 2000\ngravity = [0.0, 0.0, -1e15]\n"),
                     'passed through wall "bottom"'),
    "fixed dt 100 x critical": (lambda t: t.replace("[material]", '[timestep]\nmode = "fixed"\nvalue = 2e-6\n[material]'),
                                "overlap by more than the smaller radius"),
}


@pytest.mark.parametrize("case", list(CASES))
def test_a_run_whose_balls_go_through_a_wall_fails_with_exit_3(bpm, tmp_path, sample, case):
    edit, names = CASES[case]
    r, status = blown(bpm, tmp_path, sample, edit)
    assert r.returncode == 3, (r.returncode, r.stderr[-500:])
    assert status.startswith("failed: numerical instability at step") and names in status, status


def test_a_ball_shot_through_a_wall_fails_with_exit_3(bpm, tmp_path):
    out = tmp_path / "run.h5"
    balls = 'source = "list"\n[[balls.list]]\nx = [1.0e-3, 1.0e-3, 1.0e-3]\nradius = 1.0e-4\nv = [0.0, 0.0, 1.0e9]\n'
    scene = write_scene(tmp_path / "s.toml", out, steps=500, balls=balls)
    r = run(bpm, scene, timeout=60)
    with h5py.File(out, "r") as f:
        status = f.attrs["status"].decode()
    assert r.returncode == 3 and 'ball 0 passed through wall "top"' in status, (r.returncode, status)


def test_the_block_scene_itself_runs_to_complete(bpm, tmp_path, sample):
    r, status = blown(bpm, tmp_path, sample, lambda t: t.replace("steps = 2000", "steps = 2001"), steps=2000)
    assert r.returncode == 0 and status == "complete", r.stderr[-500:]
