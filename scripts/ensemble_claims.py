#!/usr/bin/env python3
"""The paper's six claims judged in every realization of the three beds and on the ensemble, for
the run's own thermal reading and each heat variant's.

    python3 scripts/ensemble_claims.py [--initial 2.0] --realization NAME|MONO.csv|BI-DENSITY.csv|BI-SIZE.csv ...

Each realization is a triple of tumble-analyze index tables (with --heat-variant all, so that
every reading's COLUMN@NAME columns are there). Each claim is judged in each realization by
scripts/paper_claims.py's rules; then on the ensemble by this rule: it holds if it holds in every
realization, does not hold if it holds in none (and does not hold in one at least), and is
inconclusive otherwise; the counts
(holds / does not hold / inconclusive) are given with every verdict. The readings are the run's
own and every heat variant that all the tables carry. Prints Markdown.
"""
import argparse
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import paper_claims  # noqa: E402

SHORT = {"holds": "holds", "does not hold": "does not hold", "inconclusive": "inconclusive"}


def variants_of(path):
    with open(path) as f:
        header = next(csv.reader(line for line in f if not line.startswith("#")))
    return {c.split("@", 1)[1] for c in header if "@" in c}


def ensemble_verdict(verdicts):
    """holds in all: holds; in none (and judged not to hold in one at least): does not hold;
    otherwise inconclusive; with the counts."""
    h = sum(v == "holds" for v in verdicts)
    n = sum(v == "does not hold" for v in verdicts)
    i = len(verdicts) - h - n
    v = "holds" if h == len(verdicts) else "does not hold" if h == 0 and n > 0 else "inconclusive"
    return v, f"{h}/{n}/{i}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--realization", action="append", required=True)
    ap.add_argument("--initial", type=float, default=2.0)
    a = ap.parse_args()
    realizations = paper_claims.bed_triples(a.realization, "--realization", "ensemble_claims.py")
    common = set.intersection(*[variants_of(p) for _, paths in realizations for p in paths])
    readings = [None] + sorted(common)
    k = len(realizations)
    results = {}  # reading -> [(opening, verdicts) per realization]
    for reading in readings:
        results[reading] = [paper_claims.judge([paper_claims.read_table(p, reading) for p in paths], a.initial)
                            for _, paths in realizations]
    own = results[None]
    claims = [(n, text) for n, text, _, _ in own[0][1]]
    out = [f"{k} realization{'s' if k != 1 else ''} ({', '.join(name for name, _ in realizations)}); "
           f"{own[0][0][0].lower() + own[0][0][1:]}",
           "",
           "Each claim is judged in each realization by `scripts/paper_claims.py`'s thresholds, then on the "
           "ensemble: **holds** if it holds in every realization, **does not hold** if it holds in none (and "
           "does not hold in one at least: inconclusive everywhere stays inconclusive), **inconclusive** "
           "otherwise; the counts are holds / does not hold / inconclusive.",
           "",
           "### The bed's own reading",
           "",
           "| claim | " + " | ".join(name for name, _ in realizations) + " | ensemble (counts) |",
           "|---|" + "---|" * (k + 1)]
    for c, (n, text) in enumerate(claims):
        per = [r[1][c][2] for r in own]
        v, counts = ensemble_verdict(per)
        out.append(f"| {n}. {text} | " + " | ".join(per) + f" | **{v}** ({counts}) |")
    out += ["", "Behind each verdict, per realization:", ""]
    for (name, _), (_, verdicts) in zip(realizations, own):
        for n, text, v, detail in verdicts:
            out.append(f"- {name}, claim {n} ({v}): {detail}")
    if len(readings) > 1:
        out += ["", "### Every reading (heat variants on the same trajectories)", "",
                "| reading | " + " | ".join(f"claim {n}" for n, _ in claims) + " |",
                "|---|" + "---|" * len(claims)]
        all_hold = []
        for reading in readings:
            cells = []
            holds_all = True
            for c in range(len(claims)):
                v, counts = ensemble_verdict([r[1][c][2] for r in results[reading]])
                cells.append(f"{v} ({counts})")
                holds_all &= v == "holds"
            if holds_all:
                all_hold.append(reading or "the bed's own")
            out.append(f"| {reading or 'the bed’s own'} | " + " | ".join(cells) + " |")
        out += ["", "Readings under which all six claims hold on the ensemble: "
                + (", ".join(all_hold) if all_hold else "none") + "."]
    print("\n".join(out))


if __name__ == "__main__":
    main()
