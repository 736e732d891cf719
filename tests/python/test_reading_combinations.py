#!/usr/bin/env python3
"""scripts/reading_combinations.py on synthetic index tables whose combinations are known: the
bed's own tables are built so that every claim fails (test_reading_claims.py's beds), and two
single readings of two inputs each carry half of the way (frame by frame, the square root of the
ratio) to beds built so that every claim holds. Their combination's estimate is then those beds
exactly, so all six claims hold under it and under no other combination; the singles' inputs are
grouped by their keys (an alternative of the first input changes nothing); a run carrying the
combination as a variant of its own is checked to 0 % when it is exactly the estimate and to 10 %
when its TSI is 10 % above; bad input gets one line and exit 1."""
import csv
import os
import re
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from test_reading_claims import beds  # noqa: E402

SCRIPTS = os.path.join(HERE, "..", "..", "scripts")
SCRIPT = os.path.join(SCRIPTS, "reading_combinations.py")
sys.path.insert(0, SCRIPTS)
import reading_combinations  # noqa: E402

THERMAL = re.compile(r"^(t_mean.*_c|tsi.*_k)$")


def read(path):
    with open(path) as f:
        rows = list(csv.reader(line for line in f if not line.startswith("#")))
    return rows[0], rows[1:]


def with_variants(path, own_path, variants):
    """own_path's table with, for each (name, table path, factor on tsi_k), that table's thermal
    columns as COLUMN@NAME (its tsi_k times the factor)."""
    header, rows = read(own_path)
    thermal = [c for c in header if THERMAL.match(c)]
    out_header = list(header)
    out_rows = [list(r) for r in rows]
    for name, vpath, tsi_factor in variants:
        vh, vr = read(vpath)
        for c in thermal:
            out_header.append(f"{c}@{name}")
            j = vh.index(c)
            for k, r in enumerate(out_rows):
                x = float(vr[k][j])
                r.append(f"{x * (tsi_factor if c == 'tsi_k' else 1.0):.12g}")
    with open(path, "w") as f:
        f.write("# synthetic, with heat variants\n" + ",".join(out_header) + "\n")
        for r in out_rows:
            f.write(",".join(r) + "\n")


def halfway(path, bad_path, good_path):
    """bad's table with every thermal column (rises for temperatures) moved by the square root of
    good / bad, frame by frame."""
    header, bad = read(bad_path)
    _, good = read(good_path)
    base = {c: float(bad[0][header.index(c)]) for c in header if THERMAL.match(c) and c.endswith("_c")}
    with open(path, "w") as f:
        f.write("# synthetic halfway\n" + ",".join(header) + "\n")
        for rb, rg in zip(bad, good):
            row = list(rb)
            for j, c in enumerate(header):
                if THERMAL.match(c):
                    b0 = base.get(c, 0.0)
                    xb, xg = float(rb[j]) - b0, float(rg[j]) - b0
                    row[j] = f"{b0 + (np.sign(xb) * np.sqrt(xb * xg) if xb != 0 else xb):.12g}"
            f.write(",".join(row) + "\n")


def run(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


def must_fail(args, pattern):
    r = run(*args)
    assert r.returncode == 1, (args, r.returncode, r.stdout, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and re.search(pattern, lines[0]), (args, r.stderr)
    assert r.stdout == "", r.stdout


# The inputs grouped by their keys, a combination found by its overrides.
inputs, combos = reading_combinations.inputs_and_combinations({
    "A": {"x": "1"}, "A2": {"x": "2"}, "B": {"y": "1"}, "AB": {"x": "1", "y": "1"}})
assert inputs == [["A", "A2"], ["B"]], inputs
assert combos == {"AB": ["A", "B"]}, combos

# The estimate: spreads by the product of the ratios, temperatures by the product of the rises'.
own = {"time_s": np.array([0.0, 1.0]), "tsi_k": np.array([0.0, 2.0]), "t_mean_c": np.array([25.0, 27.0])}
r1 = {"time_s": own["time_s"], "tsi_k": np.array([0.0, 3.0]), "t_mean_c": np.array([25.0, 26.0])}
r2 = {"time_s": own["time_s"], "tsi_k": np.array([0.0, 4.0]), "t_mean_c": np.array([25.0, 31.0])}
est = reading_combinations.combined(own, [r1, r2])
assert np.allclose(est["tsi_k"], [0.0, 2.0 * 1.5 * 2.0]), est
assert np.allclose(est["t_mean_c"], [25.0, 25.0 + 2.0 * 0.5 * 3.0]), est

with tempfile.TemporaryDirectory() as d:
    for sub in ("good", "bad", "A", "B", "out"):
        os.mkdir(os.path.join(d, sub))
    t = np.arange(0, 60.05, 0.1)
    good = beds(os.path.join(d, "good"), t, True)
    bad = beds(os.path.join(d, "bad"), t, False)
    variants_file = os.path.join(d, "variants.txt")
    with open(variants_file, "w") as f:
        f.write("# two inputs, the first with two alternatives\nA:x=1\nA2:x=2\nB:y=1\n")
    tables = []
    for g, b, name in zip(good, bad, ("mono.csv", "bd.csv", "bs.csv")):
        halfway(os.path.join(d, "A", name), b, g)
        out = os.path.join(d, "out", name)
        with_variants(out, b, [("A", os.path.join(d, "A", name), 1.0), ("A2", b, 1.0),
                               ("B", os.path.join(d, "A", name), 1.0)])
        tables.append(out)
    triple = "|".join(tables)
    # Two realizations (the same tables twice): the ensemble holds where each does.
    r = run("--variants", variants_file, "--realization", "r1|" + triple, "--realization", "r2|" + triple)
    assert r.returncode == 0, r.stderr
    text = r.stdout
    assert text.startswith("6 combinations of 3 single readings of 2 inputs"), text[:200]
    assert "The inputs and their alternatives: A or A2; B." in text, text
    assert "Combinations under which all six claims hold on the ensemble: A + B." in text, text
    rows = [line for line in text.splitlines() if re.match(r"^\| [1-6]\. ", line)]
    assert len(rows) == 6, text
    # Under the bed's own every claim fails (the bad beds); under A + B all hold (the good ones).
    for row in rows:
        cells = [c.strip() for c in row.strip("|").split("|")]
        assert int(cells[1]) >= 1, row

    # A run carrying the combination as its own variant: checked to 0 %, then to 10 % on TSI.
    with open(variants_file, "a") as f:
        f.write("AB:x=1,y=1\n")
    check_exact = os.path.join(d, "check-exact.csv")
    check_off = os.path.join(d, "check-off.csv")
    with_variants(check_exact, bad[2], [("A", os.path.join(d, "A", "bs.csv"), 1.0),
                                        ("B", os.path.join(d, "A", "bs.csv"), 1.0), ("AB", good[2], 1.0)])
    with_variants(check_off, bad[2], [("A", os.path.join(d, "A", "bs.csv"), 1.0),
                                      ("B", os.path.join(d, "A", "bs.csv"), 1.0), ("AB", good[2], 1.1)])
    r = run("--variants", variants_file, "--realization", "r1|" + triple, "--check", check_exact, "--check", check_off)
    assert r.returncode == 0, r.stderr
    exact = [line for line in r.stdout.splitlines() if line.startswith("| check-exact.csv | AB | A + B | ")]
    off = [line for line in r.stdout.splitlines() if line.startswith("| check-off.csv | AB | A + B | ")]
    assert len(exact) == 1 and len(off) == 1, r.stdout
    errors = lambda line: dict(re.findall(r"([a-z_A-Z0-9-]+) ([0-9.]+) %", line))
    assert all(float(e) == 0.0 for e in errors(exact[0]).values()), exact
    e = errors(off[0])
    assert e["tsi_k"] == "9.1", e  # the estimate is 1/1.1 of the real one: 0.1/1.1
    assert all(float(v) == 0.0 for k, v in e.items() if k != "tsi_k"), e
    # The same from --variant lines in place of the file.
    lines = ["A:x=1", "A2:x=2", "B:y=1", "AB:x=1,y=1"]
    r2 = run(*[f"--variant={v}" for v in lines], "--realization", "r1|" + triple, "--check", check_exact, "--check", check_off)
    assert r2.returncode == 0 and r2.stdout == r.stdout, r2.stderr

    # Bad input: one line, exit 1, nothing on stdout.
    must_fail(["--realization", "r1|" + triple], r"which readings\?")
    must_fail(["--variants", os.path.join(d, "none.txt"), "--realization", "r1|" + triple], r"none\.txt: no such file")
    must_fail(["--variant", "A:x", "--realization", "r1|" + triple], r"--variant A:x: expected NAME:KEY=VALUE")
    must_fail(["--variant", "A:x=1", "--variant", "A:x=2", "--realization", "r1|" + triple], r"'A' is given twice")
    must_fail(["--variant", "A:x=1", "--variant", "B:y=1", "--variant", "C:x=3,y=1", "--realization", "r1|" + triple],
              r"'C' sets the keys of several inputs but is no combination")
    must_fail(["--variants", variants_file, "--realization", "r1|" + triple, "--check", tables[0]],
              r"--check .*mono\.csv: no combination variant in it")
    must_fail(["--variants", variants_file, "--realization", "r1|" + triple + "|extra"], r"expected NAME\|MONO")
print("reading_combinations.py: the combination's estimate, its verdicts, its checks and its errors")
