"""The run recipe of every chapter pipeline: scene RUNDIR/NAME.toml run by the solver into its output
file, log NAME.log, from Make (each chapter's NAME.done rule) and from Python (calibration, studies).

A run is finished when its stamp NAME.done holds `digest` of its scene: the sha256 of the scene's data
(the parsed TOML in one canonical JSON form, floats as repr), so a fresh clone's new time stamps or a
rewritten text of the same data (comments, layout, key order) keep a finished run, and any changed value
reruns it. NAME.inputs holds the sha256 of each file the run reads (its balls' file: a genesis' sample),
as they were when the solver started: a test whose sample has been made again since is run again, from
the start (runs from before this record have none and are kept). A scene that is a finished run of the
same folder but for its output file names, with the same inputs, is copied from that run instead of run
again. NAME.lock keeps a second process from running the same scene at the
same time; an interrupted run resumes from its checkpoint (the solver does that when given the same
scene text).

Usage: python -m experiments.common.run [--bpm CMD] [--label TEXT] RUNDIR NAME
       python -m experiments.common.run --copy SCENE RUNDIR NAME   (take a finished run of the same
       scene but for its output file names as RUNDIR/NAME instead of running it again)
"""
import argparse
import fcntl
import hashlib
import json
import pathlib
import shlex
import shutil
import subprocess
import sys
import tomllib

from bpm_analysis.runs import run_complete, run_info, same_run

from experiments.common import scene

ROOT = pathlib.Path(__file__).resolve().parents[2]
BPM = str(ROOT / "build" / "solver" / "bpm")


class RunError(RuntimeError):
    pass


def prefix(label):
    return f"{label}: " if label else ""


def canonical(text):
    """Scene text as canonical JSON: the same string for the same data, whatever the text's layout."""
    return json.dumps(tomllib.loads(text), sort_keys=True, separators=(",", ":"))


def digest(text):
    return hashlib.sha256(canonical(text).encode()).hexdigest()


def stamp(path):
    path = pathlib.Path(path)
    path.with_suffix(".done").write_text(f"{digest(path.read_text())}  {path.name} (sha256 of its data)\n")


def stamped(path):
    """Whether scene file NAME.toml has a NAME.done stamp of its data, and its inputs are the ones its
    output was made from."""
    path, done = pathlib.Path(path), pathlib.Path(path).with_suffix(".done")
    if not (path.exists() and done.exists()):
        return False
    words = done.read_text().split()
    return bool(words) and words[0] == digest(path.read_text()) and inputs_unchanged(path)


def inputs(text):
    """The files a scene's run reads besides its scene text, as the text names them: its balls' file."""
    balls = tomllib.loads(text).get("balls", {})
    return [balls["file"]] if balls.get("source") == "file" else []


def input_digests(path):
    """Lines "SHA256  NAME" of the input files of scene file `path` (relative to its folder) as they are now
    ("missing" for one that is not there); empty for a scene that reads none."""
    path = pathlib.Path(path)
    lines = []
    for name in inputs(path.read_text()):
        f = path.parent / name
        lines.append(f"{hashlib.sha256(f.read_bytes()).hexdigest() if f.is_file() else 'missing'}  {name}\n")
    return "".join(lines)


def inputs_unchanged(path):
    """Whether the inputs of scene file `path` are those its output files were made from (NAME.inputs; a
    run without that record is taken as made from them)."""
    record = pathlib.Path(path).with_suffix(".inputs")
    return not record.exists() or record.read_text() == input_digests(path)


def record_inputs(path):
    """Write NAME.inputs for scene file `path`: what its output files are made from (none for a scene that
    reads no file)."""
    path = pathlib.Path(path)
    if digests := input_digests(path):
        path.with_suffix(".inputs").write_text(digests)
    else:
        path.with_suffix(".inputs").unlink(missing_ok=True)


def prepare(rundir, name, data, title=""):
    """Write scene `data` as RUNDIR/NAME.toml for `run`; where its text changes, the checkpoints of the
    former text go (the solver resumes only the scene text they were written for)."""
    path = pathlib.Path(rundir) / f"{name}.toml"
    new = scene.text(data, title)
    if path.exists() and path.read_text() != new:
        for ckpt in (".ckpt", ".genesis.ckpt"):
            (path.parent / f"{outputs(path.read_text())[0]}{ckpt}").unlink(missing_ok=True)
    scene.replace_text(path, new)


def clear_former(path):
    """Remove the output files (and their checkpoints) that an earlier text of scene file `path` left, or
    the same text on other inputs: the solver refuses to replace a run of another scene text, and keeps
    (or resumes) a run of its own; these are the pipeline's own files of a run that no longer exists."""
    text, changed = path.read_text(), not inputs_unchanged(path)
    for out in outputs(text):
        f = path.parent / out
        try:
            former = run_info(f).scene_text if f.is_file() else text
        except (OSError, KeyError):
            continue  # not a bpm file: the solver refuses it with a message naming it
        if former != text or changed:
            for stale in (f, f.with_name(f.name + ".ckpt"), f.with_name(f.name + ".genesis.ckpt")):
                stale.unlink(missing_ok=True)


def run(rundir, name, bpm=BPM, label="", env=None):
    """Run RUNDIR/NAME.toml unless it is finished (then its stamp is touched, for Make) or a finished run of
    RUNDIR is the same scene (then that run is copied); `bpm` is the solver command with its launcher, if
    any. Returns whether the solver ran."""
    rundir = pathlib.Path(rundir)
    path = rundir / f"{name}.toml"
    if stamped(path):
        path.with_suffix(".done").touch()
        return False
    with open(rundir / f"{name}.lock", "w") as lock:
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise RunError(f"{rundir}/{name} is already running (another process holds {name}.lock)") from None
        if stamped(path):  # finished while this one waited for the lock
            return False
        # A finished run of the same scene in this folder (the uniaxial test is the calibration's last one when
        # that converged): taken, not run again.
        if (same := finished_same_run(path, [rundir])) is not None:
            copy_finished(same, rundir, name)
            print(f"{prefix(label)}{name} is {same.stem} (the same scene): copied", flush=True)
            return False
        # from here the solver runs: a stamp of the same text on former inputs is no longer true
        path.with_suffix(".done").unlink(missing_ok=True)
        clear_former(path)
        record_inputs(path)
        log = rundir / f"{name}.log"
        print(f"{prefix(label)}running {name} (log: {log})", flush=True)
        with open(log, "w") as out:
            rc = subprocess.run([*shlex.split(bpm), "run", path.name], cwd=rundir, stdout=out,
                                stderr=subprocess.STDOUT, env=env).returncode
        if rc != 0:
            tail = "".join(log.read_text(errors="replace").splitlines(keepends=True)[-5:])
            raise RunError(f"{rundir}/{name} failed (exit status {rc}); the end of {log}:\n{tail}")
        stamp(path)
    return True


def outputs(text):
    """The files a scene's run writes: [output].file and, for a genesis, [output].sample."""
    out = tomllib.loads(text).get("output", {})
    return [out[k] for k in ("file", "sample") if k in out]


def finished(path):
    """Whether scene file `path` is a finished run: stamped, and its output complete."""
    path = pathlib.Path(path)
    return stamped(path) and run_complete(path.parent / outputs(path.read_text())[0])


def finished_same_run(scene_file, dirs):
    """The scene file of a finished run, in one of dirs, that is the run of scene file `scene_file` but for
    its output file names, on inputs of the same content; None if there is none."""
    scene_file = pathlib.Path(scene_file)
    text, mine = scene_file.read_text(), None
    for d in dirs:
        for path in sorted(pathlib.Path(d).glob("*.toml")):
            if path.resolve() != scene_file.resolve() and same_run(text, path.read_text()) and finished(path):
                mine = input_digests(scene_file) if mine is None else mine
                if input_digests(path) == mine:
                    return path
    return None


COPIED = "copied from"  # how the log of a copied run begins


def copied(path):
    """Whether run file `path` is a copy made by copy_finished (its log says so), not a run of its own."""
    log = pathlib.Path(path).with_suffix(".log")
    return log.exists() and log.read_text(errors="replace").startswith(COPIED)


def copy_finished(source, rundir, name):
    """Take finished run `source` (a scene file: the same run as RUNDIR/NAME.toml but for its output file
    names) as RUNDIR/NAME: its output files and log, and a stamp. Returns whether it copied (not when
    RUNDIR/NAME is finished already)."""
    source, path = pathlib.Path(source), pathlib.Path(rundir) / f"{name}.toml"
    if stamped(path):
        path.with_suffix(".done").touch()
        return False
    mine, theirs = path.read_text(), source.read_text()
    if not same_run(theirs, mine):
        raise RunError(f"{path} is not the run {source} (scenes differ beyond their output file names)")
    if not finished(source):
        raise RunError(f"{source} is not a finished run")
    if input_digests(source) != input_digests(path):
        raise RunError(f"{path} is not the run {source} (the files they read differ: {inputs(mine)})")
    for a, b in zip(outputs(theirs), outputs(mine)):
        shutil.copyfile(source.parent / a, path.parent / b)
    log = source.with_suffix(".log")
    note = f"{COPIED} {source.with_suffix('')} (the same scene but for its file names), not run again\n"
    path.with_suffix(".log").write_text(note + (log.read_text() if log.exists() else ""))
    record_inputs(path)
    stamp(path)
    return True


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("rundir")
    ap.add_argument("name")
    ap.add_argument("--bpm", default=BPM, help="solver command, with its launcher if any ('srun -c 8 build/solver/bpm')")
    ap.add_argument("--label", default="", help="printed before 'running NAME'")
    ap.add_argument("--copy", metavar="SCENE", help="finished run to copy instead of running")
    a = ap.parse_args()
    try:
        if a.copy is None:
            run(a.rundir, a.name, a.bpm, a.label)
        elif copy_finished(a.copy, a.rundir, a.name):
            print(f"{prefix(a.label)}{a.name} is {a.copy} (the same scene): copied")
    except RunError as e:
        sys.exit(str(e))


if __name__ == "__main__":
    main()
