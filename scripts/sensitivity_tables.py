#!/usr/bin/env python3
"""The sensitivity tables of the reproduction, from tumble-analyze's index tables.

    python3 scripts/sensitivity_tables.py [--duration S] [--heat-variants BED|CSV|VARIANTS]...
        [--base BED|CSV]... [--variant NAME|BED|OVERRIDES|CSV]... [--grid BED|GRID|CSV]...

Prints Markdown: for each --heat-variants, one table of a bed's thermal readings on its one
trajectory (CSV: tumble-analyze --heat-variant all; VARIANTS: scripts/sensitivity_variants.txt,
each line NAME:OVERRIDES), every reading beside the bed's own; one table per bed that has
separate variant runs (each beside its base run, the bed as the case file has it); and one table
of the mechanical segregation index MSI' over the grids given. Times are those of the index tables (interpolated); a time past a table's end is shown as
"-". --duration is the horizon the variants were run to: the tables report 5 s, 10 s and it.
"""
import argparse
import csv

import numpy as np


def read_table(path):
    rows = list(csv.DictReader(line for line in open(path) if not line.startswith("#")))
    if not rows:
        raise SystemExit(f"{path}: no rows (is it tumble-analyze's CSV?)")
    cols = {k: np.array([float(r[k]) for r in rows]) for k in rows[0] if k != "log"}
    pops = [k[len("msi_"):] for k in rows[0] if k.startswith("msi_") and not k.startswith("msi_floor_")]
    return cols, pops


def at(table, col, t):
    """The column at time t (linear between frames), or None past the table's span by more than half
    a frame interval (frames land on whole steps, a little before or after the round times)."""
    times = table["time_s"]
    slack = 0.51 * float(np.median(np.diff(times))) if len(times) > 1 else 1e-6
    if t > times[-1] + slack or t < times[0] - slack:
        return None
    return float(np.interp(t, times, table[col]))


def fmt(v, digits=3):
    return "-" if v is None else f"{v:.{digits}f}"


def split(arg, n, what):
    parts = arg.split("|")
    if len(parts) != n:
        raise SystemExit(f"{what} {arg}: expected {n} fields separated by '|'")
    return parts


def bed_table(bed, base, variants, times):
    """Mean temperature rise and TSI of each run at the times, and the ratio to the base at the last."""
    table, pops = base
    seg = bed != "mono" and pops
    head = ["run", "overrides"] + [f"mean rise at {t:g} s (K)" for t in times] + [f"TSI at {t:g} s (K)" for t in times]
    if seg:
        head += [f"MSI' {pops[0]} at {times[-1]:g} s (floor)"]
    head += [f"rise, TSI at {times[-1]:g} s / base"]
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    base_rise = at(table, "t_mean_c", times[-1])
    base_rise = None if base_rise is None else base_rise - table["t_mean_c"][0]
    base_tsi = at(table, "tsi_k", times[-1])
    for name, overrides, (tab, _) in [(bed + " (the case file)", "-", base)] + variants:
        rises = [at(tab, "t_mean_c", t) for t in times]
        rises = [None if r is None else r - tab["t_mean_c"][0] for r in rises]
        tsis = [at(tab, "tsi_k", t) for t in times]
        row = [name, f"`{overrides}`" if overrides != "-" else "-"] + [fmt(r) for r in rises] + [fmt(s) for s in tsis]
        if seg:
            m, f = at(tab, f"msi_{pops[0]}", times[-1]), at(tab, f"msi_floor_{pops[0]}", times[-1])
            row.append(f"{fmt(m)} ({fmt(f)})")
        if rises[-1] is None or base_rise is None or tsis[-1] is None or not base_rise or not base_tsi:
            row.append("-")
        else:
            row.append(f"{rises[-1] / base_rise:.2f}, {tsis[-1] / base_tsi:.2f}")
        out.append("| " + " | ".join(row) + " |")
    return out


def variant_overrides(path):
    """NAME -> its overrides, from a file of NAME:KEY=VALUE[,KEY=VALUE...] lines ('#' comments)."""
    out = {}
    for line in open(path):
        line = line.strip()
        if line and not line.startswith("#"):
            name, _, sets = line.partition(":")
            out[name] = sets.replace(",", ", ")
    return out


def heat_variant_table(bed, path, overrides, times):
    """A bed's readings on one trajectory (columns COLUMN@NAME): mean rise and TSI at the times, each
    population's rise at the last time, and the ratios to the bed's own reading there."""
    table, pops = read_table(path)
    names = sorted({k.split("@", 1)[1] for k in table if "@" in k}, key=lambda n: list(overrides).index(n) if n in overrides else 99)
    last = times[-1]
    head = ["reading", "overrides"] + [f"mean rise at {t:g} s (K)" for t in times] + [f"TSI at {t:g} s (K)" for t in times]
    if len(pops) > 1:
        head += [f"rise of {p} at {last:g} s (K)" for p in pops] + [f"{pops[0]} / {pops[1]}"]
    head += [f"rise, TSI at {last:g} s / the bed's own"]
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]

    def rise(col, t):
        v = at(table, col, t)
        return None if v is None else v - table[col][0]

    own_rise, own_tsi = rise("t_mean_c", last), at(table, "tsi_k", last)
    for name in [""] + names:
        sfx = "@" + name if name else ""
        rises = [rise("t_mean_c" + sfx, t) for t in times]
        tsis = [at(table, "tsi_k" + sfx, t) for t in times]
        row = [name or "the bed's own (the case file)", f"`{overrides.get(name, '?')}`" if name else "-"]
        row += [fmt(r) for r in rises] + [fmt(x) for x in tsis]
        if len(pops) > 1:
            pr = [rise(f"t_mean_{p}_c{sfx}", last) for p in pops]
            row += [fmt(r) for r in pr] + [fmt(pr[0] / pr[1], 2) if None not in pr and pr[1] else "-"]
        ok = None not in (rises[-1], tsis[-1], own_rise, own_tsi) and own_rise and own_tsi
        row.append(f"{rises[-1] / own_rise:.2f}, {tsis[-1] / own_tsi:.2f}" if ok else "-")
        out.append("| " + " | ".join(row) + " |")
    return out


def grid_table(grids, times):
    head = ["bed", "grid", "t (s)", "cells used", "beads per cell", "population", "MSI' (floor)", "excess over the floor"]
    out, rows = [], []
    for bed, grid, (tab, pops) in grids:
        for t in times:
            if at(tab, "time_s", t) is None:
                continue
            i = int(np.argmin(np.abs(tab["time_s"] - t)))
            # With two populations the fractions are complementary and so are the two MSI': the first tells both.
            p = pops[0]
            m, f = tab["msi_" + p][i], tab["msi_floor_" + p][i]
            rows.append([bed, f"`{grid}`", f"{tab['time_s'][i]:.1f}", f"{tab['cells_used'][i]:.0f}",
                         f"{tab['beads_per_cell_mean'][i]:.0f}", p, f"{m:.3f} ({f:.3f})", f"{m - f:.3f}"])
    out += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=20.0)
    ap.add_argument("--heat-variants", action="append", default=[])
    ap.add_argument("--base", action="append", default=[])
    ap.add_argument("--variant", action="append", default=[])
    ap.add_argument("--grid", action="append", default=[])
    a = ap.parse_args()
    bases = {bed: read_table(path) for bed, path in (split(b, 2, "--base") for b in a.base)}
    variants = {}
    for v in a.variant:
        name, bed, overrides, path = split(v, 4, "--variant")
        variants.setdefault(bed, []).append((name, overrides, read_table(path)))
    times = sorted({t for t in (5.0, 10.0, a.duration) if t <= a.duration + 1e-9})
    out = [f"Sensitivity runs to {a.duration:g} s (rises from the bed's first frame; TSI in K)."]
    for hv in a.heat_variants:
        bed, path, listing = split(hv, 3, "--heat-variants")
        out += ["", f"### {bed}: thermal readings on one trajectory (heat variants)", "",
                "Every reading rides on the same run of the bed (tumble-sim --variant): the beads' paths are the same, "
                "so the differences are the model's alone.", ""]
        out += heat_variant_table(bed, path, variant_overrides(listing), times)
    for bed, vs in variants.items():
        if bed not in bases:
            raise SystemExit(f"--variant of {bed}: no --base {bed}|CSV to compare it with")
        out += ["", f"### {bed}", ""] + bed_table(bed, bases[bed], vs, times)
    if a.grid:
        grids = [(bed, grid, read_table(path)) for bed, grid, path in (split(g, 3, "--grid") for g in a.grid)]
        last = min(tab["time_s"][-1] for _, _, (tab, _) in grids)
        gtimes = sorted({t for t in (10.0, 20.0, 40.0, 60.0, last) if t <= last + 1e-9})
        out += ["", "### MSI' over the grids", "",
                "MSI' of the first population (its random-mixture floor in brackets) and the excess over the floor; "
                "lab frame, cells counting with at least 10 beads.", ""] + grid_table(grids, gtimes)
    print("\n".join(out))


if __name__ == "__main__":
    main()
