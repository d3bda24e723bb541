# SPDX-License-Identifier: MIT
"""The documentation against the code it describes: every key the scene reader reads is in
docs/scenes.md, whose key table is the validator's own (`bpm schema`) and agrees with the defaults
its first table states, and docs/output.md holds the dataset table as `bpm layout` prints it."""
import importlib.util
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
_spec = importlib.util.spec_from_file_location("scene_table", ROOT / "docs" / "scene_table.py")
scene_table = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(scene_table)
# a key read by SceneTable (solver/io/scene_reader.hpp) or by the readers' helpers
READ = re.compile(r'(?:\.|->)(?:number|integer|string|boolean|vec3|numbers|strings|optional_table|table|tables|has)'
                  r'\("([A-Za-z_0-9]+)"|(?:direction|at_least)\(\w+, "([A-Za-z_0-9]+)"')


def scene_keys(probes=True):
    """Every key name the reader's source asks for; without `probes`, those it reads, not only tests for."""
    keys = set()
    for src in (ROOT / "solver" / "io").glob("scene*.cpp"):
        for m in READ.finditer(src.read_text()):
            if probes or not m.group(0).endswith('has("' + (m.group(1) or "") + '"'):
                keys.add(m.group(1) or m.group(2))
    return keys


def key_table(text):
    """{(table, key): its "required or default" cell} of a key table as `bpm schema` prints it."""
    rows, table = {}, None
    for line in text.splitlines()[2:]:
        cells = [c.strip() for c in line.strip().strip("|").split(" | ")]
        table = cells[0].strip("`") or table
        rows[(table, cells[1].strip("`"))] = cells[3]
    return rows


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


@pytest.fixture(scope="module")
def schema(bpm):
    return scene_table.table(bpm)


def test_the_key_table_is_the_validators(schema):
    assert schema.count("\n") > 150
    assert scene_table.section((ROOT / "docs" / "scenes.md").read_text()) == schema, \
        "docs/scenes.md's key table is not what the validator says: run `make docs`"


def test_the_corpus_reaches_every_key_the_reader_reads(schema):
    read = scene_keys(probes=False)
    assert "vtk" not in read and "normal" in read  # a key only tested for (refused) is not read
    tabled = {key for _, key in key_table(schema)}
    missing = sorted(read - tabled)
    assert not missing, f"no scene of the corpus (examples, tests/scenes) makes the reader read {missing}"


def test_every_key_scenes_pass_check(bpm, tmp_path):
    scenes = sorted((ROOT / "tests" / "scenes").glob("every_key_*.toml"))
    assert len(scenes) == 3
    for scene in scenes:
        r = subprocess.run([str(bpm), "check", scene.name], cwd=scene.parent, capture_output=True, text=True)
        assert r.returncode == 0, (scene.name, r.stderr)


# A default the meaning table states, as "`key` = value" or "name = { key = value }", in the forms the
# key table writes: numbers compared as numbers, "z" for the axis [0, 0, 1], "0" for the zero vector.
LITERAL = re.compile(r'-?[0-9.]+(e-?[0-9]+)?|"[^"]*"|true|false|\[\]|[xyz]')


def stated_defaults(doc):
    """[(table, key, stated)] of the meaning table of docs/scenes.md; stated is "required" for key*."""
    claims, table = [], None
    for line in doc.split("## Every key")[0].splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split(" | ")]
        if not line.startswith("|") or len(cells) < 3 or cells[0] in ("table", "---"):
            continue
        m = re.match(r"`\[(\[?)([\w.]+)\]\]?`", cells[0])
        if m:
            table = m.group(2) + ("[]" if m.group(1) else "")
        for span, after in re.findall(r"`([^`]+)`(\*?(?: = [^,|;()]+)?)", cells[1]):
            inline = re.fullmatch(r"(\w+) = \{(.*)\}", span)
            if inline:
                for entry in inline.group(2).split(","):
                    key, _, value = entry.strip().partition(" = ")
                    claims.append((table + "." + inline.group(1), key.rstrip("*"), "required" if key.endswith("*") else value))
            elif re.fullmatch(r"\w+", span):
                claims.append((table, span, "required" if after.startswith("*") else after[3:].strip()))
    return [(t, k, v) for t, k, v in claims if v == "required" or LITERAL.fullmatch(v)]


def same_default(stated, cell):
    """Whether one of the alternatives of a key-table cell says what the meaning table states."""
    axes = {"x": "[1, 0, 0]", "y": "[0, 1, 0]", "z": "[0, 0, 1]"}
    for need in (part.split(" (")[0].strip() for part in cell.split("; ")):
        if stated == "required":
            if need == "required":
                return True
            continue
        if axes.get(stated) == need or (stated == "0" and need == "[0, 0, 0]") or stated == need:
            return True
        try:
            if float(stated) == float(need):
                return True
        except ValueError:
            pass
    return False


def test_the_stated_defaults_are_the_validators(schema):
    rows = key_table(schema)
    claims = stated_defaults((ROOT / "docs" / "scenes.md").read_text())
    assert len(claims) > 80, claims
    wrong = [(t, k, v, rows.get((t, k))) for t, k, v in claims if not same_default(v, rows.get((t, k), ""))]
    assert not wrong, f"docs/scenes.md states defaults the validator does not have: {wrong}"


def test_schema_refuses_an_invalid_scene(bpm, tmp_path):
    scene = tmp_path / "bad.toml"
    scene.write_text((ROOT / "tests" / "scenes" / "every_key_packing.toml").read_text().replace("rmin = 0.2e-3", "rmin = -1.0"))
    r = subprocess.run([str(bpm), "schema", str(scene)], capture_output=True, text=True)
    assert r.returncode == 2 and r.stdout == ""
    assert "balls.packing.rmin = -1 is out of range" in r.stderr


def test_speed_against_error_is_written_from_the_studies_tables():
    """docs/speed-vs-error.md is what docs/speed_vs_error.py writes from the committed study tables today."""
    out = subprocess.run([sys.executable, str(ROOT / "docs" / "speed_vs_error.py"), "--check"], capture_output=True,
                         text=True)
    assert out.returncode == 0, "docs/speed-vs-error.md is stale: run `make speed-vs-error`"
