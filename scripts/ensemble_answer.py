#!/usr/bin/env python3
"""The paper's question answered on the ensemble: does mechanical segregation enhance thermal
segregation in these beds, and by how much?

    python3 scripts/ensemble_answer.py [--window 5] --realization NAME|MONO.csv|BI-DENSITY.csv|BI-SIZE.csv ...
        [--case BED|CASE.toml|LOG.h5 ...]

Each realization is a triple of tumble-analyze index tables. Per bed and realization, averaged
over the frames of the last --window seconds of the tables' common span (which smooths a frame's
jitter):
- TSI, the spread of the beads' temperatures (paper eq. 7);
- the mean rise ΔT̄, the bed's mean temperature less its first frame's;
- TSI / ΔT̄, the spread per kelvin of heating, which compares beds that take heat at different
  rates; ΔT̄ is the count mean of paper eq. 7;
- with --case for the bed (its case file, or a log's resolved case, for the populations' m c):
  the rise by heat content ΔT̄_H, the populations' means weighted by count and m c (the heat the
  bed has taken over its M c), and TSI / ΔT̄_H. The two differ where the populations' m c do: a
  large bead of the bi-size bed holds 3.4 times a small one's heat;
- σ²_between / σ², the share of the temperature variance due to the populations' different mean
  temperatures (σ² = σ²_within + σ²_between, design.md: the thermal footprint of segregation);
- MSI′ of the first population (paper eq. 6).
Across the realizations: the mean, the sample standard deviation and the min–max. Each
bi-dispersed bed against the mono bed: the difference of the mean TSI / ΔT̄ with its standard
error √(sd_a²/n + sd_b²/n), called larger (smaller) when the difference exceeds twice its standard
error, else not distinguished; with one realization there is no standard error and nothing is
called. Prints Markdown: one paragraph, then the table.
"""
import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import paper_claims  # noqa: E402
import penetration_model  # noqa: E402  (a case's or a log's populations' m c)

BEDS = ("mono", "bi-density", "bi-size")


def window_measures(cols, pops, t0, t1, heat_capacity=None):
    """The measures of one bed's table averaged over its frames with t0 <= t <= t1; with
    heat_capacity ({population: m c of a bead}), the rise by heat content too."""
    t = cols["time_s"]
    m = (t >= t0 - 1e-9) & (t <= t1 + 1e-9)
    if not m.any():
        raise SystemExit(f"no frame between t = {t0:g} and {t1:g} s")
    tsi = float(np.mean(cols["tsi_k"][m]))
    rise = float(np.mean(cols["t_mean_c"][m]) - cols["t_mean_c"][0])
    within, between = float(np.mean(cols["var_within_k2"][m])), float(np.mean(cols["var_between_k2"][m]))
    rise_h = math.nan
    if heat_capacity is not None:
        missing = [p for p in pops if p not in heat_capacity]
        if missing:
            raise SystemExit(f"ensemble_answer.py: the case has no population {', '.join(missing)} of the table")
        w = {p: float(cols[f"count_{p}"][0]) * heat_capacity[p] for p in pops}
        heat_mean = sum(w[p] * cols[f"t_mean_{p}_c"] for p in pops) / sum(w.values())
        rise_h = float(np.mean(heat_mean[m]) - heat_mean[0])
    return {"tsi": tsi, "rise": rise, "ratio": tsi / rise if rise > 0 else math.nan,
            "rise_h": rise_h, "ratio_h": tsi / rise_h if rise_h > 0 else math.nan,
            "share": between / (within + between) if within + between > 0 else math.nan,
            "msi": float(np.mean(cols[f"msi_{pops[0]}"][m])) if len(pops) > 1 else math.nan}


def spread(values):
    """(mean, sample sd or nan for one value, min, max)."""
    v = np.array(values, dtype=float)
    return float(v.mean()), float(v.std(ddof=1)) if len(v) > 1 else math.nan, float(v.min()), float(v.max())


def against_mono(stats, n, bed, key="ratio"):
    """The bed's TSI / ΔT̄ (key "ratio"; by heat content: "ratio_h") against the mono bed's:
    (difference, standard error, its relative size, word)."""
    (mb, sb, _, _), (mm, sm, _, _) = stats[bed][key], stats["mono"][key]
    d = mb - mm
    se = math.sqrt(sb * sb / n + sm * sm / n) if n > 1 else math.nan
    word = ("not called (one realization)" if n < 2 else "larger" if d > 2 * se else "smaller" if d < -2 * se
            else "not distinguished from it")
    return d, se, d / mm if mm else math.nan, word


def fmt(s, digits):
    mean, sd, lo, hi = s
    if math.isnan(mean):
        return "–"
    sd_text = "" if math.isnan(sd) else f" ± {sd:.{digits}f}"
    return f"{mean:.{digits}f}{sd_text} ({lo:.{digits}f}–{hi:.{digits}f})"


def answer(realizations, window, heat_capacities=None):
    """The paragraph and the table, as Markdown lines; heat_capacities: {bed: {population: m c}}."""
    heat_capacities = heat_capacities or {}
    tables = [(name, [paper_claims.read_table(p) for p in paths]) for name, paths in realizations]
    end = min(cols["time_s"][-1] for _, beds in tables for cols, _ in beds)
    t0 = max(0.0, end - window)
    # The frames' own times over every table (a frame's time is within a step of its nominal one).
    times = [c["time_s"][(c["time_s"] >= t0 - 1e-9) & (c["time_s"] <= end + 1e-9)] for _, beds in tables for c, _ in beds]
    times = [t for t in times if len(t)]
    first, last = (min(float(t[0]) for t in times), max(float(t[-1]) for t in times)) if times else (t0, end)
    per_bed = {bed: [window_measures(cols, pops, t0, end, heat_capacities.get(bed)) for _, beds in tables
                     for b, (cols, pops) in zip(BEDS, beds) if b == bed] for bed in BEDS}
    n = len(tables)
    stats = {bed: {k: spread([m[k] for m in per_bed[bed]]) for k in ("tsi", "rise", "ratio", "rise_h", "ratio_h", "share", "msi")}
             for bed in BEDS}
    by_heat = all(bed in heat_capacities for bed in BEDS)
    r = lambda bed: fmt(stats[bed]["ratio"], 2)
    lines = [f"**Does mechanical segregation enhance thermal segregation?** On {n} realization{'s' if n != 1 else ''} "
             f"of each bed ({', '.join(name for name, _ in tables)}), averaged over the frames of t = {first:.3f}–{last:.3f} s "
             f"(mean ± sd (min–max) across the realizations):"]
    for bed in ("bi-density", "bi-size"):
        d, se, rel, word = against_mono(stats, n, bed)
        se_text = "" if math.isnan(se) else f" ± {se:.2f}"
        lines.append(f"the {bed} bed's temperatures spread {r(bed)} per kelvin of heating (TSI / ΔT̄) against the "
                     f"mono bed's {r('mono')}: {word} (difference {d:+.2f}{se_text}, {100 * rel:+.0f} %); the "
                     f"populations' different mean temperatures hold {fmt(stats[bed]['share'], 3)} of its temperature "
                     f"variance, at MSI′ {fmt(stats[bed]['msi'], 3)}" + by_heat_text(stats, n, bed, by_heat)
                     + (";" if bed == "bi-density" else "."))
    order = sorted(BEDS, key=lambda b: -stats[b]["tsi"][0])
    tsis = ", ".join(f"{b} {stats[b]['tsi'][0]:.3f} K" for b in order)
    rises = ", ".join(f"{b} {stats[b]['rise'][0]:.3f} K" for b in BEDS)
    lines.append(f"In raw TSI the beds stand {' > '.join(order)} ({tsis}), as they heat by {rises}. A difference "
                 "is called when it exceeds twice its standard error (√(sd²/n + sd²/n)).")
    table = ["", "| bed | TSI (K) | mean rise ΔT̄ (K) | TSI / ΔT̄ | rise by heat content ΔT̄_H (K) | TSI / ΔT̄_H | "
             "σ²_between / σ² | MSI′ (first population) |",
             "|---|---|---|---|---|---|---|---|"]
    for bed in BEDS:
        s = stats[bed]
        table.append(f"| {bed} | {fmt(s['tsi'], 3)} | {fmt(s['rise'], 3)} | {fmt(s['ratio'], 2)} | {fmt(s['rise_h'], 3)} | "
                     f"{fmt(s['ratio_h'], 2)} | {fmt(s['share'], 3)} | {fmt(s['msi'], 3)} |")
    return [" ".join(lines)] + table


def by_heat_text(stats, n, bed, by_heat):
    """The same comparison per kelvin of heat content, when every bed's m c is known."""
    if not by_heat:
        return ""
    d, se, rel, word = against_mono(stats, n, bed, "ratio_h")
    se_text = "" if math.isnan(se) else f" ± {se:.2f}"
    return (f"; per kelvin of heat taken (TSI / ΔT̄_H, the rise by heat content) it spreads {fmt(stats[bed]['ratio_h'], 2)} "
            f"against the mono bed's {fmt(stats['mono']['ratio_h'], 2)}: {word} (difference {d:+.2f}{se_text}, {100 * rel:+.0f} %)")


def case_heat_capacities(specs, script):
    """{bed: {population: m c of a bead}} from --case BED|CASE.toml or BED|LOG.h5 options; a bad one
    ends the script with one line naming it."""
    heat_capacities = {}
    for spec in specs:
        bed, sep, path = spec.partition("|")
        if not sep or bed not in BEDS or not path:
            sys.exit(f"{script}: --case {spec}: expected BED|CASE.toml or BED|LOG.h5, BED one of {', '.join(BEDS)}")
        if not os.path.isfile(path):
            sys.exit(f"{script}: --case {spec}: {path}: no such file")
        heat_capacities[bed] = penetration_model.bead_heat_capacities(penetration_model.read_case(path))
    return heat_capacities


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--realization", action="append", required=True)
    ap.add_argument("--case", action="append", default=[], help="BED|CASE.toml or BED|LOG.h5: the bed's populations' m c")
    ap.add_argument("--window", type=float, default=5.0)
    a = ap.parse_args()
    if not a.window > 0:
        sys.exit(f"ensemble_answer.py: --window {a.window:g}: must be a positive time in s")
    realizations = paper_claims.bed_triples(a.realization, "--realization", "ensemble_answer.py")
    print("\n".join(answer(realizations, a.window, case_heat_capacities(a.case, "ensemble_answer.py"))))


if __name__ == "__main__":
    main()
