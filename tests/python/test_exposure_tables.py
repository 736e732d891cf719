"""scripts/exposure_tables.py's heat budget on two made-up beds whose numbers are known: the walls'
heat and the bead-seconds of wall contact summed over the populations (count times mean t_w), their
ratios to the first bed, the mean number of beads on the walls, each population's share of its
bed's contact and heat per bead-second; a time with no frame near it is left out."""
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(os.path.dirname(os.path.dirname(HERE)), "scripts", "exposure_tables.py")
STATS = ["t_w_mean_s", "t_w_sd_s", "wall_heat_j", "pearson_r", "spearman_rho", "slope_k_per_s", "wall_share",
         "heat_from_beads_j"]


def table(path, pops):
    """pops: {name: (count, mean t_w, wall heat)} at t = 10 s (and a frame at 0 s)."""
    header = ["frame", "time_s", "direct_wall_share"] + [f"{c}_{p}" for p in pops for c in ["count"] + STATS]
    rows = [["0", "0", "nan"] + [v for p in pops for v in [str(pops[p][0])] + ["0"] * len(STATS)],
            ["20", "10.0", "0.9"] + [v for p, (n, tw, q) in pops.items()
                                     for v in [str(n), str(tw), "1", str(q), "0.9", "0.8", "0.2", "1", "0"]]]
    with open(path, "w") as f:
        f.write("# made up\n" + ",".join(header) + "\n" + "".join(",".join(r) + "\n" for r in rows))


with tempfile.TemporaryDirectory() as d:
    table(f"{d}/a.csv", {"A": (1000, 2.0, 8.0)})                     # 2000 bead-s, 8 J
    table(f"{d}/b.csv", {"S": (3000, 1.0, 6.0), "L": (500, 2.0, 4.0)})  # 3000 + 1000 bead-s, 10 J
    p = subprocess.run([sys.executable, SCRIPT, "--times", "10,30", "--bed", f"one|{d}/a.csv", "--bed", f"two|{d}/b.csv"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    out = p.stdout
    budget = out[out.index("#### the walls' heat budget"):]
    for line in ("| 10 s | one | 8.0 | 1.00 | 2000 | 1.00 | 200 |",
                 "| 10 s | two | 10.0 | 1.25 | 4000 | 2.00 | 400 |",
                 "| 10 s | one | A | 1000 | 2000 | 1.000 | 8.0 | 4.00 |",
                 "| 10 s | two | S | 3000 | 3000 | 0.750 | 6.0 | 2.00 |",
                 "| 10 s | two | L | 500 | 1000 | 0.250 | 4.0 | 4.00 |"):
        assert line in budget, (line, budget)
    assert "| 30 s |" not in out, "a time with no frame near it was tabled"
    assert "| 10 s | S | 1.000 |" in out  # the per-bed exposure table is still there
print("exposure_tables.py: the heat budget's sums, ratios, shares and heat per bead-second as made up")
