#!/usr/bin/env python3
"""Compares ccd_bench runs of the same scenes placed at different distances from the origin
(--offset) with the run at the origin, method by method (cdist's methods only):

    ccd_bench --no-fcl-ca --csv off_0.csv
    ccd_bench --no-fcl-ca --offset 1e6 --csv off_1e6.csv
    python3 bench/ccd/compare_offsets.py off_0.csv off_1e6.csv ...

Prints a Markdown table: per run, the rows whose answer (collides or not) equals the origin
run's, rows where the ground truth's answer differs, missed hits and late tocs against that
run's own ground truth, the loop turns summed over all rows (and the origin run's), and the
median time per query of each method (µs). Python 3 standard library only.
"""
import csv
import statistics
import sys


def load(path):
    with open(path, newline="") as f:
        return [r for r in csv.DictReader(f) if not r["method"].startswith("fcl")]


def main(argv):
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    base = load(argv[1])
    methods = sorted({r["method"] for r in base})
    print("| run | rows | same answer as at the origin | truth differs | missed | late | loop turns (origin) | "
          + " | ".join(f"{m} µs" for m in methods) + " |")
    print("|---|---:|---:|---:|---:|---:|---:|" + "---:|" * len(methods))
    for path in argv[1:]:
        rows = load(path)
        if len(rows) != len(base) or any(a["pair"] != b["pair"] or a["method"] != b["method"] for a, b in zip(base, rows)):
            print(f"{path}: not the same scenes as {argv[1]}", file=sys.stderr)
            return 1
        same = sum(a["collides"] == b["collides"] for a, b in zip(base, rows))
        truth = sum(a["truth_collides"] != b["truth_collides"] for a, b in zip(base, rows))
        missed = sum(int(r["missed"]) for r in rows)
        late = sum(int(r["late"]) for r in rows)
        turns = sum(int(r["iterations"]) for r in rows)
        turns0 = sum(int(r["iterations"]) for r in base)
        medians = [statistics.median(float(r["seconds"]) for r in rows if r["method"] == m) * 1e6 for m in methods]
        print(f"| {path} | {len(rows)} | {same} | {truth} | {missed} | {late} | {turns:,} ({turns0:,}) | "
              + " | ".join(f"{t:.2f}" for t in medians) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
