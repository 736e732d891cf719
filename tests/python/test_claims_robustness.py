"""scripts/claims_robustness.py on synthetic beds whose verdicts are known to turn: the beds of
tests/python/test_paper_claims.py where every claim holds, but the bi-density TSI 3 % from the mean
of its TSI′ (claim 5 holds under 5 %, not under 2 %) and the bi-size MSI′ coming to 12 % of the
bi-density one (claim 2 holds with the MSIs within 15 % or 20 %, is inconclusive within 10 %); and
lined up by frame, a bi-size table written at half the others' frame interval misplaces its frames
in time. Robust claims say so; a bad --initial is refused."""
import os
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import test_paper_claims as tpc  # noqa: E402  (its table writer)

SCRIPT = os.path.join(HERE, "..", "..", "scripts", "claims_robustness.py")


def run(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


with tempfile.TemporaryDirectory() as d:
    t = np.arange(0, 60.05, 0.1)
    ones = np.ones_like(t)
    tsi_mono, tsi_bd, tsi_bs = 0.3 * np.sqrt(t), 0.5 * np.sqrt(t), np.where(t < 25, 0.35, 0.2) * np.sqrt(t)
    msi_bd, msi_bs = 0.2 * ones, np.minimum(0.176, 0.2 * t / 30)  # 12 % below at the end
    paths = [os.path.join(d, n) for n in ("mono.csv", "bd.csv", "bs.csv")]
    tpc.write(paths[0], t, tsi_mono, 25 + 0.010 * t, [("CA-3", 16366, 0 * t, tsi_mono)])
    tpc.write(paths[1], t, tsi_bd, 25 + 0.011 * t, [("CA-3", 8183, msi_bd, 1.13 * tsi_bd), ("PP-3", 8055, msi_bd, 0.93 * tsi_bd)])
    tpc.write(paths[2], t, tsi_bs, 25 + 0.020 * t, [("CA-2", 27905, msi_bs, tsi_bs), ("CA-3", 8183, msi_bs, 0.5 * tsi_bs)])
    p = run("--realization", "r1|" + "|".join(paths))
    assert p.returncode == 0, p.stderr
    rows = [line for line in p.stdout.splitlines() if line.startswith("| ") and not line.startswith("| claim")]
    by = {(line.split(" | ")[0][2:], line.split(" | ")[1]): line for line in rows}
    assert "r1 holds" in by[("5", "practically (nominal 0.05)")] and "0.02 does not hold" not in by[("5", "practically (nominal 0.05)")], by
    assert "r1: 0.02 inconclusive" in by[("5", "practically (nominal 0.05)")], by
    assert by[("5", "practically (nominal 0.05)")].endswith("| robust in 0 of 1 |"), by
    assert "r1: 0.05 inconclusive; 0.1 inconclusive" in by[("2", "close (nominal 0.15)")], by
    assert by[("1", "holds (nominal 0.9)")].endswith("| robust |"), by
    assert "- `close` = 0.15:" in p.stdout, p.stdout
    bad = run("--initial", "nan", "--realization", "r1|" + "|".join(paths))
    assert bad.returncode != 0 and "--initial nan" in bad.stderr, bad.stderr
print("1 passed, 0 failed")
