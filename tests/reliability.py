"""The reliability table: every fault case of the reliability probe (issue "Reliability"), the test that
covers it, and that test's outcome now, run here.

Usage: python tests/reliability.py [--write docs/reliability.md] (make reliability). Runs the tests named
below (pytest node ids, or Catch2 cases of build/tests/bpm_tests) and prints the table as Markdown.
"""
import argparse
import os
import pathlib
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

ROOT = pathlib.Path(__file__).resolve().parents[1]
BUILD = ROOT / os.environ.get("BUILD", "build")
PY = "tests/python/"
# (case as the probe found it, what happens now, test: a pytest node id or "catch2:CASE NAME")
CASES = [
    ("safety factors 1.9 and 2.0: every bond broken, 'complete'", "refused before the run (allowed up to sqrt 2), exit 2",
     PY + "test_blowup_guard.py::test_a_time_step_too_long_to_be_stable_is_refused"),
    ("energy created during a run", "stopped, exit 3, status 'failed: ...' naming the step",
     "catch2:the blow-up guard stops a run whose integration creates energy"),
    ("platen at 1e4 or 1e7 m/s passes through the sample", "stopped, exit 3",
     PY + "test_blowup_guard.py::test_a_run_whose_balls_go_through_a_wall_fails_with_exit_3"),
    ("fixed dt 100 times the critical step", "refused before the run, exit 2",
     PY + "test_output.py::test_a_fixed_time_step_too_long_to_be_stable_is_refused_with_a_message"),
    ("a ball at 1e9 m/s tunnels through a wall", "warned of, then stopped, exit 3",
     PY + "test_blowup_guard.py::test_a_ball_shot_through_a_wall_fails_with_exit_3"),
    ("bad sample files (shapes, dtypes, NaN) crash the reader", "refused by check and run, exit 2",
     PY + "test_sample_files.py::test_a_bad_sample_file_is_refused_by_check_and_run"),
    ("zero balls, or no free ball under the automatic step", "refused, exit 2",
     PY + "test_blowup_guard.py::test_a_run_without_balls_or_free_balls_under_the_automatic_step_is_refused"),
    ("a full disk (file-size limit) segfaults and loses the run", "exit 4, output readable, resumes bit-identically",
     PY + "test_output_guard.py::test_a_full_file_stops_with_exit_4_a_readable_output_and_the_same_command_resumes"),
    ("two runs of one output at once", "the second refused at once, the first intact",
     PY + "test_output_guard.py::test_a_second_writer_of_one_output_is_refused_at_once"),
    ("a corrupt checkpoint resumes silently", "refused by its checksum; the intact one resumes",
     PY + "test_output_guard.py::test_a_corrupt_checkpoint_is_refused_and_the_intact_one_resumes"),
    ("an output in a missing folder found only after genesis; check says valid", "refused by run and check, exit 2",
     PY + "test_output_guard.py::test_an_output_in_a_missing_folder_is_refused_before_anything_runs"),
    ("SIGTERM and SIGINT: no message, status 'running'", "step finished, checkpoint, 'interrupted', 143/130, resumes",
     PY + "test_output_guard.py::test_a_signal_stops_after_a_step_and_the_same_command_resumes_bit_identically"),
    ("SIGTERM and SIGINT during a genesis: killed without a message",
     "ended at once, 143 (SIGINT 130: the same handler), a message; resumes after the last stage",
     PY + "test_output_guard.py::test_a_signal_in_a_genesis_ends_it_at_once_and_the_same_command_resumes_after_its_last_stage"),
    ("a stop rule between a wall and itself never fires", "refused, exit 2",
     PY + "test_output_guard.py::test_a_stop_rule_between_a_wall_and_itself_is_refused"),
    ("a listed ball behind a wall is launched", "refused, exit 2",
     PY + "test_shear_walls.py::test_a_wall_with_a_ball_behind_it_is_refused"),
    ("the output path is the scene or the input sample", "refused, nothing overwritten",
     PY + "test_output_guard.py::test_an_output_may_not_be_an_input"),
    ("a completed run is started over", "kept: 'already complete', exit 0",
     PY + "test_output_guard.py::test_a_finished_run_is_kept_and_another_scenes_run_is_not_replaced"),
    ("a file that is not a bpm output is overwritten", "left alone, exit 2",
     PY + "test_output_guard.py::test_a_file_that_is_not_a_bpm_output_is_left_alone"),
    ("old checkpoint formats after a format change", "formats 4 and 5, genesis 2, resume",
     PY + "test_old_checkpoints.py"),
    ("a genesis killed after its last stage resumes with unbalanced_ratio NaN", "the same report as uninterrupted",
     "catch2:a genesis interrupted after a stage or a floater round resumes to the same sample, bit for bit"),
    ("degenerate catalogues: b of equal magnitudes, dm = 0", "ValueError saying why",
     "analysis/tests/test_statistics.py::test_b_value_of_a_degenerate_catalogue_is_refused"),
    ("curve readers analyse a killed run", "refused: the run is not complete",
     "analysis/tests/test_runs.py::test_an_unfinished_run_is_refused_by_the_curve_readers"),
    ("run_complete on a non-HDF5 file raises OSError", "returns False",
     "analysis/tests/test_runs.py::test_run_complete_only_for_a_finished_run"),
]
OPEN = ["A genesis checkpoint of format 2 (written before this table) resumed after its last stage reports the "
        "unbalanced ratio of an earlier stage (tests/python/test_old_checkpoints.py); today's checkpoints carry it."]


def pytest_outcomes(nodes):
    """{node: (outcome, seconds)}, a node's outcome the worst of its parametrised cases."""
    with tempfile.TemporaryDirectory() as d:
        xml = pathlib.Path(d) / "r.xml"
        subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", f"--junitxml={xml}", *nodes],
                       cwd=ROOT, capture_output=True, text=True)
        out = {}
        for case in ET.parse(xml).getroot().iter("testcase"):
            file = case.get("classname").replace(".", "/")
            name = case.get("name").split("[")[0]
            failed = any(c.tag in ("failure", "error") for c in case)
            for node in nodes:
                if node in (f"{file}.py::{name}", f"{file}.py"):
                    prev, seconds = out.get(node, ("pass", 0.0))
                    out[node] = ("FAIL" if failed or prev == "FAIL" else "pass", seconds + float(case.get("time")))
    return out


def catch2_outcome(name):
    t = time.monotonic()
    r = subprocess.run([str(BUILD / "tests" / "bpm_tests"), name], cwd=ROOT, capture_output=True, text=True)
    return ("pass" if r.returncode == 0 else "FAIL", time.monotonic() - t)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--write", type=pathlib.Path, help="also write the table to this Markdown file")
    a = ap.parse_args()
    nodes = [t for *_, t in CASES if not t.startswith("catch2:")]
    outcome = pytest_outcomes(nodes)
    outcome.update({t: catch2_outcome(t[len("catch2:"):]) for *_, t in CASES if t.startswith("catch2:")})
    lines = ["# Reliability", "", "The fault cases of the reliability probe, what the solver does now, and the test that",
             "shows it (written by `make reliability`, `tests/reliability.py`, which runs them).", "",
             "| case | now | test | outcome | s |", "|---|---|---|---|---|"]
    for case, now, test in CASES:
        result, seconds = outcome.get(test, ("not run", 0.0))
        lines.append(f"| {case} | {now} | `{test}` | {result} | {seconds:.1f} |")
    lines += ["", "Still open:", ""] + [f"- {o}" for o in OPEN]
    text = "\n".join(lines) + "\n"
    print(text)
    if a.write:
        a.write.write_text(text)
    if any(outcome.get(t, ("not run",))[0] != "pass" for *_, t in CASES):
        sys.exit(1)


if __name__ == "__main__":
    main()
