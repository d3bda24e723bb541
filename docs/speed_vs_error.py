"""Speed against error in one place: docs/speed-vs-error.md and docs/images/speed_vs_error.png, the wall time of
a run against the error it makes in UCS (a peak strength), E and the energy ledger's closure residual, across the
three settings that buy speed: the time-step safety factor, the number of balls and the loading rate.

Usage: python docs/speed_vs_error.py [--check]  (`make speed-vs-error`). It reads the tables the studies
committed (STUDIES); --check exits 1 if the committed page differs from what it would write. Each study has
its own sample and reference (its most accurate setting), so a point says what one setting costs in that
study, and the seed-to-seed spread of the chapter-4 sample says which errors a single run can resolve.
"""
import csv
import pathlib
import sys

import matplotlib
import matplotlib.ticker

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from bpm_analysis import plots  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
PAGE, IMAGE = ROOT / "docs" / "speed-vs-error.md", ROOT / "docs" / "images" / "speed_vs_error.png"
# (table, the make target that writes it)
STUDIES = {
    "timestep": ("figures/ch4/small/timestep_study.csv", "make ch4-timestep"),
    "resolution": ("figures/ch4/resolution/resolution.csv", "make ch4-resolution"),
    "rate_ch4_small": ("figures/ch4/small/quasi_static.csv", "make ch4-quasistatic"),
    "rate_ch4_full": ("figures/ch4/full/quasi_static.csv", "make ch4 SIZE=full"),
    "rate_ch5": ("figures/ch5/full/table_5_rate.csv", "make ch5-rate SIZE=full"),
}
SMALL_BALLS, FULL_BALLS = 2000, 10578  # the chapter-4 samples of SIZE=small and full (resolution.csv's rows)
QUANTITIES = [("ucs", "UCS or peak strength"), ("E", "Young's modulus E"), ("residual", "ledger residual / boundary work")]


def read(key):
    with open(ROOT / STUDIES[key][0], newline="") as f:
        return list(csv.DictReader(f))


def points():
    """Rows (knob, setting, study, wall time [s], |error| per quantity or None), the errors against each study's
    most accurate setting (the finest step, the largest sample, the slowest rate); and the seed spreads
    {balls: {quantity: sd / mean}} of the resolution study."""
    out = []
    for r in read("timestep"):
        f = float(r["safety factor"])
        if f == 0.1:
            continue  # the reference
        out.append(("time step", f"safety {f:g}", "ch4 small uniaxial", float(r["run time [s]"]),
                    {"ucs": abs(float(r["UCS vs f=0.1"])), "E": abs(float(r["E vs f=0.1"])),
                     "residual": abs(float(r["residual / boundary work"]))}))
    res = sorted(read("resolution"), key=lambda r: float(r["balls (mean)"]))
    for r in res[:-1]:
        out.append(("particle count", f"{r['balls (mean)']} balls", "ch4 uniaxial, 3 seeds (genesis + test)",
                    float(r["run time [s]"]),
                    {"ucs": abs(float(r["UCS vs largest"])), "E": abs(float(r["E vs largest"])), "residual": None}))
    for key, size in (("rate_ch4_small", "small"), ("rate_ch4_full", "full")):
        q = {r["quantity"]: r for r in read(key)}
        out.append(("loading rate", "5 /s against 2.5 /s", f"ch4 {size} uniaxial",
                    float(q["run time [s]"]["production rate"]),
                    {"ucs": abs(float(q["UCS [MPa]"]["rel. diff"])), "E": abs(float(q["E [GPa]"]["rel. diff"])),
                     "residual": None}))
    rates = sorted(read("rate_ch5"), key=lambda r: float(r["strain rate [1/s]"]))
    slowest = rates[0]
    for r in rates[1:]:
        err = float(r["peak [MPa]"]) / float(slowest["peak [MPa]"]) - 1.0
        out.append(("loading rate", f"{float(r['strain rate [1/s]']):g} /s against {float(slowest['strain rate [1/s]']):g} /s",
                    "ch5 full triaxial S7 (20 MPa)", float(r["wall time [s]"]), {"ucs": abs(err), "E": None, "residual": None}))
    # the seed-to-seed sd of each sample size: the column after each quantity (the header repeats "sd")
    with open(ROOT / STUDIES["resolution"][0], newline="") as f:
        head, *rows = list(csv.reader(f))
    by_size = {round(float(row[head.index("balls (mean)")])): {q: float(row[head.index(c) + 1]) / float(row[head.index(c)])
                                                             for q, c in (("ucs", "UCS [MPa]"), ("E", "E [GPa]"))}
               for row in rows}
    spread = {balls: by_size[min(by_size, key=lambda k: abs(k - balls))] for balls in (SMALL_BALLS, FULL_BALLS)}
    spread.update({f"at {k}": v for k, v in by_size.items()})
    return out, spread


def figure(pts, spread):
    fig, axs = plt.subplots(1, 3, figsize=(12.5, 4.8), constrained_layout=True)
    style = {"time step": ("o", plots.PALETTE["blue"]), "particle count": ("s", plots.PALETTE["orange"]),
             "loading rate": ("^", plots.PALETTE["green"])}
    for ax, (q, label) in zip(axs, QUANTITIES):
        for knob, (marker, colour) in style.items():
            sel = [p for p in pts if p[0] == knob and p[4][q] is not None]
            if not sel:
                continue
            ax.plot([p[3] for p in sel], [p[4][q] for p in sel], marker, ls="none", color=colour, ms=6, label=knob)
            for p in sel:
                text = p[1] if knob != "loading rate" else f"{p[1].split(' against')[0]}, {p[2].split(' uniaxial')[0].split(' triaxial')[0]}"
                ax.annotate(text.replace("safety ", "f = "), (p[3], p[4][q]), fontsize=6.5, xytext=(3, 3),
                            textcoords="offset points")
        if q != "residual":
            for balls, ls in ((SMALL_BALLS, (0, (1, 2))), (FULL_BALLS, (0, (4, 2)))):
                ax.axhline(spread[balls][q], color="0.45", ls=ls, lw=1, label=f"seed-to-seed sd, {balls} balls")
            ax.axhline(0.03, color=plots.PALETTE["vermillion"], ls="--", lw=1, label="3 % (the quasi-static aim)")
        ax.set_xscale("log"), ax.set_yscale("log")
        ax.xaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_xlabel("wall time of the run [s]")
        ax.set_ylabel("|relative error|" if q != "residual" else "|residual| / boundary work")
        ax.set_title(label, fontsize=10)
    handles, labels = axs[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=6, fontsize=8, bbox_to_anchor=(0.5, -0.01))
    fig.get_layout_engine().set(rect=(0, 0.07, 1, 0.93))
    fig.suptitle("Speed against error: each faster setting against its study's most accurate run", fontsize=10)
    IMAGE.parent.mkdir(exist_ok=True)
    fig.savefig(IMAGE, dpi=150)
    plt.close(fig)


def fmt(x):
    return "" if x is None else f"{100 * x:.3g} %"


def page(pts, spread):
    small, full = spread[SMALL_BALLS], spread[FULL_BALLS]
    lines = ["# Speed against error", "",
             "Written by `make speed-vs-error` (`docs/speed_vs_error.py`) from the tables the studies committed; "
             "do not edit by hand.", "",
             "Each faster setting is run beside a more accurate one, and its error in UCS and E is the relative "
             "difference from its study's most accurate run: the finest time step (safety factor 0.1), the largest "
             "sample, or the slowest loading rate; the residual is each run's own closure of the energy ledger. Each "
             "study has its own sample and reference, so a point says what one setting costs in that study. Wall "
             "times are those of the test, and for the particle count of its genesis as well. The grey lines, the "
             "standard deviation over three packings "
             f"(`{STUDIES['resolution'][0]}`), are the differences a single run cannot resolve: UCS "
             f"{100 * small['ucs']:.2g} % and E {100 * small['E']:.2g} % at {SMALL_BALLS} balls (SIZE=small), UCS "
             f"{100 * full['ucs']:.2g} % and E {100 * full['E']:.2g} % at {FULL_BALLS} (SIZE=full).", "",
             "![wall time against error](images/speed_vs_error.png)", "",
             "| setting | knob | study | wall time [s] | UCS or peak | E | residual / boundary work |",
             "|---|---|---|---|---|---|---|"]
    for knob, setting, study, wall, err in pts:
        lines.append(f"| {setting} | {knob} | {study} | {wall:.4g} | {fmt(err['ucs'])} | {fmt(err['E'])} | "
                     f"{fmt(err['residual'])} |")
    ts = {p[1]: p for p in pts if p[0] == "time step"}
    default, fastest = ts["safety 0.8"], ts[max(ts, key=lambda k: float(k.split()[-1]))]
    worst = max(ts.values(), key=lambda p: p[4]["ucs"])
    lines += ["", "What it shows:", "",
              f"- **Time step.** UCS moves by up to {100 * worst[4]['ucs']:.2g} % ({worst[1]}), "
              + (f"under the {100 * small['ucs']:.2g} % seed spread of its {SMALL_BALLS}-ball sample: a change of "
                 "step perturbs the failure of one packing as a change of packing does, only less. "
                 if worst[4]["ucs"] < small["ucs"] else
                 f"beyond the {100 * small['ucs']:.2g} % seed spread of its {SMALL_BALLS}-ball sample. ")
              + f"E moves by at most {100 * max(p[4]['E'] for p in ts.values()):.3g} %, and the ledger's residual "
              f"goes from {100 * min(p[4]['residual'] for p in ts.values()):.3g} % of the boundary work to at most "
              f"{100 * max(p[4]['residual'] for p in ts.values()):.3g} %. "
              f"At {fastest[1]} the run takes {fastest[3]:.3g} s against {default[3]:.3g} s at the default safety 0.8 "
              f"({default[3] / fastest[3]:.2f} times faster)."]
    pc = [p for p in pts if p[0] == "particle count"]
    lines.append("- **Particle count.** " + "; ".join(
        f"{p[1]} {100 * p[4]['ucs']:.3g} % in UCS and {100 * p[4]['E']:.3g} % in E in {p[3]:.4g} s" for p in pc)
        + f", against the {FULL_BALLS}-ball sample's {float(read('resolution')[-1]['run time [s]']):.4g} s (genesis "
        "and test). "
        + ("Every one is negative and more than twice its size's seed spread: fewer balls across the sample "
           "make a weaker, softer material, not a noisier one."
           if all(float(r[c]) < 0 and abs(float(r[c])) > 2 * spread[f"at {round(float(r['balls (mean)']))}"][q]
                  for r in sorted(read("resolution"), key=lambda r: float(r["balls (mean)"]))[:-1]
                  for q, c in (("ucs", "UCS vs largest"), ("E", "E vs largest")))
           else "Not all of them are negative and beyond twice the seed spread: see the table."))
    lr = [p for p in pts if p[0] == "loading rate"]
    lines.append("- **Loading rate.** " + "; ".join(f"{p[2]}, {p[1]}: {100 * p[4]['ucs']:.2g} % in strength"
                                                   + (f", {100 * p[4]['E']:.2g} % in E" if p[4]['E'] is not None else "")
                                                   for p in lr)
                 + (". Every one is within the 3 % the chapters aim for." if all(p[4]["ucs"] < 0.03 for p in lr)
                    else ". Some exceed the 3 % the chapters aim for."))
    lines += ["", "Sources: " + ", ".join(f"`{path}` (`{cmd}`)" for path, cmd in STUDIES.values()) + "."]
    return "\n".join(lines) + "\n"


def main():
    pts, spread = points()
    text = page(pts, spread)
    if "--check" in sys.argv[1:]:
        sys.exit(0 if PAGE.exists() and PAGE.read_text() == text else 1)
    figure(pts, spread)
    PAGE.write_text(text)
    print(f"wrote {PAGE.relative_to(ROOT)} and {IMAGE.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
