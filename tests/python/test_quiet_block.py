# SPDX-License-Identifier: MIT
"""A quiet boundary on the six faces of a bonded block (docs/physics.md 18.3) lets a P pulse leave: at a
receiver in the middle of the block, the reverberation that follows the direct wave (every reflection off
the faces) is far weaker than in the same block with free faces. The block is a simple cubic lattice of
equal balls, bonded, at rest and free of stress, so a run's receiver records the pulse alone; the links
are the bonds (the contact modulus is 1e-7 of theirs), whose long-wave speeds physics.md 18.5 gives."""
import math
import subprocess

import h5py
import numpy as np
import pytest

N = 16                 # balls along each edge
R = 1.0e-4             # [m]
RHO, EC_BAR, KN_KS_BAR = 2650.0, 30e9, 2.5
MASS = RHO * 4 / 3 * math.pi * R ** 3
KN = EC_BAR / (2 * R) * math.pi * R ** 2     # bond normal stiffness k_n A [N/m] (P&C: k_n = E_c / (R_A + R_B))
D = 2 * R
VP, VS = D * math.sqrt(KN / MASS), D * math.sqrt(KN / KN_KS_BAR / (2 * MASS))
DT = 0.1 * math.sqrt(MASS / KN)
F = VP / (8 * D)       # Ricker frequency: a P wavelength of 8 balls
STEPS = round(8e-6 / DT)
LATE = 1.5 / F + 0.8 * N * D / VP  # the direct pulse (source two layers in) has passed the middle


def scene(quiet):
    balls = "".join(f"[[balls.list]]\nx = [{i * D}, {j * D}, {k * D}]\nradius = {R}\n"
                    for i in range(N) for j in range(N) for k in range(N))
    c = (N - 1) * D / 2
    text = f"""[run]
seed = 1
steps = {STEPS}
[timestep]
mode = "fixed"
value = {DT}
[material]
density = {RHO}
Ec = 1e3
kn_ks = 1.9
mu = 0.0
damping = 0.0
[material.parallel_bond]
lambda = 1.0
Ec = {EC_BAR}
kn_ks = {KN_KS_BAR}
sigma_c_mean = 1e12
tau_c_mean = 1e12
[balls]
source = "list"
{balls}[bonds]
install = "touching"
[output]
file = "run.h5"
progress = false
end_snapshots = false
[[receivers]]
name = "middle"
position = [{c}, {c}, {c}]
[[sources]]
name = "p"
position = [{c}, {c}, {2 * D}]
wavelet = "ricker"
frequency = {F}
amplitude = 0.01
direction = [0.0, 0.0, 1.0]
"""
    if quiet:  # the outer layer of balls, rho = m / d^3 and the lattice's speeds (A_i = d^2)
        text += f"""[[quiet_boundaries]]
shape = "box"
faces = ["x-", "x+", "y-", "y+", "z-", "z+"]
thickness = {0.5 * R}
density = {MASS / D ** 3}
p_wave_speed = {VP}
s_wave_speed = {VS}
"""
    return text


@pytest.fixture(scope="module")
def records(bpm, tmp_path_factory):
    out = {}
    for quiet in (False, True):
        folder = tmp_path_factory.mktemp("quiet" if quiet else "free")
        (folder / "s.toml").write_text(scene(quiet))
        r = subprocess.run([str(bpm), "run", "s.toml"], cwd=folder, capture_output=True, text=True, timeout=300)
        assert r.returncode == 0, r.stderr
        with h5py.File(folder / "run.h5", "r") as f:
            out[quiet] = f["receivers/time"][()], f["receivers/middle/velocity"][()]
    return out


def test_a_quiet_shell_takes_the_reflections_out_of_a_block(records):
    t, free = records[False]
    _, quiet = records[True]
    late, direct = t > LATE, t <= LATE
    rms = {k: float(np.sqrt(np.mean(np.sum(v[late] ** 2, axis=1)))) for k, v in (("free", free), ("quiet", quiet))}
    peak = {k: float(np.abs(v[direct, 2]).max()) for k, v in (("free", free), ("quiet", quiet))}
    print(f"{N}^3 lattice block, Ricker P pulse of {F / 1e6:.2f} MHz: direct peak free {peak['free']:.4e}, quiet "
          f"{peak['quiet']:.4e} m/s; reflections (rms after {LATE * 1e6:.2f} us) free {rms['free']:.3e}, quiet "
          f"{rms['quiet']:.3e} m/s, quiet / free {rms['quiet'] / rms['free']:.3f}")
    # the direct wave is the same wave, to 15 %: in the free block the bottom face, two layers under the
    # source, returns a reflection of opposite sign within the pulse (11 % here)
    assert peak["quiet"] == pytest.approx(peak["free"], rel=0.15)
    assert rms["quiet"] < 0.25 * rms["free"]  # the reflections at least 4 times weaker (5.2 measured)
