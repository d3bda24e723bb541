# SPDX-License-Identifier: MIT
"""Helpers for the end-to-end tests of the solver binary: the test block scene and running it."""
import os
import pathlib
import subprocess


ROOT = pathlib.Path(__file__).resolve().parents[2]
BPM = ROOT / os.environ.get("BUILD", "build") / "solver" / "bpm"

SCENES = ROOT / "tests" / "scenes"
BLOCK = (SCENES / "block.toml.in").read_text()
PACKING = (SCENES / "block_packing.toml.in").read_text().format(rmin=0.09e-3, rmax=0.15e-3)


def write_scene(path, out, steps=500, balls=PACKING, output=""):
    path.write_text(BLOCK.format(steps=steps, out=out, balls=balls, output=output, damping=0.7))
    return path


def run(bpm, scene, **kw):
    return subprocess.run([str(bpm), "run", str(scene)], capture_output=True, text=True, **kw)
