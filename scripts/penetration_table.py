#!/usr/bin/env python3
"""The penetration model from each bed's own log beside the DEM, as Markdown tables: what
tumble-analyze --penetration measured (its summary table) and the mean rises it gives (its frame
table's model T(t) beside the DEM's).

    python3 scripts/penetration_table.py --bed NAME|PREFIX-summary.csv|PREFIX.csv ... [--times 5,10,20,60]

Nothing is recomputed here: every number is a column of tumble-analyze's two tables, each mean
with its sd over the frames at t >= the summary's steady_from_s (analysis/penetration). The DEM's
rise and the model's are read at the frame nearest each time (none past the table's last frame).
"""
import argparse
import csv
import os
import sys

ME = "penetration_table.py"


def rows_of(path):
    if not os.path.isfile(path):
        sys.exit(f"{ME}: {path}: no such file")
    rows = list(csv.DictReader(line for line in open(path, encoding="utf-8") if not line.startswith("#")))
    if not rows:
        sys.exit(f"{ME}: {path}: no rows (is it tumble-analyze --penetration's table?)")
    return rows


def number(row, key, path):
    try:
        return float(row[key])
    except (KeyError, ValueError):
        sys.exit(f"{ME}: {path}: no number in column {key}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bed", action="append", required=True, help="NAME|PREFIX-summary.csv|PREFIX.csv")
    ap.add_argument("--times", default="5,10,20,60")
    a = ap.parse_args()
    try:
        times = [float(t) for t in a.times.split(",")]
    except ValueError:
        sys.exit(f"{ME}: --times {a.times}: expected seconds, comma separated")
    beds = []
    for spec in a.bed:
        parts = spec.split("|")
        if len(parts) != 3 or not parts[0]:
            sys.exit(f"{ME}: --bed {spec}: expected NAME|PREFIX-summary.csv|PREFIX.csv")
        summary = rows_of(parts[1])[0]
        beds.append((parts[0], summary, parts[1], rows_of(parts[2]), parts[2]))
    pm = lambda s, key, path, scale=1.0, digits=3: (
        f"{number(s, key + '_mean', path) * scale:.{digits}g} ± {number(s, key + '_sd', path) * scale:.2g}")
    out = ["The model's inputs, measured on each bed's log (mean ± sd over the frames from "
           f"t = {number(beds[0][1], 'steady_from_s', beds[0][2]):g} s; `tumble-analyze LOG --penetration PREFIX`):", "",
           "| bed | wetted half-angle ε (°) | contact time t_c (s) | heated area A (cm²) | solid fraction | coordination Z | "
           "λ_bed (W/mK) | (ρc)_bed (MJ/m³K) | α_ws (W/m²K) | α_bed (W/m²K) | α (W/m²K) | the DEM's α (W/m²K) | "
           "the DEM's wall-to-first-layer α (W/m²K) |",
           "|---|" + "---|" * 12]
    for name, s, sp, _, _ in beds:
        out.append(f"| {name} | {pm(s, 'half_angle_deg', sp)} | {pm(s, 'contact_time_s', sp)} | "
                   f"{pm(s, 'heated_area_m2', sp, 1e4)} | {pm(s, 'solid_fraction', sp)} | {pm(s, 'coordination', sp)} | "
                   f"{pm(s, 'lambda_bed_w_mk', sp)} | {pm(s, 'heat_capacity_j_m3k', sp, 1e-6)} | {pm(s, 'alpha_ws_w_m2k', sp)} | "
                   f"{pm(s, 'alpha_bed_w_m2k', sp)} | {number(s, 'alpha_w_m2k', sp):.3g} | {pm(s, 'alpha_dem_w_m2k', sp)} | "
                   f"{pm(s, 'alpha_ws_dem_w_m2k', sp)} |")
    out += ["", "The time constants (τ = M c / (α A) for the model; the DEM's fitted to its mean temperature, "
            "by heat capacity) and the mean rises:", "",
            "| bed | τ model (s) | τ DEM (s) | DEM / model heating rate | the beads' stay at the wall (s) | "
            "τ model, the layer renewed at that stay (s) | DEM / that model | "
            + " | ".join(f"rise at {t:g} s: model / renewed / DEM (K)" for t in times) + " |",
            "|---|---|---|---|---|---|---|" + "---|" * len(times)]
    for name, s, sp, frames, fp in beds:
        tau_m, tau_d = number(s, "tau_model_s", sp), number(s, "tau_dem_s", sp)
        t0 = number(frames[0], "t_mean_c", fp)
        ft = [number(r, "time_s", fp) for r in frames]
        half = (ft[-1] - ft[0]) / max(1, len(ft) - 1) / 2
        cells = []
        for t in times:
            if t > ft[-1] + half:
                cells.append("-")
                continue
            k = min(range(len(ft)), key=lambda i: abs(ft[i] - t))
            cells.append(f"{number(frames[k], 't_model_c', fp) - t0:.3f} / {number(frames[k], 't_renewed_c', fp) - t0:.3f} / "
                         f"{number(frames[k], 't_mean_c', fp) - t0:.3f}")
        tau_r = number(s, "tau_renewed_s", sp)
        out.append(f"| {name} | {tau_m:.0f} | {tau_d:.0f} | {tau_m / tau_d:.2f} | {pm(s, 'wall_episode_s', sp)} | {tau_r:.0f} | "
                   f"{tau_r / tau_d:.2f} | " + " | ".join(cells) + " |")
    print("\n".join(out))


if __name__ == "__main__":
    main()
