#!/usr/bin/env python3
"""The beds' indices at chosen times, from tumble-analyze's index tables: one Markdown table per
bed.

    python3 scripts/indices_table.py [--times 10,20,40,60] --bed NAME|INDICES.csv ...

Per time (the frame nearest it, within half the frame interval; a time with none is left out):
the mean temperature and its rise from the first frame, TSI (paper eq. 7); for a bed of two or
more populations, MSI′ of the first (paper eq. 6) with its random-mixture floor, each
population's TSI′ (paper eq. 8) and mean temperature. The run's own heat (a table's COLUMN@NAME
heat-variant columns are not read).
"""
import argparse
import sys

import numpy as np

from paper_claims import read_table


def nearest(times, t):
    """The index of the frame nearest t, or None when it is more than half a frame interval away."""
    k = int(np.argmin(np.abs(times - t)))
    step = float(np.median(np.diff(times))) if len(times) > 1 else 0.0
    return k if abs(times[k] - t) <= step / 2 + 1e-9 else None


def bed_table(name, path, times):
    cols, pops = read_table(path)
    split = len(pops) > 1
    head = "| t | mean temperature (rise) | TSI |"
    if split:
        head += (f" MSI′ {pops[0]} (floor) | TSI′ {', '.join(pops)} | mean T {', '.join(pops)} |")
    lines = [f"#### {name}", "", head, "|" + "---|" * (3 + 3 * split)]
    t0 = cols["t_mean_c"][0]
    for t in times:
        k = nearest(cols["time_s"], t)
        if k is None:
            continue
        row = f"| {t:g} s | {cols['t_mean_c'][k]:.3f} °C ({cols['t_mean_c'][k] - t0:+.3f} K) | {cols['tsi_k'][k]:.3f} K |"
        if split:
            row += (f" {cols[f'msi_{pops[0]}'][k]:.3f} ({cols[f'msi_floor_{pops[0]}'][k]:.3f}) | "
                    + ", ".join(f"{cols[f'tsi_{p}_k'][k]:.3f}" for p in pops) + " K | "
                    + ", ".join(f"{cols[f't_mean_{p}_c'][k]:.3f}" for p in pops) + " °C |")
        lines.append(row)
    return lines + [""]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bed", action="append", required=True)
    ap.add_argument("--times", default="10,20,40,60")
    a = ap.parse_args()
    try:
        times = [float(t) for t in a.times.split(",")]
    except ValueError:
        sys.exit(f"indices_table.py: --times {a.times}: expected seconds separated by commas")
    out = []
    for spec in a.bed:
        name, sep, path = spec.partition("|")
        if not sep or not name or not path:
            sys.exit(f"indices_table.py: --bed {spec}: expected NAME|INDICES.csv")
        out += bed_table(name, path, times)
    print("\n".join(out).rstrip("\n"))


if __name__ == "__main__":
    main()
