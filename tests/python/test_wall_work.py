# SPDX-License-Identifier: MIT
"""bpm_analysis.ledger.wall_work, integrated from the history rows, sums over all walls to the boundary
work the solver's ledger adds up step by step."""
import numpy as np

from bpm_analysis import ledger
from bpm_run import run, write_scene

WALLS = ("bottom", "top", "x0", "x1", "y0", "y1")


def test_the_walls_work_sums_to_the_ledgers_boundary_work(bpm, tmp_path):
    out = tmp_path / "w.h5"
    scene = write_scene(tmp_path / "w.toml", out, steps=4000, platen_speed=0.5, output="[monitors]\nenergy = true")
    r = run(bpm, scene)
    assert r.returncode == 0, r.stderr
    e = ledger.read(out)
    works = {w: ledger.wall_work(out, w) for w in WALLS}
    total = sum(works.values())
    assert e.boundary[-1] > 0 and works["top"][-1] > 0.9 * e.boundary[-1]  # the moving platen does most of it
    # history rows every 20 steps, trapezoidal rule: measured 2e-4 at the end
    np.testing.assert_allclose(total[-1], e.boundary[-1], rtol=1e-3)
    assert np.max(np.abs(total - e.boundary)) < 1e-3 * e.boundary[-1]  # (measured 2e-4 on every row)
