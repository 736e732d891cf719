#!/usr/bin/env python3
"""Every combination of the paper's open thermal inputs, judged against the six claims on the
ensemble, from the single readings that ride on each realization as heat variants.

    python3 scripts/reading_combinations.py (--variants FILE | --variant NAME:KEY=VALUE,...)...
        [--initial 2.0] --realization NAME|MONO.csv|BI-DENSITY.csv|BI-SIZE.csv ... [--check TABLE ...]

A heat variant (tumble-sim --variant NAME:KEY=VALUE,...) reads one open input one way. The
variants that set the same keys are alternatives of one input (the conductance law: edem or
liggghts); a combination takes at most one alternative of each input. Running every combination
from t = 0 on every realization would take a run per combination; instead each is estimated from
its singles on the same trajectory, frame by frame:

    X_combo(t) = X_own(t) * prod_r X_r(t) / X_own(t)

for each spread (TSI, TSI', the variances) and for each mean rise (T_mean(t) - T_mean(0), per
population too). It is exact where the readings scale the conductances of the bed by factors
that do not depend on the bead (the step is linear in the temperatures while the rise is small
against the wall's drive, so scaling every conductance by c gives T(t) -> T(c t), and a spread
growing in proportion to t is scaled by c), and first order otherwise (two readings that add
heat sources add their rises, where the product adds them plus their product). Its error is
measured, not assumed: a run that carries a combination as a heat variant of its own (--check:
a variant whose overrides are the union of two singles' or more, found by its overrides in the
--variants files) has the estimate set beside the real one, the largest relative error over
t >= --initial for each thermal column the claims use.

Each combination's tables are judged by scripts/paper_claims.py's rules in every realization and
on the ensemble by scripts/ensemble_claims.py's rule. Prints Markdown: how many combinations each
claim holds under, the combinations under which all six hold (if any), the most claims that hold
at once and where, and the checks.
"""
import argparse
import csv
import itertools
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ensemble_claims  # noqa: E402
import paper_claims  # noqa: E402

ME = "reading_combinations.py"
OWN = "the bed's own"


def read_variants(paths, lines=()):
    """{name: {key: value}} from tumble-sim --variant lines (NAME:KEY=VALUE,...): the files' ('#'
    comments) and the lines given; a variant given twice must read the same."""
    given = [(f"--variant {line}", line) for line in lines]
    for path in paths:
        if not os.path.isfile(path):
            sys.exit(f"{ME}: --variants {path}: no such file")
        with open(path, encoding="utf-8") as f:
            given += [(f"{path}: line {n}", line.strip()) for n, line in enumerate(f, 1)
                      if line.strip() and not line.strip().startswith("#")]
    out = {}
    for where, line in given:
        name, sep, rest = line.partition(":")
        pairs = [p.partition("=") for p in rest.split(",")] if sep else []
        if not name or not pairs or any(not k or not eq for k, eq, _ in pairs):
            sys.exit(f"{ME}: {where}: expected NAME:KEY=VALUE[,KEY=VALUE...], got {line!r}")
        overrides = {k: v for k, _, v in pairs}
        if out.get(name, overrides) != overrides:
            sys.exit(f"{ME}: {where}: the variant '{name}' is given twice, with other overrides")
        out[name] = overrides
    return out


def inputs_and_combinations(variants):
    """The single readings grouped into inputs (the same set of keys: alternatives of one input),
    and the combination variants ({name: [singles]}: overrides the union of two singles or more,
    one of each input)."""
    by_keys = {}
    for name, overrides in variants.items():
        by_keys.setdefault(frozenset(overrides), []).append(name)
    singles = {}
    combos = {}
    # A set of keys that is the union of other inputs' key sets (disjoint) marks a combination.
    key_sets = sorted(by_keys, key=len)
    for keys in key_sets:
        parts = [k for k in singles if k < keys]
        if parts and frozenset().union(*parts) >= keys:
            for name in by_keys[keys]:
                chosen = [s for k in parts for s in by_keys[k] if all(variants[name][x] == variants[s][x] for x in k)]
                if frozenset().union(*[frozenset(variants[s]) for s in chosen]) == keys and len(chosen) >= 2:
                    combos[name] = sorted(chosen)
                else:
                    sys.exit(f"{ME}: the variant '{name}' sets the keys of several inputs but is no combination of "
                             f"the singles given (each key's value must be one single's)")
        else:
            singles[keys] = sorted(by_keys[keys])
    return [singles[k] for k in sorted(singles, key=lambda k: sorted(k))], combos


def combined(own, readings):
    """A bed's table (columns) under the combination of readings (each a table of the same frames
    with that reading's thermal columns): every column that some reading changes, as the product
    of the own column's ratios (spreads) or rises' ratios (columns in degrees C: temperatures)."""
    out = dict(own)
    for col, x in own.items():
        changed = [r[col] for r in readings if not np.array_equal(r[col], x)]
        if not changed:
            continue
        base = x[0] if col.endswith("_c") else 0.0
        y = x - base
        safe = np.where(y != 0, y, 1.0)
        factor = np.ones_like(y)
        for r in changed:
            factor *= np.where(y != 0, (r - base) / safe, 1.0)
        out[col] = base + y * factor
    return out


def tables_of(paths, names):
    """{reading (None: the bed's own): [(columns, populations) of each bed]} for one realization."""
    return {r: [paper_claims.read_table(p, r) for p in paths] for r in [None] + names}


def combination_tables(per_reading, chosen):
    return [(combined(per_reading[None][b][0], [per_reading[r][b][0] for r in chosen]), per_reading[None][b][1])
            for b in range(3)]


def check(path, combos, initial):
    """For each combination variant the table carries, the estimate's largest relative error over
    t >= initial, per thermal column the claims use."""
    own, _ = paper_claims.read_table(path)
    header = next(csv.reader(line for line in open(path) if not line.startswith("#")))
    carried = {c.split("@", 1)[1] for c in header if "@" in c}
    rows = []
    for name in sorted(set(combos) & carried):
        missing = [s for s in combos[name] if s not in carried]
        if missing:
            sys.exit(f"{ME}: --check {path}: the combination '{name}' has no column of its single reading(s) "
                     f"{', '.join(missing)}")
        est = combined(own, [paper_claims.read_table(path, s)[0] for s in combos[name]])
        real, _ = paper_claims.read_table(path, name)
        late = own["time_s"] >= initial
        if not late.any():
            sys.exit(f"{ME}: --check {path}: no frame at t >= {initial:g} s (--initial) to check on")
        cols = [c for c in own if (c == "tsi_k" or (c.startswith("tsi_") and c.endswith("_k")) or
                                   (c.startswith("t_mean") and c.endswith("_c")))]
        errors = []
        for c in cols:
            base = own[c][0] if c.endswith("_c") else 0.0
            r, e = real[c][late] - base, est[c][late] - base
            errors.append((c, float(np.max(np.abs(e - r) / np.maximum(np.abs(r), 1e-12)))))
        rows.append((name, combos[name], errors))
    if not rows:
        sys.exit(f"{ME}: --check {path}: no combination variant in it (a variant whose overrides are two singles' or more)")
    return rows


def judge_all(tables, choices, initial):
    """Every combination judged in every realization: the claims (number, text), each deciding
    number's description {claim: (what, sign)}, and per combination (chosen readings, [(verdict,
    counts) per claim on the ensemble], {claim: mean measure over the realizations})."""
    judged, claims, what = [], None, {}
    for choice in choices:
        chosen = [r for r in choice if r]
        per, measured = [], []
        for t in tables:
            m = {}
            per.append(paper_claims.judge(combination_tables(t, chosen), initial, m)[1])
            measured.append(m)
        claims = claims or [(n, text) for n, text, _, _ in per[0]]
        means = {}
        for n, _ in claims:
            if all(n in m for m in measured):
                means[n] = float(np.mean([m[n][0] for m in measured]))
                what[n] = measured[0][n][1:]
        judged.append((chosen, [ensemble_claims.ensemble_verdict([p[c][2] for p in per]) for c in range(len(claims))],
                       means))
    return claims, what, judged


def label(chosen):
    return " + ".join(chosen) if chosen else OWN


def claim_rows(claims, what, judged):
    """A row per claim: on how many combinations it holds, fails, is inconclusive; its deciding number."""
    rows = []
    for c, (n, text) in enumerate(claims):
        h = sum(vs[c][0] == "holds" for _, vs, _ in judged)
        nh = sum(vs[c][0] == "does not hold" for _, vs, _ in judged)
        if n in what:
            sign = what[n][1]
            have = [(chosen, m[n]) for chosen, _, m in judged if n in m]
            near = max(have, key=lambda x: sign * x[1])
            own = judged[0][2].get(n)
            number = (f"{what[n][0]}: {'-' if own is None else f'{own:.2f}'}; {near[1]:.2f}, under {label(near[0])}")
        else:
            number = "not reached in every realization under any combination"
        rows.append(f"| {n}. {text} | {h} | {nh} | {len(judged) - h - nh} | {number} |")
    return rows


def summary_lines(claims, judged):
    holding = [(chosen, sum(v == "holds" for v, _ in vs)) for chosen, vs, _ in judged]
    best = max(h for _, h in holding)
    at_best = [chosen for chosen, h in holding if h == best]
    all_six = [chosen for chosen, h in holding if h == len(claims)]
    return ["", "Combinations under which all six claims hold on the ensemble: "
            + ("; ".join(label(x) for x in all_six) if all_six else "none") + ".",
            "",
            f"The most claims that hold at once: {best} of {len(claims)}, under {len(at_best)} combination"
            f"{'s' if len(at_best) != 1 else ''}" + (": " + "; ".join(label(x) for x in at_best) if len(at_best) <= 6 else "")
            + ("." if at_best else "")]


def check_lines(paths, combos, initial):
    out = ["", "### The estimate checked against combinations run as variants of their own", "",
           "Largest relative error of the estimate over t ≥ " f"{initial:g} s (rises and spreads):", "",
           "| table | combination | of | the largest error, per column |", "|---|---|---|---|"]
    for path in paths:
        for name, parts, errors in check(path, combos, initial):
            cells = ", ".join(f"{c} {100 * e:.1f} %" for c, e in errors)
            out.append(f"| {os.path.basename(path)} | {name} | {' + '.join(parts)} | {cells} |")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--variants", action="append", default=[], help="a file of tumble-sim --variant lines")
    ap.add_argument("--variant", action="append", default=[], help="one tumble-sim --variant line")
    ap.add_argument("--realization", action="append", required=True)
    ap.add_argument("--check", action="append", default=[], help="an index table carrying a combination variant")
    ap.add_argument("--initial", type=float, default=2.0)
    a = ap.parse_args()
    if not a.variants and not a.variant:
        sys.exit(f"{ME}: which readings? give --variants FILE or --variant NAME:KEY=VALUE,...")
    variants = read_variants(a.variants, a.variant)
    inputs, combos = inputs_and_combinations(variants)
    realizations = paper_claims.bed_triples(a.realization, "--realization", ME)
    carried = set.intersection(*[ensemble_claims.variants_of(p) for _, paths in realizations for p in paths])
    inputs = [[s for s in alts if s in carried] for alts in inputs]
    inputs = [alts for alts in inputs if alts]
    singles = [s for alts in inputs for s in alts]
    if not singles:
        sys.exit(f"{ME}: no single reading of the --variants files is carried by every table")
    tables = [tables_of(paths, singles) for _, paths in realizations]
    choices = list(itertools.product(*[[None] + alts for alts in inputs]))
    k = len(realizations)
    claims, what, judged = judge_all(tables, choices, a.initial)
    out = [f"{len(choices)} combinations of {len(singles)} single readings of {len(inputs)} inputs (at most one "
           f"alternative of each; the bed's own and the singles among them), each judged in {k} realization"
           f"{'s' if k != 1 else ''} ({', '.join(n for n, _ in realizations)}) and on the ensemble "
           f"(`scripts/ensemble_claims.py`'s rule); the initial period left out: t < {a.initial:g} s. A combination's "
           "thermal columns are estimated from its singles on the same trajectory (each spread and mean rise as the "
           "bed's own times the product of the singles' ratios to it; `scripts/reading_combinations.py`).",
           "",
           "The inputs and their alternatives: " + "; ".join(" or ".join(alts) for alts in inputs) + ".",
           "",
           "| claim | holds on the ensemble under | does not hold under | inconclusive under | its deciding number: the bed's own; the nearest to holding, under |",
           "|---|---|---|---|---|"]
    out += claim_rows(claims, what, judged) + summary_lines(claims, judged)
    if a.check:
        out += check_lines(a.check, combos, a.initial)
    print("\n".join(out))


if __name__ == "__main__":
    main()
