# SPDX-License-Identifier: MIT
"""Helpers for the end-to-end tests of the solver binary: the test block scene and running it."""
import os
import pathlib
import subprocess

import h5py
import numpy as np


ROOT = pathlib.Path(__file__).resolve().parents[2]
BPM = ROOT / os.environ.get("BUILD", "build") / "solver" / "bpm"

SCENES = ROOT / "tests" / "scenes"
BLOCK = (SCENES / "block.toml.in").read_text()
PACKING = (SCENES / "block_packing.toml.in").read_text().format(rmin=0.09e-3, rmax=0.15e-3)


def write_scene(path, out, steps=500, balls=PACKING, output="", platen_speed=0.05):
    """The test block scene at `path`, its top platen moving down at `platen_speed` [m/s] (as
    tests/solver/helpers.hpp block_scene)."""
    text = BLOCK.format(steps=steps, out=out, balls=balls, output=output, damping=0.7)
    path.write_text(text.replace("velocity = [0.0, 0.0, -0.05]", f"velocity = [0.0, 0.0, {-platen_speed!r}]"))
    return path


def run(bpm, scene, **kw):
    return subprocess.run([str(bpm), "run", str(scene)], capture_output=True, text=True, **kw)


# The only values that may differ between two runs of one scene (runs/README.md).
RUN_DEPENDENT = {"/provenance": {"created_utc", "wall_seconds", "peak_memory_MiB"}}


def links(f):
    out = []
    f.visit_links(out.append)
    return sorted(out)


def differences(a, b, ignore_attrs=()):
    """Every path whose value, shape, type or attributes (but those named in `ignore_attrs`) differ between
    open files a and b."""
    out = [] if links(a) == links(b) else ["object list"]
    for path in ["/"] + [p for p in links(a) if p in b]:
        x, y = a[path], b[path]
        if isinstance(x, h5py.Dataset):
            if x.dtype != y.dtype or x.shape != y.shape or not np.array_equal(x[()], y[()], equal_nan=x.dtype.kind == "f"):
                out.append(path)
        skip = RUN_DEPENDENT.get(x.name, set()) | set(ignore_attrs)
        names = set(x.attrs) - skip
        if names != set(y.attrs) - skip or any(not np.array_equal(x.attrs[n], y.attrs[n]) for n in names):
            out.append(path + " (attributes)")
    return out
