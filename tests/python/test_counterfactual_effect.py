"""scripts/counterfactual_effect.py on made-up bi-density tables whose effect is known: the own bed
heats at 0.01 K/s with TSI = 0.012 K/s t; the 'shuffled' deal spreads 0.02 K more (r1) and 0.04 K
more (r2) at every frame and heats 0.001 K/s faster, the 'shuffled-s2' deal 0.03 K more in both;
'all-ca' spreads 0.01 K less. Over t = 8-10 s: own − shuffled of TSI is -0.03 K, sd 0.01414, SE
0.01 (reduces: below -2 SE, and both deals agree in sign); ΔT̄ -0.009 K; own − all-ca +0.01 K with
no spread (own higher). A window past a table's end, a variant no table carries and a malformed
realization are each refused with one line."""
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(os.path.dirname(os.path.dirname(HERE)), "scripts", "counterfactual_effect.py")
VARIANTS = ("shuffled", "shuffled-s2", "all-ca")


def table(path, extra):
    """extra: {variant: (TSI offset, heating offset in K/s)}"""
    thermal = ["t_mean_c", "tsi_k", "var_within_k2", "var_between_k2", "t_mean_CA-3_c", "tsi_CA-3_k", "t_mean_PP-3_c", "tsi_PP-3_k"]
    cols = ["log", "frame", "time_s", *thermal[:4], "count_CA-3", "msi_CA-3", *thermal[4:6], "count_PP-3", "msi_PP-3", *thermal[6:]]
    cols += [f"{c}@{v}" for v in VARIANTS for c in thermal]
    with open(path, "w") as f:
        f.write("# made up\n" + ",".join(cols) + "\n")
        for k in range(11):
            own_t, own_s = 25 + 0.01 * k, 0.012 * k
            row = ["x.h5", str(k), f"{k:g}", f"{own_t:.12g}", f"{own_s:.12g}", "1", "0", "1000", "0.2", f"{own_t:.12g}", "0",
                   "1000", "0.2", f"{own_t:.12g}", "0"]
            for v in VARIANTS:
                ds, dh = extra[v]
                t, s = 25 + (0.01 + dh) * k, own_s + ds
                row += [f"{t:.12g}", f"{s:.12g}", "1", "0", f"{t:.12g}", "0", f"{t:.12g}", "0"]
            f.write(",".join(row) + "\n")


def split_table(path, position, response):
    pair = "CA-3_PP-3"
    with open(path, "w") as f:
        f.write(f"# made up\nframe,time_s,dt_{pair}_k,position_{pair}_k,response_{pair}_k,"
                f"dt_{pair}_k@shuffled,position_{pair}_k@shuffled,response_{pair}_k@shuffled\n")
        for k in range(11):
            f.write(f"{k},{k},{position + response},{position},{response},{position},{position},0\n")


def run(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


with tempfile.TemporaryDirectory() as d:
    table(f"{d}/r1.csv", {"shuffled": (0.02, 0.001), "shuffled-s2": (0.03, 0.001), "all-ca": (-0.01, 0.0)})
    table(f"{d}/r2.csv", {"shuffled": (0.04, 0.001), "shuffled-s2": (0.03, 0.001), "all-ca": (-0.01, 0.0)})
    split_table(f"{d}/p1.csv", -0.1, -0.05)
    split_table(f"{d}/p2.csv", -0.3, -0.05)
    specs = ["--realization", f"r1|{d}/r1.csv|{d}/p1.csv", "--realization", f"r2|{d}/r2.csv|{d}/p2.csv"]
    cfs = [x for v in VARIANTS for x in ("--counterfactual", v)]
    p = run("--window", "2", "--at", "10", *cfs, *specs)
    assert p.returncode == 0, p.stderr
    out = p.stdout
    rows = {line.split(" | ")[1]: line for line in out.splitlines() if line.startswith("| 10 |")}
    assert "| -0.03000 ± 0.01000 (sd 0.01414) |" in rows["TSI (K), shuffled"], rows
    assert rows["TSI (K), shuffled"].endswith("| own lower |"), rows
    assert "| -0.00900 ± 0.00000 " in rows["ΔT̄ (K), shuffled"], rows
    assert "| +0.01000 ± 0.00000 (sd 0.00000) |" in rows["TSI (K), all-ca"], rows
    assert rows["TSI (K), all-ca"].endswith("| own higher |"), rows
    assert "| -0.2000 ± 0.1000 (sd 0.1414) |" in rows["where they sit: position part of T̄_CA-3 − T̄_PP-3 (K), own"], rows
    assert "| -0.0500 ± 0.0000 " in rows["how they respond: response part of T̄_CA-3 − T̄_PP-3 (K), own"], rows
    assert "| +0.0000 ± 0.0000 " in rows["how they respond: response part of T̄_CA-3 − T̄_PP-3 (K), shuffled"], rows
    assert "Over t = 8.000–10.000 s the segregation reduces the bed's thermal spread: TSI -0.0300 ± 0.0100 K" in out, out
    assert "the 2 deals of the materials differ by at most 0.0100 K in TSI" in out, out
    # The two deals disagreeing in sign: not resolved, however small the SE.
    table(f"{d}/r1.csv", {"shuffled": (0.02, 0.001), "shuffled-s2": (-0.03, 0.001), "all-ca": (-0.01, 0.0)})
    table(f"{d}/r2.csv", {"shuffled": (0.02, 0.001), "shuffled-s2": (-0.03, 0.001), "all-ca": (-0.01, 0.0)})
    p = run("--window", "2", *cfs, *specs)
    assert p.returncode == 0, p.stderr
    assert "the segregation does not resolvably change the bed's thermal spread" in p.stdout, p.stdout
    bad = run("--at", "12", *cfs, *specs)
    assert bad.returncode == 1 and "--at 12: the table of r1 ends at t = 10 s" in bad.stderr, bad.stderr
    bad = run("--counterfactual", "nope", *specs)
    assert bad.returncode == 1 and "--counterfactual nope: the table of r1" in bad.stderr, bad.stderr
    bad = run("--counterfactual", "shuffled", "--realization", f"r1|{d}/missing.csv")
    assert bad.returncode == 1 and f"--realization r1: {d}/missing.csv: no such file" in bad.stderr, bad.stderr
    bad = run("--counterfactual", "shuffled", "--realization", f"{d}/r1.csv")
    assert bad.returncode == 1 and "expected NAME|INDICES.csv" in bad.stderr, bad.stderr
    bad = run("--counterfactual", "shuffled", "--realization", f"r1|{d}/r1.csv|{d}/p1.csv", "--realization", f"r2|{d}/r2.csv")
    assert bad.returncode == 1 and "for every realization or for none" in bad.stderr, bad.stderr
print("1 passed, 0 failed")
