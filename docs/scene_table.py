# SPDX-License-Identifier: MIT
"""docs/scenes.md's key table: what `bpm schema` prints over the scene corpus (the examples and
tests/scenes/*.toml, which together take every branch of the validator), written between the
file's two markers. `make docs` runs it; tests/python/test_docs.py fails when the file differs.

    python docs/scene_table.py BPM    rewrite the table with the solver at BPM
"""
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "scenes.md"
BEGIN = "<!-- key table: written by `make docs` (docs/scene_table.py) from `bpm schema`; edits here are lost -->"
END = "<!-- end of the key table -->"


def corpus():
    """The scenes the table is gathered over, relative to the repository root."""
    return [str(p.relative_to(ROOT)) for d in ("examples", "tests/scenes") for p in sorted((ROOT / d).glob("*.toml"))]


def table(bpm):
    """The key table as `bpm schema` prints it over the corpus."""
    return subprocess.run([str(bpm), "schema", *corpus()], cwd=ROOT, capture_output=True, text=True, check=True).stdout


def section(text):
    """The part of docs/scenes.md between the markers."""
    head, rest = text.split(BEGIN + "\n", 1)
    return rest.split(END, 1)[0]


def write(bpm):
    text = DOC.read_text()
    head, rest = text.split(BEGIN + "\n", 1)
    DOC.write_text(head + BEGIN + "\n" + table(bpm) + END + rest.split(END, 1)[1])


if __name__ == "__main__":
    write(Path(sys.argv[1]).resolve())
