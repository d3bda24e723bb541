"""The tables of docs/benchmarks.md from the rows `make bench` appends to bench/out/bench.jsonl
(solver/bench/bench.cpp): one row per sample, thread count and monitor setting, each figure the median over
the bench's repeats (BENCH_REPEATS, run interleaved), and each monitor's cost as the rise in ns per contact
update over the monitors-off run of the same sample, threads and repeat (a median of the pairs); the range of ns
per update over the repeats says which differences the repeats resolve.

Usage: python docs/bench_table.py [BENCH.jsonl]  prints Markdown.
"""
import collections
import json
import pathlib
import statistics
import sys


def monitors(row):
    parts = [name for key, name in (("energy_ledger", "ledger"), ("acoustic_emission", "AE")) if row[key]]
    if row["receivers"]:
        parts.append(f"{row['receivers']} receivers")
    return " + ".join(parts) or "none"


def table(rows):
    groups = collections.defaultdict(list)  # (sample, balls, threads, monitors): the repeats, in order
    for r in rows:
        groups[(r["sample"], r["balls"], r["threads"], monitors(r))].append(r)
    out = ["| sample | balls | threads | monitors | repeats | phase | steps/s | M contact updates/s | ns per update "
           "(range) | monitor cost | cracks | peak memory (KiB per ball) |", "|---" * 12 + "|"]
    for (sample, balls, threads, mon), reps in groups.items():
        base = groups.get((sample, balls, threads, "none"))
        for phase in ("elastic", "burst"):
            ns = [r[phase]["ns_per_contact_update"] for r in reps]
            cost = "–"
            if mon != "none" and base:
                pairs = [n / b[phase]["ns_per_contact_update"] - 1.0 for n, b in zip(ns, base)]
                cost = f"{100 * statistics.median(pairs):+.0f} %"
            mib = statistics.median(r["peak_memory_MiB"] for r in reps)
            kib = statistics.median(r["KiB_per_ball"] for r in reps)
            out.append(f"| {pathlib.Path(sample).name} | {balls:,} | {threads} | {mon} | {len(reps)} | {phase} "
                       f"| {statistics.median(r[phase]['steps_per_second'] for r in reps):.0f} "
                       f"| {statistics.median(r[phase]['contact_updates_per_second'] for r in reps) / 1e6:.2f} "
                       f"| {statistics.median(ns):.0f} ({min(ns):.0f}–{max(ns):.0f}) | {cost} "
                       f"| {statistics.median(r[phase]['cracks'] for r in reps):.0f} "
                       f"| {mib:.0f} MiB ({kib:.1f}) |")
    return "\n".join(out)


if __name__ == "__main__":
    path = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "bench/out/bench.jsonl")
    print(table([json.loads(line) for line in path.read_text().splitlines() if line.strip()]))
