#!/usr/bin/env python3
"""The paper's six claims checked against tumble-analyze's index tables of the three beds.

    python3 scripts/paper_claims.py MONO.csv BI-DENSITY.csv BI-SIZE.csv [--initial 2.0] [--heat-variant NAME]

Prints a Markdown section: for each claim holds / does not hold / inconclusive, with the numbers
and the time window behind it. The tables are tumble-analyze's CSV (one log each, one row per
frame; default populations, i.e. one per species). The beds are compared on their common time
span, each table interpolated onto the frames of the shortest. Thresholds are stated in the
output; "inconclusive" means the numbers fall between them or the common span is too short
(under 5 s after the initial period).
"""
import argparse
import csv
import os
import sys
import types

import numpy as np


def read_table(path, heat_variant=None):
    """A bed's index table as columns; with heat_variant, that reading's thermal columns
    (COLUMN@NAME, tumble-analyze --heat-variant all) in place of the run's own."""
    rows = list(csv.DictReader(line for line in open(path) if not line.startswith("#")))
    if not rows:
        raise SystemExit(f"{path}: no rows (is it tumble-analyze's CSV?)")
    if heat_variant:
        suffix = "@" + heat_variant
        if not any(k.endswith(suffix) for k in rows[0]):
            raise SystemExit(f"{path}: no heat variant '{heat_variant}' (no column ending in {suffix})")
        rows = [{k: r[k + suffix] if k + suffix in r else v for k, v in r.items() if "@" not in k} for r in rows]
    else:
        rows = [{k: v for k, v in r.items() if "@" not in k} for r in rows]
    cols = {k: np.array([float(r[k]) for r in rows]) for k in rows[0] if k != "log"}
    pops = [k[len("tsi_"):-len("_k")] for k in rows[0] if k.startswith("tsi_") and k != "tsi_k"]
    return cols, pops


def bed_triples(specs, option, script):
    """Each NAME|MONO.csv|BI-DENSITY.csv|BI-SIZE.csv (a triple of the beds' index tables, as the
    ensemble and readings scripts take them) as (name, [paths]); a malformed one or a missing file
    ends the script with one line naming it, the option and the reason."""
    triples = []
    for spec in specs:
        parts = spec.split("|")
        if len(parts) != 4 or not parts[0]:
            sys.exit(f"{script}: {option} {spec}: expected NAME|MONO.csv|BI-DENSITY.csv|BI-SIZE.csv")
        for path in parts[1:]:
            if not os.path.isfile(path):
                sys.exit(f"{script}: {option} {parts[0]}: {path}: no such file")
        triples.append((parts[0], parts[1:]))
    return triples


def verdict(fraction, holds=0.9, fails=0.1):
    if fraction >= holds:
        return "holds"
    if fraction <= fails:
        return "does not hold"
    return "inconclusive"


# The claims' thresholds, each the reading of a word of the paper (docs/results.md, the claims'
# robustness: scripts/claims_robustness.py moves each over a range): "approaches" and "close",
# MSIs within 15 % of each other; a claim about the frames holds in 90 % of them and fails in 10 %;
# "significantly above", a ratio over 1.1; "near the end", the last 20 % of the span; "follows
# closely", an RMS relative difference under 10 % (failing above 30 %); "practically the mean",
# under 5 % (failing above 20 %); a gap that "grows", a trend over the span above 10 % of its mean.
THRESHOLDS = dict(close=0.15, holds=0.9, fails=0.1, significant=1.1, tail=0.2, follows=0.1, follows_fails=0.3,
                  practically=0.05, practically_fails=0.2, grows=0.1)


def pct(x):
    """A fraction as the claims' text states it (0.15: "15")."""
    return f"{100 * x:g}"


def judge(tables, initial=2.0, measures=None, thresholds=None):
    """The six claims on the three beds' tables ((columns, populations) of mono, bi-density,
    bi-size): the opening line and, per claim, (number, claim, verdict, the numbers behind it).
    With a dict as measures, each claim's deciding number goes in it as measures[number] =
    (value, what it is, +1 if a larger value is nearer the claim holding else -1). thresholds:
    any of THRESHOLDS's, in place of its value."""
    measures = {} if measures is None else measures
    th = {**THRESHOLDS, **(thresholds or {})}
    (mono, _), (bd, bd_pops), (bs, bs_pops) = tables
    if len(bd_pops) != 2 or len(bs_pops) != 2:
        raise SystemExit("bi-density and bi-size tables need two populations each (tumble-analyze's default: one per species)")
    verdicts = []
    end = min(mono["time_s"][-1], bd["time_s"][-1], bs["time_s"][-1])
    t = bd["time_s"] if bd["time_s"][-1] <= end + 1e-9 else mono["time_s"]
    t = t[(t <= end + 1e-9)]
    at = lambda table, col: np.interp(t, table["time_s"], table[col])
    late = t >= initial
    span = end - initial
    short = span < 5.0
    opening = (f"Common span t = 0 .. {end:.1f} s; the initial period left out: t < {initial:g} s"
               + (" (under 5 s remain: every claim is inconclusive for now)" if short else "") + ".")

    def claim(n, text, fraction, detail, holds=th["holds"], fails=th["fails"]):
        verdicts.append((n, text, "inconclusive" if short else verdict(fraction, holds, fails), detail))

    tsi_m, tsi_d, tsi_s = at(mono, "tsi_k"), at(bd, "tsi_k"), at(bs, "tsi_k")
    c = types.SimpleNamespace(mono=mono, bd=bd, bd_pops=bd_pops, bs=bs, bs_pops=bs_pops, t=t, at=at, late=late, initial=initial,
                              end=end, span=span, th=th, measures=measures, claim=claim, verdicts=verdicts, tsi_m=tsi_m,
                              tsi_d=tsi_d, tsi_s=tsi_s)
    claims_of_the_spread(c)
    claims_of_the_populations(c)
    return opening, verdicts


def claims_of_the_spread(c):
    """Claims 1-3 (judge's): which bed spreads most, and how the spread follows the MSIs."""
    (bd, bd_pops, bs, bs_pops, t, at, late, initial, end, th, measures, claim, verdicts, tsi_m, tsi_d, tsi_s) = (
        c.bd, c.bd_pops, c.bs, c.bs_pops, c.t, c.at, c.late, c.initial, c.end, c.th, c.measures, c.claim, c.verdicts,
        c.tsi_m, c.tsi_d, c.tsi_s)
    # 1. TSI largest for the bi-density bed, except for a very short initial period.
    f1 = float(np.mean(((tsi_d > tsi_m) & (tsi_d > tsi_s))[late])) if late.any() else 0.0
    measures[1] = (f1, f"the fraction of frames with the bi-density TSI above both others (holds at {th['holds']:g})", +1)
    claim(1, "Except for a very short initial period, TSI is largest for the bi-density bed", f1,
          f"Bi-density TSI above both others in {100 * f1:.0f} % of the frames with t ≥ {initial:g} s "
          f"(holds ≥ {pct(th['holds'])} %, does not hold ≤ {pct(th['fails'])} %); at t = {end:.3f} s (each bed interpolated to it): mono {tsi_m[-1]:.3f} K, "
          f"bi-density {tsi_d[-1]:.3f} K, bi-size {tsi_s[-1]:.3f} K.")

    # 2. Once the bi-size MSI approaches the bi-density MSI, the bi-size TSI falls below the mono TSI.
    msi_d, msi_s = at(bd, f"msi_{bd_pops[0]}"), at(bs, f"msi_{bs_pops[0]}")
    close = np.abs(msi_s - msi_d) <= th["close"] * np.maximum(msi_d, 1e-12)
    if close[late].any():
        t_star = float(t[late][np.argmax(close[late])])
        after = t >= t_star
        f2 = float(np.mean((tsi_s < tsi_m)[after]))
        measures[2] = (f2, f"the fraction of frames, once the MSIs are close, with the bi-size TSI below the mono TSI (holds at {th['holds']:g})", +1)
        claim(2, "Once the bi-size MSI approaches the bi-density MSI, the bi-size TSI falls below the mono TSI", f2,
              f"The MSIs first come within {pct(th['close'])} % of each other at t = {t_star:.1f} s; after that the bi-size TSI is below "
              f"the mono TSI in {100 * f2:.0f} % of the frames (holds ≥ {pct(th['holds'])} %, does not hold ≤ {pct(th['fails'])} %).")
    else:
        verdicts.append((2, "Once the bi-size MSI approaches the bi-density MSI, the bi-size TSI falls below the mono TSI",
                         "inconclusive", f"The two MSIs never come within {pct(th['close'])} % of each other after {initial:g} s "
                         f"(at {end:.3f} s: bi-size {msi_s[-1]:.3f}, bi-density {msi_d[-1]:.3f})."))

    # 3. Near the end, bi-density TSI significantly above bi-size TSI while their MSIs are close.
    tail = t >= end - th["tail"] * end
    msi_close = float(np.mean(close[tail]))
    ratio = float(np.mean(tsi_d[tail] / np.maximum(tsi_s[tail], 1e-12)))
    f3 = msi_close if ratio > th["significant"] else 0.0
    measures[3] = (ratio, f"the TSI ratio bi-density / bi-size near the end (significant above {th['significant']:g}, with the MSIs close)", +1)
    claim(3, "Near the end the bi-density TSI is significantly above the bi-size TSI while their MSIs are close", f3,
          f"Over the last {pct(th['tail'])} % of the span (t ≥ {end - th['tail'] * end:.1f} s): MSIs within {pct(th['close'])} % in "
          f"{100 * msi_close:.0f} % of the frames, TSI bi-density / bi-size = {ratio:.2f} (significant: above {th['significant']:g}).")


def claims_of_the_populations(c):
    """Claims 4-6 (judge's): the populations' TSI′ against TSI, and the bi-size bed's mean temperature."""
    (mono, bd, bd_pops, bs, bs_pops, t, at, late, initial, end, span, th, measures, claim, tsi_d, tsi_s) = (
        c.mono, c.bd, c.bd_pops, c.bs, c.bs_pops, c.t, c.at, c.late, c.initial, c.end, c.span, c.th, c.measures, c.claim,
        c.tsi_d, c.tsi_s)
    # 4. Bi-size: the small beads' TSI' follows the overall TSI closely.
    # The small beads: the more numerous population (Table 1: 27 905 small against 8 183 large).
    small = bs_pops[0] if float(bs[f"count_{bs_pops[0]}"][0]) > float(bs[f"count_{bs_pops[1]}"][0]) else bs_pops[1]
    tsi_small = at(bs, f"tsi_{small}_k")
    rel4 = float(np.sqrt(np.mean(((tsi_small - tsi_s) / np.maximum(tsi_s, 1e-12))[late] ** 2))) if late.any() else 1.0
    measures[4] = (rel4, f"the RMS relative difference of the small beads' TSI′ from TSI (holds under {th['follows']:g})", -1)
    claim(4, "In the bi-size bed, the small beads' TSI′ follows the overall TSI closely",
          1.0 if rel4 < th["follows"] else 0.0 if rel4 > th["follows_fails"] else 0.5,
          f"RMS relative difference of TSI′ ({small}) from TSI over t ≥ {initial:g} s: {100 * rel4:.1f} % "
          f"(holds under {pct(th['follows'])} %, does not hold above {pct(th['follows_fails'])} %).")

    # 5. Bi-density: the overall TSI is practically the mean of the two TSI'.
    mean_pop = 0.5 * (at(bd, f"tsi_{bd_pops[0]}_k") + at(bd, f"tsi_{bd_pops[1]}_k"))
    rel5 = float(np.sqrt(np.mean(((mean_pop - tsi_d) / np.maximum(tsi_d, 1e-12))[late] ** 2))) if late.any() else 1.0
    measures[5] = (rel5, f"the RMS relative difference of the mean TSI′ from TSI (holds under {th['practically']:g})", -1)
    claim(5, "In the bi-density bed, the overall TSI is practically the mean of the two TSI′",
          1.0 if rel5 < th["practically"] else 0.0 if rel5 > th["practically_fails"] else 0.5,
          f"RMS relative difference of the mean TSI′ from TSI over t ≥ {initial:g} s: {100 * rel5:.1f} % "
          f"(holds under {pct(th['practically'])} %, does not hold above {pct(th['practically_fails'])} %).")

    # 6. The bi-size mean temperature rises fastest, and the gap grows with time.
    tm_m, tm_d, tm_s = at(mono, "t_mean_c"), at(bd, "t_mean_c"), at(bs, "t_mean_c")
    gap = tm_s - np.maximum(tm_m, tm_d)
    f6 = float(np.mean((gap > 0)[late])) if late.any() else 0.0
    # The gap grows: its least-squares trend over t >= initial is positive (noise of single frames
    # aside), by more than 10 % of its mean over the span.
    gap_start = float(gap[late][0]) if late.any() else float(gap[0])
    slope = float(np.polyfit(t[late], gap[late], 1)[0]) if late.sum() > 2 else 0.0
    grows = slope * span > th["grows"] * abs(float(np.mean(gap[late]))) if late.any() else False
    measures[6] = (f6 if grows else 0.0, f"the fraction of frames with the bi-size bed the warmest, 0 if the gap does not grow (holds at {th['holds']:g})", +1)
    claim(6, "The bi-size bed's mean temperature rises fastest, and the gap grows with time", f6 if grows else 0.0,
          f"Bi-size mean temperature above both others in {100 * f6:.0f} % of the frames with t ≥ {initial:g} s; the gap to "
          f"the next bed is {gap_start * 1e3:.1f} mK at {initial:g} s and {gap[-1] * 1e3:.1f} mK at {end:.3f} s, its trend "
          f"{slope * 1e3:+.2f} mK/s ({'growing' if grows else 'not growing'}: growing when the trend over the span exceeds "
          f"{pct(th['grows'])} % of the mean gap).")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("mono")
    ap.add_argument("bi_density")
    ap.add_argument("bi_size")
    ap.add_argument("--initial", type=float, default=2.0, help="the 'very short initial period' left out, s")
    ap.add_argument("--heat-variant", help="judge this heat variant's reading (the tables' COLUMN@NAME columns)")
    a = ap.parse_args()
    opening, verdicts = judge([read_table(p, a.heat_variant) for p in (a.mono, a.bi_density, a.bi_size)], a.initial)
    print("\n".join([opening, ""] + [f"{n}. **{text}** — {v}. {detail}" for n, text, v, detail in verdicts]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
