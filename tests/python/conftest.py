# SPDX-License-Identifier: MIT
"""Fixtures for the end-to-end tests of the solver binary (built by `make test`)."""
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
BPM = ROOT / os.environ.get("BUILD", "build") / "solver" / "bpm"

BLOCK = """
[run]
seed = 5
steps = {steps}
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
sigma_c_sd = 35e6
tau_c_mean = 156e6
tau_c_sd = 35e6
[balls]
{balls}
[bonds]
install = "touching"
[[walls]]
name = "bottom"
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
area = 4.0e-6
[[walls]]
name = "top"
type = "plane"
point = [0.0, 0.0, 2.0e-3]
normal = [0.0, 0.0, -1.0]
velocity = [0.0, 0.0, -0.05]
ramp_steps = 200
area = 4.0e-6
[[walls]]
name = "x0"
type = "rectangle"
point = [0.0, 1.0e-3, 1.0e-3]
normal = [1.0, 0.0, 0.0]
u_axis = [0.0, 1.0, 0.0]
half_u = 1.0e-3
half_v = 1.5e-3
[[walls]]
name = "x1"
type = "plane"
point = [2.0e-3, 0.0, 0.0]
normal = [-1.0, 0.0, 0.0]
[[walls]]
name = "y0"
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 1.0, 0.0]
[[walls]]
name = "y1"
type = "plane"
point = [0.0, 2.0e-3, 0.0]
normal = [0.0, -1.0, 0.0]
[[groups]]
name = "top_layer"
shape = "box"
lo = [0.0, 0.0, 1.7e-3]
hi = [2.0e-3, 2.0e-3, 2.0e-3]
[output]
file = "{out}"
history_interval = 20
{output}
"""

PACKING = """source = "packing"
[balls.packing]
region = "box"
lo = [0.0, 0.0, 0.0]
hi = [2.0e-3, 2.0e-3, 2.0e-3]
rmin = 0.09e-3
rmax = 0.15e-3
porosity = 0.38
stages = 4
steps_per_stage = 200
max_settle_steps = 2000"""


@pytest.fixture(scope="session")
def bpm():
    if not BPM.exists():
        pytest.fail(f"solver binary {BPM} missing: run `make build` first")
    return BPM


def write_scene(path, out, steps=500, balls=PACKING, output=""):
    path.write_text(BLOCK.format(steps=steps, out=out, balls=balls, output=output))
    return path


def run(bpm, scene, **kw):
    return subprocess.run([str(bpm), "run", str(scene)], capture_output=True, text=True, **kw)
