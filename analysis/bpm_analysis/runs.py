"""Run bookkeeping shared by the chapter pipelines: whether a run finished, whether two scenes are
the same run, and what an output file records about its run (provenance, wall time, genesis
attributes, when loading starts)."""
from __future__ import annotations

import pathlib
import tomllib
from dataclasses import dataclass

import h5py
import numpy as np


def run_status(path) -> str | None:
    """The root attribute `status` of a solver output file ("running", "complete", "interrupted",
    "failed: ..."); None where the file is missing, is not HDF5 or has none."""
    try:
        with h5py.File(path, "r") as f:
            status = f.attrs.get("status")
    except OSError:
        return None
    return _value(status) if status is not None else None


def run_complete(path) -> bool:
    """Whether a solver output file exists and holds a completed run (root attribute status); False for
    a missing file or one that is not HDF5."""
    return run_status(path) == "complete"


def check_complete(path):
    """Refuse (ValueError) a solver output whose run has not completed: a killed, interrupted or failed
    run's histories end where it stopped, and an analysis of them would read as a finished test's.
    Files without a status (not written by the solver) pass."""
    status = run_status(path)
    if status is not None and status != "complete":
        raise ValueError(f"{path}: the run is not complete (status {status!r}); its histories end where it stopped")


def _without_output_names(text):
    d = tomllib.loads(text)
    for key in ("file", "sample"):
        d.get("output", {}).pop(key, None)
    return d


def same_run(scene_a, scene_b) -> bool:
    """Whether two scene texts describe the same run but for the names of their output files."""
    return _without_output_names(scene_a) == _without_output_names(scene_b)


def _value(v):
    """An HDF5 attribute as a Python value: strings decoded, numpy scalars unwrapped."""
    if isinstance(v, bytes):
        return v.decode()
    return v.item() if isinstance(v, np.generic) else v


@dataclass(frozen=True)
class RunInfo:
    """What a solver output file says about its run: /provenance, the root attributes, the wall time."""
    status: str
    stop_reason: str
    wall_seconds: float        # NaN where the file does not record it
    peak_memory_mib: float     # of the process that finished the run; NaN where the file does not record it
    scene_text: str
    scene_path: str
    seed: int | None
    solver_version: str
    git_commit: str
    created_utc: str

    @property
    def scene(self) -> dict:
        return tomllib.loads(self.scene_text)


def run_info(path) -> RunInfo:
    """The run metadata of a solver output file. `wall_seconds` is read from /provenance and, in
    files written before it moved there, from the root attributes."""
    with h5py.File(path, "r") as f:
        prov = {k: _value(v) for k, v in f["provenance"].attrs.items()} if "provenance" in f else {}
        root = {k: _value(v) for k, v in f.attrs.items()}
    return RunInfo(status=root.get("status", ""), stop_reason=root.get("stop_reason", ""),
                   wall_seconds=float(prov.get("wall_seconds", root.get("wall_seconds", float("nan")))),
                   peak_memory_mib=float(prov.get("peak_memory_MiB", float("nan"))),
                   scene_text=prov.get("scene_text", ""), scene_path=prov.get("scene_path", ""),
                   seed=prov.get("seed"), solver_version=prov.get("solver_version", ""),
                   git_commit=prov.get("git_commit", ""), created_utc=prov.get("created_utc", ""))


def ball_count(path) -> int:
    """The number of balls of a sample file (/balls)."""
    with h5py.File(path, "r") as f:
        return int(f["balls/radius"].shape[0])


def genesis_attributes(path) -> dict:
    """The /genesis attributes of a genesis run (balls, porosity_packed, porosity, floaters_final, ...)."""
    with h5py.File(path, "r") as f:
        return {k: _value(v) for k, v in f["genesis"].attrs.items()}


def loading_start_step(scene: dict) -> int:
    """The step at which a test's loading starts: walls with a servo phase of `steps` steps are
    stress-controlled that long before their prescribed motion, and a wall's `ramp_start` delays its
    motion to that step (0: neither)."""
    return max((max(int(w.get("servo", {}).get("steps", 0)), int(w.get("ramp_start", 0)))
                for w in scene.get("walls", [])), default=0)
