"""`make bench-peers`: bpm against YADE's JCFpm law on the same sample, bond network, loading and step count.

    python docs/bench_peers.py --sample S --bench BUILD/solver/bpm_bench [--steps N] [--repeats K] [--threads 1,2]
                               [--out bench/out/peers.jsonl]

For each repeat and thread count, interleaved: `bpm_bench --steps` (its steps after the platens' ramp, the
'loading' phase) and YADE (docs/bench_peers_yade.py), the same steps after the same ramp, at two stiffnesses:
  contact  YADE's springs as stiff as bpm's contact springs: kn = 4 E_c R1 R2 / (R1 + R2), ks = kn / (kn/ks)
           (young 2 E_c, poisson 1 / (kn/ks)), with the E_c and kn/ks that bpm_bench reports (Table 4.3's);
  bonded   YADE's springs as stiff in the normal direction as bpm's contact spring and parallel bond together
           for two equal balls, R (2 E_c + pi Ebar_c / 2) (young 2 E_c + pi Ebar_c / 2): the nearest to an
           equal-stiffness setting that a law without a bond of its own allows.
Each run appends a JSON line to --out; the table printed gives, per setting and thread count, the medians of
interaction (contact) updates per second, the ratio bpm / YADE of those, the time steps, and simulated time per
wall second for both.
"""
import argparse
import json
import math
import pathlib
import statistics
import subprocess
import sys

SETTINGS = ("contact", "bonded")
YADE_SCRIPT = pathlib.Path(__file__).with_name("bench_peers_yade.py")
SPEED = 0.5  # [m/s] each platen, as bpm_bench's default


def run_bpm(bench, sample, steps, threads, out):
    p = subprocess.run([str(bench), "--sample", str(sample), "--threads", str(threads), "--steps", str(steps),
                        "--speed", str(SPEED)], capture_output=True, text=True)
    if p.returncode not in (0, 3):  # 3: no failure within the steps, as here on purpose
        sys.exit(f"bench-peers: bpm_bench failed ({p.returncode}): {p.stderr.strip()}")
    r = json.loads(p.stdout.strip().splitlines()[-1])
    e = r["loading"]  # every step after the ramp: a run this short has no failure; dt: the mean of its steps
    row = {"code": "bpm", "label": "bpm", "sample": str(sample), "threads": threads, "balls": r["balls"],
           "bonds": r["bonds"], "interactions": e["contacts"], "dt": e["simulated_seconds"] / e["steps"], "steps": e["steps"],
           "seconds": e["seconds"], "steps_per_second": e["steps_per_second"],
           "updates_per_second": e["contact_updates_per_second"],
           **{k: r[k] for k in ("Ec", "kn_ks", "Ec_bar", "kn_ks_bar")}}
    with open(out, "a") as f:
        f.write(json.dumps(row) + "\n")
    return row


def yade_springs(bpm, label):
    """(young, poisson) of YADE's JCFpm springs for a setting, from the stiffness of bpm's run `bpm`."""
    young = 2 * bpm["Ec"] + (0.5 * math.pi * bpm["Ec_bar"] if label == "bonded" else 0.0)
    return young, 1 / bpm["kn_ks"]


def run_yade(sample, steps, threads, label, springs, out):
    young, poisson = springs
    p = subprocess.run(["yade", "-n", "-x", "-j", str(threads), str(YADE_SCRIPT), str(sample), str(steps), str(SPEED),
                        repr(young), repr(poisson), str(out), label], capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"bench-peers: yade failed ({p.returncode}): {p.stderr.strip()[-2000:]}")


def table(rows):
    """Markdown rows: per YADE setting and thread count, medians over the repeats."""
    def med(code, label, threads, key):
        v = [r[key] for r in rows if r["code"] == code and r["label"] == label and r["threads"] == threads]
        return statistics.median(v) if v else float("nan")

    lines = ["| YADE setting | threads | bpm, M updates/s | YADE, M updates/s | ratio per update | time step: bpm / YADE "
             "| simulated us per wall second: bpm / YADE |", "|---|---|---|---|---|---|---|"]
    for label in SETTINGS:
        for t in sorted({r["threads"] for r in rows}):
            b, y = med("bpm", "bpm", t, "updates_per_second"), med("yade", label, t, "updates_per_second")
            db, dy = med("bpm", "bpm", t, "dt"), med("yade", label, t, "dt")
            sb = 1e6 * db * med("bpm", "bpm", t, "steps_per_second")
            sy = 1e6 * dy * med("yade", label, t, "steps_per_second")
            lines.append(f"| {label} | {t} | {b / 1e6:.2f} | {y / 1e6:.2f} | {b / y:.2f} | {db:.3g} / {dy:.3g} s "
                         f"| {sb:.2f} / {sy:.2f} |")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sample", type=pathlib.Path, required=True)
    ap.add_argument("--bench", type=pathlib.Path, required=True)
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--out", type=pathlib.Path, default=pathlib.Path("bench/out/peers.jsonl"))
    a = ap.parse_args()
    if not a.sample.exists():
        sys.exit(f"bench-peers: {a.sample} not made yet (its chapter's full-size genesis)")
    a.out.parent.mkdir(parents=True, exist_ok=True)
    a.out.unlink(missing_ok=True)
    for _ in range(a.repeats):
        for t in (int(s) for s in a.threads.split(",")):
            bpm = run_bpm(a.bench, a.sample, a.steps + 300, t, a.out)  # + the ramp, which bpm_bench leaves out
            for label in SETTINGS:
                run_yade(a.sample, a.steps, t, label, yade_springs(bpm, label), a.out)
    print(table([json.loads(ln) for ln in a.out.read_text().splitlines()]))
    print(f"results: {a.out}")


if __name__ == "__main__":
    main()
