#!/usr/bin/env python3
"""MSI' against the grid's cell size over time, as a heat map: a figure tumble-analyze does not make.

    PYTHONPATH=build/python /usr/bin/python3 docs/examples/msi_vs_cell_size.py LOG.h5 OUT [--population NAME]

For each cell size from 3 to 20 mm, the index table of the log over a cartesian grid of that size
(tumble's own analysis, through the module), then the first population's MSI' minus its
random-mixture floor (what compares across grids: smaller cells hold fewer beads and have a higher
floor) at every frame: OUT.png (cell size x time) and OUT.csv (the same numbers).
"""
import argparse
import csv

import numpy as np

import tumble

ap = argparse.ArgumentParser()
ap.add_argument("log")
ap.add_argument("out")
ap.add_argument("--population", help="default: the first species")
ap.add_argument("--sizes", default="3,4,5,6,8,10,12,15,20", help="cell sizes, mm")
a = ap.parse_args()

sizes = [float(s) for s in a.sizes.split(",")]
with tumble.open(a.log) as log:
    pop = a.population or log.header["species"][0]["name"]
    tables = [log.indices(grid=f"cartesian:{s:g}mm", min_beads=5) for s in sizes]
    case = log.header["case_name"]
times = tables[0]["time_s"]
excess = np.array([t[f"msi_{pop}"] - t[f"msi_floor_{pop}"] for t in tables])  # [size][frame]

with open(a.out + ".csv", "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["cell_mm"] + [f"{t:.6g}" for t in times])
    for s, row in zip(sizes, excess):
        w.writerow([f"{s:g}"] + [f"{v:.9g}" for v in row])

import matplotlib  # noqa: E402
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

fig, ax = plt.subplots(figsize=(8, 4), constrained_layout=True)
mesh = ax.pcolormesh(times, sizes, excess, shading="nearest", cmap="viridis")
ax.set_xlabel("t (s)")
ax.set_ylabel("cell size (mm)")
ax.set_title(f"{case}: MSI' of {pop} above its random-mixture floor")
fig.colorbar(mesh, ax=ax, label="MSI' - floor")
fig.savefig(a.out + ".png", dpi=100)
print(f"{a.out}.png: {len(sizes)} cell sizes x {len(times)} frames")
