#!/usr/bin/env python3
"""Plots distance evaluations per CCD query against the rotation angle per interval, for the
displacement bound (plain, and reusing distances across turns) and the trajectory-length
bound, from the CSV of ccd_bench. Python 3
standard library only: writes an SVG by hand (no matplotlib needed).

    python3 bench/ccd/plot_ccd.py ccd_bench.csv docs/data/ccd_calls_vs_rotation.svg [PLACEMENT]

PLACEMENT (default "mix") selects the scenes of one placement of ccd_bench ("mix" or
"broadphase"); CSVs without a placement column are all "mix".
"""
import csv
import math
import statistics
import sys
from collections import defaultdict

COLOURS = {"displacement": "#1f77b4", "trajectory": "#d62728", "displacement_reuse": "#2ca02c"}
SPEEDS = [math.pi / 8 * 2 ** k for k in range(8)][:7] + [20 * math.pi]  # π/8 … 8π, 20π
LABELS = {"displacement": "displacement bound (λ, Eq. 5)", "trajectory": "trajectory-length bound (μ)",
          "displacement_reuse": "λ reusing a distance a turn later (CcdOptions::reuse_distances)"}


def main(src, dst, placement="mix"):
    pts = defaultdict(list)  # method -> [(|theta|, evals, full calls)]
    with open(src) as f:
        for row in csv.DictReader(f):
            if row.get("placement", "mix") != placement:
                continue
            if row["method"] in COLOURS:
                pts[row["method"]].append((abs(float(row["theta"])), int(row["iterations"]), int(row["distance_calls"])))
    W, H, L, R, T, B = 860, 520, 80, 30, 40, 70
    xmin, xmax = math.log(math.pi / 8 * 0.9), math.log(20 * math.pi * 1.05)
    ymax = max(math.log10(1 + e) for m in pts.values() for _, e, _ in m)
    ymax = max(1.0, math.ceil(ymax))

    def X(theta):
        return L + (math.log(theta) - xmin) / (xmax - xmin) * (W - L - R)

    def Y(evals):
        return H - B - math.log10(1 + evals) / ymax * (H - T - B)

    out = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="sans-serif" font-size="12">' % (W, H),
           '<rect width="100%" height="100%" fill="white"/>',
           '<text x="%d" y="22" font-size="15">CCD distance evaluations per query vs rotation per interval (%d scenes, placement %s)</text>'
           % (L, len(pts.get("displacement", [])), placement)]
    # axes and grid
    for k in range(int(ymax) + 1):
        v = 10 ** k - 1 if k else 0
        y = Y(v)
        out.append('<line x1="%d" y1="%.1f" x2="%d" y2="%.1f" stroke="#ddd"/>' % (L, y, W - R, y))
        out.append('<text x="%d" y="%.1f" text-anchor="end">%d</text>' % (L - 6, y + 4, v))
    for label, theta in [("π/8", math.pi / 8), ("π/4", math.pi / 4), ("π/2", math.pi / 2), ("π", math.pi),
                         ("2π", 2 * math.pi), ("4π", 4 * math.pi), ("8π", 8 * math.pi), ("20π", 20 * math.pi)]:
        x = X(theta)
        out.append('<line x1="%.1f" y1="%d" x2="%.1f" y2="%d" stroke="#eee"/>' % (x, T, x, H - B))
        out.append('<text x="%.1f" y="%d" text-anchor="middle">%s</text>' % (x, H - B + 18, label))
    out.append('<text x="%d" y="%d" text-anchor="middle">|rotation angle| per interval (log scale)</text>' % ((L + W - R) // 2, H - 25))
    out.append('<text transform="translate(20,%d) rotate(-90)" text-anchor="middle">distance evaluations (log(1+n) scale)</text>' % ((T + H - B) // 2))
    out.append('<line x1="%d" y1="%d" x2="%d" y2="%d" stroke="black"/>' % (L, H - B, W - R, H - B))
    out.append('<line x1="%d" y1="%d" x2="%d" y2="%d" stroke="black"/>' % (L, T, L, H - B))
    for i, (m, p) in enumerate(sorted(pts.items())):
        dx = {"displacement": -2, "trajectory": 2}.get(m, 0)
        for theta, e, _ in p:
            out.append('<circle cx="%.1f" cy="%.1f" r="1.6" fill="%s" fill-opacity="0.25"/>' % (X(theta) + dx, Y(e), COLOURS[m]))
        # medians per speed bucket (the nearest of the benchmark's speeds on a log scale)
        buckets = defaultdict(list)
        for theta, e, _ in p:
            k = min(range(len(SPEEDS)), key=lambda j: abs(math.log(theta / SPEEDS[j])))
            buckets[k].append(e)
        line = []
        for k in sorted(buckets):
            line.append((X(SPEEDS[k]), Y(statistics.median(buckets[k]))))
        out.append('<polyline fill="none" stroke="%s" stroke-width="2.5" points="%s"/>' % (COLOURS[m], " ".join("%.1f,%.1f" % q for q in line)))
        for q in line:
            out.append('<circle cx="%.1f" cy="%.1f" r="4" fill="%s"/>' % (q[0], q[1], COLOURS[m]))
        out.append('<rect x="%d" y="%d" width="14" height="4" fill="%s"/>' % (L + 20, T + 10 + 18 * i, COLOURS[m]))
        out.append('<text x="%d" y="%d">%s: median (line) and every query (dots)</text>' % (L + 40, T + 16 + 18 * i, LABELS[m]))
    out.append("</svg>")
    with open(dst, "w") as f:
        f.write("\n".join(out) + "\n")


if __name__ == "__main__":
    if len(sys.argv) not in (3, 4):
        sys.exit("usage: plot_ccd.py CCD_BENCH.csv OUT.svg [PLACEMENT]")
    main(*sys.argv[1:])
