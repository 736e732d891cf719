#!/usr/bin/env python3
"""How robust the paper's claims are (issue 46): each claim judged (scripts/paper_claims.py) over a
stated range of each of its thresholds, over MSI′ smoothed in time, and with the beds lined up by
time (the claims' own: each table interpolated onto one time axis) and by frame (row k of every
table taken as one instant), per realization. A claim is robust in a realization where its verdict
is the same over the whole of every range; the table says which way it turns where it is not.

    python3 scripts/claims_robustness.py [--initial 2] --realization NAME|MONO.csv|BI-DENSITY.csv|BI-SIZE.csv ...

Prints Markdown: a line per threshold on why its nominal value reads the paper's word, then one
table, a row per claim and choice.
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import paper_claims  # noqa: E402

# Each threshold: the claims it decides, the range tried, and why its nominal value reads the word.
RANGES = {
    "close": ((2, 3), (0.05, 0.10, 0.15, 0.20, 0.25),
              "\"approaches\", \"close\": the MSIs within 15 % of each other, three times the 5 % by which one realization's MSI′ "
              "differs from another's (±0.01 on 0.2), so that two beds within it cannot be told apart by a realization's chance"),
    "holds": ((1, 2, 6), (0.80, 0.85, 0.90, 0.95),
              "a statement about the frames \"holds\" in 90 % of them: one frame in ten may go the other way (a frame's jitter), "
              "not one in two"),
    "significant": ((3,), (1.05, 1.10, 1.15, 1.20),
                    "\"significantly above\": a ratio over 1.1, ten times the realizations' 1 % spread of TSI"),
    "tail": ((3,), (0.10, 0.20, 0.30), "\"near the end\": the last fifth of the span"),
    "follows": ((4,), (0.05, 0.10, 0.15, 0.20),
                "\"follows closely\": an RMS relative difference under 10 %"),
    "practically": ((5,), (0.02, 0.05, 0.10),
                    "\"practically the mean\": under 5 %, twice as strict as \"closely\""),
    "grows": ((6,), (0.05, 0.10, 0.20),
              "a gap that \"grows\": its trend over the span more than 10 % of its mean (a constant gap does not grow)"),
}
SMOOTHING_S = (0.0, 0.5, 1.0, 2.0)


def smoothed(table, seconds):
    """The table with each msi_ column a centred moving mean over `seconds` of frames."""
    cols, pops = table
    if seconds <= 0:
        return table
    t = cols["time_s"]
    step = float(np.median(np.diff(t))) if len(t) > 1 else 1.0
    half = max(0, int(round(seconds / step / 2)))
    out = dict(cols)
    for k, v in cols.items():
        if k.startswith("msi_") and not k.startswith("msi_floor_"):
            padded = np.concatenate([np.full(half, v[0]), v, np.full(half, v[-1])])
            kernel = np.ones(2 * half + 1) / (2 * half + 1)
            out[k] = np.convolve(padded, kernel, mode="valid")
    return out, pops


def by_frame(tables):
    """The three tables cut to their common rows, each row k at the first table's time of row k."""
    n = min(len(c["time_s"]) for c, _ in tables)
    t = tables[0][0]["time_s"][:n]
    return [({k: (t if k == "time_s" else v[:n]) for k, v in cols.items()}, pops) for cols, pops in tables]


def verdicts_of(tables, initial, **choices):
    thresholds = {k: v for k, v in choices.items() if k in paper_claims.THRESHOLDS}
    if choices.get("smooth"):
        tables = [smoothed(t, choices["smooth"]) for t in tables]
    if choices.get("frames"):
        tables = by_frame(tables)
    _, verdicts = paper_claims.judge(tables, initial, thresholds=thresholds)
    return {n: v for n, _, v, _ in verdicts}


def row(claim, label, values, per_realization, nominal_index):
    """One table row: the verdict at the nominal choice and the verdicts over the range, per
    realization; robust where they are all one."""
    at_nominal, over, robust = [], [], 0
    for name, verdicts in per_realization:
        seen = [v[claim] for v in verdicts]
        at_nominal.append(f"{name} {seen[nominal_index]}")
        turns = [f"{values[i]} {s}" for i, s in enumerate(seen) if s != seen[nominal_index]]
        over.append(f"{name}: " + ("the same" if not turns else "; ".join(turns)))
        robust += not turns
    return (f"| {claim} | {label} | {', '.join(str(v) for v in values)} | {'; '.join(at_nominal)} | {'. '.join(over)} | "
            f"{'robust' if robust == len(per_realization) else f'robust in {robust} of {len(per_realization)}'} |")


def robustness(realizations, initial):
    tables = {name: [paper_claims.read_table(p) for p in paths] for name, paths in realizations}
    lines = ["Each threshold's nominal value, and why it reads the paper's word:", ""]
    lines += [f"- `{k}` = {paper_claims.THRESHOLDS[k]:g}: {why}." for k, (_, _, why) in RANGES.items()]
    lines += ["", "| claim | choice | values tried | verdict at the nominal value | where the verdict turns | robust? |",
              "|---|---|---|---|---|---|"]
    for claim in range(1, 7):
        for key, (claims, values, _) in RANGES.items():
            if claim not in claims:
                continue
            per = [(name, [verdicts_of(t, initial, **{key: v}) for v in values]) for name, t in tables.items()]
            lines.append(row(claim, f"{key} (nominal {paper_claims.THRESHOLDS[key]:g})", values, per,
                             values.index(paper_claims.THRESHOLDS[key])))
        if claim in (2, 3):
            per = [(name, [verdicts_of(t, initial, smooth=s) for s in SMOOTHING_S]) for name, t in tables.items()]
            lines.append(row(claim, "MSI′ smoothed over (s)", SMOOTHING_S, per, 0))
        per = [(name, [verdicts_of(t, initial, frames=f) for f in (False, True)]) for name, t in tables.items()]
        lines.append(row(claim, "the beds lined up by", ("time", "frame"), per, 0))
    return lines


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--realization", action="append", required=True)
    ap.add_argument("--initial", type=float, default=2.0)
    a = ap.parse_args()
    if not (a.initial >= 0 and np.isfinite(a.initial)):
        sys.exit(f"claims_robustness.py: --initial {a.initial:g}: must be a time >= 0 in s")
    print("\n".join(robustness(paper_claims.bed_triples(a.realization, "--realization", "claims_robustness.py"), a.initial)))


if __name__ == "__main__":
    main()
