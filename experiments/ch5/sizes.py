"""Chapter 5 at both sizes: what the small (CI) samples change against the thesis-scale ones.

Usage: python -m experiments.ch5.sizes SMALL_FIGDIR FULL_FIGDIR OUTDIR. Reads the tables that figures.py wrote for
each size and writes OUTDIR/sizes.csv and sizes.md: every headline number of the chapter (Tables
5.3 to 5.8, the damping runs, the energy-magnitude fit) at both sizes beside the thesis', with the
change from small to full. The small README's caveats (more scatter between seeds, a measurement
sphere as large as the sample, energy fractions that depend on the size) are checked here.
"""
import csv
import pathlib
import sys

from bpm_analysis.tables import rel, write_table

from experiments.common import report

# (label, table, row, column, scale): the row and column as figures.py names them; the thesis value is the
# column after it when that is a "thesis" column
QUANTITIES = [
    ("UCS, damping 0.7, mean of 5 [MPa]", "table_5_6", "mean", "UCS [MPa]", 1.0),
    ("UCS, damping 0.7, sd of 5 [MPa]", "table_5_6", "sd", "UCS [MPa]", 1.0),
    ("E, damping 0.7, mean of 5 [GPa]", "table_5_6", "mean", "E [GPa]", 1.0),
    ("nu, damping 0.7, mean of 5", "table_5_6", "mean", "nu", 1.0),
    ("UCS, damping 0.05236, mean of 5 [MPa]", "table_5_6_low_damping", "UCS [MPa]", "mean, alpha 0.05236", 1.0),
    ("20 MPa peak, intact, mean [MPa]", "table_5_7", "intact mean", "peak [MPa]", 1.0),
    ("20 MPa peak, intact, sd [MPa]", "table_5_7", "intact sd", "peak [MPa]", 1.0),
    ("20 MPa peak, weakened, mean [MPa]", "table_5_7", "weak mean", "peak [MPa]", 1.0),
    ("friction / boundary work, intact [%]", "table_5_7_fractions", "intact mean", "friction / BW", 100.0),
    ("total KE / boundary work, intact [%]", "table_5_7_fractions", "intact mean", "total KE / BW", 100.0),
    ("E_K / boundary work, intact [%]", "table_5_7_fractions", "intact mean", "E_K / BW", 100.0),
    ("E_R / boundary work, intact [%]", "table_5_7_fractions", "intact mean", "E_R / BW", 100.0),
    ("damping / boundary work, intact [%]", "table_5_7_fractions", "intact mean", "damping / BW", 100.0),
    ("closure residual / boundary work, intact [%]", "table_5_7_fractions", "intact mean", "residual / BW", 100.0),
    ("E-Mw fit slope", "table_energy_magnitude", "slope", "measurement sphere", 1.0),
    ("E-Mw fit intercept", "table_energy_magnitude", "intercept", "measurement sphere", 1.0),
    ("Q2: E_K / boundary work [%]", "table_5_damping", "Q2", "E_K / BW [%]", 1.0),
    ("Q30: E_K / boundary work [%]", "table_5_damping", "Q30", "E_K / BW [%]", 1.0),
    ("Q200: E_K / boundary work [%]", "table_5_damping", "Q200", "E_K / BW [%]", 1.0),
    ("5.1 peak at 20 MPa [MPa]", "table_5_3", "20", "no joint: peak [MPa]", 1.0),
    ("5.1 peak at 40 MPa [MPa]", "table_5_3", "40", "no joint: peak [MPa]", 1.0),
]
# b-values and event counts: Table 5.8's rows (the thesis' simulations), means over the five seeds here
TABLE_5_8 = report.read_ref("ch5", "table_5_8.csv")
B_ROWS = [(f"b (LSQ), {label}, mean of 5", [r["simulation"] for r in TABLE_5_8 if r["weakened"] == weakened])
          for label, weakened in (("intact", "no"), ("weakened", "yes"))]


def read(figdir, table):
    """Rows of figdir/table.csv keyed by their first cell; each row a list of (column, value) pairs."""
    with open(figdir / f"{table}.csv", newline="") as f:
        r = csv.reader(f)
        header = next(r)
        return {row[0]: list(zip(header, row)) for row in r}


def cell(figdir, table, row, column):
    """(value, thesis value or NaN): the named column and the 'thesis' column after it (after its
    standard error, if it has one)."""
    pairs = read(figdir, table)[row]
    names = [c for c, _ in pairs]
    i = j = names.index(column)
    while j + 1 < len(names) and names[j + 1] == "std. error":
        j += 1
    thesis = pairs[j + 1][1] if j + 1 < len(names) and names[j + 1].startswith("thesis") else ""
    return float(pairs[i][1]), float(thesis) if thesis not in ("", "nan") else float("nan")


def b_mean(figdir, samples):
    rows = read(figdir, "table_5_8")
    vals = [dict(rows[s]) for s in samples]
    mean = lambda key: sum(float(v[key]) for v in vals) / len(vals)  # noqa: E731
    return mean("b (LSQ)"), mean("thesis b"), mean("events")


def main(small, full, outdir):
    small, full, outdir = pathlib.Path(small), pathlib.Path(full), pathlib.Path(outdir)
    rows = []
    for label, table, row, column, scale in QUANTITIES:
        (s, _), (f, t) = cell(small, table, row, column), cell(full, table, row, column)
        rows.append([label, s * scale, f * scale, t * scale, 100 * rel(f, s)])
    for label, samples in B_ROWS:
        (s, _, ns), (f, t, nf) = b_mean(small, samples), b_mean(full, samples)
        rows.append([label, s, f, t, 100 * rel(f, s)])
        rows.append([label.replace("b (LSQ)", "events per test"), ns, nf, float("nan"), 100 * rel(nf, ns)])
    write_table(outdir, "sizes", ["quantity", "SIZE=small", "SIZE=full", "thesis", "full vs small [%]"], rows,
                "Chapter 5 at both sizes",
                [f"From {small}/*.csv and {full}/*.csv (written by `make ch5 SIZE=small` and `SIZE=full`). "
                 "'full vs small' is 100 (full - small) / small; the thesis column is what figures.py puts beside "
                 "the full-size value (blank where the thesis gives none)."])


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit("usage: python -m experiments.ch5.sizes SMALL_FIGDIR FULL_FIGDIR OUTDIR")
    main(*sys.argv[1:])
