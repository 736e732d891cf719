#!/usr/bin/env python3
"""A sweep's figure: the final mechanical segregation index MSI' of one population (with the
random-mixture floor it cannot go below) and the thermal segregation index TSI, against one axis
of the sweep, a line for each value of the other; and the same numbers as a CSV.

    python3 scripts/sweep_figure.py --x AXIS --series AXIS [--x-label L] [--series-label L]
        [--population NAME] --out PREFIX --run NAME|X|SERIES|CSV ...

CSV: each run's tumble-analyze index table. "Final" is the mean over the last 10 % of the frames
(at least 3), with the standard deviation of those frames as the error bar: a single frame's MSI'
jitters by about 0.01. Writes PREFIX.png, PREFIX.csv and PREFIX.md (the same numbers as a
Markdown table, for the results page).
"""
import argparse
import csv
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "workflow"))
from publish import publish, publish_figure  # noqa: E402


def final(rows, col):
    values = np.array([float(r[col]) for r in rows])
    n = max(3, len(values) // 10)
    tail = values[-n:]
    return float(tail.mean()), float(tail.std(ddof=1)) if len(tail) > 1 else 0.0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--x", required=True)
    ap.add_argument("--series", required=True)
    ap.add_argument("--x-label", default="")
    ap.add_argument("--series-label", default="")
    ap.add_argument("--population", default="")
    ap.add_argument("--out", required=True)
    ap.add_argument("--run", action="append", required=True)
    a = ap.parse_args()
    points = []
    for spec in a.run:
        name, x, series, path = spec.split("|")
        rows = list(csv.DictReader(line for line in open(path) if not line.startswith("#")))
        if len(rows) < 3:
            sys.exit(f"{path}: {len(rows)} frames; the sweep figure needs 3 or more")
        pops = [k[4:] for k in rows[0] if k.startswith("msi_") and not k.startswith("msi_floor_")]
        pop = a.population or (pops[0] if pops else "")
        if pop not in pops:
            sys.exit(f"{path}: no population '{pop}' (has: {', '.join(pops) or 'none'})")
        msi, msi_sd = final(rows, f"msi_{pop}")
        floor, _ = final(rows, f"msi_floor_{pop}")
        tsi, tsi_sd = final(rows, "tsi_k")
        points.append(dict(run=name, x=float(x), series=series, population=pop, time_s=float(rows[-1]["time_s"]),
                           msi=msi, msi_sd=msi_sd, msi_floor=floor, tsi_k=tsi, tsi_sd_k=tsi_sd))
    points.sort(key=lambda p: (p["series"], p["x"]))
    def write(f):
        f.write(f"# made by scripts/sweep_figure.py: final = the mean over the last 10 % of the frames (sd over them)\n")
        w = csv.DictWriter(f, fieldnames=list(points[0]))
        w.writeheader()
        w.writerows(points)
    publish(a.out + ".csv", write)
    pop = points[0]["population"]
    table = [f"| {a.x_label or a.x} | {a.series_label or a.series} | final MSI′ {pop} (sd), floor | final TSI (sd), K |",
             "|---|---|---|---|"]
    table += [f"| {p['x']:g} | {p['series']} | {p['msi']:.3f} ({p['msi_sd']:.3f}), {p['msi_floor']:.3f} | "
              f"{p['tsi_k']:.3f} ({p['tsi_sd_k']:.3f}) |" for p in points]
    publish(a.out + ".md", lambda f: f.write("\n".join(table) + "\n"))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    for series in sorted({p["series"] for p in points}, key=lambda s: float(s) if s.replace(".", "").isdigit() else s):
        ps = [p for p in points if p["series"] == series]
        label = f"{a.series_label or a.series} {series}"
        line = left.errorbar([p["x"] for p in ps], [p["msi"] for p in ps], yerr=[p["msi_sd"] for p in ps],
                             marker="o", capsize=3, label=label)
        left.plot([p["x"] for p in ps], [p["msi_floor"] for p in ps], ls=":", color=line[0].get_color())
        right.errorbar([p["x"] for p in ps], [p["tsi_k"] for p in ps], yerr=[p["tsi_sd_k"] for p in ps],
                       marker="o", capsize=3, label=label)
    left.set_ylabel(f"final MSI' of {pop} (dotted: random-mixture floor)")
    right.set_ylabel("final TSI (K)")
    for ax in (left, right):
        ax.set_xlabel(a.x_label or a.x)
        ax.grid(alpha=0.3)
        ax.legend()
    fig.suptitle(f"final indices at t = {max(p['time_s'] for p in points):.1f} s (mean and sd over the last 10 % of frames)")
    publish_figure(a.out + ".png", fig, dpi=110)


if __name__ == "__main__":
    main()
