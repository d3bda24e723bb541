"""Tables of the chapter pipelines: CSV and Markdown beside the thesis' numbers."""
import csv

import numpy as np


def rel(a, b):
    """Relative difference (a - b) / b; NaN when b is 0 or either is not a number."""
    try:
        return (a - b) / b if b else float("nan")
    except TypeError:
        return float("nan")


def write_table(figdir, stem, header, rows, title, notes=()):
    """figdir/stem.csv, and figdir/stem.md with a title, numbers to 4 digits and optional notes."""
    with open(figdir / f"{stem}.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)

    def fmt(x):
        if isinstance(x, (float, np.floating)):
            return "" if np.isnan(x) else f"{x:.4g}"
        return str(x)

    md = [f"# {title}", "", "| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    md += ["| " + " | ".join(fmt(x) for x in row) + " |" for row in rows]
    if notes:
        md += [""] + list(notes)
    (figdir / f"{stem}.md").write_text("\n".join(md) + "\n")
