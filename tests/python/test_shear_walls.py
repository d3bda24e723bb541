# SPDX-License-Identifier: MIT
"""What the direct-shear environment (experiments/ch6/scenes.py) asks of the walls, checked on a few
listed balls: a loaded area that shrinks with another wall's displacement (`overlap_from`), motion
that starts at `ramp_start`, and the refusals of walls that do not enclose the balls and of joints
and bond exclusions that miss the sample."""
import subprocess

import h5py
import numpy as np
import pytest

from bpm_run import run

MATERIAL = """
[material]
density = 3400.0
Ec = 37.9e9
kn_ks = 1.9
mu = 0.6
damping = 0.7
[material.parallel_bond]
lambda = 1.0
Ec = 38.9e9
kn_ks = 1.9
sigma_c_mean = 156e6
tau_c_mean = 156e6
"""
R = 1.0e-4
A0, W, V, DT, STEPS, START = 1.0e-4, 1.0e-2, 1.0, 1.0e-6, 2000, 500


def scene(path, out, balls, walls, extra="", steps=STEPS, dt=DT):
    path.write_text(f"""[run]
seed = 1
steps = {steps}
[timestep]
mode = "fixed"
value = {dt}
{MATERIAL}
[balls]
source = "list"
{balls}
{extra}
{walls}
[output]
file = "{out}"
history_interval = 1
progress = false
""")
    return path


def ball(x, fixed=False):
    return f"[[balls.list]]\nx = [{x[0]}, {x[1]}, {x[2]}]\nradius = {R}\nfixed = {str(fixed).lower()}\n"


def test_a_loaded_area_shrinks_with_the_shear_offset_and_the_panel_starts_at_ramp_start(bpm, tmp_path):
    # A fixed ball pressed 1 um into `top`; `panel` slides along its own plane (no contact) from step
    # START at V: top's stress must be F_n / (A0 - W d), d the panel's displacement, which takes the
    # area down by W V (STEPS - START) DT = 15 % by the end.
    out = tmp_path / "o.h5"
    walls = f"""
[[walls]]
name = "top"
type = "plane"
point = [0.0, 0.0, {R - 1e-6}]
normal = [0.0, 0.0, -1.0]
area = {A0}
overlap_from = "panel"
overlap_width = {W}
[[walls]]
name = "panel"
type = "plane"
point = [-0.5, 0.0, 0.0]
normal = [1.0, 0.0, 0.0]
velocity = [0.0, 0.0, {V}]
ramp_start = {START}
"""
    r = run(bpm, scene(tmp_path / "s.toml", out, ball([0, 0, 0], fixed=True), walls), timeout=60)
    assert r.returncode == 0, r.stderr
    with h5py.File(out) as f:
        h = f["history"]
        step, sigma = h["step"][:], h["walls/top/stress"][:]
        fn = h["walls/top/force"][:, 2]  # the ball pushes the wall up, against its normal
        d = np.linalg.norm(h["walls/panel/point"][:] - [-0.5, 0.0, 0.0], axis=1)
    assert np.all(d[step < START] == 0.0) and d[-1] == pytest.approx(V * (STEPS - START) * DT, rel=2e-3)
    expected = fn / (A0 - W * d)
    sigma, expected = sigma[1:], expected[1:]  # row 0 precedes the first cycle: no force yet
    # the stress of a row was computed before that row's wall move: one step of offset, W V DT / A
    assert np.max(np.abs(sigma / expected - 1.0)) < 2.0 * W * V * DT / (A0 - W * d[-1])
    assert sigma[-1] / (fn[-1] / A0) - 1.0 > 0.15


def refused(bpm, tmp_path, balls, walls, extra=""):
    out = tmp_path / "o.h5"
    r = run(bpm, scene(tmp_path / "s.toml", out, balls, walls, extra, steps=10), timeout=60)
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert not out.exists()
    return r.stderr


PAIR = ball([0, 0, -0.99 * R]) + ball([0, 0, 0.99 * R])


def test_a_wall_with_a_ball_behind_it_is_refused(bpm, tmp_path):
    walls = '[[walls]]\nname = "lid"\ntype = "plane"\npoint = [0.0, 0.0, 0.5e-4]\nnormal = [0.0, 0.0, -1.0]\n'
    err = refused(bpm, tmp_path, PAIR, walls)
    assert 'walls[0] ("lid") does not enclose the balls: ball 1 has its centre' in err, err


def test_a_rectangle_covers_only_its_extent(bpm, tmp_path):
    # the same lid as a small rectangle beside the balls: nothing lies behind it
    walls = ('[[walls]]\nname = "lid"\ntype = "rectangle"\npoint = [1.0e-3, 0.0, 0.5e-4]\nnormal = [0.0, 0.0, -1.0]\n'
             'half_u = 1.0e-4\nhalf_v = 1.0e-4\n')
    out = tmp_path / "o.h5"
    r = run(bpm, scene(tmp_path / "s.toml", out, PAIR, walls, steps=10, dt=2e-8), timeout=60)  # free balls: a stable step
    assert r.returncode == 0, r.stderr


@pytest.mark.parametrize("extra, message", [
    ('[bonds]\ninstall = "touching"\n[[bonds.exclude]]\nshape = "cut"\npoint = [0.0, 0.0, 1.0]\nnormal = [0.0, 0.0, 1.0]\n',
     "bonds.exclude[0] misses the sample"),
    ('[bonds]\ninstall = "touching"\n[[bonds.exclude]]\nshape = "slab"\npoint = [0.0, 0.0, 1.0]\nnormal = [0.0, 0.0, 1.0]\n'
     'thickness = 1e-4\n', "bonds.exclude[0] misses the sample"),
    ('[[joints]]\ntype = "plane"\ncentre = [0.0, 0.0, 1.0]\nnormal = [0.0, 0.0, 1.0]\nmu = 0.3\n',
     "joints[0] misses the sample"),
])
def test_a_joint_or_exclusion_that_misses_the_sample_is_refused(bpm, tmp_path, extra, message):
    assert message in refused(bpm, tmp_path, PAIR, "", extra)


@pytest.mark.parametrize("extra, message", [
    ('[[joints]]\ntype = "plane"\ncentre = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 0.0]\nmu = 0.3\n',
     "joints[0].normal = [0, 0, 0] is not allowed: a direction must be non-zero"),
    ('[bonds]\ninstall = "touching"\n[[bonds.exclude]]\nshape = "slab"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 0.0]\n'
     'thickness = 1e-4\n', "bonds.exclude[0].normal = [0, 0, 0] is not allowed"),
    ('[bonds]\ninstall = "touching"\n[[bonds.exclude]]\nshape = "slab"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\n'
     'thickness = 0.0\n', "bonds.exclude[0].thickness = 0"),
    ('[bonds]\ninstall = "touching"\n[[bonds.exclude]]\nshape = "slab"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\n'
     'thickness = 1e-4\nradius = -1e-4\n', "bonds.exclude[0].radius = -1e-04"),
    ('[[joints]]\ntype = "disc"\ncentre = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\nradius = -1.0\nmu = 0.3\n',
     "joints[0].radius = -1"),
])
def test_a_joint_or_exclusion_with_a_zero_normal_or_a_bad_size_is_refused(bpm, tmp_path, extra, message):
    err = refused(bpm, tmp_path, PAIR, "", extra)
    assert message in err and "allowed" in err, err


@pytest.mark.parametrize("wall, message", [
    ('overlap_from = "nowhere"\noverlap_width = 0.01\narea = 1e-4\n', 'overlap_from = "nowhere" is not allowed'),
    ('overlap_from = "lid"\noverlap_width = 0.01\n', "overlap_from needs area > 0"),
    ('overlap_width = 0.01\narea = 1e-4\n', "overlap_width needs overlap_from"),
    ('area = 1e-4\noverlap_from = "lid"\noverlap_width = -1.0\n', "overlap_width = -1"),
    ('servo = { stress = 1e6, vmax = 0.1 }\narea = 1e-4\nramp_start = 5\n', "ramp_start is not allowed with a servo"),
])
def test_bad_wall_keys_are_refused(bpm, tmp_path, wall, message):
    walls = f'[[walls]]\nname = "lid"\ntype = "plane"\npoint = [0.0, 0.0, 1.0]\nnormal = [0.0, 0.0, -1.0]\n{wall}'
    assert message in refused(bpm, tmp_path, PAIR, walls)


def test_check_refuses_what_run_refuses(bpm, tmp_path):
    walls = '[[walls]]\nname = "lid"\ntype = "plane"\npoint = [0.0, 0.0, 0.5e-4]\nnormal = [0.0, 0.0, -1.0]\n'
    s = scene(tmp_path / "s.toml", tmp_path / "o.h5", PAIR, walls)
    r = subprocess.run([str(bpm), "check", str(s)], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and 'walls[0] ("lid") does not enclose the balls' in r.stderr, r.stderr
