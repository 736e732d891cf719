#!/usr/bin/env python3
"""The paper's six claims under readings of its open inputs that need runs of their own (a
mechanical input, such as the beads' shear modulus: it changes the trajectories, so it cannot be a
heat variant), each beside the others over one span.

    python3 scripts/reading_claims.py [--initial 2.0] [--until S] --reading NAME|MONO.csv|BI-DENSITY.csv|BI-SIZE.csv ...

Each reading is a triple of tumble-analyze index tables, one run of each bed (the case's own
reading: the first realization's tables). Every table is cut at the end of the shortest one and at
--until, so that every reading is judged over the same t = 0 .. end; then each reading's claims by
scripts/paper_claims.py's rules. Prints Markdown: a table of each reading's verdict on each claim,
the numbers behind every verdict, and the readings under which all six hold.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import paper_claims  # noqa: E402


def cut(table, end):
    """A table's rows at t <= end."""
    cols, pops = table
    keep = cols["time_s"] <= end + 1e-9
    return {k: v[keep] for k, v in cols.items()}, pops


def judge_readings(readings, initial, until=None):
    """[(name, (opening, verdicts))] for [(name, [three tables])], all cut at one end."""
    end = min(t[0]["time_s"][-1] for _, tables in readings for t in tables)
    if until is not None:
        end = min(end, until)
    return end, [(name, paper_claims.judge([cut(t, end) for t in tables], initial)) for name, tables in readings]


def markdown(end, judged):
    names = [name for name, _ in judged]
    opening = judged[0][1][0]
    claims = [(n, text) for n, text, _, _ in judged[0][1][1]]
    out = [f"{len(judged)} readings ({', '.join(names)}), one run of each bed per reading, all cut at "
           f"t = {end:.1f} s; {opening[0].lower() + opening[1:]}",
           "",
           "| claim | " + " | ".join(names) + " |",
           "|---|" + "---|" * len(names)]
    for c, (n, text) in enumerate(claims):
        out.append(f"| {n}. {text} | " + " | ".join(verdicts[c][2] for _, (_, verdicts) in judged) + " |")
    out += ["", "Behind each verdict:", ""]
    for name, (_, verdicts) in judged:
        for n, _, v, detail in verdicts:
            out.append(f"- {name}, claim {n} ({v}): {detail}")
    all_hold = [name for name, (_, verdicts) in judged if all(v == "holds" for _, _, v, _ in verdicts)]
    out += ["", "Readings under which all six claims hold: " + (", ".join(all_hold) if all_hold else "none") + "."]
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reading", action="append", required=True)
    ap.add_argument("--initial", type=float, default=2.0)
    ap.add_argument("--until", type=float, help="judge every reading over t <= this (s)")
    a = ap.parse_args()
    if a.until is not None and not a.until > 0:
        sys.exit(f"reading_claims.py: --until {a.until:g}: must be a positive time in s")
    readings = [(name, [paper_claims.read_table(p) for p in paths])
                for name, paths in paper_claims.bed_triples(a.reading, "--reading", "reading_claims.py")]
    end, judged = judge_readings(readings, a.initial, a.until)
    print(markdown(end, judged))


if __name__ == "__main__":
    main()
