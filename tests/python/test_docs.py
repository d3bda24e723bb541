# SPDX-License-Identifier: MIT
"""The documentation against the code it describes: every key the scene reader reads is in
docs/scenes.md, and docs/output.md holds the dataset table as `bpm layout` prints it."""
import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
# a key read by SceneTable (solver/io/scene_reader.hpp) or by the readers' helpers
READ = re.compile(r'(?:\.|->)(?:number|integer|string|boolean|vec3|numbers|strings|optional_table|table|tables|has)'
                  r'\("([A-Za-z_0-9]+)"|(?:direction|at_least)\(\w+, "([A-Za-z_0-9]+)"')


def scene_keys():
    keys = set()
    for src in (ROOT / "solver" / "io").glob("scene*.cpp"):
        for m in READ.finditer(src.read_text()):
            keys.add(m.group(1) or m.group(2))
    return keys


def test_every_scene_key_is_documented():
    keys = scene_keys()
    assert len(keys) > 100, sorted(keys)  # the pattern still finds the reader's calls
    doc = re.sub(r"```.*?```", "", (ROOT / "docs" / "scenes.md").read_text(), flags=re.S)
    # every identifier inside a `code span` of the reference: `[balls.packing]`, `line = { from, to, count }`
    documented = {w for span in re.findall(r"`([^`]+)`", doc) for w in re.findall(r"[A-Za-z_0-9]+", span)}
    missing = sorted(keys - documented)
    assert not missing, f"scene keys the reader knows but docs/scenes.md does not name: {missing}"


def test_the_dataset_table_is_the_solvers(bpm):
    table = subprocess.run([str(bpm), "layout"], capture_output=True, text=True, check=True).stdout
    assert table.count("\n") > 60
    assert table in (ROOT / "docs" / "output.md").read_text(), "docs/output.md: paste `bpm layout` into its Datasets section"
