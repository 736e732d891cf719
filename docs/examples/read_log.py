#!/usr/bin/env python3
"""Read a tumble log with h5py and numpy, following its H5MD layout (docs/python.md).

    python3 docs/examples/read_log.py LOG.h5                 # summary, and TSI of the last frame
    python3 docs/examples/read_log.py LOG.h5 --check-csv C   # compare with tumble-analyze's CSV

The CSV comparison (tumble-analyze LOG.h5 --frames last --csv C) is what the test suite runs: the
script exits 1 when its TSI or mean temperature differs from tumble-analyze's by more than 1e-6 K.
"""
import argparse
import csv
import sys

import h5py
import numpy as np


def read_log(path):
    """Everything a reanalysis needs, as numpy arrays and plain values."""
    f = h5py.File(path, "r")  # a log still being written opens too (HDF5 SWMR)
    beads = f["particles/beads"]
    params = f["parameters/tumble"]
    frames = min(len(beads["position/step"]), len(beads["temperature/value"]))
    log = {
        "file": f,
        "format": (int(params.attrs["format_version"]), int(params.attrs.get("format_minor_version", 0))),
        "frames": frames,
        "time_s": beads["position/time"][:frames],            # s since t = 0 (rotation and heat start)
        "step": beads["position/step"][:frames],
        "position": beads["position/value"],                   # [frames][N][3] float32, m (read lazily)
        "temperature": beads["temperature/value"],             # [frames][N] float32, K
        "radius_m": beads["radius"][:],                        # [N]
        "species": beads["species"][:],                        # [N] index into species_names
        "species_names": [s.decode() for s in params["species_names"][:]],
        "wall_names": [s.decode() for s in params["wall_names"][:]],
        "case_text": params["case_text"][0].decode(),          # the resolved case, TOML (one string)
        "initial_temperature_k": float(params.attrs["initial_temperature_k"]),
        "drum_angle": f["observables/drum_angle/value"][:frames],
    }
    if "wall_contact_time" in beads:  # format 1.1: each bead's wall exposure since t = 0
        log["wall_contact_time"] = beads["wall_contact_time/value"]    # [frames][N][walls], s
        log["wall_heat_received"] = beads["wall_heat_received/value"]  # [frames][N], J
    return log


def tsi(temperatures_k):
    """TSI (paper eq. 7): the sample standard deviation (N - 1) of the bead temperatures, K."""
    return float(np.std(np.asarray(temperatures_k, dtype=np.float64), ddof=1))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("log")
    ap.add_argument("--check-csv", help="tumble-analyze's CSV of the same log (--frames last)")
    args = ap.parse_args()
    log = read_log(args.log)
    last = log["frames"] - 1
    t = log["temperature"][last].astype(np.float64)
    x = log["position"][last]
    names = log["species_names"]
    print(f"{args.log}: format {log['format'][0]}.{log['format'][1]}, {len(t)} beads, {log['frames']} frames, "
          f"t = {log['time_s'][0]:g} .. {log['time_s'][-1]:g} s")
    for s, name in enumerate(names):
        members = log["species"] == s
        print(f"  {name}: {members.sum()} beads, mean T {t[members].mean() - 273.15:.4f} C")
    print(f"  last frame: TSI {tsi(t):.6f} K, mean T {t.mean() - 273.15:.6f} C, "
          f"bed centroid ({x[:, 0].mean():.4f}, {x[:, 1].mean():.4f}) m")
    if "wall_heat_received" in log:
        q = log["wall_heat_received"][last].astype(np.float64)
        print(f"  heat from the walls since t = 0: {q.sum():.4f} J")
    if not args.check_csv:
        return 0
    rows = [r for r in csv.DictReader(line for line in open(args.check_csv) if not line.startswith("#"))]
    row = next((r for r in rows if int(r["frame"]) == last), None)
    if row is None:
        print(f"{args.check_csv}: no row for frame {last}", file=sys.stderr)
        return 1
    worst = max(abs(tsi(t) - float(row["tsi_k"])), abs(t.mean() - 273.15 - float(row["t_mean_c"])))
    ok = worst <= 1e-6
    print(f"  tumble-analyze: TSI {float(row['tsi_k']):.6f} K; largest difference {worst:.2e} K: {'agrees' if ok else 'DIFFERS'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
