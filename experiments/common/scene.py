"""Scenes as data: every chapter builds its scenes as nested dicts and writes them as TOML here.

A chapter that reuses another's scene imports the builder and overrides keys (`override`), so a
change to one chapter's scene is a change of data that the run stamps see (experiments/common/run.py).
"""
import argparse
import copy
import os
import pathlib
import tomllib

import tomli_w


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


def write(path, data, title=""):
    """Write scene `data` as TOML to `path` (replace_text)."""
    replace_text(path, text(data, title))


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
