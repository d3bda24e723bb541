import tomllib

import h5py
import numpy as np
import pytest
from bpm_analysis import runs


def write_output(path, status):
    with h5py.File(path, "w") as f:
        f.attrs["status"] = np.bytes_(status)  # as the solver writes it: a fixed-length string


def test_run_complete_only_for_a_finished_run(tmp_path):
    assert not runs.run_complete(tmp_path / "missing.h5")
    (tmp_path / "text.h5").write_text("not HDF5")
    assert not runs.run_complete(tmp_path / "text.h5") and runs.run_status(tmp_path / "text.h5") is None
    for status, done in (("running", False), ("failed: unstable", False), ("complete", True)):
        p = tmp_path / f"{status[:6]}.h5"
        write_output(p, status)
        assert runs.run_complete(p) is done


SCENE = '# a\n[run]\nseed = 1\n\n[output]\nfile = "a.h5"\nsample = "sa.h5"\nprogress_seconds = 30\n'


def test_same_run_ignores_only_the_output_file_names():
    assert runs.same_run(SCENE, SCENE.replace("# a", "# b").replace('"a.h5"', '"b.h5"').replace('"sa.h5"', '"sb.h5"'))
    assert not runs.same_run(SCENE, SCENE.replace("seed = 1", "seed = 2"))
    assert not runs.same_run(SCENE, SCENE.replace("progress_seconds = 30", "progress_seconds = 31"))


def write_provenance(path, scene_text, root_wall=None, provenance_wall=None):
    with h5py.File(path, "w") as f:
        f.attrs["status"] = np.bytes_("complete")
        f.attrs["stop_reason"] = np.bytes_("end of run")
        if root_wall is not None:
            f.attrs["wall_seconds"] = root_wall
        p = f.create_group("provenance")
        p.attrs["scene_text"] = scene_text.encode()
        p.attrs["scene_path"] = np.bytes_("a.toml")
        p.attrs["seed"] = np.int64(1)
        p.attrs["solver_version"] = np.bytes_("0.1.0")
        p.attrs["git_commit"] = np.bytes_("abc123")
        p.attrs["created_utc"] = np.bytes_("2026-01-01T00:00:00Z")
        if provenance_wall is not None:
            p.attrs["wall_seconds"] = provenance_wall


def test_run_info_reads_provenance_and_the_wall_time_of_either_layout(tmp_path):
    write_provenance(tmp_path / "old.h5", SCENE, root_wall=12.5)
    write_provenance(tmp_path / "new.h5", SCENE, provenance_wall=7.25)
    write_provenance(tmp_path / "both.h5", SCENE, root_wall=1.0, provenance_wall=2.0)
    write_provenance(tmp_path / "none.h5", SCENE)
    old = runs.run_info(tmp_path / "old.h5")
    assert (old.status, old.stop_reason, old.wall_seconds) == ("complete", "end of run", 12.5)
    assert (old.scene_text, old.scene_path, old.seed) == (SCENE, "a.toml", 1)
    assert (old.solver_version, old.git_commit, old.created_utc) == ("0.1.0", "abc123", "2026-01-01T00:00:00Z")
    assert old.scene["output"]["file"] == "a.h5"
    assert runs.run_info(tmp_path / "new.h5").wall_seconds == 7.25
    assert runs.run_info(tmp_path / "both.h5").wall_seconds == 2.0
    assert np.isnan(runs.run_info(tmp_path / "none.h5").wall_seconds)


def test_genesis_attributes_are_plain_numbers(tmp_path):
    with h5py.File(tmp_path / "g.h5", "w") as f:
        g = f.create_group("genesis")
        g.attrs["balls"] = np.int64(10578)
        g.attrs["porosity"] = np.float64(0.362)
        g.attrs["floaters_final"] = np.int8(3)
    a = runs.genesis_attributes(tmp_path / "g.h5")
    assert a == {"balls": 10578, "porosity": 0.362, "floaters_final": 3}
    assert all(type(v) in (int, float) for v in a.values())


def test_loading_start_step_is_the_longest_servo_phase():
    wall = '[[walls]]\nname = "{}"\ntype = "plane"\n{}\n'
    uniaxial = SCENE + wall.format("top", "velocity = [0.0, 0.0, -0.05]")
    triaxial = SCENE + wall.format("cylinder", "servo = { stress = 1e7, vmax = 0.5 }") + \
        wall.format("top", "servo = { stress = 1e7, vmax = 0.5, steps = 20000 }\nvelocity = [0.0, 0.0, -0.05]") + \
        wall.format("bottom", "servo = { stress = 1e7, vmax = 0.5, steps = 15000 }\nvelocity = [0.0, 0.0, 0.05]")
    assert runs.loading_start_step(tomllib.loads(SCENE)) == 0
    assert runs.loading_start_step(tomllib.loads(uniaxial)) == 0
    assert runs.loading_start_step(tomllib.loads(triaxial)) == 20000


def test_an_unfinished_run_is_refused_by_the_curve_readers(tmp_path):
    from bpm_analysis import lab, shear
    p = tmp_path / "killed.h5"
    write_output(p, "interrupted")
    for read in (lab.read_curve, shear.read_curve):
        with pytest.raises(ValueError, match="not complete \\(status 'interrupted'\\)"):
            read(p)
    runs.check_complete(tmp_path / "missing.h5")  # no status: not the solver's file, nothing to refuse


def test_ball_count_of_a_sample_file(tmp_path):
    with h5py.File(tmp_path / "s.h5", "w") as f:
        f["balls/radius"] = np.full(7, 1e-4)
    assert runs.ball_count(tmp_path / "s.h5") == 7
