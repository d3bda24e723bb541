# SPDX-License-Identifier: MIT
"""The size budget of the committed runs (runs/README.md, "Size budget"): what each group of
chapters' runs add to .git, over every version ever committed plus the changes not yet committed.

`python tests/python/test_run_budget.py` prints the table."""
import pathlib
import re
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
README = ROOT / "runs" / "README.md"


def budgets(text):
    """{('ch6', 'ch7'): 150e6, ...} from the rows `| ch6, ch7 | 150 |` of the budget table."""
    rows = re.findall(r"^\|\s*((?:ch\d+(?:,\s*)?)+)\s*\|\s*(\d+)\s*\|", text, re.M)
    return {tuple(re.findall(r"ch\d+", c)): float(mb) * 1e6 for c, mb in rows}


def git(*args, **kw):
    return subprocess.run(["git", "-C", str(ROOT), *args], capture_output=True, text=True, check=True, **kw).stdout


def git_bytes(chapters):
    """Bytes that the runs of `chapters` take in .git (every blob ever committed under runs/chN/,
    as stored), plus the size of their files changed or added since the last commit."""
    prefixes = tuple(f"runs/{c}/" for c in chapters)
    blobs = {line.split(" ", 1)[0] for line in git("rev-list", "--objects", "--all").splitlines()
             if line.partition(" ")[2].startswith(prefixes)}
    stored = 0
    if blobs:
        out = git("cat-file", "--batch-check=%(objecttype) %(objectsize:disk)", input="\n".join(sorted(blobs)) + "\n")
        stored = sum(int(size) for kind, size in (line.split() for line in out.splitlines()) if kind == "blob")
    pending = 0
    for line in git("status", "--porcelain", "--untracked-files=all", "--", *prefixes).splitlines():
        f = ROOT / line[3:]
        pending += f.stat().st_size if f.is_file() else 0
    return stored + pending


def test_the_budget_table_is_read():
    b = budgets(README.read_text())
    assert b[("ch6", "ch7")] == 150e6
    assert budgets("| ch1, ch2 | 5 |\n| ch3 | 7 |\n") == {("ch1", "ch2"): 5e6, ("ch3",): 7e6}


def test_a_new_file_counts_against_its_chapter(tmp_path):
    if not (ROOT / ".git").exists():
        pytest.skip("not a git checkout")
    folder = ROOT / "runs" / "ch99" / "full"
    folder.mkdir(parents=True)
    try:
        (folder / "x.h5").write_bytes(b"\0" * 12345)
        assert git_bytes(["ch99"]) == 12345
    finally:
        (folder / "x.h5").unlink()
        folder.rmdir(), folder.parent.rmdir()


@pytest.mark.parametrize("chapters", list(budgets(README.read_text())))
def test_committed_runs_stay_within_their_budget(chapters):
    if not (ROOT / ".git").exists():
        pytest.skip("not a git checkout")
    limit = budgets(README.read_text())[chapters]
    used = git_bytes(chapters)
    assert used <= limit, f"runs of {', '.join(chapters)}: {used / 1e6:.1f} MB in .git, budget {limit / 1e6:.0f} MB"


if __name__ == "__main__":
    print("| runs | in .git, MB | budget, MB |\n|---|---|---|")
    limits = budgets(README.read_text())
    for chapters in [("ch4",), ("ch5",)] + list(limits):
        limit = f"{limits[chapters] / 1e6:.0f}" if chapters in limits else ""
        print(f"| {', '.join(chapters)} | {git_bytes(chapters) / 1e6:.1f} | {limit} |")
