#!/usr/bin/env python3
"""scripts/reading_claims.py on synthetic index tables (test_paper_claims.py's beds): a reading
built so that every claim holds beside one built so that every claim fails, the second's runs
shorter; every reading is judged over the shortest span (and --until), each verdict the one
paper_claims.py gives on the tables cut there; bad arguments get one line and exit 1."""
import os
import re
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from test_paper_claims import write  # noqa: E402

SCRIPTS = os.path.join(HERE, "..", "..", "scripts")
SCRIPT = os.path.join(SCRIPTS, "reading_claims.py")
sys.path.insert(0, SCRIPTS)
import paper_claims  # noqa: E402


def beds(folder, t, good):
    """Three tables of the test's beds: every claim holds (good) or fails."""
    ones = np.ones_like(t)
    tsi_mono, tsi_bd = 0.3 * np.sqrt(t), 0.5 * np.sqrt(t)
    tsi_bs = np.where(t < 25, 0.35, 0.2) * np.sqrt(t) if good else 0.8 * np.sqrt(t)
    msi_bd, msi_bs = 0.2 * ones, np.minimum(0.2, 0.2 * t / 30)
    paths = [os.path.join(folder, n) for n in ("mono.csv", "bd.csv", "bs.csv")]
    write(paths[0], t, tsi_mono, 25 + 0.010 * t, [("CA-3", 16366, 0 * t, tsi_mono)])
    k = (1.1, 0.9) if good else (2.0, 1.5)
    write(paths[1], t, tsi_bd, 25 + 0.011 * t, [("CA-3", 8183, msi_bd, k[0] * tsi_bd), ("PP-3", 8055, msi_bd, k[1] * tsi_bd)])
    small, rise = (tsi_bs, 0.020) if good else (2 * tsi_bs, 0.005)
    write(paths[2], t, tsi_bs, 25 + rise * t, [("CA-2", 27905, msi_bs, small), ("CA-3", 8183, msi_bs, (0.5 if good else 1.0) * tsi_bs)])
    return paths


def run(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


def table_rows(text, names):
    rows = [line for line in text.splitlines() if re.match(r"^\| [1-6]\. ", line)]
    assert len(rows) == 6, text
    return [[c.strip() for c in row.strip("|").split("|")[1:]] for row in rows]


def main():
    with tempfile.TemporaryDirectory() as d:
        os.mkdir(os.path.join(d, "good")), os.mkdir(os.path.join(d, "bad"))
        good = beds(os.path.join(d, "good"), np.arange(0, 60.05, 0.1), True)
        bad = beds(os.path.join(d, "bad"), np.arange(0, 40.05, 0.1), False)
        r = run("--reading", "good|" + "|".join(good), "--reading", "bad|" + "|".join(bad))
        assert r.returncode == 0, r.stderr
        assert "all cut at t = 40.0 s" in r.stdout, r.stdout
        # Each verdict is paper_claims.py's on the tables cut at 40 s.
        cut = lambda paths, end: [(lambda c, p: ({k: v[c["time_s"] <= end + 1e-9] for k, v in c.items()}, p))(*paper_claims.read_table(x)) for x in paths]
        want_good = [v for _, _, v, _ in paper_claims.judge(cut(good, 40.0))[1]]
        want_bad = [v for _, _, v, _ in paper_claims.judge(cut(bad, 40.0))[1]]
        assert want_bad == ["does not hold"] * 6, want_bad
        assert table_rows(r.stdout, 2) == [[g, b] for g, b in zip(want_good, want_bad)], r.stdout
        # The good beds to 40 s still hold all six (their MSIs meet by 30 s).
        assert want_good == ["holds"] * 6, want_good
        assert "Readings under which all six claims hold: good." in r.stdout, r.stdout
        # --until cuts every reading: at 4 s under 5 s remain after the initial period, so all inconclusive.
        r = run("--until", "4", "--reading", "good|" + "|".join(good), "--reading", "bad|" + "|".join(bad))
        assert r.returncode == 0 and "all cut at t = 4.0 s" in r.stdout, r.stdout + r.stderr
        assert table_rows(r.stdout, 2) == [["inconclusive", "inconclusive"]] * 6, r.stdout
        assert "Readings under which all six claims hold: none." in r.stdout
        for args, reason in [(["--until", "0", "--reading", "good|" + "|".join(good)], "must be a positive time"),
                             (["--reading", "good|" + "|".join(good[:2])], "expected NAME|MONO.csv"),
                             (["--reading", "good|" + "|".join(good[:2] + [os.path.join(d, "none.csv")])], "none.csv: no such file")]:
            r = run(*args)
            assert r.returncode == 1 and r.stderr.count("\n") == 1 and reason in r.stderr, (args, r.stderr)
    print("reading_claims.py: readings judged over one span, each verdict paper_claims.py's, bad arguments refused")


if __name__ == "__main__":
    main()
