#!/usr/bin/env python3
"""What the segregation's link to the beads' thermal materials does to the bi-density bed's thermal
spread (issue 46): the same trajectories with the link cut, at chosen times.

    python3 scripts/counterfactual_effect.py [--window 5] [--at T ...] --counterfactual VARIANT [--counterfactual ...]
        --realization NAME|INDICES.csv[|POSITION-RESPONSE.csv] ...

Each realization is the bi-density bed's tumble-analyze index table with every reading's columns
(--heat-variant all), and optionally its --position-response table. The heat never acts back on
the mechanics, so a heat variant that deals the thermal materials to the beads at random
(heat.thermal_identity = "shuffled") is the same bed, bead for bead and step for step, with the
materials in their numbers but no longer where the segregation put them: own − shuffled is what
the segregation's link adds to the spread, paired within each realization (one trajectory).
Over the frames with T − window <= t <= T (their own times are stated), per realization and
counterfactual: TSI (paper eq. 7), ΔT̄ (the count mean's rise from the first frame; in this bed of
one bead size it is the volume mean too) and TSI / ΔT̄; the difference own − counterfactual, its
mean over the realizations, the sample sd and SE = sd / √n. The first --counterfactual is the one
judged: "enhances" ("reduces") when the TSI difference exceeds twice its SE and every deal of the
materials (each --counterfactual whose name starts with the first's) gives it the same sign,
otherwise "not resolved". The others (e.g. the bed thermally all one material) are set beside it.
With the position-response tables: the populations' difference of mean temperature split into where
they sit and how they respond in place, under the own reading and the first counterfactual.
Prints Markdown: a paragraph, then the table.
"""
import argparse
import csv
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ensemble_answer  # noqa: E402  (a window's TSI, ΔT̄ and TSI / ΔT̄)
import ensemble_claims  # noqa: E402  (the readings a table carries)
import paper_claims  # noqa: E402  (an index table under one reading)

SCRIPT = "counterfactual_effect.py"
MEASURES = (("tsi", "TSI (K)", 4), ("rise", "ΔT̄ (K)", 4), ("ratio", "TSI / ΔT̄", 3))


def fail(message):
    sys.exit(f"{SCRIPT}: {message}")


def window_mask(t, end, window, what):
    m = (t >= end - window - 1e-9) & (t <= end + 1e-9)
    if not m.any():
        fail(f"{what}: no frame between t = {end - window:g} and {end:g} s")
    return m


def reaches(t, end, what):
    """A table must reach the window's end: its last frame within one frame interval of it."""
    step = float(np.median(np.diff(t))) if len(t) > 1 else 0.0
    if t[-1] < end - 1.01 * step - 1e-9:
        fail(f"--at {end:g}: {what} ends at t = {t[-1]:g} s")


def measures(cols, end, window):
    """TSI, ΔT̄ and TSI / ΔT̄ of one reading's columns over the window (ensemble_answer's)."""
    w = ensemble_answer.window_measures(cols, [], end - window, end)
    return {k: w[k] for k in ("tsi", "rise", "ratio")}


def stats(values):
    v = np.array(values, dtype=float)
    n = len(v)
    sd = float(v.std(ddof=1)) if n > 1 else math.nan
    return float(v.mean()), sd, sd / math.sqrt(n) if n > 1 else math.nan


def fmt(x, digits, sign=False):
    return "–" if math.isnan(x) else f"{x:{'+' if sign else ''}.{digits}f}"


def verdict(d, se, same_sign):
    if math.isnan(se):
        return "not resolved (one realization)"
    if d > 2 * se and same_sign:
        return "own higher"
    if d < -2 * se and same_sign:
        return "own lower"
    return "not resolved"


def read_split(path):
    rows = list(csv.DictReader(line for line in open(path) if not line.startswith("#")))
    if not rows or "time_s" not in rows[0]:
        fail(f"{path}: no rows (is it tumble-analyze --position-response's CSV?)")
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def split_pair(cols, path):
    pairs = [n[len("dt_"):-len("_k")] for n in cols if n.startswith("dt_") and "@" not in n]
    if not pairs:
        fail(f"{path}: no populations' difference (dt_A_B_k): is it a bi-bed's --position-response table?")
    return pairs[0]


def effect_at(end, window, realizations, counterfactuals):
    """{counterfactual: {measure: ([own − it per realization], [own], [it])}}, and the frames' span."""
    out = {cf: {k: ([], [], []) for k, _, _ in MEASURES} for cf in counterfactuals}
    span = None
    for name, tables in realizations:
        own_cols, _ = tables[""]
        t = own_cols["time_s"]
        reaches(t, end, f"the table of {name}")
        m = window_mask(t, end, window, f"the table of {name}")
        span = (float(t[m][0]), float(t[m][-1])) if span is None else (min(span[0], t[m][0]), max(span[1], t[m][-1]))
        own = measures(own_cols, end, window)
        for cf in counterfactuals:
            it = measures(tables[cf][0], end, window)
            for k, _, _ in MEASURES:
                out[cf][k][0].append(own[k] - it[k]), out[cf][k][1].append(own[k]), out[cf][k][2].append(it[k])
    return out, span


def split_rows(end, window, splits, judged):
    """The own reading's and the judged counterfactual's position and response parts of T̄_A − T̄_B."""
    rows = []
    pair = split_pair(splits[0][1], splits[0][0])
    for reading in ("", judged):
        for part, words in (("position", "where they sit"), ("response", "how they respond")):
            column = f"{part}_{pair}_k" + (f"@{reading}" if reading else "")
            values = []
            for path, cols in splits:
                if column not in cols:
                    fail(f"{path}: no column {column}")
                reaches(cols["time_s"], end, path)
                values.append(float(np.mean(cols[column][window_mask(cols["time_s"], end, window, path)])))
            mean, sd, se = stats(values)
            a, b = pair.split("_", 1)
            rows.append(f"| {end:g} | {words}: {part} part of T̄_{a} − T̄_{b} (K), {reading or 'own'} | "
                        f"{fmt(mean, 4, True)} ± {fmt(se, 4)} (sd {fmt(sd, 4)}) | – | – | – |")
    return rows


def answer(ends, window, realizations, counterfactuals, splits):
    judged = counterfactuals[0]
    deals = [cf for cf in counterfactuals if cf.startswith(judged)]
    n = len(realizations)
    table = ["| t (s) | measure, own against | own − it ± SE (sd) | own | it | verdict |", "|---|---|---|---|---|---|"]
    sentences = []
    for end in ends:
        per, span = effect_at(end, window, realizations, counterfactuals)
        for cf in counterfactuals:
            for key, label, digits in MEASURES:
                diffs, own, it = per[cf][key]
                d, sd, se = stats(diffs)
                signs = {np.sign(stats(per[c][key][0])[0]) for c in deals} if cf in deals else {np.sign(d)}
                word = verdict(d, se, len(signs) == 1)
                table.append(f"| {end:g} | {label}, {cf} | {fmt(d, digits + 1, True)} ± {fmt(se, digits + 1)} "
                             f"(sd {fmt(sd, digits + 1)}) | {fmt(stats(own)[0], digits)} | {fmt(stats(it)[0], digits)} | {word} |")
        if splits:
            table += split_rows(end, window, splits, judged)
        d, sd, se = stats(per[judged]["tsi"][0])
        it = stats(per[judged]["tsi"][2])[0]
        rd, _, rse = stats(per[judged]["ratio"][0])
        word = verdict(d, se, len({np.sign(stats(per[c]["tsi"][0])[0]) for c in deals}) == 1)
        effect = {"own higher": "enhances", "own lower": "reduces"}.get(word, "does not resolvably change")
        deal_gap = max((abs(a - b) for c in deals for a, b in zip(per[c]["tsi"][2], per[judged]["tsi"][2])), default=0.0)
        sentences.append(
            f"Over t = {span[0]:.3f}–{span[1]:.3f} s the segregation {effect} the bed's thermal spread: TSI "
            f"{fmt(d, 4, True)} ± {fmt(se, 4)} K own − {judged} ({fmt(100 * d / it, 1, True)} % of the {judged} bed's "
            f"{it:.4f} K), per kelvin of the count mean's rise {fmt(rd, 3, True)} ± {fmt(rse, 3)}"
            + (f"; the {len(deals)} deals of the materials differ by at most {deal_gap:.4f} K in TSI" if len(deals) > 1 else "")
            + ".")
    head = (f"**The counterfactual: the bi-density bed with the segregation's link to its thermal materials cut.** "
            f"{n} realization{'s' if n != 1 else ''} (paired: own and counterfactual on one trajectory, SE = sd / √n), "
            f"the frames of the last {window:g} s before each time; {judged}: {', '.join(deals)} deal the thermal "
            f"materials to the beads at random, keeping their numbers. " + " ".join(sentences))
    return [head, ""] + table


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--realization", action="append", required=True, help="NAME|INDICES.csv[|POSITION-RESPONSE.csv]")
    ap.add_argument("--counterfactual", action="append", required=True, help="a heat variant the tables carry")
    ap.add_argument("--at", type=float, action="append", default=[], help="a window's end, s (default: the tables' end)")
    ap.add_argument("--window", type=float, default=5.0)
    a = ap.parse_args()
    if not (a.window > 0 and math.isfinite(a.window)):
        fail(f"--window {a.window:g}: must be a positive time in s")
    for end in a.at:
        if not (math.isfinite(end) and end > a.window):
            fail(f"--at {end:g}: must be a time in s past the window's {a.window:g} s")
    realizations, splits = [], []
    for spec in a.realization:
        parts = spec.split("|")
        if len(parts) not in (2, 3) or not all(parts):
            fail(f"--realization {spec}: expected NAME|INDICES.csv[|POSITION-RESPONSE.csv]")
        for path in parts[1:]:
            if not os.path.isfile(path):
                fail(f"--realization {parts[0]}: {path}: no such file")
        carried = ensemble_claims.variants_of(parts[1])
        for cf in a.counterfactual:
            if cf not in carried:
                fail(f"--counterfactual {cf}: the table of {parts[0]} ({parts[1]}) carries no such heat variant")
        tables = {r: paper_claims.read_table(parts[1], r or None) for r in ["", *a.counterfactual]}
        realizations.append((parts[0], tables))
        if len(parts) == 3:
            splits.append((parts[2], read_split(parts[2])))
    if splits and len(splits) != len(realizations):
        fail("--realization: give a position-response table for every realization or for none")
    ends = a.at or [min(float(t[""][0]["time_s"][-1]) for _, t in realizations)]
    print("\n".join(answer(ends, a.window, realizations, a.counterfactual, splits)))


if __name__ == "__main__":
    main()
