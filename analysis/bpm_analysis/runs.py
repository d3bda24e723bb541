"""Run bookkeeping shared by the chapter pipelines: whether a run finished, whether two scenes are
the same run, and where a finished copy of a run already lies.

A run is a scene file NAME.toml with its output [output].file; the Makefile's run recipe marks it
finished with NAME.done, which holds the sha256 of NAME.toml (`sha256sum` format).
"""
from __future__ import annotations

import hashlib
import pathlib
import tomllib

import h5py


def run_complete(path) -> bool:
    """Whether a solver output file exists and holds a completed run (root attribute status)."""
    if not pathlib.Path(path).exists():
        return False
    with h5py.File(path, "r") as f:
        return f.attrs.get("status", b"") in (b"complete", "complete")


def _without_output_names(text):
    d = tomllib.loads(text)
    for key in ("file", "sample"):
        d.get("output", {}).pop(key, None)
    return d


def same_run(scene_a, scene_b) -> bool:
    """Whether two scene texts describe the same run but for the names of their output files."""
    return _without_output_names(scene_a) == _without_output_names(scene_b)


def stamped(scene) -> bool:
    """Whether scene NAME.toml has a NAME.done stamp holding its sha256 (the Makefile's run recipe)."""
    scene = pathlib.Path(scene)
    done = scene.with_suffix(".done")
    if not done.exists():
        return False
    stamp = done.read_text().split()
    return bool(stamp) and stamp[0] == hashlib.sha256(scene.read_bytes()).hexdigest()


def finished_same_run(text, dirs):
    """The scene file of a finished run, in one of dirs, that is the run of scene text `text` but for
    its output file names (stamped, and its output file complete); None if there is none."""
    for d in dirs:
        for scene in sorted(pathlib.Path(d).glob("*.toml")):
            other = scene.read_text()
            if same_run(text, other) and stamped(scene) and \
                    run_complete(scene.parent / tomllib.loads(other)["output"]["file"]):
                return scene
    return None
