#!/usr/bin/env python3
"""The paper's question under every normalisation (issue 46): does each bi-dispersed bed's thermal
spread exceed the mono bed's, and does the answer hold however the spread is normalised?

    python3 scripts/normalised_answer.py [--window 5] [--until T] --realization NAME|MONO.csv|BI-DENSITY.csv|BI-SIZE.csv ...
        [--case BED|CASE.toml|LOG.h5 ...] [--counterfactual VARIANT] [--split NAME|BI-DENSITY.csv|BI-SIZE.csv ...]

Each realization is a triple of tumble-analyze index tables with every reading's columns
(--heat-variant all). Over the frames of the last --window seconds of the tables' common span
(with --until T, of the tables cut at t <= T; the frames' own times are stated), per bed, realization and reading:
- raw: TSI, the spread of the beads' temperatures (paper eq. 7), at equal time;
- per kelvin at equal time: TSI / ΔT̄, ΔT̄ the count mean's rise from the first frame;
- per kelvin at equal mean rise: the bi-bed's TSI / ΔT̄ against the mono bed's at the time its
  ΔT̄ reached the bi-bed's (interpolated linearly in the mono bed's own table, same reading and
  realization), so that beds heating at different rates are compared at one state of heating;
- per kelvin of heat taken: TSI / ΔT̄_H, the rise by heat content (the populations' means weighted
  by count and m c; needs --case for each bed).
Each normalisation gives the difference bi-bed − mono of the mean over the realizations, with
their sample sd and the standard error √(sd_b²/n + sd_m²/n), and the range of that difference over
the thermal readings the tables carry (the run's own and each variant's). The verdict: enhanced
(reduced) when the difference exceeds twice its standard error and every reading's difference has
its sign; otherwise not resolved (within 2 SE, or the readings' range straddling zero).

--counterfactual VARIANT (a variant the bi-density tables carry, e.g. shuffled): the same
trajectories with the beads' thermal materials dealt at random; own − VARIANT of TSI and of ΔT̄ at
equal time per realization (paired: one trajectory), mean ± sd and SE = sd / √n: what the
segregation's link to the materials adds to the spread.

--split NAME|BI-DENSITY.csv|BI-SIZE.csv (tumble-analyze --position-response tables of a
realization's bi-beds, every reading's columns): the first two populations' difference of mean
temperature over the same window split into where they sit (position) and how they respond in
place (response), mean ± SE over the realizations and the range over the readings. Prints
Markdown: a paragraph, the table.
"""
import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ensemble_answer  # noqa: E402  (the window's measures, the --case options' m c)
import ensemble_claims  # noqa: E402  (the readings a table carries)
import paper_claims  # noqa: E402

BEDS = ("mono", "bi-density", "bi-size")
NORMALISATIONS = (("raw", "TSI at equal time (K)"), ("ratio", "TSI / ΔT̄ at equal time"),
                  ("rise", "TSI / ΔT̄ at equal mean rise"), ("heat", "TSI / ΔT̄_H at equal time"))


def rise_series(cols):
    return cols["t_mean_c"] - cols["t_mean_c"][0]


def window_of(cols, t0, t1):
    t = cols["time_s"]
    m = (t >= t0 - 1e-9) & (t <= t1 + 1e-9)
    if not m.any():
        raise SystemExit(f"normalised_answer.py: no frame between t = {t0:g} and {t1:g} s")
    return m


def measures(cols, pops, t0, t1, heat_capacity=None):
    """A bed's window means (ensemble_answer.window_measures): TSI, ΔT̄, TSI / ΔT̄, and by heat
    content when its m c is known."""
    w = ensemble_answer.window_measures(cols, pops, t0, t1, heat_capacity)
    return {"raw": w["tsi"], "dT": w["rise"], "ratio": w["ratio"], "heat": w["ratio_h"]}


def mono_at_rise(cols, rise):
    """The mono bed's TSI / ΔT̄ when its ΔT̄ reached `rise` (linear between its frames; NaN when it
    never did or the rise is not positive)."""
    r = rise_series(cols)
    if not rise > 0 or r[-1] < rise:
        return math.nan
    k = int(np.argmax(r >= rise))
    if k == 0:
        return math.nan
    f = (rise - r[k - 1]) / (r[k] - r[k - 1])
    tsi = cols["tsi_k"][k - 1] + f * (cols["tsi_k"][k] - cols["tsi_k"][k - 1])
    return float(tsi / rise)


def stats(values):
    v = np.array(values, dtype=float)
    return float(v.mean()), float(v.std(ddof=1)) if len(v) > 1 else math.nan


def differences(tables, readings, window, heat_capacities):
    """{reading: {bed: {normalisation: ([bi values], [mono values])}}} over the realizations, and
    the window's first and last frame times."""
    end = min(cols["time_s"][-1] for beds in tables.values() for cols, _ in beds[""])
    out, span = {}, None
    for reading in readings:
        per = {bed: {k: ([], []) for k, _ in NORMALISATIONS} for bed in BEDS[1:]}
        for name in tables:
            beds = tables[name][reading]
            (mono_cols, mono_pops) = beds[0]
            frames = [c["time_s"][window_of(c, end - window, end)] for c, _ in beds]
            first, last = min(float(f[0]) for f in frames), max(float(f[-1]) for f in frames)
            span = (first, last) if span is None else (min(span[0], first), max(span[1], last))
            mono = measures(mono_cols, mono_pops, end - window, end, heat_capacities.get("mono"))
            for bed, (cols, pops) in zip(BEDS[1:], beds[1:]):
                bi = measures(cols, pops, end - window, end, heat_capacities.get(bed))
                for k in ("raw", "ratio", "heat"):
                    per[bed][k][0].append(bi[k]), per[bed][k][1].append(mono[k])
                per[bed]["rise"][0].append(bi["ratio"]), per[bed]["rise"][1].append(mono_at_rise(mono_cols, bi["dT"]))
        out[reading] = per
    return out, span


def verdict(d, se, lo, hi):
    if math.isnan(d) or math.isnan(se):
        return "not resolved (one realization)" if math.isnan(se) and not math.isnan(d) else "–"
    if abs(d) <= 1e-12:  # rounding's size: no difference to call
        return "not resolved"
    if d > 2 * se and lo > 0:
        return "enhanced"
    if d < -2 * se and hi < 0:
        return "reduced"
    return "not resolved"


def counterfactual_rows(tables, variant, window):
    """Own − variant of TSI and ΔT̄ at equal time in the bi-density bed, per realization (paired)."""
    d_tsi, d_rise, d_ratio = [], [], []
    for name in tables:
        cols, pops = tables[name][""][1]
        alt, _ = tables[name][variant][1]
        end = min(c["time_s"][-1] for c, _ in tables[name][""])
        own, it = measures(cols, pops, end - window, end), measures(alt, pops, end - window, end)
        d_tsi.append(own["raw"] - it["raw"])
        d_rise.append(own["dT"] - it["dT"])
        d_ratio.append(own["ratio"] - it["ratio"])
    n = len(d_tsi)
    rows = []
    for what, v in (("TSI own − " + variant + " (K)", d_tsi), ("ΔT̄ own − " + variant + " (K)", d_rise),
                    ("TSI / ΔT̄ own − " + variant, d_ratio)):
        mean, sd = stats(v)
        se = sd / math.sqrt(n) if n > 1 else math.nan
        rows.append(f"| bi-density | counterfactual: {what} | – | – | {mean:+.4f} ± {se:.4f} (sd {sd:.4f}) | – | "
                    f"{verdict(mean, se, mean, mean)} |")
    return rows, stats(d_tsi), n


def split_rows(splits, window, until=None):
    """Each bi-bed's position and response parts of its populations' difference over the window."""
    rows = []
    for k, bed in ((0, "bi-density"), (1, "bi-size")):
        tables = [cut(read_columns(paths[k]), until) for _, paths in splits]
        end = min(c["time_s"][-1] for c, _ in tables)
        pair = next(n[len("dt_"):-len("_k")] for n in tables[0][0] if n.startswith("dt_") and "@" not in n)
        readings = [""] + sorted({n.split("@", 1)[1] for n in tables[0][0] if "@" in n})
        for part in ("position", "response"):
            def mean_of(cols, reading):
                m = window_of(cols, end - window, end)
                return float(np.mean(cols[f"{part}_{pair}_k" + (f"@{reading}" if reading else "")][m]))
            own = [mean_of(c, "") for c, _ in tables]
            mean, sd = stats(own)
            se = sd / math.sqrt(len(own)) if len(own) > 1 else math.nan
            by_reading = [stats([mean_of(c, r) for c, _ in tables])[0] for r in readings]
            rows.append(f"| {bed} | {'where they sit' if part == 'position' else 'how they respond'}: {part} part of "
                        f"T̄_{pair.replace('_', ' − T̄_', 1)} (K) | – | – | {mean:+.4f} ± {fmt(se, 4)} (sd {fmt(sd, 4)}) | "
                        f"{min(by_reading):+.4f} to {max(by_reading):+.4f} ({len(readings)} readings) | – |")
    return rows


def read_columns(path):
    """A --position-response table as columns (every column, readings' included), and nothing else."""
    import csv
    rows = list(csv.DictReader(line for line in open(path) if not line.startswith("#")))
    if not rows:
        raise SystemExit(f"normalised_answer.py: {path}: no rows (is it tumble-analyze --position-response's CSV?)")
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}, None


def fmt(x, digits):
    return "–" if math.isnan(x) else f"{x:.{digits}f}"


def cut(table, until):
    """A (columns, populations) table cut to its frames with t <= until (None: as it is)."""
    if table is None or until is None:
        return table
    cols, pops = table
    m = cols["time_s"] <= until + 1e-9
    return {k: v[m] for k, v in cols.items()}, pops


def answer(realizations, window, heat_capacities, counterfactual=None, splits=None, until=None):
    tables = dict(realizations)
    # The readings every table carries (their order changes no number: each is one more value).
    readings = sorted(set.intersection(*[ensemble_claims.variants_of(p) for paths in tables.values() for p in paths]))
    wanted = [""] + [r for r in readings if r != counterfactual]
    loaded = {name: {r: [paper_claims.read_table(p, r or None) for p in paths] for r in wanted} for name, paths in tables.items()}
    if counterfactual:  # the bi-density bed's alone carries it
        for name, paths in tables.items():
            loaded[name][counterfactual] = [None, paper_claims.read_table(paths[1], counterfactual), None]
    loaded = {name: {r: [cut(t, until) for t in beds] for r, beds in by.items()} for name, by in loaded.items()}
    per, span = differences(loaded, wanted, window, heat_capacities)
    n = len(realizations)
    table = ["| bed | normalisation | bi-bed | mono | bi − mono ± SE (sd) | the readings' range of bi − mono | verdict |",
             "|---|---|---|---|---|---|---|"]
    verdicts = {}
    for bed in BEDS[1:]:
        for key, label in NORMALISATIONS:
            bi, mono = per[""][bed][key]
            (mb, sb), (mm, sm) = stats(bi), stats(mono)
            d = mb - mm
            se = math.sqrt(sb * sb / n + sm * sm / n) if n > 1 else math.nan
            by_reading = [stats(per[r][bed][key][0])[0] - stats(per[r][bed][key][1])[0] for r in wanted]
            by_reading = [x for x in by_reading if not math.isnan(x)]
            lo, hi = (min(by_reading), max(by_reading)) if by_reading else (math.nan, math.nan)
            word = verdict(d, se, lo, hi)
            verdicts[(bed, key)] = word
            digits = 3 if key == "raw" else 2
            d_text = "–" if math.isnan(d) else f"{d:+.{digits + 1}f}"
            table.append(f"| {bed} | {label} | {fmt(mb, 3)} | {fmt(mm, 3)} | {d_text} ± {fmt(se, digits + 1)} "
                         f"(sd {fmt(sb, digits + 1)}, {fmt(sm, digits + 1)}) | {fmt(lo, digits + 1)} to {fmt(hi, digits + 1)} "
                         f"({len(by_reading)} readings) | {word} |")
    cf_text = ""
    if counterfactual:
        rows, (d_cf, sd_cf), n_cf = counterfactual_rows(loaded, counterfactual, window)
        table += rows
        cf_text = (f" On the same trajectories with the beads' thermal materials dealt at random ({counterfactual}), the "
                   f"bi-density bed's TSI is {abs(d_cf):.4f} K {'higher' if d_cf > 0 else 'lower'} with its own identities "
                   f"(sd {sd_cf:.4f} K over {n_cf} realizations).")
    if splits:
        table += split_rows(splits, window, until)
    agree = {bed: sorted({verdicts[(bed, k)] for k, _ in NORMALISATIONS if verdicts[(bed, k)] != "–"}) for bed in BEDS[1:]}
    words = "; ".join(f"{bed}: " + ", ".join(f"{label} {verdicts[(bed, k)]}" for k, label in NORMALISATIONS) for bed in BEDS[1:])
    lines = [f"**The answer under every normalisation.** {n} realization{'s' if n != 1 else ''} of each bed, the frames of "
             f"t = {span[0]:.3f}–{span[1]:.3f} s, {len(wanted)} thermal readings (the run's own and {len(wanted) - 1} variants). "
             f"Verdicts: {words}." + "".join(f" The {bed} bed's normalisations " + ("agree." if len(agree[bed]) == 1 else "disagree.")
                                              for bed in BEDS[1:]) + cf_text, ""]
    return lines + table


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--realization", action="append", required=True)
    ap.add_argument("--case", action="append", default=[], help="BED|CASE.toml or BED|LOG.h5: the bed's populations' m c")
    ap.add_argument("--window", type=float, default=5.0)
    ap.add_argument("--until", type=float, default=None, help="the tables cut at this time, s (the window ends there)")
    ap.add_argument("--counterfactual", default=None, help="a heat variant of the bi-density tables (e.g. shuffled)")
    ap.add_argument("--split", action="append", default=[], help="NAME|BI-DENSITY.csv|BI-SIZE.csv: --position-response tables")
    a = ap.parse_args()
    if not (a.window > 0 and math.isfinite(a.window)):
        sys.exit(f"normalised_answer.py: --window {a.window:g}: must be a positive time in s")
    if a.until is not None and not (math.isfinite(a.until) and a.until > a.window):
        sys.exit(f"normalised_answer.py: --until {a.until:g}: must be a time in s past the window's {a.window:g} s")
    realizations = paper_claims.bed_triples(a.realization, "--realization", "normalised_answer.py")
    if a.counterfactual:
        for name, paths in realizations:
            if a.counterfactual not in ensemble_claims.variants_of(paths[1]):
                sys.exit(f"normalised_answer.py: --counterfactual {a.counterfactual}: the bi-density table of {name} "
                         f"({paths[1]}) carries no such heat variant")
    heat_capacities = ensemble_answer.case_heat_capacities(a.case, "normalised_answer.py")
    splits = []
    for spec in a.split:
        parts = spec.split("|")
        if len(parts) != 3 or not all(parts):
            sys.exit(f"normalised_answer.py: --split {spec}: expected NAME|BI-DENSITY.csv|BI-SIZE.csv")
        for path in parts[1:]:
            if not os.path.isfile(path):
                sys.exit(f"normalised_answer.py: --split {parts[0]}: {path}: no such file")
        splits.append((parts[0], parts[1:]))
    print("\n".join(answer(realizations, a.window, heat_capacities, a.counterfactual, splits, a.until)))


if __name__ == "__main__":
    main()
