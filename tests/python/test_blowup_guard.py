# SPDX-License-Identifier: MIT
"""Runs that blow up end with exit 3 and status "failed: ...", never "complete": the reliability
probe's cases where balls went through the walls (a platen far too fast, a ball shot at 1e9 m/s,
gravity of 1e15 m/s^2) ended "complete" with exit 0; time steps too long to be stable are refused."""
import h5py
import numpy as np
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
        status = f.attrs["status"]
    return r, status


# edit of the test block's scene, and what the failure names: the platen at 1e7 m/s jumps past every
# ball in one step, so no contact ever forms (at 1e4 m/s the overlap check already stopped it).
CASES = {
    "platen at 1e7 m/s": (lambda t: t.replace("velocity = [0.0, 0.0, -0.05]", "velocity = [0.0, 0.0, -1e7]"),
                          'passed through wall "top"'),
    "gravity 1e15": (lambda t: t.replace("steps = 2000\n", "steps = 2000\ngravity = [0.0, 0.0, -1e15]\n"),
                     'passed through wall "bottom"'),
}


@pytest.mark.parametrize("case", list(CASES))
def test_a_run_whose_balls_go_through_a_wall_fails_with_exit_3(bpm, tmp_path, sample, case):
    edit, names = CASES[case]
    r, status = blown(bpm, tmp_path, sample, edit)
    assert r.returncode == 3, (r.returncode, r.stderr[-500:])
    assert status.startswith("failed: numerical instability at step") and names in status, status


# A time step beyond sqrt 2 of the critical estimate, where central differences need not be stable
# (docs/physics.md 6): the probe's safety factors 1.9 and 2.0 (the kinetic energy from 1e-9 to 0.2 J, every
# bond broken, "complete") and fixed steps of 1.5 and 100 times the estimate are refused before the run.
TOO_LONG = {
    "safety 1.9": ("[timestep]\nsafety = 1.9\n", "timestep.safety = 1.9 is out of range: allowed (0, 1.41421"),
    "safety 2.0": ("[timestep]\nsafety = 2.0\n", "timestep.safety = 2 is out of range"),
    "fixed dt 100 x critical": ('[timestep]\nmode = "fixed"\nvalue = 2e-6\n', "timestep.value = 2e-06 s is out of range"),
}


@pytest.mark.parametrize("case", list(TOO_LONG))
def test_a_time_step_too_long_to_be_stable_is_refused(bpm, tmp_path, sample, case):
    table, names = TOO_LONG[case]
    out = tmp_path / "run.h5"
    scene = write_scene(tmp_path / "s.toml", out, steps=100, balls=f'source = "file"\nfile = "{sample}"')
    scene.write_text(scene.read_text().replace("[material]", table + "[material]"))
    r = run(bpm, scene, timeout=60)
    assert r.returncode == 2 and names in r.stderr and not out.exists(), (r.returncode, r.stderr[-500:])


def test_a_ball_shot_through_a_wall_fails_with_exit_3(bpm, tmp_path):
    out = tmp_path / "run.h5"
    balls = 'source = "list"\n[[balls.list]]\nx = [1.0e-3, 1.0e-3, 1.0e-3]\nradius = 1.0e-4\nv = [0.0, 0.0, 1.0e9]\n'
    scene = write_scene(tmp_path / "s.toml", out, steps=500, balls=balls)
    r = run(bpm, scene, timeout=60)
    with h5py.File(out, "r") as f:
        status = f.attrs["status"]
    assert r.returncode == 3 and 'ball 0 passed through wall "top"' in status, (r.returncode, status)
    assert "warning: balls.list[0].v = 1e+09 m/s is faster than 100 m/s" in r.stderr  # said before it ran


def test_the_block_scene_itself_runs_to_complete(bpm, tmp_path, sample):
    r, status = blown(bpm, tmp_path, sample, lambda t: t.replace("steps = 2000", "steps = 2001"), steps=2000)
    assert r.returncode == 0 and status == "complete", r.stderr[-500:]


def gate_scene(path, out, x, v):
    """A free ball at x with velocity v beside the rectangle "gate" at x = 1 mm (normal -x, |y|, |z| <= 0.5 mm)."""
    path.write_text(f"""[run]
seed = 1
steps = 50000
[timestep]
mode = "fixed"
value = 5e-8
[material]
density = 3400.0
Ec = 37.9e9
kn_ks = 1.9
mu = 0.6
damping = 0.0
[balls]
source = "list"
[[balls.list]]
x = [{x[0]}, {x[1]}, {x[2]}]
radius = 1.0e-4
v = [{v[0]}, {v[1]}, {v[2]}]
[[walls]]
name = "gate"
type = "rectangle"
point = [1.0e-3, 0.0, 0.0]
normal = [-1.0, 0.0, 0.0]
u_axis = [0.0, 1.0, 0.0]
half_u = 0.5e-3
half_v = 0.5e-3
[output]
file = "{out}"
progress = false
""")
    return path


def test_a_ball_that_leaves_past_a_rectangles_edge_is_no_instability(bpm, tmp_path):
    # The ball passes beside the gate and then drifts behind it (as a loose grain squeezed out of a
    # shear box's gap can): no contact, no instability, the run completes.
    out = tmp_path / "run.h5"
    r = run(bpm, gate_scene(tmp_path / "s.toml", out, (0.0, 2.0e-3, 0.0), (2.0, -1.0, 0.0)), timeout=60)
    assert r.returncode == 0, r.stderr
    with h5py.File(out, "r") as f:
        x = f["snapshots/000001/position"][0]
    assert x[0] > 1.0e-3 + 2e-3 and abs(x[1]) < 0.5e-3  # behind the rectangle, inside its extent


def test_a_ball_that_comes_round_a_rectangles_edge_from_behind_bounces_off_the_plate_s_rim(bpm, tmp_path):
    # Centre 50 um behind the gate's plane (less than its radius R = 100 um), moving in -y toward the gate's
    # extent. The gate is a thin plate (physics.md 7): the ball meets its rim, the overlap growing from zero,
    # and bounces off with its speed (no damping, no friction; a step of 5e-9 s resolves the contact in
    # about 40 steps). A wall acting in front only let it pass untouched; one acting on the centres behind
    # its face threw it with an overlap of 150 um at once.
    out = tmp_path / "run.h5"
    scene = gate_scene(tmp_path / "s.toml", out, (1.05e-3, 0.7e-3, 0.0), (0.0, -1.0, 0.0))
    scene.write_text(scene.read_text().replace("steps = 50000", "steps = 100000").replace("value = 5e-8", "value = 5e-9")
                     .replace("progress = false", "progress = false\nhistory_interval = 1"))
    r = run(bpm, scene, timeout=60)
    assert r.returncode == 0, r.stderr
    with h5py.File(out, "r") as f:
        v = f["snapshots/000001/velocity"][0]
        contacts = f["history/walls/gate/contacts"][:]
    assert contacts.max() == 1 and contacts[-1] == 0
    assert v[1] > 0.0  # turned back by the rim
    assert np.linalg.norm(v) == pytest.approx(1.0, rel=1e-2)


@pytest.mark.parametrize("balls, names", [
    # a packing region too small for one ball of radius rmin
    ('source = "packing"\n[balls.packing]\nregion = "box"\nlo = [0.0, 0.0, 0.0]\nhi = [1.0e-5, 1.0e-5, 1.0e-5]\n'
     'rmin = 1.0e-4\nrmax = 1.2e-4\nporosity = 0.38\n', "makes no ball"),
    # every ball velocity-controlled under the automatic step (the probe: dt became 0.8 s, a bond broke at 124 GPa)
    ('source = "list"\n[[balls.list]]\nx = [1.0e-3, 1.0e-3, 1.0e-3]\nradius = 1.0e-4\nfixed = true\n'
     '[[balls.list]]\nx = [1.0e-3, 1.0e-3, 1.2e-3]\nradius = 1.0e-4\nfixed = true\nv = [0.0, 0.0, 1.0]\n',
     'timestep.mode = "auto" needs a free ball'),
])
def test_a_run_without_balls_or_free_balls_under_the_automatic_step_is_refused(bpm, tmp_path, balls, names):
    out = tmp_path / "run.h5"
    r = run(bpm, write_scene(tmp_path / "s.toml", out, steps=10, balls=balls), timeout=60)
    assert r.returncode == 2 and names in r.stderr and not out.exists(), (r.returncode, r.stderr[-400:])
