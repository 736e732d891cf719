#!/usr/bin/env python3
"""scripts/paper_claims.py on synthetic index tables whose answers are known: beds built so that
every claim holds, then so that every claim fails; and a span too short to say anything."""
import os
import subprocess
import sys
import tempfile

import numpy as np

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts", "paper_claims.py")


def write(path, t, tsi, t_mean, pops):
    """pops: list of (name, count, msi, tsi_pop)."""
    cols = ["log", "frame", "time_s", "t_mean_c", "tsi_k"]
    for name, *_ in pops:
        cols += [f"count_{name}", f"msi_{name}", f"tsi_{name}_k"]
    with open(path, "w") as f:
        f.write("# synthetic\n" + ",".join(cols) + "\n")
        for k in range(len(t)):
            row = ["x.h5", str(k), f"{t[k]:.6f}", f"{t_mean[k]:.9f}", f"{tsi[k]:.9f}"]
            for name, count, msi, tsi_pop in pops:
                row += [str(count), f"{msi[k]:.9f}", f"{tsi_pop[k]:.9f}"]
            f.write(",".join(row) + "\n")


def run(tables):
    r = subprocess.run([sys.executable, SCRIPT, *tables], capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"paper_claims.py failed: {r.stderr}")
    return r.stdout


def verdicts(text):
    return [line.split("** — ")[1].split(".")[0] for line in text.splitlines() if line[:2] in {f"{i}." for i in range(1, 7)}]


def main():
    t = np.arange(0, 60.05, 0.1)
    ones = np.ones_like(t)
    with tempfile.TemporaryDirectory() as d:
        paths = [os.path.join(d, n) for n in ("mono.csv", "bd.csv", "bs.csv")]
        # The paper's picture: bi-density TSI largest; the bi-size MSI rises to meet the
        # bi-density MSI by 30 s, after which its TSI drops below the mono's; the small beads'
        # TSI' equals the TSI; the bi-density TSI is the mean of its two TSI'; the bi-size bed is
        # the warmest, by a growing margin.
        tsi_mono = 0.3 * np.sqrt(t)
        tsi_bd = 0.5 * np.sqrt(t)
        tsi_bs = np.where(t < 25, 0.35, 0.2) * np.sqrt(t)
        msi_bd = 0.2 * ones
        msi_bs = np.minimum(0.2, 0.2 * t / 30)
        write(paths[0], t, tsi_mono, 25 + 0.010 * t, [("CA-3", 16366, 0 * t, tsi_mono)])
        write(paths[1], t, tsi_bd, 25 + 0.011 * t, [("CA-3", 8183, msi_bd, 1.1 * tsi_bd), ("PP-3", 8055, msi_bd, 0.9 * tsi_bd)])
        write(paths[2], t, tsi_bs, 25 + 0.020 * t, [("CA-2", 27905, msi_bs, tsi_bs), ("CA-3", 8183, msi_bs, 0.5 * tsi_bs)])
        good = verdicts(run(paths))
        assert good == ["holds"] * 6, good
        # Every claim fails: bi-size TSI largest throughout, MSIs meet but bi-size TSI stays above
        # the mono's, the small beads' TSI' far from the TSI, the bi-density TSI far from the mean of
        # its TSI's, the bi-size bed the coldest.
        tsi_bs_bad = 0.8 * np.sqrt(t)
        write(paths[1], t, tsi_bd, 25 + 0.011 * t, [("CA-3", 8183, msi_bd, 2.0 * tsi_bd), ("PP-3", 8055, msi_bd, 1.5 * tsi_bd)])
        write(paths[2], t, tsi_bs_bad, 25 + 0.005 * t, [("CA-2", 27905, msi_bs, 2 * tsi_bs_bad), ("CA-3", 8183, msi_bs, tsi_bs_bad)])
        bad = verdicts(run(paths))
        assert bad == ["does not hold"] * 6, bad
        # A span of 3 s after the initial period says nothing yet.
        short = t <= 5.0
        write(paths[2], t[short], tsi_bs[short], 25 + 0.02 * t[short],
              [("CA-2", 27905, msi_bs[short], tsi_bs[short]), ("CA-3", 8183, msi_bs[short], tsi_bs[short])])
        assert verdicts(run(paths)) == ["inconclusive"] * 6
    print("paper_claims.py: all verdicts as built")
    return 0


if __name__ == "__main__":
    sys.exit(main())
