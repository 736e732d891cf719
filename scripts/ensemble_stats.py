#!/usr/bin/env python3
"""Ensemble statistics of one bed: its independent realizations' index tables (tumble-analyze's
CSV, one per realization, the same case with other insertion seeds) at each frame time.

    python3 scripts/ensemble_stats.py --bed NAME --out PREFIX CSV CSV [CSV ...]

Writes PREFIX.csv: for every index column (the run's own and each heat variant's, COLUMN@NAME),
its mean, sample standard deviation (n - 1), minimum and maximum across the realizations, at the
frame times they share (the realizations of a case share their time step and frame times: a
table whose times differ from the first's by more than a micro-second is refused; the tables
are cut to the shortest). And PREFIX.png: the paper's Figs. 1-3 for the bed with bands, MSI' of
each population (a bed of two or more), TSI (and each population's TSI'), and the mean temperature
rise, the mean as a line, the min-max as a band.
"""
import argparse
import csv
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "workflow"))
from publish import publish, publish_figure  # noqa: E402

SKIP = {"log", "frame", "time_s", "beads", "cells_used"}


def read(path):
    rows = list(csv.DictReader(line for line in open(path) if not line.startswith("#")))
    if len(rows) < 2:
        sys.exit(f"{path}: {len(rows)} frames; an ensemble needs two or more per realization")
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0] if k != "log"}


def stats(tables):
    """{column: (mean, sd, min, max)} over the realizations, on the shortest one's frames."""
    n = min(len(t["time_s"]) for t in tables)
    times = tables[0]["time_s"][:n]
    for i, t in enumerate(tables[1:], 2):
        if np.max(np.abs(t["time_s"][:n] - times)) > 1e-6:
            sys.exit(f"realization {i}: its frame times differ from the first's (not the same case?)")
    columns = [c for c in tables[0] if c not in SKIP and all(c in t for t in tables)]
    out = {}
    for c in columns:
        v = np.vstack([t[c][:n] for t in tables])
        out[c] = (v.mean(axis=0), v.std(axis=0, ddof=1), v.min(axis=0), v.max(axis=0))
    return times, out


def write_csv(path, bed, k, times, s):
    columns = list(s)
    def write(f):
        f.write(f"# made by scripts/ensemble_stats.py: the bed {bed}, {k} realizations; for each index COLUMN "
                "its mean, sd (n - 1), min and max across them at each frame time\n")
        w = csv.writer(f)
        w.writerow(["time_s", "realizations"] + [f"{c}_{q}" for c in columns for q in ("mean", "sd", "min", "max")])
        for i, t in enumerate(times):
            w.writerow([f"{t:.9g}", k] + [f"{s[c][q][i]:.9g}" for c in columns for q in range(4)])
    publish(path, write)


def figure(path, bed, k, times, s):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    pops = [c[4:] for c in s if c.startswith("msi_") and not c.startswith("msi_floor_") and "@" not in c]
    # A bed of one population has no mechanical segregation, and its one TSI' is its TSI: no MSI'
    # panel, no TSI' line.
    mixed = len(pops) > 1
    fig, axes = plt.subplots(1, 3 if mixed else 2, figsize=(15 if mixed else 10, 4), constrained_layout=True)
    if mixed:
        for p in pops:
            mean, _, lo, hi = s[f"msi_{p}"]
            line, = axes[0].plot(times, mean, label=f"MSI' {p}")
            axes[0].fill_between(times, lo, hi, color=line.get_color(), alpha=0.25)
            axes[0].plot(times, s[f"msi_floor_{p}"][0], ls=":", color=line.get_color())
        axes[0].set_ylabel("MSI' (dotted: random-mixture floor)")
    tsi_ax, rise_ax = axes[-2], axes[-1]
    mean, _, lo, hi = s["tsi_k"]
    tsi_ax.plot(times, mean, label="TSI")
    tsi_ax.fill_between(times, lo, hi, alpha=0.25)
    for p in pops if mixed else []:
        if f"tsi_{p}_k" in s:
            m, _, l, h = s[f"tsi_{p}_k"]
            line, = tsi_ax.plot(times, m, ls="--", label=f"TSI' {p}")
            tsi_ax.fill_between(times, l, h, color=line.get_color(), alpha=0.15)
    tsi_ax.set_ylabel("TSI, TSI' (K)" if mixed else "TSI (K)")
    t0 = s["t_mean_c"][0][0]
    mean, _, lo, hi = s["t_mean_c"]
    rise_ax.plot(times, mean - t0, label="mean rise")
    rise_ax.fill_between(times, lo - t0, hi - t0, alpha=0.25)
    rise_ax.set_ylabel("mean temperature rise (K)")
    for ax in axes:
        ax.set_xlabel("t (s)")
        ax.grid(alpha=0.3)
        ax.legend()
    fig.suptitle(f"{bed}: the mean of {k} realizations, the band their min-max")
    publish_figure(path, fig, dpi=100)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bed", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("tables", nargs="+")
    a = ap.parse_args()
    if len(a.tables) < 2:
        sys.exit("an ensemble needs two or more realizations")
    times, s = stats([read(p) for p in a.tables])
    write_csv(a.out + ".csv", a.bed, len(a.tables), times, s)
    figure(a.out + ".png", a.bed, len(a.tables), times, s)


if __name__ == "__main__":
    main()
