# SPDX-License-Identifier: MIT
"""Chapter pipelines: a run one chapter takes from another must be the same run (ch5.mk copies
chapter 4's full-size genesis as chapter 5's seed-10000 sample); the run recipe's stamps of scene data
and its lock; chapters found by wildcard; the two sizes of chapter 5 side by side."""
import csv
import importlib
import json
import os
import pathlib
import shutil
import subprocess
import sys
import time

import h5py
import numpy as np
import pytest
from bpm_analysis.runs import same_run

from experiments.ch4 import resolution
from experiments.ch4 import scenes as ch4
from experiments.ch5 import scenes as ch5
from experiments.ch5 import sizes
from experiments.common import report, run
from experiments.common.scene import override, text

ROOT = pathlib.Path(__file__).resolve().parents[2]
MAKE_ENV = {k: v for k, v in os.environ.items() if k not in ("MAKEFLAGS", "MFLAGS", "MAKELEVEL")}  # under make test


def test_full_size_seed_10000_sample_of_chapter_5_is_chapter_4s_genesis(tmp_path):
    genesis = text(ch4.scenes("full", tmp_path)["genesis"])
    ch5_full = {k: text(v) for k, v in ch5.scenes("full", tmp_path).items()}
    assert same_run(genesis, ch5_full["s52_genesis_10000"])
    # other seeds, another material, or the smaller sizes are other runs
    assert not same_run(genesis, ch5_full["s52_genesis_7"])
    assert not same_run(genesis, ch5_full["s51_genesis"])
    assert not same_run(genesis, text(ch5.scenes("small", tmp_path)["s52_genesis_10000"]))


def test_chapter_5_overrides_chapter_4s_scene_data():
    """A chapter-5 test is chapter 4's compression test with keys overridden: a change to chapter 4's
    builder reaches it as data (no text to fail to match)."""
    t = next(t for t in ch5.runs() if t.name == "s52_S7w")
    data = ch5.test_scene(t, "small", ch5.TABLE_4_3, (3000.0, 1800.0, {}))
    geo = ch5.geometry("small")
    base = ch4.compression(t.name, "sample_s52_genesis_7.h5", geo["radius"], geo["height"], t.sigma3,
                           0.5 * ch4.STRAIN_RATE * geo["height"], ch5.MAX_STEPS, ch5.CHECKPOINT,
                           {**ch5.TABLE_4_3, "damping": t.damping})
    assert data["walls"] == base["walls"] and data["output"] == base["output"]
    assert data["run"]["seed"] == 7 and data["stop"][0]["type"] == "axial_strain"
    assert len(data["bonds"]["exclude"]) == len(ch5.weak_spheres(geo["radius"])[0])
    assert override({"a": {"b": 1, "c": 2}}, {"a": {"c": None, "d": 3}}) == {"a": {"b": 1, "d": 3}}


def test_the_two_joint_readings_differ_only_in_the_joints_dip():
    """`make ch5-joint-readings`: each run with the normal at 27 deg to the axis is its plane-reading twin (a run of
    make ch5) with the joint's dip 27 instead of 63 and another output file, nothing else."""
    readings = ch5.joint_readings()
    assert len(readings["plane"]) == len(readings["normal"]) == 4
    for plane, normal in zip(readings["plane"], readings["normal"]):
        a, b = (ch5.test_scene(t, "small", ch5.TABLE_5_1, (3000.0, 1800.0, {})) for t in (plane, normal))
        assert (a["joints"][0]["dip"], b["joints"][0]["dip"]) == (63, 27)
        for d in (a, b):
            d["joints"][0].pop("dip"), d.pop("output")
        assert a == b and normal.name == f"{plane.name}_normal"
    assert {t.name for t in readings["plane"]} <= {t.name for t in ch5.jointed("full")}


def test_the_loading_rate_runs_differ_from_s7_only_in_the_platen_speed():
    """`make ch5-rate`: each run is S7's 20 MPa test with both platens slower by its rate over 5/s."""
    s7 = next(t for t in ch5.runs() if t.name == "s52_S7")
    for t in ch5.RATE_52:
        base, data = (ch5.test_scene(x, "small", ch5.TABLE_4_3, (3000.0, 1800.0, {})) for x in (s7, t))
        moving = [(w, ref) for w, ref in zip(data["walls"], base["walls"]) if "velocity" in ref]
        assert len(moving) == 2
        for w, ref in moving:
            assert w.pop("velocity") == pytest.approx([v * t.strain_rate / ch5.STRAIN_RATE for v in ref.pop("velocity")],
                                                      rel=1e-12)
        data.pop("output"), base.pop("output")
        assert data == base


def test_the_brazilian_run_on_past_the_peak_differs_from_the_base_only_in_its_stop():
    """`make ch4-brazilian-study`: post_peak_0.3 is each packing's base test with its post-peak rule at 30 % of the
    peak instead of 70 %: the same test run on, whose cracks show whether a split forms later."""
    study = ch4.brazilian_study("small", ch4.TABLE_4_3)
    for seed in ch4.BRAZILIAN_SEEDS:
        base, on = (study[ch4.brazilian_test(v, seed)] for v in ("base", "post_peak_0.3"))
        assert (base["stop"][0].pop("fraction"), on["stop"][0].pop("fraction")) == (0.7, 0.3)
        assert on.pop("output")["file"] == f"{ch4.brazilian_test('post_peak_0.3', seed)}.h5"
        base.pop("output")
        assert on == base


def test_resolution_check_at_full_size_copies_the_chapters_full_size_geneses(tmp_path):
    """resolution.py --reuse copies its thesis-cylinder geneses: seed 10000 is chapter 4's full-size
    genesis, seeds 7 and 8 are chapter 5's."""
    mine = {s: text(resolution.genesis_scene(5.0, s)[1]) for s in resolution.SEEDS}
    assert 5.0 in resolution.RADII_MM
    ch5_full = {k: text(v) for k, v in ch5.scenes("full", tmp_path).items()}
    assert same_run(mine[ch4.SEED], text(ch4.scenes("full", tmp_path)["genesis"]))
    for s in resolution.SEEDS[1:]:
        assert same_run(mine[s], ch5_full[f"s52_genesis_{s}"])
    assert not same_run(mine[7], ch5_full["s52_genesis_8"])


@pytest.mark.parametrize("chapter", sorted(p.stem for p in ROOT.glob("experiments/*/*.mk")))
def test_committed_full_size_runs_are_the_scenes_the_code_builds(chapter):
    """Every finished full-size run (calibration tests included) is stamped with the digest of the scene the
    chapter's code builds today: a change to a scene builder that would redo hours of committed runs fails here."""
    mod, rundir = importlib.import_module(f"experiments.{chapter}.scenes"), ROOT / "runs" / chapter / "full"
    if not rundir.exists():
        pytest.skip(f"{chapter} has no full-size runs yet")
    built = {rundir / name: data for name, data in mod.scenes("full", rundir).items()}
    calibrations = getattr(mod, "calibrations", lambda size, rundir: {})  # chapter 6 uses chapters 4 and 5's
    for cal in calibrations("full", rundir).values():
        for it in json.loads((cal.folder / "calibration.json").read_text())["iterations"]:
            name = f"calibration_{it['iteration']}"
            built[cal.folder / name] = cal.test(name, {**cal.start, **it["params"]})
    stamps = {p.with_suffix(""): p.read_text().split()[0] for p in rundir.glob("**/*.done")}
    if not stamps:
        pytest.skip(f"{chapter} has no finished full-size runs yet")
    assert set(stamps) <= set(built)
    assert {p: run.digest(text(built[p])) for p in stamps} == stamps
    # and each test that records its sample (NAME.inputs) read the committed one
    assert [p for p in stamps if not run.inputs_unchanged(p.parent / f"{p.name}.toml")] == []


def test_stamp_is_of_the_scene_data_not_its_text():
    a = '# a\n[run]\nseed = 1\nsteps = 2\n\n[output]\nfile = "a.h5"\n'
    same = '[output]\nfile = "a.h5"\n[run]\nsteps = 2\nseed = 1 # the seed\n'
    assert run.digest(a) == run.digest(same)
    assert run.digest(a) != run.digest(a.replace("seed = 1", "seed = 1.0"))  # another type
    assert run.digest(a) != run.digest(a.replace("steps = 2", "steps = 3"))


def test_a_scene_written_anew_keeps_its_checkpoint_only_for_the_same_text(tmp_path):
    """The solver resumes a checkpoint only for the scene text it was written for."""
    data = {"run": {"seed": 1}, "output": {"file": "a.h5"}}
    run.prepare(tmp_path, "a", data)
    (tmp_path / "a.h5.ckpt").write_text("state")
    run.prepare(tmp_path, "a", data)
    assert (tmp_path / "a.h5.ckpt").exists()
    run.prepare(tmp_path, "a", data, "a new title")
    assert not (tmp_path / "a.h5.ckpt").exists()


def test_a_changed_scene_replaces_its_former_run_and_a_foreign_file_is_kept(bpm, tmp_path):
    """The solver refuses to replace a run of another scene text; the recipe clears the former run
    of a scene it reruns, but never a file that is not a bpm output."""
    from bpm_run import write_scene
    scene = write_scene(tmp_path / "a.toml", "a.h5", steps=20)
    assert run.run(tmp_path, "a", bpm=str(bpm))
    write_scene(scene, "a.h5", steps=40)
    assert run.run(tmp_path, "a", bpm=str(bpm))
    with h5py.File(tmp_path / "a.h5", "r") as f:
        assert f["history/step"][-1] == 40
    (tmp_path / "a.h5").write_text("not ours")
    write_scene(scene, "a.h5", steps=60)
    with pytest.raises(run.RunError, match="is not a bpm output"):
        run.run(tmp_path, "a", bpm=str(bpm))
    assert (tmp_path / "a.h5").read_text() == "not ours"


def write_output(path, status):
    with h5py.File(path, "w") as f:
        f.attrs["status"] = np.bytes_(status)


def test_a_finished_run_of_the_same_scene_is_copied_with_a_stamp(tmp_path):
    src, dst = tmp_path / "src", tmp_path / "dst"
    src.mkdir(), dst.mkdir()
    scene = '[run]\nseed = 1\n\n[output]\nfile = "{0}.h5"\nsample = "s_{0}.h5"\n'
    (src / "a.toml").write_text(scene.format("a"))
    (dst / "b.toml").write_text(scene.format("b"))
    write_output(src / "a.h5", "complete")
    (src / "s_a.h5").write_text("sample")
    with pytest.raises(run.RunError, match="not a finished run"):
        run.copy_finished(src / "a.toml", dst, "b")  # no stamp
    run.stamp(src / "a.toml")
    assert run.finished_same_run(dst / "b.toml", [dst, src]) == src / "a.toml"
    assert run.copy_finished(src / "a.toml", dst, "b")
    assert run.finished(dst / "b.toml") and (dst / "s_b.h5").read_text() == "sample"
    assert not run.copy_finished(src / "a.toml", dst, "b")  # finished already
    (dst / "c.toml").write_text(scene.format("c").replace("seed = 1", "seed = 2"))
    with pytest.raises(run.RunError, match="is not the run"):
        run.copy_finished(src / "a.toml", dst, "c")


def test_a_test_whose_sample_was_made_again_runs_again_from_the_start(tmp_path):
    """The genesis' sample is the test's input: a new one reruns the test (its old output and checkpoint
    go, for the solver would keep or resume them), the same bytes keep it, a rerun that fails leaves no
    stamp, and no other folder's run on another sample is copied for it."""
    solver = tmp_path / "bpm"  # a stand-in: notes its call (and a checkpoint it finds), writes a complete output
    solver.write_text("#!/bin/bash\n[ -e t.h5.ckpt ] && echo 'found a checkpoint' >> calls\necho run >> calls\n"
                      "[ -e fail ] && exit 3\n"
                      f"{sys.executable} -c \"import h5py, numpy, sys; f = h5py.File('t.h5', 'w'); "
                      "f.attrs['status'] = numpy.bytes_('complete'); "
                      "f.create_group('provenance').attrs['scene_text'] = open(sys.argv[1]).read()\" $2\n")
    solver.chmod(0o755)
    rundir, other = tmp_path / "a", tmp_path / "b"
    rundir.mkdir(), other.mkdir()
    scene = '[run]\nseed = 1\n\n[balls]\nsource = "file"\nfile = "sample.h5"\n\n[output]\nfile = "t.h5"\n'
    for d, sample in ((rundir, "one"), (other, "two")):
        (d / "t.toml").write_text(scene)
        (d / "sample.h5").write_text(sample)
    calls = rundir / "calls"
    assert run.run(rundir, "t", bpm=str(solver)) and run.finished(rundir / "t.toml")
    assert (rundir / "t.inputs").read_text() == run.input_digests(rundir / "t.toml") != ""
    assert not run.run(rundir, "t", bpm=str(solver))  # the same sample: kept
    assert run.finished_same_run(other / "t.toml", [rundir]) is None  # another sample: not the same run
    with pytest.raises(run.RunError, match="the files they read differ"):
        run.copy_finished(rundir / "t.toml", other, "t")
    # a new sample under a finished run: its output (of the same scene text, which the solver would keep) goes
    (rundir / "sample.h5").write_text("one, made again")
    assert not run.stamped(rundir / "t.toml") and not run.finished(rundir / "t.toml")
    (rundir / "fail").touch()
    with pytest.raises(run.RunError, match="failed"):
        run.run(rundir, "t", bpm=str(solver))
    assert not run.stamped(rundir / "t.toml") and not (rundir / "t.h5").exists()  # no stamp of the former sample
    # an interrupted run (a checkpoint, no output) whose sample is then made again starts afresh
    (rundir / "fail").unlink()
    (rundir / "t.h5.ckpt").write_text("a checkpoint of 'one, made again'")
    (rundir / "sample.h5").write_text("one, made a third time")
    assert run.run(rundir, "t", bpm=str(solver)) and run.finished(rundir / "t.toml")
    assert calls.read_text() == "run\nrun\nrun\n" and not (rundir / "t.h5.ckpt").exists()
    # a scene that stops reading a file loses its record
    (rundir / "t.toml").write_text(scene.replace('source = "file"\nfile = "sample.h5"', 'source = "list"'))
    run.record_inputs(rundir / "t.toml")
    assert not (rundir / "t.inputs").exists()
    (other / "t.h5").write_text("a run from before NAME.inputs")  # no record: taken as made from its inputs
    run.stamp(other / "t.toml")
    assert run.stamped(other / "t.toml") and not (other / "t.inputs").exists()


def test_run_copies_a_finished_run_of_the_same_scene_in_its_folder_instead_of_running_it(tmp_path):
    """The chapter-4 uniaxial test is the calibration's last test when that converged: taken, not run twice."""
    scene = '[run]\nseed = {1}\n\n[output]\nfile = "{0}.h5"\n'
    (tmp_path / "calibration_5.toml").write_text(scene.format("calibration_5", 1))
    write_output(tmp_path / "calibration_5.h5", "complete")
    run.stamp(tmp_path / "calibration_5.toml")
    (tmp_path / "uniaxial.toml").write_text(scene.format("uniaxial", 1))
    no_solver = str(tmp_path / "no-such-solver")  # running it would raise
    assert not run.run(tmp_path, "uniaxial", bpm=no_solver)
    assert run.finished(tmp_path / "uniaxial.toml")
    assert (tmp_path / "uniaxial.h5").read_bytes() == (tmp_path / "calibration_5.h5").read_bytes()
    assert run.copied(tmp_path / "uniaxial.h5") and not run.copied(tmp_path / "calibration_5.h5")
    with h5py.File(tmp_path / "calibration_5.h5", "a") as f:  # the copy holds its source's wall time
        f.create_group("provenance").attrs["wall_seconds"] = 75.0
    shutil.copyfile(tmp_path / "calibration_5.h5", tmp_path / "uniaxial.h5")
    line = report.wall_time_line("Wall time", {n: tmp_path / f"{n}.h5" for n in ("calibration_5", "uniaxial")})
    assert line == ("Wall time: calibration_5 75, uniaxial (copied, not run here); total 1.2 min over the 1 runs that "
                    "record it.")
    (tmp_path / "triaxial.toml").write_text(scene.format("triaxial", 2))  # another scene: run
    with pytest.raises(FileNotFoundError):
        run.run(tmp_path, "triaxial", bpm=no_solver)


def test_run_stamps_survive_new_time_stamps_and_a_second_make_is_refused(tmp_path):
    """The Makefile's run_scene recipe with a stand-in solver: a finished run is not redone when its
    scene gets a newer time stamp (a fresh clone) or a new text of the same data, is redone when its
    data change, a second make started while it runs stops with a message instead of running it too,
    and a failed run shows its log's end and gets no stamp."""
    size = f"stamptest{time.time_ns()}"
    rundir = ROOT / "runs" / "ch4" / size
    rundir.mkdir(parents=True)
    calls, release = tmp_path / "calls", tmp_path / "release"
    fake = tmp_path / "bpm"  # runs until the test releases it (at most 60 s), so that a second make meets it running
    fake.write_text(f"#!/bin/bash\necho $2 >> {calls}\n"
                    f"for i in $(seq 600); do [ -e {release} ] && break; sleep 0.1; done\n"
                    f"if grep -q 'seed = 3' $2; then echo 'it broke'; exit 1; fi\n")
    fake.chmod(0o755)
    make = ["make", "-s", "-C", str(ROOT), "-o", "build", "-o", "deps", f"SIZE={size}", f"BPM={fake}",
            f"runs/ch4/{size}/x.done"]
    scene = rundir / "x.toml"
    try:
        scene.write_text("[run]\nseed = 1\n")
        first = subprocess.Popen(make, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=MAKE_ENV)
        # the second starts once the first runs its solver, which waits for it: fixed delays lost the race on
        # loaded cores
        deadline = time.monotonic() + 60
        while not calls.exists() and first.poll() is None and time.monotonic() < deadline:
            time.sleep(0.05)
        second = subprocess.run(make, capture_output=True, text=True, env=MAKE_ENV)
        release.touch()
        assert first.wait() == 0
        assert second.returncode != 0 and "already running" in second.stdout + second.stderr
        assert calls.read_text().split() == ["x.toml"]
        time.sleep(0.01)
        scene.touch()  # newer than its stamp, same text
        assert subprocess.run(make, env=MAKE_ENV).returncode == 0
        scene.write_text("# the same data\n[run]\nseed   = 1\n")
        assert subprocess.run(make, env=MAKE_ENV).returncode == 0
        assert calls.read_text().split() == ["x.toml"]
        scene.write_text("[run]\nseed = 2\n")
        assert subprocess.run(make, env=MAKE_ENV).returncode == 0
        assert calls.read_text().split() == ["x.toml"] * 2
        scene.write_text("[run]\nseed = 3\n")
        failed = subprocess.run(make, capture_output=True, text=True, env=MAKE_ENV)
        assert failed.returncode != 0 and "it broke" in failed.stdout + failed.stderr
        assert not run.stamped(scene)
    finally:
        shutil.rmtree(rundir)


def test_chapters_are_found_by_wildcard():
    out = subprocess.run(["make", "-s", "-C", str(ROOT), "--eval", "chapters: ; @echo $(CHAPTERS)", "chapters"],
                         capture_output=True, text=True, env=MAKE_ENV, check=True).stdout.split()
    assert out == sorted(p.stem for p in ROOT.glob("experiments/*/*.mk")) and {"ch4", "ch5"} <= set(out)


def make_list(variable, size="small"):
    return subprocess.run(["make", "-s", "-C", str(ROOT), "--eval", f"list: ; @echo $({variable})", "list", f"SIZE={size}"],
                          capture_output=True, text=True, env=MAKE_ENV, check=True).stdout.split()


def test_chapter_4_studies_run_the_scenes_their_tables_read():
    # ch4.mk lists the studies' runs for Make; they must be the variants experiments/ch4/scenes.py builds
    assert make_list("CH4_POROSITY_STUDY") == [ch4.porosity_study_run(v) for v in ch4.POROSITY_STUDY]
    assert make_list("CH4_POROSITY_LOWEST") == [ch4.LOWEST_GENESIS, ch4.LOWEST_TRIAXIAL]
    brazil = make_list("CH4_BRAZIL_DISCS") + make_list("CH4_BRAZIL_TESTS") + [ch4.TENSION]
    assert sorted(brazil) == sorted(ch4.brazilian_study("small", ch4.TABLE_4_3)) and len(brazil) == len(set(brazil))
    assert make_list("CH4_BRAZIL_SEEDS") == [str(s) for s in ch4.BRAZILIAN_SEEDS]
    assert set(make_list("CH4_POROSITY_STUDY") + make_list("CH4_POROSITY_LOWEST") + brazil) <= set(ch4.scenes("small", ROOT / "runs" / "ch4" / "small"))


@pytest.mark.parametrize("study", ["ch4-quasistatic", "ch4-porosity", "ch4-porosity-study", "ch4-brazilian-study",
                                   "ch4-moduli", "ch5-dynamic", "ch5-joint-readings", "ch5-rate"])
def test_a_study_writes_its_chapters_figures_once_with_its_runs_among_their_inputs(study, tmp_path):
    chapter = study.split("-")[0]
    # empty run and figure folders, so that every run is due whatever this checkout has run
    fresh = [f"{c}_{k}DIR={tmp_path / (c + k)}" for c in ("CH4", "CH5") for k in ("RUN", "FIG")]

    def plan(goal):
        return subprocess.run(["make", "-n", "-C", str(ROOT), goal, "SIZE=small", *fresh], capture_output=True,
                              text=True, env=MAKE_ENV, check=True).stdout
    study_plan, alone = plan(study), plan(chapter)
    assert study_plan.count(f"-m experiments.{chapter}.figures") == 1

    def runs(text):
        return {line.split()[-1] for line in text.splitlines() if "-m experiments.common.run" in line}
    # the study's runs come before the figures, and the chapter's README alone (`make chN`) waits for none of them
    before = study_plan[:study_plan.index(f"-m experiments.{chapter}.figures")]
    assert runs(before) == runs(study_plan) > runs(alone)


def test_chapter_5_studies_run_the_scenes_their_tables_read():
    assert make_list("CH5_RATE_RUNS") == [t.name for t in ch5.RATE_52]
    readings = ch5.joint_readings()
    assert sorted(make_list("CH5_READINGS")) == sorted(t.name for ts in readings.values() for t in ts)


@pytest.mark.parametrize("size", ["small", "full"])
def test_chapter_6_makefile_runs_the_scenes_it_builds(size):
    # ch6.mk lists its runs for Make; they must be the runs of experiments/ch6/scenes.py at that size
    from experiments.ch6 import scenes as ch6
    out = make_list("CH6_RUNS", size)
    assert sorted(out) == sorted(ch6.run_names(size)) and len(out) == len(set(out))


@pytest.mark.parametrize("size", ["small", "full"])
def test_chapter_7_makefile_runs_the_scenes_it_builds(size):
    # ch7.mk lists its runs for Make; they must be the runs of experiments/ch7/scenes.py at that size
    from experiments.ch7 import scenes as ch7
    out = make_list("CH7_RUNS", size)
    names = (["genesis_hrs1", "uniaxial_hrs1"] if size == "full" else []) + ch7.wave_names() + ch7.sweep_names(size) \
        + list(ch7.TRIAXIAL_RUNS) + [ch7.H1_RUN]
    assert sorted(out) == sorted(names) and len(out) == len(set(out))


def test_chapter_7_wave_runs_record_the_receivers_their_figures_read():
    # the P and S runs (and sweeps) the axis line and their source ball, the radiation runs the ring and theirs
    from experiments.ch7 import scenes as ch7
    m = {"density": 2100.0, "E": 38e9, "nu": 0.26, "dt": 1e-8}
    for kind, ratio, names in (("p", None, {"axis", "source_axis"}), ("s", 6, {"axis", "source_axis"}),
                               ("radiation", None, {"ring", "source_centre"})):
        data = ch7.wave("run", "small", kind, "free", m, ch7.TABLE_4_3, ratio=ratio)
        assert {r["name"] for r in data["receivers"]} == names, kind
        # velocities alone, no crack columns, no ledger: only the exported run keeps its displacements and ledger
        assert not any(r.get("displacement") for r in data["receivers"]) and "monitors" not in data, kind
        assert data["output"]["crack_columns"] == [], kind
    exported = ch7.wave(ch7.EXPORTED, "small", "p", "quiet", m, ch7.TABLE_4_3)
    assert exported["monitors"] == {"energy": True}
    assert [r.get("displacement", False) for r in exported["receivers"]] == [True, False]  # axis, source_axis


def test_size_comparison_reads_each_number_with_its_thesis_value(tmp_path):
    """sizes.py on the committed SIZE=small tables, given as both sizes: every row found, the thesis
    value taken from the column after the number (after its standard error in the E-Mw fit), no change."""
    small = ROOT / "figures" / "ch5" / "small"
    assert sizes.cell(small, "table_energy_magnitude", "slope", "measurement sphere")[1] == 1.86  # eq. 5.6
    assert sizes.cell(small, "table_5_6", "mean", "UCS [MPa]")[1] == pytest.approx(178.1, abs=0.05)  # Table 5.6
    sizes.main(small, small, tmp_path)
    with open(tmp_path / "sizes.csv", newline="") as f:
        rows = list(csv.reader(f))[1:]
    assert len(rows) == len(sizes.QUANTITIES) + 2 * len(sizes.B_ROWS)
    assert all(float(r[1]) == float(r[2]) and float(r[4]) == 0.0 for r in rows)


def test_the_direct_tension_test_pulls_the_chapters_cylinder_apart_by_its_end_balls():
    """`make ch4-brazilian-study`'s tension run: grips of 2 R_max at each end at +-v along z, no wall (so the
    ledger's boundary work is the grips' and their force is dW/dt / 2v), the chapter's sample and rate."""
    scene = ch4.brazilian_study("small", ch4.TABLE_4_3)[ch4.TENSION]
    g = ch4.SIZES["small"]
    assert "walls" not in scene and scene["monitors"]["energy"] and scene["balls"]["file"] == "sample.h5"
    top, bottom = scene["groups"]
    v = 0.5 * ch4.STRAIN_RATE * g["height"]
    assert top["fixed"] and bottom["fixed"] and top["velocity"] == [0, 0, v] and bottom["velocity"] == [0, 0, -v]
    assert top["lo"][2] == pytest.approx(0.5 * g["height"] - 2 * ch4.TABLE_4_3["rmax"]) and top["hi"][2] > 0.5 * g["height"]
    assert bottom["hi"][2] == pytest.approx(-top["lo"][2]) and scene["output"]["history_groups"] == ["top", "bottom"]


def test_the_rate_sentence_takes_the_slowest_run_and_its_step_ratio():
    from experiments.ch5 import figures as ch5_figures
    row = lambda rate, peak_change, events, overlap, steps, wall: (  # noqa: E731  table_rate's columns
        [f"{rate}/s", rate, 1.0, 240.0, peak_change, 1, events, overlap, 74.0, 2.8, 2.7] + [0.0] * 5 + [steps, wall])
    rows = [row(5, 0.0, 100, 70.0, 1000, 10.0), row(1, -0.01, 90, 60.0, 5000, 80.0), row(2.5, 0.02, 95, 65.0, 2000, 30.0)]
    line = ch5_figures.rate_cost(rows)
    assert "At 1/s the peak moves by -1.0 %, the event count by -10 %" in line and "from 70 to 60 %" in line
    assert "5.0 times the steps (8.0 times the wall time" in line
    rows[0][6], rows[0][17] = 0, float("nan")  # no events, no recorded wall time: said, not divided
    assert "event count by n/a" in ch5_figures.rate_cost(rows) and "(n/a times the wall time" in ch5_figures.rate_cost(rows)


def test_the_lowest_porosity_line_says_whether_its_sample_is_the_studys_lowest():
    from experiments.ch4 import porosity_study
    rows = [[label, gen, 100, 5, 0.3, 200.0, 0.0, 40.0, 0.25, 10.0, 250, 0.2, 10.0, 30]
            for label, gen, _ in porosity_study.LOWEST_SAMPLES]
    assert len(rows[0]) == len(porosity_study.LOWEST_HEADER)
    study = [[name] + [0.0] * 16 + [0.30 if name == ch4.POROSITY_LOWEST else 0.31] for name in ch4.POROSITY_STUDY]
    assert "the study's lowest porosity at the end of step 4 at this size" in porosity_study.lowest_line(rows, study)
    study[-1][17] = 0.29
    assert f"the study's lowest at this size is {study[-1][0]}" in porosity_study.lowest_line(rows, study)
    assert "not every run done" in porosity_study.lowest_line(None, study)


def test_memory_line_gives_each_run_file_s_peak_memory_and_its_share_per_ball(tmp_path):
    write_output(tmp_path / "a.h5", "complete")
    with h5py.File(tmp_path / "a.h5", "a") as f:
        f.require_group("provenance").attrs["peak_memory_MiB"] = 250.0
    write_output(tmp_path / "b.h5", "complete")  # written before the solver recorded it
    line = report.memory_line("Peak memory", {n: tmp_path / f"{n}.h5" for n in ("a", "b", "c")}, 100_000)
    assert line == "Peak memory, 100,000 balls: a 250 MiB (2.56 KiB per ball), b (not recorded), c (not run)."
    shutil.copyfile(tmp_path / "a.h5", tmp_path / "d.h5")  # as run.copy_finished leaves it: its log says so
    (tmp_path / "d.log").write_text(run.COPIED + " a.toml\n")
    line = report.memory_line("Peak memory", {"d": tmp_path / "d.h5"}, 100_000)
    assert line == "Peak memory, 100,000 balls: d 250 MiB (2.56 KiB per ball, copied: the run it copies)."


def test_chapter_7_burst_figure_takes_the_largest_burst_with_its_record_after_it():
    """The burst figure's burst is the largest 2-us window of cracks that has 20 us of record after it: a larger
    one at the run's end (its final collapse) is passed over, and taken only when no window has that record."""
    import types
    from experiments.ch7 import triaxial
    early = 10e-6 + 1e-8 * np.arange(50)     # 50 cracks at 10 us
    late = 95e-6 + 1e-8 * np.arange(200)     # 200 at 95 us, 5 us before the record ends
    t = types.SimpleNamespace(cracks=np.concatenate([early, late]), rec=types.SimpleNamespace(time=np.linspace(0, 100e-6, 501)))
    assert triaxial.busiest(t, triaxial.BURST) == (pytest.approx(95e-6), 200)
    assert triaxial.readable_burst(t) == (pytest.approx(10e-6), 50)
    t.cracks = late
    assert triaxial.readable_burst(t) == (pytest.approx(95e-6), 200)


def test_chapter_7_reads_a_triaxial_run_without_events(bpm, sample, tmp_path):
    """The H1 run's reading (triaxial.report_h1) on a crushed block recorded as triaxial_h1 is: a 3 x 3 x 3 array,
    the cracks' times only, no monitor and so no events."""
    from bpm_run import write_scene
    from experiments.ch7 import scenes as ch7
    from experiments.ch7 import triaxial
    extra = ('crack_columns = ["time"]\nreceiver_interval = 4\n[timestep]\nmode = "fixed"\nvalue = 5e-9\n'
             '[[receivers]]\nname = "array"\n'
             'grid = { lo = [0.5e-3, 0.5e-3, 0.5e-3], hi = [1.5e-3, 1.5e-3, 1.5e-3], count = [3, 3, 3] }\n')
    scene = write_scene(tmp_path / f"{ch7.H1_RUN}.toml", f"{ch7.H1_RUN}.h5", steps=6000, platen_speed=0.5,
                        balls=f'source = "file"\nfile = "{sample}"', output=extra)
    r = subprocess.run([str(bpm), "run", scene.name], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    t = triaxial.Triaxial(tmp_path / f"{ch7.H1_RUN}.h5")
    assert t.events is None and t.cracks.size > 10 and len(t.rec.receivers) == 27
    lines = triaxial.report_h1(tmp_path, tmp_path)
    assert f"{t.cracks.size} cracks, 6000 steps" in "\n".join(lines)
    assert (tmp_path / "fig_7_h1_seismogram.png").stat().st_size > 0 and (tmp_path / "fig_7_h1_burst.png").exists()
