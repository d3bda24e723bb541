"""What the chapters' figures.py share: the thesis' numbers from experiments/chN/reference/, the
calibration tables, and the README lines on run times and solver commits read from the run files."""
import csv
import json
import pathlib
import re
from decimal import Decimal

import numpy as np
from bpm_analysis import runs
from bpm_analysis.tables import write_table

from experiments.common import run

EXPERIMENTS = pathlib.Path(__file__).resolve().parents[1]


def read_ref(chapter, name):
    """The rows of experiments/<chapter>/reference/<name> as dicts of strings."""
    with open(EXPERIMENTS / chapter / "reference" / name, newline="") as f:
        return list(csv.DictReader(f))


def numbers(chapter):
    """A chapter's figures_numbers.csv as {item: value}, for the rows whose value is one number (the
    others hold a list, a note or nothing)."""
    out = {}
    for r in read_ref(chapter, "figures_numbers.csv"):
        try:
            out[r["item"]] = float(r["value"])
        except ValueError:
            pass
    return out


# symbol in table_4_3.csv / table_5_1.csv: key of the scenes' parameter sets (value, then sd)
SYMBOLS = {"rho": ("density",), "E_c": ("Ec",), "kn/ks": ("kn_ks",), "mu": ("mu",), "lambda_bar": ("lam",),
           "E_c_bar": ("Ec_bar",), "kbar_n/kbar_s": ("kn_ks_bar",), "sigma_c_bar": ("sigma_c", "sigma_sd"),
           "tau_c_bar": ("tau_c", "tau_sd"), "Rmin": ("rmin",), "Rmax": ("rmax",), "sigma_0^t": ("sigma0",),
           "alpha": ("damping",)}
SI = {"GPa": "1e9", "MPa": "1e6"}


def si(text, unit):
    """A number of a reference CSV in SI units, exactly as the literal of its decimal value would be
    ("37.9", "GPa" -> 37.9e9)."""
    return float(Decimal(text) * Decimal(SI.get(unit, "1")))


def micro_parameters(chapter, name):
    """A thesis micro-parameter table (table_4_3.csv, table_5_1.csv) in SI units, keyed as the scenes'
    parameter sets; parameters the thesis leaves blank are left out."""
    out = {}
    for r in read_ref(chapter, name):
        for key, col in zip(SYMBOLS.get(r["symbol"], ()), ("value", "sd")):
            if r[col]:
                out[key] = si(r[col], r["unit"])
    return out


# key of a parameter set: its row label and the factor to the table's unit
PARAMETERS = {"density": ("rho_p [kg/m3]", 1), "Ec": ("E_c [GPa]", 1e-9), "kn_ks": ("k_n/k_s", 1), "mu": ("mu", 1),
              "lam": ("lambda_bar", 1), "Ec_bar": ("E_c_bar [GPa]", 1e-9), "kn_ks_bar": ("k_n_bar/k_s_bar", 1),
              "sigma_c": ("sigma_c_bar mean [MPa]", 1e-6), "sigma_sd": ("sigma_c_bar sd [MPa]", 1e-6),
              "tau_c": ("tau_c_bar mean [MPa]", 1e-6), "tau_sd": ("tau_c_bar sd [MPa]", 1e-6),
              "rmin": ("R_min [mm]", 1e3), "rmax": ("R_max [mm]", 1e3), "sigma0": ("sigma_0 [MPa]", 1e-6),
              "damping": ("damping alpha", 1)}


def read_calibration(caldir):
    return json.loads((pathlib.Path(caldir) / "calibration.json").read_text())


def calibration_state(cal):
    return (f"{'converged' if cal['converged'] else 'NOT converged'}, {len(cal['iterations'])} uniaxial tests, "
            f"tolerance {100 * cal['tolerance']:g} %")


def micro_parameter_table(figdir, stem, rows, thesis_column, title, cal):
    """The thesis' micro-parameters beside the calibrated ones: rows of [label, thesis, ours, rel. diff]."""
    write_table(figdir, stem, ["micro-parameter", thesis_column, "calibrated here", "rel. diff"], rows,
                f"{title} ({calibration_state(cal)})")


def calibration_iterations_table(figdir, stem, cal, title):
    """One row per uniaxial test of a calibration: E, nu, UCS and their errors against the targets."""
    rows = [[i["iteration"], i["E"] / 1e9, 100 * i["error"]["E"], i["nu"], 100 * i["error"]["nu"], i["ucs"] / 1e6,
             100 * i["error"]["ucs"]] for i in cal["iterations"]]
    write_table(figdir, stem, ["test", "E [GPa]", "E error [%]", "nu", "nu error [%]", "UCS [MPa]", "UCS error [%]"],
                rows, title)


def calibration_runs(caldir, cal):
    """The run files of a calibration's uniaxial tests, by name."""
    return {f"calibration_{i['iteration']}": pathlib.Path(caldir) / f"calibration_{i['iteration']}.h5"
            for i in cal["iterations"]}


def logged_wall_seconds(path):
    """The wall time in the `done:` line of a run's log (NAME.log beside NAME.h5), for run files
    written before the solver recorded `wall_seconds`; None where the log has none."""
    log = pathlib.Path(path).with_suffix(".log")
    found = re.findall(r"^done: .*?, ([0-9.]+) s wall", log.read_text(errors="replace"), re.M) if log.exists() else []
    return float(found[-1]) if found else None


def wall_time_line(intro, files):
    """README line: the wall time each run file records (files: {name: path}), or its log's for files
    written before the solver recorded it (marked "log"), and their total."""
    cells, told = [], []
    for n, p in files.items():
        t = runs.run_info(p).wall_seconds if p.exists() else None
        if t is None:
            cells.append(f"{n} (not run)")
            continue
        if run.copied(p):
            cells.append(f"{n} (copied, not run here)")  # its file holds the wall time of the run it copies
            continue
        logged = not np.isfinite(t)
        t = logged_wall_seconds(p) if logged else t
        if t is None:
            cells.append(f"{n} (not recorded)")
            continue
        cells.append(f"{n} {t:.0f}" + (" (log)" if logged else ""))
        told.append(t)
    return (f"{intro}: " + ", ".join(cells) + f"; total {sum(told) / 60:.1f} min" +
            (f" over the {len(told)} runs that record it." if len(told) < len(files) else "."))


def memory_line(intro, files, balls):
    """README line: the peak resident memory each run file records (MiB, of the process that finished the run)
    and per ball, for runs of `balls` balls (files: {name: path}); a copied run is marked, its file holding
    the memory of the run it copies (the same scene)."""
    cells = []
    for n, p in files.items():
        m = runs.run_info(p).peak_memory_mib if p.exists() else None
        if m is None or not np.isfinite(m):
            cells.append(f"{n} ({'not run' if m is None else 'not recorded'})")
            continue
        copy = ", copied: the run it copies" if run.copied(p) else ""
        cells.append(f"{n} {m:.0f} MiB ({m * 1024 / balls:.2f} KiB per ball{copy})")
    return f"{intro}, {balls:,} balls: " + ", ".join(cells) + "."


def commits_note(inputs):
    """README lines naming the solver commits of each table or figure built from runs of more than one
    (inputs: {output: [run files]}); none where each comes from one commit."""
    lines = []
    for output, files in sorted(inputs.items()):  # in a fixed order, however the chapter gathered them
        by = {}
        for p in files:
            if p.exists():
                by.setdefault(runs.run_info(p).git_commit or "unknown", []).append(p.stem)
        if len(by) > 1:
            lines.append(f"- {output}: " + "; ".join(f"{c} ({', '.join(n)})" for c, n in sorted(by.items())))
    if not lines:
        return []
    return ["## Solver commits", "", "These outputs come from runs of more than one solver commit (`/provenance` "
            "git_commit of each run file):", "", *lines, ""]
