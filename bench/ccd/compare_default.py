#!/usr/bin/env python3
"""Compares the library's default CCD method (`displacement_default`) between two CSVs of
ccd_bench run on the same scenes with one setting changed, e.g. spins in place with and
without stopping after the first turn:

    ccd_bench --no-fcl-ca --in-place --csv with.csv
    ccd_bench --no-fcl-ca --in-place --no-periodicity --csv without.csv
    python3 bench/ccd/compare_default.py with.csv without.csv

Prints whether every answer agrees (status and time of contact) and both runs' missed and
late counts, then a Markdown table by placement, speed (2π and faster) and class: loop turns
(evaluated + reused; median / p90) and time per query (ms, median / p90) of each run, and
the ratios of their sums (second run / first). Python 3 standard library only.
"""
import csv
import statistics
import sys
from collections import defaultdict

METHOD = "displacement_default"
SPEEDS = ["2pi", "4pi", "8pi", "20pi", "all"]


def load(path):
    rows = {}
    with open(path) as f:
        for r in csv.DictReader(f):
            if r["method"] == METHOD:
                rows[(r["pair"], r["placement"], r["speed"], r["theta"], r["class"])] = r
    return rows


def p90(xs):
    xs = sorted(xs)
    return xs[int(0.9 * (len(xs) - 1))]


def turns(r):
    return int(r["iterations"]) + int(r["reused_steps"])


def main(first_path, second_path):
    first, second = load(first_path), load(second_path)
    if set(first) != set(second):
        sys.exit("the two CSVs hold different scenes")
    same = sum(1 for k in first if first[k]["collides"] == second[k]["collides"]
               and abs(float(first[k]["toc"]) - float(second[k]["toc"])) <= 1e-9)
    for name, rows in ((first_path, first), (second_path, second)):
        missed = sum(int(r["missed"]) for r in rows.values())
        late = sum(int(r["late"]) for r in rows.values())
        print(f"{name}: {len(rows)} scenes, missed {missed}, late {late}")
    print(f"same answer on {same} of {len(first)} scenes\n")
    groups = defaultdict(list)
    for k in first:
        _, placement, speed, _, cls = k
        for s, c in ((speed, cls), ("all", cls), ("all", "all")):
            groups[(placement, s, c)].append(k)
    print("| placement | speed | class | n | turns (1st) | turns (2nd) | 2nd / 1st | ms (1st) | ms (2nd) | 2nd / 1st |")
    print("|---|---|---|---:|---|---|---:|---|---|---:|")
    for (placement, speed, cls), keys in sorted(groups.items(), key=lambda g: (g[0][0], SPEEDS.index(g[0][1])
                                                                                 if g[0][1] in SPEEDS else -1, g[0][2])):
        if speed not in SPEEDS:
            continue
        t1 = [turns(first[k]) for k in keys]
        t2 = [turns(second[k]) for k in keys]
        s1 = [1e3 * float(first[k]["seconds"]) for k in keys]
        s2 = [1e3 * float(second[k]["seconds"]) for k in keys]
        print(f"| {placement} | {speed} | {cls} | {len(keys)} | {statistics.median(t1):g} / {p90(t1):g} | "
              f"{statistics.median(t2):g} / {p90(t2):g} | {sum(t2) / max(1, sum(t1)):.2f} | "
              f"{statistics.median(s1):.4f} / {p90(s1):.4f} | {statistics.median(s2):.4f} / {p90(s2):.4f} | "
              f"{sum(s2) / sum(s1):.2f} |")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
