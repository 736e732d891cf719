#!/usr/bin/env python3
"""The wall-exposure tables of docs/results.md ("Why a bead is hot"), from tumble-analyze's
--bead-stats CSVs, at chosen times.

    python3 scripts/exposure_tables.py [--times 10,20,40,60] --bed NAME|EXPOSURE.csv ...

Prints Markdown: for each bed, per time and population, the mean and sd of the contact time with
the heated walls t_w, Pearson's r and Spearman's rho of the rise against t_w, the least-squares
slope (K per second of t_w), the wall's share of the population's heat Q_w / H and the heat it
took from other beads; and the bed's direct wall share S (the share of its heat held by the beads
that took it from the walls). Then the walls' heat budget across the beds: per bed, the heat the
walls gave (the sum of Q_w) and the bead-seconds of wall contact (the sum of t_w: a population's
count times its mean t_w), each also as a ratio to the first bed's, and the mean number of beads
on the walls (bead-seconds over t); per population, its share of the bed's wall contact and the
heat per bead-second of contact. The frame nearest each time is used (frames every 0.5 s in the
paper campaign's tables).
"""
import argparse
import csv
import sys


def rows_of(path):
    rows = list(csv.DictReader(line for line in open(path) if not line.startswith("#")))
    if not rows:
        sys.exit(f"{path}: no rows (is it tumble-analyze --bead-stats's CSV?)")
    return rows


def nearest(rows, t):
    row = min(rows, key=lambda r: abs(float(r["time_s"]) - t))
    return row if abs(float(row["time_s"]) - t) <= 0.26 else None


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bed", action="append", required=True)
    ap.add_argument("--times", default="10,20,40,60")
    a = ap.parse_args()
    times = [float(t) for t in a.times.split(",")]
    out = []
    for spec in a.bed:
        name, path = spec.split("|")
        rows = rows_of(path)
        pops = [k[len("count_"):] for k in rows[0] if k.startswith("count_")]
        out += [f"#### {name}", "",
                "| t | population | mean t_w (s) | sd t_w (s) | Pearson r (dT, t_w) | Spearman rho | slope (K per s of t_w) "
                "| Q_w / H | heat from beads (J) |",
                "|---|---|---|---|---|---|---|---|---|"]
        shares = []
        for t in times:
            r = nearest(rows, t)
            if r is None:
                continue
            shares.append(f"{float(r['direct_wall_share']):.3f} at {t:g} s")
            for p in pops:
                g = lambda col: float(r[f"{col}_{p}"])
                out.append(f"| {t:g} s | {p} | {g('t_w_mean_s'):.3f} | {g('t_w_sd_s'):.2f} | {g('pearson_r'):.3f} | "
                           f"{g('spearman_rho'):.3f} | {g('slope_k_per_s'):.3f} | {g('wall_share'):.3f} | "
                           f"{g('heat_from_beads_j'):+.2f} |")
        out += ["", f"S, the bed's direct wall share: {', '.join(shares)}.", ""]
    print("\n".join(out + budget_tables(a.bed, times)))


def population_budget(row, pop):
    """(beads, bead-seconds of wall contact, heat from the walls in J) of one population at a frame."""
    count = float(row[f"count_{pop}"])
    return count, count * float(row[f"t_w_mean_s_{pop}"]), float(row[f"wall_heat_j_{pop}"])


def budget_tables(beds, times):
    """The walls' heat budget: per bed (and as ratios to the first bed), then per population."""
    tables = []
    for spec in beds:
        name, path = spec.split("|")
        rows = rows_of(path)
        tables.append((name, rows, [k[len("count_"):] for k in rows[0] if k.startswith("count_")]))
    first = tables[0][0]
    bed_rows, pop_rows = [], []
    for t in times:
        base = None
        for name, rows, pops in tables:
            r = nearest(rows, t)
            if r is None:
                continue
            parts = [population_budget(r, p) for p in pops]
            contact, heat = sum(c for _, c, _ in parts), sum(q for _, _, q in parts)
            if name == first:
                base = (contact, heat)
            ratio = lambda x, b: f"{x / b:.2f}" if base and b > 0 else "–"
            bed_rows.append(f"| {t:g} s | {name} | {heat:.1f} | {ratio(heat, base[1] if base else 0)} | {contact:.0f} | "
                            f"{ratio(contact, base[0] if base else 0)} | {contact / t:.0f} |")
            for p, (count, c, q) in zip(pops, parts):
                share = f"{c / contact:.3f}" if contact > 0 else "–"
                per = f"{1e3 * q / c:.2f}" if c > 0 else "–"
                pop_rows.append(f"| {t:g} s | {name} | {p} | {count:.0f} | {c:.0f} | {share} | {q:.1f} | {per} |")
    return ["#### the walls' heat budget", "",
            f"| t | bed | heat from the walls (J) | × {first}'s | wall contact (bead-s) | × {first}'s | beads on the walls (mean) |",
            "|---|---|---|---|---|---|---|", *bed_rows, "",
            "| t | bed | population | beads | wall contact (bead-s) | share of the bed's | heat from the walls (J) | mW per bead-s |",
            "|---|---|---|---|---|---|---|---|", *pop_rows, ""]


if __name__ == "__main__":
    main()
