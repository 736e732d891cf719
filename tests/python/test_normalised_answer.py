"""scripts/normalised_answer.py on made-up beds whose answer is known under each normalisation:
the mono bed heats at 0.02 K/s with TSI = 0.01 K + 0.02 K/s t (its TSI / ΔT̄ falls with time), the
bi-density bed at 0.01 K/s with TSI = 0.012 K/s t (TSI / ΔT̄ = 1.2 throughout). Over the last 2 s
(t = 8-10 s): raw TSI 0.108 against 0.19 K (reduced); TSI / ΔT̄ 1.2 against 1.0556 at equal time
(enhanced) and against mono's 0.1 / 0.09 = 1.1111 where mono had risen the bi-bed's 0.09 K (at
t = 4.5 s: enhanced by +0.0889); a reading ('alt') under which the bi-density bed spreads half as
much makes the ratios' readings straddle zero (not resolved); a counterfactual variant 0.01 K
below the own TSI gives +0.0100 K; a bad --counterfactual is refused."""
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(os.path.dirname(os.path.dirname(HERE)), "scripts", "normalised_answer.py")


def table(path, pops, heating, tsi, alt_scale=1.0, shuffled_offset=None):
    cols = ["log", "frame", "time_s", "t_mean_c", "tsi_k", "var_within_k2", "var_between_k2"]
    cols += [c for p in pops for c in (f"count_{p}", f"msi_{p}", f"t_mean_{p}_c", f"tsi_{p}_k")]
    thermal = ["t_mean_c", "tsi_k", "var_within_k2", "var_between_k2"] + [c for p in pops for c in (f"t_mean_{p}_c", f"tsi_{p}_k")]
    variants = ["alt"] + (["shuffled"] if shuffled_offset is not None else [])
    cols += [f"{c}@{v}" for v in variants for c in thermal]
    with open(path, "w") as f:
        f.write("# made up\n" + ",".join(cols) + "\n")
        for k in range(11):
            t = 25 + heating * k
            own = {"t_mean_c": t, "tsi_k": tsi(k), "var_within_k2": 1.0, "var_between_k2": 0.0}
            row = ["x.h5", str(k), f"{k:g}", *(f"{own[c]:.12g}" for c in ("t_mean_c", "tsi_k", "var_within_k2", "var_between_k2"))]
            row += [v for p in pops for v in ("1000", "0.2", f"{t:.12g}", "0")]
            for v in variants:
                scale = alt_scale if v == "alt" else 1.0
                spread = tsi(k) * scale - (shuffled_offset if v == "shuffled" else 0.0)
                row += [f"{t:.12g}", f"{spread:.12g}", "1.0", "0.0"] + [x for p in pops for x in (f"{t:.12g}", "0")]
            f.write(",".join(row) + "\n")


def run(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


with tempfile.TemporaryDirectory() as d:
    specs = []
    for r in ("r1", "r2"):
        table(f"{d}/m{r}.csv", ["CA-3"], 0.02, lambda k: 0.01 + 0.02 * k)
        table(f"{d}/d{r}.csv", ["CA-3", "PP-3"], 0.01, lambda k: 0.012 * k, alt_scale=0.5, shuffled_offset=0.01)
        table(f"{d}/s{r}.csv", ["CA-2", "CA-3"], 0.02, lambda k: 0.01 + 0.02 * k)
        specs += ["--realization", f"{r}|{d}/m{r}.csv|{d}/d{r}.csv|{d}/s{r}.csv"]
    # Position-response tables: the bi-density pair's difference 0.3 K where they sit and 0.1 K
    # how they respond (0.2 K under 'alt'), the bi-size pair's -0.2 K and +0.05 K.
    for r in ("r1", "r2"):
        for bed, pair, pos, resp in (("d", "CA-3_PP-3", 0.3, 0.1), ("s", "CA-2_CA-3", -0.2, 0.05)):
            with open(f"{d}/{bed}{r}-pr.csv", "w") as f:
                f.write(f"# made up\nframe,time_s,dt_{pair}_k,position_{pair}_k,response_{pair}_k,"
                        f"dt_{pair}_k@alt,position_{pair}_k@alt,response_{pair}_k@alt\n")
                for k in range(11):
                    f.write(f"{k},{k},{pos + resp},{pos},{resp},{pos + 2 * resp},{pos},{2 * resp}\n")
        specs += ["--split", f"{r}|{d}/d{r}-pr.csv|{d}/s{r}-pr.csv"]
    p = run("--window", "2", "--counterfactual", "shuffled", *specs)
    assert p.returncode == 0, p.stderr
    out = p.stdout
    assert "2 realizations of each bed, the frames of t = 8.000–10.000 s, 2 thermal readings" in out, out
    rows = {line.split(" | ")[1]: line for line in out.splitlines() if line.startswith("| bi-density |")}
    assert "| 0.108 | 0.190 | -0.0820 ± 0.0000" in rows["TSI at equal time (K)"], rows
    assert "| 1.200 | 1.056 | +0.144 ± 0.000" in rows["TSI / ΔT̄ at equal time"], rows
    assert "| 1.200 | 1.111 | +0.089 ± 0.000" in rows["TSI / ΔT̄ at equal mean rise"], rows
    # Under 'alt' the bi-density bed's ratio is 0.6: below the mono bed's, so the readings straddle zero.
    assert rows["TSI / ΔT̄ at equal time"].endswith("| not resolved |"), rows
    assert rows["TSI at equal time (K)"].endswith("| reduced |"), rows
    # The bi-size bed is the mono bed here: a difference of rounding's size is no verdict.
    size_rows = {line.split(" | ")[1]: line for line in out.splitlines() if line.startswith("| bi-size |")}
    assert size_rows["TSI / ΔT̄ at equal mean rise"].endswith("| not resolved |"), size_rows
    assert "-0.456 to 0.144 (2 readings)" in rows["TSI / ΔT̄ at equal time"], rows
    assert "| bi-density | counterfactual: TSI own − shuffled (K) | – | – | +0.0100 ± 0.0000" in out, out
    assert "TSI is 0.0100 K higher with its own identities" in out, out
    assert "| bi-density | counterfactual: TSI / ΔT̄ own − shuffled | – | – | +0.1111 ± 0.0000" in out, out
    assert "| bi-density | where they sit: position part of T̄_CA-3 − T̄_PP-3 (K) | – | – | +0.3000 ± 0.0000" in out, out
    assert "| bi-density | how they respond: response part of T̄_CA-3 − T̄_PP-3 (K) | – | – | +0.1000 ± 0.0000 (sd 0.0000) | +0.1000 to +0.2000 (2 readings)" in out, out
    assert "| bi-size | where they sit: position part of T̄_CA-2 − T̄_CA-3 (K) | – | – | -0.2000 ± 0.0000" in out, out
    # No heat contents given: that normalisation has no value and no verdict.
    assert rows["TSI / ΔT̄_H at equal time"].endswith("| – |"), rows
    # --until: the tables cut there, the window its last 2 s (the bi-density bed's raw TSI at
    # t = 6-8 s: 0.084 K; the mono bed's 0.15 K).
    p = run("--window", "2", "--until", "8", *specs)
    assert p.returncode == 0 and "the frames of t = 6.000–8.000 s" in p.stdout, p.stdout + p.stderr
    assert "| bi-density | TSI at equal time (K) | 0.084 | 0.150 |" in p.stdout, p.stdout
    bad = run("--until", "1", *specs)
    assert bad.returncode != 0 and "--until 1: must be a time in s past the window's 5 s" in bad.stderr, bad.stderr
    bad = run("--counterfactual", "nope", *specs)
    assert bad.returncode == 1 and "--counterfactual nope: the bi-density table of r1" in bad.stderr, bad.stderr
    bad = run("--window", "nan", *specs)
    assert bad.returncode != 0 and "--window nan" in bad.stderr, bad.stderr
print("1 passed, 0 failed")
