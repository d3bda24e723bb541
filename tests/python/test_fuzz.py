# SPDX-License-Identifier: MIT
"""Fuzzing the solver's input (issue 21): structure-aware mutations of the test and chapter-style
scenes through `bpm check`, crafted sample files through `bpm run` with a few steps, and the
corpus of inputs that once crashed it. Every command runs in a scratch folder with relative paths
only, as the unprivileged user `nobody` where this process is root and may switch to it, and must
end with no signal, within its timeout, with exit code 0, 2 (refused: the message names a key or the
file) or 3 (the run diverged).

BPM_FUZZ_EXAMPLES=N runs N examples of each fuzz test (default 500, the same ones every time);
the long mode, with N set, draws new ones on each run (tests/README.md)."""
import copy
import os
import pathlib
import pwd
import re
import shutil
import subprocess
import tempfile
import tomllib

import h5py
import numpy as np
import pytest
import tomli_w
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from bpm_run import BLOCK, PACKING, SCENES

pytestmark = pytest.mark.slow

EXAMPLES = int(os.environ.get("BPM_FUZZ_EXAMPLES", "0"))
FUZZ = settings(max_examples=EXAMPLES or 500, derandomize=not EXAMPLES, deadline=None, database=None,
                suppress_health_check=list(HealthCheck))
TIMEOUT = 60

# The common scene of the issue, with two listed balls so that `bpm check` builds them.
COMMON = {
    "run": {"seed": 1, "steps": 1},
    "material": {"density": 3400.0, "Ec": 37.9e9, "kn_ks": 1.9, "mu": 0.6, "damping": 0.7},
    "balls": {"source": "list", "list": [{"x": [0.0, 0.0, 0.0], "radius": 1e-4, "group": "a"},
                                         {"x": [2.1e-4, 0.0, 0.0], "radius": 1e-4, "v": [1.0, 0.0, 0.0]}]},
    "walls": [{"name": "floor", "type": "plane", "point": [0.0, 0.0, -1e-4], "normal": [0.0, 0.0, 1.0], "area": 1e-8},
              {"name": "side", "type": "cylinder", "radius": 1e-3, "height": 1e-3}],
    "groups": [{"name": "g", "shape": "sphere", "centre": [0.0, 0.0, 0.0], "radius": 1e-4, "fixed": True}],
    "output": {"file": "out.h5", "progress": False, "history_groups": ["g"]},
}
SAMPLE_SCENE = {**COMMON, "balls": {"source": "file", "file": "smp.h5"}, "walls": [], "groups": [],
                "output": {"file": "out.h5", "progress": False}}
SEEDS = {
    "common": COMMON,
    "block": tomllib.loads(BLOCK.format(steps=10, out="out.h5", balls=PACKING, output="", damping=0.7)),
    "uniaxial": tomllib.loads((SCENES / "bonded_block_uniaxial.toml").read_text()),
}
TABLES = {"run", "timestep", "material", "balls", "bonds", "joints", "walls", "groups", "output", "stop", "monitors"}


def unprivileged():
    """subprocess keywords that run a command as `nobody`, where this process may switch to it."""
    if os.geteuid() != 0:
        return {}
    try:
        nobody = pwd.getpwnam("nobody")
    except KeyError:
        return {}
    return {"user": nobody.pw_uid, "group": nobody.pw_gid, "extra_groups": []}


AS_USER = unprivileged()


@pytest.fixture
def scratch(bpm):
    """An empty folder that `nobody` may write, and the command runner for it."""
    folder = pathlib.Path(tempfile.mkdtemp(prefix="bpm-fuzz-"))
    folder.chmod(0o777)

    def run(*args):
        r = subprocess.run([str(bpm), *args], cwd=folder, capture_output=True, text=True, errors="replace",
                           stdin=subprocess.DEVNULL, timeout=TIMEOUT, env={**os.environ, "OMP_NUM_THREADS": "1"},
                           **AS_USER)
        check_outcome(r)
        return r

    run.folder = folder
    yield run
    shutil.rmtree(folder)


def clear(folder):
    for p in folder.iterdir():
        shutil.rmtree(p) if p.is_dir() else p.unlink()


KEY_PATH = re.compile(r"^(scene|output|restart) error: (?P<at>\S+)")


def check_outcome(r):
    assert r.returncode >= 0, f"killed by signal {-r.returncode}: {r.stderr[-2000:]}"
    assert r.returncode in (0, 2, 3), f"exit {r.returncode}: {r.stderr[-2000:]}"
    if r.returncode == 2:
        line = r.stderr.strip().splitlines()[-1] if r.stderr.strip() else ""
        m = KEY_PATH.match(line)
        assert m, f"an exit-2 message without `scene error:` and a key or file: {line[:500]!r}"
        at = m["at"]
        names_key = re.split(r"[.\[]", at)[0] in TABLES or "is not a known key" in line
        names_file = at.startswith("s.toml:") or (m[1] != "scene" and '"' in line)
        assert names_key or names_file, f"names neither a key nor a file: {line[:500]!r}"


# ---------------------------------------------------------------- structure-aware scene mutations

ODD_TEXT = st.text(st.characters(blacklist_characters="/", blacklist_categories=["Cs"]), max_size=40) | st.sampled_from(
    ["", "plane", "pl\u200bane", "a\x00b", "x" * 100_000, "out.h5", "s.toml", ".", "..", "nan", "0.0", "é"])
ODD_NUMBER = (st.floats(allow_nan=True, allow_infinity=True) | st.sampled_from([0.0, -0.0, 1e308, -1e308, 1e-320, 1e-300, 5e-324])
              | st.integers(min_value=-(2**63), max_value=2**63 - 1) | st.sampled_from([0, -1, 1, 2**31, 2**32 + 1, 1024, 5 * 10**7 + 1]))
ODD_FLOAT = st.floats(allow_nan=True, allow_infinity=True) | st.sampled_from([0.0, -0.0, 1e308, -1e308, 1e-320]) | st.floats(1e-5, 1e-3)
ODD_LEAF = ODD_NUMBER | ODD_TEXT | st.booleans()
ODD_VALUE = ODD_LEAF | st.lists(ODD_NUMBER, max_size=5) | st.lists(ODD_LEAF, max_size=4) | st.dictionaries(
    st.sampled_from(["x", "name", "type", "radius", "a"]), ODD_LEAF, max_size=3)


def places(node, path=()):
    """Every (container, key) below node, key an index for lists."""
    items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else []
    for k, v in items:
        yield node, k
        yield from places(v, path + (k,))


@st.composite
def mutated_scene(draw):
    scene = copy.deepcopy(SEEDS[draw(st.sampled_from(sorted(SEEDS)))])
    for _ in range(draw(st.integers(1, 4))):
        spots = list(places(scene))
        if not spots:
            break
        node, key = draw(st.sampled_from(spots))
        op = draw(st.sampled_from(["delete", "replace", "replace", "duplicate", "extreme", "add"]))
        if op == "delete":
            del node[key]
        elif op == "replace":
            node[key] = draw(ODD_VALUE)
        elif op == "duplicate" and isinstance(node, list):
            node.append(copy.deepcopy(node[key]))
        elif op == "duplicate":
            node[key + "_2"] = copy.deepcopy(node[key])
        elif op == "extreme" and isinstance(node[key], (int, float)) and not isinstance(node[key], bool):
            node[key] = draw(ODD_NUMBER)
        elif op == "add" and isinstance(node, dict):
            node[draw(st.sampled_from(["count", "porosity", "threads", "radius", "sample", "file", "normal", "name",
                                       "x", "group", "servo", "snapshot_times", "zz"]))] = draw(ODD_VALUE)
    try:
        text = tomli_w.dumps(scene)
    except (TypeError, ValueError):  # a list of tables and values mixed: TOML cannot hold it
        text = tomli_w.dumps(SEEDS["common"])
    # byte-level damage on some: flipped, deleted or inserted bytes
    data = text.encode()
    for _ in range(draw(st.integers(0, 3)) if draw(st.booleans()) else 0):
        at = draw(st.integers(0, max(0, len(data) - 1)))
        byte = bytes([draw(st.integers(0, 255))])
        data = draw(st.sampled_from([data[:at] + byte + data[at + 1:], data[:at] + data[at + 1:], data[:at] + byte + data[at:]]))
    return data


@FUZZ
@given(data=mutated_scene())
def test_mutated_scenes_are_checked_without_a_crash(scratch, data):
    clear(scratch.folder)
    (scratch.folder / "s.toml").write_bytes(data)
    scratch("check", "s.toml")


# ---------------------------------------------------------------- crafted sample files

DTYPES = ["f8", "f4", "i4", "i1", "u8", "S4", "bool"]


@st.composite
def sample_dataset(draw, cols):
    rank = draw(st.sampled_from([1, 2, 2, 2, 3] if cols else [1, 1, 1, 2]))
    n = draw(st.integers(0, 6))
    shape = (n,) + ((draw(st.sampled_from([cols, cols, 0, 1, 2, 4])),) if rank >= 2 else ()) + ((1,) * (rank - 2))
    if draw(st.integers(0, 9)) == 0:  # a huge shape declared, nothing written
        return {"declared": (draw(st.sampled_from([5000, 5 * 10**7 + 1, 10**9])),) + tuple(max(1, k) for k in shape[1:])}
    dtype = draw(st.sampled_from(DTYPES))
    values = draw(st.lists(ODD_FLOAT,
                           min_size=int(np.prod(shape)), max_size=int(np.prod(shape))))
    array = np.array(values, dtype="f8").reshape(shape)
    with np.errstate(all="ignore"):
        return {"data": array.astype("S4") if dtype == "S4" else array.astype(dtype)}


@st.composite
def sample_file(draw):
    return {name: draw(st.none() | sample_dataset(cols)) if draw(st.integers(0, 5)) == 0 else draw(sample_dataset(cols))
            for name, cols in (("position", 3), ("radius", 0))}


def write_sample(path, datasets):
    with h5py.File(path, "w") as f:
        g = f.create_group("balls")
        for name, d in datasets.items():
            if d is None:
                continue
            if "declared" in d:
                g.create_dataset(name, shape=d["declared"], chunks=(1,) + d["declared"][1:], dtype="f8")
            else:
                g[name] = d["data"]


@FUZZ
@given(datasets=sample_file())
def test_crafted_sample_files_are_read_without_a_crash(scratch, datasets):
    clear(scratch.folder)
    write_sample(scratch.folder / "smp.h5", datasets)
    (scratch.folder / "s.toml").write_text(tomli_w.dumps({**SAMPLE_SCENE, "run": {"seed": 1, "steps": 3}}))
    r = scratch("run", "s.toml")
    if r.returncode == 2:
        assert 'balls.file = "smp.h5"' in r.stderr or "scene error: walls" in r.stderr, r.stderr


# ---------------------------------------------------------------- corpus: inputs that once failed


def with_(base, **tables):
    scene = copy.deepcopy(base)
    for key, value in tables.items():
        scene[key] = value
    return scene


def packing(hi, **keys):
    return {"source": "packing", "packing": {"region": "box", "lo": [0.0, 0.0, 0.0], "hi": [hi] * 3, **keys}}


FILE_BALLS = {"source": "file", "file": "smp.h5"}
TWO = COMMON["balls"]
# name: (command, scene, sample datasets or None, exit codes allowed, text the message holds)
CORPUS = {
    "C1 nan position": ("run", SAMPLE_SCENE, {"position": [[0, 0, 0], [np.nan, 0, 0]]}, {2}, "not finite"),
    "C2 position 2x4": ("run", SAMPLE_SCENE, {"position": np.zeros((2, 4))}, {2}, "(2, 4)"),
    "C2 radius 2x2": ("run", SAMPLE_SCENE, {"radius": np.full((2, 2), 1e-4)}, {2}, "(2, 2)"),
    "C2 rank 3": ("run", SAMPLE_SCENE, {"position": np.zeros((2, 3, 1))}, {2}, "(2, 3, 1)"),
    "C3 grid 0.16255 m": ("run", with_(SAMPLE_SCENE, balls=packing(0.16255, rmin=1e-4, rmax=1e-4, count=1)), None, {0}, "done"),
    "C3 grid 1 m": ("run", with_(SAMPLE_SCENE, balls=packing(1.0, rmin=1e-4, rmax=1e-4, count=1)), None, {0}, "done"),
    "O1 1e9 declared": ("run", SAMPLE_SCENE, {"radius": {"declared": (10**9,)}}, {2}, "at most 50000000"),
    "O2 porosity count": ("check", with_(SAMPLE_SCENE, balls=packing(1e-3, rmin=1e-9, rmax=1e-9, porosity=0.4)), None, {2},
                          "balls.packing.porosity = 0.4 with rmin = 1e-09, rmax = 1e-09"),
    "O3 1024 threads": ("run", with_(COMMON, run={"seed": 1, "steps": 1, "threads": 1024}), None, {0},
                        "more than the"),
    "balls at 1e308": ("run", with_(COMMON, balls={"source": "list", "list": [{"x": [1e308, 0.0, 0.0], "radius": 1e-4},
                                                                             {"x": [-1e308, 0.0, 0.0], "radius": 1e-4}]},
                                    walls=[], groups=[], output={"file": "out.h5", "progress": False}), None, {0}, "done"),
    "inf in a sample": ("run", SAMPLE_SCENE, {"position": [[0, 0, 0], [np.inf, 0, 0]]}, {2}, "not finite"),
    "dt 1e300": ("run", with_(COMMON, timestep={"mode": "fixed", "value": 1e300}, run={"seed": 1, "steps": 200}), None,
                 {2}, "timestep.value = 1e+300 s is out of range: allowed at most"),
    "kn_ks 1e-300": ("run", with_(COMMON, material={**COMMON["material"], "kn_ks": 1e-300}, run={"seed": 1, "steps": 200}),
                     None, {0, 3}, ""),
    "scene text over 64 KiB with a sample": ("run", tomli_w.dumps(with_(COMMON, output={**COMMON["output"], "sample": "smp.h5"}))
                                             + "#" + "c" * 70_000 + "\n", None, {0}, "done"),
    "NUL in a wall name": ("check", with_(COMMON, walls=[{**COMMON["walls"][0], "name": "a\x00b"}]), None, {2},
                           'walls[0].name = "a\\x00b"'),
    "output is the scene": ("run", with_(COMMON, output={"file": "s.toml"}), None, {2}, "output.file"),
    "zero-width space": ("check", with_(COMMON, walls=[{**COMMON["walls"][0], "type": "pl\u200bane"}]), None, {2},
                         '"pl\\u200Bane"'),
    "100 kB value": ("check", with_(COMMON, walls=[{**COMMON["walls"][0], "type": "p" * 100_000}]), None, {2},
                     "(100000 bytes)"),
    "33 groups": ("check", with_(COMMON, groups=[{"name": f"g{k}", "shape": "ids", "ids": [0]} for k in range(33)],
                                 output={"file": "out.h5"}), None, {2}, 'groups[31].name = "g31" is one group too many'),
    "rmax below rmin": ("check", with_(SAMPLE_SCENE, balls=packing(1e-3, rmin=1e-6, rmax=1e-7, porosity=0.4)), None, {2},
                        "rmax = 1e-07 is out of range: allowed >= rmin = 1e-06"),
    "z_hi missing": ("check", with_(COMMON, groups=[{"name": "s", "shape": "cylinder_shell", "inner": 0.0, "outer": 1.0,
                                                     "z_lo": 0.0}], output={"file": "out.h5"}), None, {2},
                     "groups[0].z_hi is missing: a finite number [m] is required"),
    "a string for a number": ("check", with_(COMMON, walls=[{**COMMON["walls"][0], "point": [0.0, "0.0", -1e-4]}]), None, {2},
                              'walls[0].point[1] = "0.0" has the wrong type: a string'),
    "normal of length 2": ("check", with_(COMMON, walls=[{**COMMON["walls"][0], "normal": [0.0, 1.0]}]), None, {2},
                           "has length 2: expected an array of three numbers"),
}


@pytest.mark.parametrize("case", list(CORPUS))
def test_corpus_of_former_failures(scratch, case):
    command, scene, sample, codes, message = CORPUS[case]
    if sample is not None:
        write_sample(scratch.folder / "smp.h5", {name: {"data": np.asarray(d)} if not isinstance(d, dict) else d
                                                 for name, d in {"position": [[5e-4] * 3, [1e-3] * 3],
                                                                 "radius": [1e-4, 1e-4], **sample}.items()})
    (scratch.folder / "s.toml").write_text(scene if isinstance(scene, str) else tomli_w.dumps(scene))
    r = scratch(command, "s.toml")
    assert r.returncode in codes and message in r.stderr + r.stdout, (r.returncode, r.stderr[-1000:])
    if case == "O3 1024 threads":  # capped at the processors this process may use
        assert f"{len(os.sched_getaffinity(0))} threads" in r.stderr.splitlines()[-1]
    if case.startswith("scene text over 64 KiB"):  # the sample is written whole, no .tmp left
        assert (scratch.folder / "smp.h5").exists() and not (scratch.folder / "smp.h5.tmp").exists()
