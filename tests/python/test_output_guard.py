# SPDX-License-Identifier: MIT
"""The solver never destroys a file that is not its own: an output may not be an input, an existing
file is replaced only when it is a bpm output of the same scene (or with --fresh), a finished run is
kept, and a second writer of one output is refused at once."""
import signal
import subprocess

import h5py
import pytest

from bpm_run import SCENES, differences, run, write_scene


def bpm_run(bpm, scene, *flags):
    return subprocess.run([str(bpm), "run", str(scene), *flags], capture_output=True, text=True, timeout=300)


@pytest.fixture
def balls(sample):
    """The [balls] section that reads `sample`."""
    return f'source = "file"\nfile = "{sample}"'


def test_an_output_may_not_be_an_input(bpm, tmp_path, sample, balls):
    scene = write_scene(tmp_path / "s.toml", tmp_path / "s.toml", steps=10, balls=balls)
    text = scene.read_text()
    r = bpm_run(bpm, scene, "--fresh")
    assert r.returncode == 2 and 'output.file = "' in r.stderr and "is the scene file" in r.stderr
    assert scene.read_text() == text
    before = sample.read_bytes()
    scene = write_scene(tmp_path / "b.toml", sample, steps=10, balls=balls)
    r = bpm_run(bpm, scene, "--fresh")
    assert r.returncode == 2 and "is balls.file" in r.stderr and sample.read_bytes() == before


def test_a_file_that_is_not_a_bpm_output_is_left_alone(bpm, tmp_path, balls):
    out = tmp_path / "notes.h5"
    out.write_text("my notes\n")
    scene = write_scene(tmp_path / "s.toml", out, steps=10, balls=balls)
    r = bpm_run(bpm, scene)
    assert r.returncode == 2 and f'output.file = "{out}" exists and is not a bpm output' in r.stderr
    assert out.read_text() == "my notes\n"
    h5 = tmp_path / "data.h5"
    with h5py.File(h5, "w") as f:
        f["x"] = [1, 2, 3]
    r = bpm_run(bpm, write_scene(tmp_path / "t.toml", h5, steps=10, balls=balls))
    assert r.returncode == 2 and "is not a bpm output" in r.stderr
    with h5py.File(h5, "r") as f:
        assert list(f) == ["x"]
    assert bpm_run(bpm, scene, "--fresh").returncode == 0  # asked for: replaced
    with h5py.File(out, "r") as f:
        assert f.attrs["status"] == "complete"


def test_a_finished_run_is_kept_and_another_scenes_run_is_not_replaced(bpm, tmp_path, balls):
    out = tmp_path / "run.h5"
    scene = write_scene(tmp_path / "s.toml", out, steps=40, balls=balls)
    assert bpm_run(bpm, scene).returncode == 0
    before = out.read_bytes()
    r = bpm_run(bpm, scene)
    assert r.returncode == 0 and "already complete" in r.stderr and out.read_bytes() == before
    other = write_scene(tmp_path / "s.toml", out, steps=60, balls=balls)
    r = bpm_run(bpm, other)
    assert r.returncode == 2 and "holds a run of another scene text" in r.stderr and out.read_bytes() == before
    assert bpm_run(bpm, other, "--fresh").returncode == 0
    with h5py.File(out, "r") as f:
        assert f["history/step"][-1] == 60


def test_an_output_in_a_missing_folder_is_refused_before_anything_runs(bpm, tmp_path):
    scene = write_scene(tmp_path / "s.toml", tmp_path / "nowhere" / "run.h5", steps=10)
    r = bpm_run(bpm, scene)
    assert r.returncode == 2 and f'its folder "{tmp_path / "nowhere"}" does not exist' in r.stderr, r.stderr
    assert list(tmp_path.iterdir()) == [scene]
    r = subprocess.run([str(bpm), "check", str(scene)], capture_output=True, text=True)  # `bpm check` says so too
    assert r.returncode == 2 and "does not exist" in r.stderr


def test_a_stop_rule_between_a_wall_and_itself_is_refused(bpm, tmp_path):
    scene = write_scene(tmp_path / "s.toml", tmp_path / "run.h5", steps=10,
                        output='[[stop]]\ntype = "axial_strain"\nwall_a = "top"\nwall_b = "top"\nstrain = 0.01')
    r = subprocess.run([str(bpm), "check", str(scene)], capture_output=True, text=True)
    assert r.returncode == 2 and 'stop[0].wall_b = "top" is wall_a' in r.stderr, r.stderr


def test_a_strain_stop_rule_on_a_cylinder_is_refused(bpm, tmp_path):
    """The rule measures two planes' gap along wall_a's normal; on a cylinder (a jaw) it would never fire."""
    jaw = '[[walls]]\nname = "jaw"\ntype = "cylinder"\nradius = 1.0\nheight = 1.0\n'
    scene = write_scene(tmp_path / "s.toml", tmp_path / "run.h5", steps=10,
                        output=jaw + '[[stop]]\ntype = "axial_strain"\nwall_a = "top"\nwall_b = "jaw"\nstrain = 0.01')
    r = subprocess.run([str(bpm), "check", str(scene)], capture_output=True, text=True)
    assert r.returncode == 2 and 'stop[0].wall_b = "jaw" is not allowed: it names a cylinder' in r.stderr, r.stderr


def test_a_second_writer_of_one_output_is_refused_at_once(bpm, tmp_path, balls):
    out = tmp_path / "run.h5"
    scene = write_scene(tmp_path / "s.toml", out, steps=10_000_000, balls=balls, output="progress_seconds = 0.2\nflush_seconds = 0.1")
    first = subprocess.Popen([str(bpm), "run", str(scene)], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        progress = 0
        for line in first.stderr:  # wait until the first has cycled and flushed
            progress += line.startswith("step ")
            if progress == 2:
                break
        r = bpm_run(bpm, scene)
        assert r.returncode == 2 and "is being written by another bpm process" in r.stderr
        r = bpm_run(bpm, scene, "--fresh")  # not even --fresh takes it over
        assert r.returncode == 2 and "another bpm process" in r.stderr
        assert first.poll() is None
    finally:
        first.kill()
        first.wait()
    with h5py.File(out, "r") as f:  # the first run's file is intact
        assert f.attrs["status"] == "running" and f["history/step"].shape[0] > 0


def test_output_and_sample_may_not_be_one_file(bpm, tmp_path):
    out = tmp_path / "run.h5"
    scene = write_scene(tmp_path / "s.toml", out, steps=10, output=f'sample = "{out}"')
    r = bpm_run(bpm, scene)
    assert r.returncode == 2 and "output.sample" in r.stderr and not out.exists()


@pytest.mark.parametrize("sig, code", [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_a_signal_stops_after_a_step_and_the_same_command_resumes_bit_identically(bpm, tmp_path, balls, sig, code):
    def scene(folder):
        folder.mkdir()
        return write_scene(folder / "s.toml", "run.h5", steps=3000, balls=balls,
                           output="checkpoint_interval = 1000\nprogress_seconds = 0.05\nflush_seconds = 0.05")
    whole = scene(tmp_path / "whole")
    assert subprocess.run([str(bpm), "run", "s.toml"], cwd=whole.parent, capture_output=True).returncode == 0
    part = scene(tmp_path / "part")
    p = subprocess.Popen([str(bpm), "run", "s.toml"], cwd=part.parent, stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE, text=True)
    for line in p.stderr:  # stop it part-way, between two checkpoints
        if line.startswith("step ") and 1100 < int(line.split()[1]) < 2500:
            break
    p.send_signal(sig)
    err = p.stderr.read()
    assert p.wait() == code, err
    assert "interrupted by" in err and "checkpoint written" in err
    out = part.parent / "run.h5"
    with h5py.File(out, "r") as f:
        assert f.attrs["status"] == "interrupted"
        stopped_at = int(f["history/step"][-1])
    assert stopped_at < 3000 and (part.parent / "run.h5.ckpt").exists()
    r = subprocess.run([str(bpm), "run", "s.toml"], cwd=part.parent, capture_output=True, text=True)
    assert r.returncode == 0 and "resuming" in r.stderr, r.stderr
    with h5py.File(whole.parent / "run.h5", "r") as a, h5py.File(out, "r") as b:
        assert differences(a, b) == []


def test_a_signal_in_a_genesis_ends_it_at_once_and_the_same_command_resumes_after_its_last_stage(bpm, tmp_path):
    """A genesis checkpoints only as its stages end: a signal ends the process at once with a message, and the
    same command resumes after the last finished stage to the file an uninterrupted run writes. (SIGTERM only:
    SIGINT has the same handler, 128 + the signal, and this case is among the slowest under the sanitizers.)"""
    sig, code = signal.SIGTERM, 143
    # a coarse block (139 balls): step 1, then the stress installed and three floater rounds, each checkpointed
    packing = (SCENES / "block_packing.toml.in").read_text().format(rmin=0.15e-3, rmax=0.25e-3) + \
        "isotropic_stress = 1.0e6\nmax_iterations = 3\ncycle_steps = 200\n"

    def scene(folder):
        folder.mkdir()
        return write_scene(folder / "s.toml", "run.h5", steps=10, balls=packing, output="progress_seconds = 0.05")
    whole = scene(tmp_path / "whole")
    assert subprocess.run([str(bpm), "run", "s.toml"], cwd=whole.parent, capture_output=True).returncode == 0
    part = scene(tmp_path / "part")
    p = subprocess.Popen([str(bpm), "run", "s.toml"], cwd=part.parent, stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE, text=True)
    for line in p.stderr:  # in the second floater round: the checkpoints of steps 1 and 2 are written
        if line.startswith("genesis: floater round 1,"):
            break
    p.send_signal(sig)
    err = p.stderr.read()
    assert p.wait() == code, err
    assert "during the genesis: `bpm run` of the scene (without --fresh) resumes after its last finished stage" in err, err
    assert (part.parent / "run.h5.genesis.ckpt").exists() and not (part.parent / "run.h5").exists()
    r = subprocess.run([str(bpm), "run", "s.toml"], cwd=part.parent, capture_output=True, text=True)
    assert r.returncode == 0 and "genesis: resuming after stage" in r.stderr, r.stderr
    with h5py.File(whole.parent / "run.h5", "r") as a, h5py.File(part.parent / "run.h5", "r") as b:
        assert differences(a, b) == []


def interrupted(bpm, folder, balls):
    """A run of 3000 steps stopped by SIGTERM between its checkpoints at 1000 and 2000 steps."""
    folder.mkdir()
    write_scene(folder / "s.toml", "run.h5", steps=3000, balls=balls,
                output="checkpoint_interval = 1000\nprogress_seconds = 0.05\nflush_seconds = 0.05")
    p = subprocess.Popen([str(bpm), "run", "s.toml"], cwd=folder, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                         text=True)
    for line in p.stderr:
        if line.startswith("step ") and 1100 < int(line.split()[1]) < 2500:
            break
    p.send_signal(signal.SIGTERM)
    p.stderr.read()
    assert p.wait() == 143
    return folder / "run.h5.ckpt"


@pytest.mark.parametrize("damage", ["flip", "truncate"])
def test_a_corrupt_checkpoint_is_refused_and_the_intact_one_resumes(bpm, tmp_path, balls, damage):
    ckpt = interrupted(bpm, tmp_path / "run", balls)
    good = ckpt.read_bytes()
    bad = bytearray(good)
    if damage == "flip":  # eight bytes inverted at 60 % of its length (the reliability probe's bit-rot)
        k = int(0.6 * len(bad))
        bad[k:k + 8] = bytes(b ^ 0xFF for b in bad[k:k + 8])
    else:
        bad = bad[: len(bad) // 2]
    ckpt.write_bytes(bytes(bad))
    out = ckpt.parent / "run.h5"
    before = out.read_bytes()
    r = subprocess.run([str(bpm), "run", "s.toml"], cwd=ckpt.parent, capture_output=True, text=True, timeout=300)
    assert r.returncode == 2, r.stderr
    assert 'checkpoint "run.h5.ckpt" is corrupt (its checksum does not match); delete it or run with --fresh' in r.stderr
    assert out.read_bytes() == before  # nothing written
    ckpt.write_bytes(good)
    r = subprocess.run([str(bpm), "run", "s.toml"], cwd=ckpt.parent, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0 and "resuming" in r.stderr, r.stderr


def limited(size):
    """preexec_fn of a process whose files may not grow beyond `size` bytes (ulimit -f), with SIGXFSZ
    ignored so that a write past it fails with EFBIG instead of killing the process."""
    import resource

    def apply():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (size, size))
    return apply


def test_a_full_file_stops_with_exit_4_a_readable_output_and_the_same_command_resumes(bpm, tmp_path, balls):
    """The output may not grow past a file-size limit (as on a full disk): the run stops before the write
    with exit 4 and a message naming the file and the reason, the output opens with everything up to its
    last flush, and once the limit is gone the same command resumes from the last checkpoint to the file
    an uninterrupted run writes."""
    def scene(folder):
        folder.mkdir()
        return write_scene(folder / "s.toml", "run.h5", steps=3000, balls=balls,
                           output="checkpoint_interval = 500\nsnapshot_interval = 200\nflush_seconds = 0.05\n"
                                  "progress = false")
    whole = scene(tmp_path / "whole")
    assert subprocess.run([str(bpm), "run", "s.toml"], cwd=whole.parent, capture_output=True).returncode == 0
    part = scene(tmp_path / "part")
    r = subprocess.run([str(bpm), "run", "s.toml"], cwd=part.parent, capture_output=True, text=True,
                       preexec_fn=limited(1_000_000), timeout=300)
    assert r.returncode == 4, (r.returncode, r.stderr[-800:])
    assert 'output error (output.file = "run.h5"): cannot write "run.h5": File too large' in r.stderr, r.stderr[-800:]
    assert "HDF5-DIAG" not in r.stderr  # no raw HDF5 error stack
    with h5py.File(part.parent / "run.h5", "r") as f:
        assert f.attrs["status"] == "running" and 0 < int(f["history/step"][-1]) < 3000
    assert (part.parent / "run.h5.ckpt").exists()
    r = subprocess.run([str(bpm), "run", "s.toml"], cwd=part.parent, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0 and "(resumed:" in r.stderr, r.stderr[-800:]
    with h5py.File(whole.parent / "run.h5", "r") as a, h5py.File(part.parent / "run.h5", "r") as b:
        assert differences(a, b) == []
