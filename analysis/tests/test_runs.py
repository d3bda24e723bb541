import hashlib

import h5py
import numpy as np
from bpm_analysis import runs


def write_output(path, status):
    with h5py.File(path, "w") as f:
        f.attrs["status"] = np.bytes_(status)  # as the solver writes it: a fixed-length string


def test_run_complete_only_for_a_finished_run(tmp_path):
    assert not runs.run_complete(tmp_path / "missing.h5")
    for status, done in (("running", False), ("failed: unstable", False), ("complete", True)):
        p = tmp_path / f"{status[:6]}.h5"
        write_output(p, status)
        assert runs.run_complete(p) is done


SCENE = '# a\n[run]\nseed = 1\n\n[output]\nfile = "a.h5"\nsample = "sa.h5"\nprogress_seconds = 30\n'


def test_same_run_ignores_only_the_output_file_names():
    assert runs.same_run(SCENE, SCENE.replace("# a", "# b").replace('"a.h5"', '"b.h5"').replace('"sa.h5"', '"sb.h5"'))
    assert not runs.same_run(SCENE, SCENE.replace("seed = 1", "seed = 2"))
    assert not runs.same_run(SCENE, SCENE.replace("progress_seconds = 30", "progress_seconds = 31"))


def test_finished_same_run_needs_the_scene_its_stamp_and_a_complete_output(tmp_path):
    wanted = SCENE.replace('"a.h5"', '"mine.h5"')
    d = tmp_path / "other"
    d.mkdir()
    assert runs.finished_same_run(wanted, [d]) is None
    scene = d / "a.toml"
    scene.write_text(SCENE)
    write_output(d / "a.h5", "complete")
    assert runs.finished_same_run(wanted, [d]) is None  # no stamp
    (d / "a.done").write_text("0" * 64 + "  a.toml\n")
    assert runs.finished_same_run(wanted, [d]) is None  # a stamp of another scene text
    (d / "a.done").write_text(hashlib.sha256(SCENE.encode()).hexdigest() + "  a.toml\n")
    assert runs.finished_same_run(wanted, [tmp_path, d]) == scene
    assert runs.finished_same_run(wanted.replace("seed = 1", "seed = 2"), [d]) is None  # another run
    write_output(d / "a.h5", "running")
    assert runs.finished_same_run(wanted, [d]) is None  # its output not complete
