"""Scenes as Python data: a nested dict is written as a TOML scene, validated by the solver, and run.

    from bpm_analysis import scene
    s = scene.load("examples/uniaxial.toml")                  # a dict
    s = scene.override(s, {"material": {"damping": 0.05236}, "output": {"file": "q30.h5"}})
    path = scene.write("runs/mine/q30.toml", s)
    scene.check(path)                                          # bpm check: SceneError with its message
    run = scene.run(path)                                      # bpm run, then bpm_analysis.Run

Relative paths inside a scene are relative to its file (docs/scenes.md); the solver is `BPM_BINARY`,
else `bpm` on the PATH, else the repository's build/solver/bpm. The chapter pipelines build every
scene with these functions (experiments/common/scene.py).
"""
from __future__ import annotations

import copy
import os
import pathlib
import shutil
import subprocess
import tomllib

import tomli_w


class SceneError(ValueError):
    """The solver refused a scene (exit 2); the message is the solver's, naming the key, value and range."""


def load(path) -> dict:
    """A scene file as a dict."""
    return tomllib.loads(pathlib.Path(path).read_text())


def override(base, changes):
    """A copy of scene `base` with the tables of `changes` merged in key by key (a value None deletes
    the key); lists and other values are replaced whole."""
    out = copy.deepcopy(base)
    for key, value in changes.items():
        if value is None:
            out.pop(key, None)
        elif isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = override(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def rounded(x, spec):
    """x as a scene states it to the precision `spec` (a format spec: ".6e", ".1f", "g"): the number,
    int or float, that TOML reads from f"{x:{spec}}"."""
    return tomllib.loads(f"x = {x:{spec}}")["x"]


def text(data, title=""):
    """TOML text of scene `data`, headed by the comment `title` (one line or several)."""
    head = "".join(f"# {line}\n" for line in title.splitlines())
    return head + tomli_w.dumps(data)


def replace_text(path, content):
    """Write `content` to `path` atomically (make -j may write one file from two processes). The file
    is always replaced, so Make sees it newer than what it was made from."""
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}")
    tmp.write_text(content)
    os.replace(tmp, path)


def write(path, data, title="") -> pathlib.Path:
    """Write scene `data` as TOML to `path` (replace_text); returns the path."""
    replace_text(path, text(data, title))
    return pathlib.Path(path)


def solver() -> pathlib.Path:
    """The bpm binary: $BPM_BINARY, else `bpm` on the PATH, else this repository's build/solver/bpm."""
    if os.environ.get("BPM_BINARY"):
        return pathlib.Path(os.environ["BPM_BINARY"])
    found = shutil.which("bpm")
    if found:
        return pathlib.Path(found)
    built = pathlib.Path(__file__).resolve().parents[2] / "build" / "solver" / "bpm"
    if not built.exists():
        raise FileNotFoundError("no bpm binary: build it (make solver), put it on the PATH or set BPM_BINARY")
    return built


def _bpm(command, path, settings, **kw):
    args = [str(solver()), command, str(path)]
    for s in settings or ():
        args += ["--set", s]
    r = subprocess.run(args, capture_output=True, text=True, **kw)
    if r.returncode == 2:
        raise SceneError(r.stderr.strip())
    if r.returncode != 0:
        raise RuntimeError(f"bpm {command} {path} ended with exit {r.returncode}: {r.stderr.strip()[-2000:]}")
    return r


def check(path, settings=None) -> str:
    """`bpm check` of a scene file; returns its summary, raises SceneError for a refused scene."""
    return _bpm("check", path, settings).stdout


def run(path, settings=None, **kw):
    """`bpm run` of a scene file (resuming from its checkpoint where there is one); returns the output
    as a bpm_analysis.Run. Raises SceneError for a refused scene, RuntimeError for a failed run."""
    from .run import Run
    _bpm("run", path, settings, **kw)
    data = load(path)
    out = pathlib.Path(data["output"]["file"])
    return Run(out if out.is_absolute() else pathlib.Path(path).parent / out)
