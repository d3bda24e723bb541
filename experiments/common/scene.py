"""Scenes as data: every chapter builds its scenes as nested dicts and writes them as TOML here.

A chapter that reuses another's scene imports the builder and overrides keys (`override`), so a
change to one chapter's scene is a change of data that the run stamps see (experiments/common/run.py).
"""
import argparse
import pathlib

# The scene functions are the analysis package's (bpm_analysis.scene), so that users and chapters build
# scenes the same way; re-exported here for the chapters.
from bpm_analysis.scene import override, replace_text, rounded, text, write  # noqa: F401


def main(chapter, sizes, scenes):
    """Command line of a chapter's scenes module: SIZE RUNDIR [NAME ...] writes RUNDIR/NAME.toml for
    each named scene of `scenes(size, rundir)` (all by default)."""
    ap = argparse.ArgumentParser(description=f"Write the scene files of {chapter}.")
    ap.add_argument("size", choices=list(sizes))
    ap.add_argument("rundir", type=pathlib.Path)
    ap.add_argument("names", nargs="*", help="run names (default: every run of the chapter)")
    a = ap.parse_args()
    data = scenes(a.size, a.rundir)
    unknown = [n for n in a.names if n not in data]
    if unknown:
        ap.error(f"no such scene in {chapter} at size {a.size}: {', '.join(unknown)}")
    for name in a.names or data:
        write(a.rundir / f"{name}.toml", data[name], f"{chapter}, run {name} (size {a.size}). Written from the "
              "chapter's scene data: edit those, not this file.")
