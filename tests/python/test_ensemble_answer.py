"""scripts/ensemble_answer.py on made-up beds whose answer is known: linear heating and spreading,
so that TSI / ΔT̄ over the window is the ratio of the slopes, the between-population share is
v / (w + v) and MSI′ a constant; three realizations with a sd of 0.1 in TSI / ΔT̄, one bi-bed 0.5
above the mono bed (larger: beyond twice the standard error 0.082), one 0.05 above (not
distinguished); one realization calls nothing; a bad --window is refused."""
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(os.path.dirname(os.path.dirname(HERE)), "scripts", "ensemble_answer.py")


def table(path, pops, heating, spreading, within, between, msi, pop_heating=None):
    """pop_heating: each population's own rate (count 1000 each), so that by heat content the bed
    heats as the populations' m c weigh them; by default both at the bed's rate."""
    pop_heating = pop_heating or [heating] * len(pops)
    cols = ["log", "frame", "time_s", "t_mean_c", "tsi_k", "var_within_k2", "var_between_k2"]
    cols += [c for p in pops for c in (f"count_{p}", f"msi_{p}", f"t_mean_{p}_c", f"tsi_{p}_k")]
    with open(path, "w") as f:
        f.write("# made up\n" + ",".join(cols) + "\n")
        for k in range(11):
            row = ["x.h5", str(k), f"{k:g}", f"{25 + heating * k:.12g}", f"{spreading * k:.12g}", f"{within}", f"{between}"]
            row += [v for p, h in zip(pops, pop_heating) for v in ("1000", f"{msi}", f"{25 + h * k:.12g}", "0")]
            f.write(",".join(row) + "\n")


def case(path, pops):
    """A case whose populations' beads hold m c = rho 4/3 pi r^3 c: (name, diameter, c)."""
    with open(path, "w") as f:
        for name, d, c in pops:
            f.write(f'[[populations]]\nname = "{name}"\nmaterial = "{name}"\ndiameter_m = {d}\n')
        for name, d, c in pops:
            f.write(f'[materials.{name}]\ndensity_kg_m3 = 1000.0\nheat_capacity_j_kgk = {c}\n')


def run(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


with tempfile.TemporaryDirectory() as d:
    specs = []
    for r, jitter in (("r1", 0.0), ("r2", 0.1), ("r3", -0.1)):
        table(f"{d}/m{r}.csv", ["CA-3"], 0.02, 0.02 * (1.0 + jitter), 1.0, 0.0, 0)
        table(f"{d}/d{r}.csv", ["CA-3", "PP-3"], 0.01, 0.01 * (1.05 + jitter), 0.9, 0.1, 0.2)
        # The bi-size bed: its small beads (CA-2) heat at 0.02 K/s, its large ones at 0.04 K/s; the count
        # mean at 0.03 K/s; by heat content (a CA-3 bead holds 3.375 times a CA-2 bead's heat, 2 mm
        # against 3 mm) at (0.02 + 3.375 * 0.04) / 4.375 = 0.035429 K/s.
        table(f"{d}/s{r}.csv", ["CA-2", "CA-3"], 0.03, 0.03 * (1.5 + jitter), 0.75, 0.25, 0.3, [0.02, 0.04])
        specs += ["--realization", f"{r}|{d}/m{r}.csv|{d}/d{r}.csv|{d}/s{r}.csv"]
    p = run("--window", "2", *specs)
    assert p.returncode == 0, p.stderr
    out = p.stdout
    assert "On 3 realizations of each bed (r1, r2, r3), averaged over the frames of t = 8.000–10.000 s" in out, out
    assert "the bi-size bed's temperatures spread 1.50 ± 0.10 (1.40–1.60) per kelvin" in out, out
    assert "against the mono bed's 1.00 ± 0.10 (0.90–1.10): larger (difference +0.50 ± 0.08, +50 %)" in out, out
    assert "the bi-density bed's temperatures spread 1.05 ± 0.10 (0.95–1.15)" in out, out
    assert "not distinguished from it (difference +0.05 ± 0.08, +5 %)" in out, out
    assert "| bi-size | " in out and "| 0.250 ± 0.000 (0.250–0.250) | 0.300 ± 0.000 (0.300–0.300) |" in out, out
    assert "| bi-density | " in out and "| 0.100 ± 0.000 (0.100–0.100) | 0.200 ± 0.000 (0.200–0.200) |" in out, out
    # TSI at the window's mean time 9 s: 0.02 * 9 = 0.180 K for r1's mono bed; the mean rise 0.180 K.
    assert "| mono | 0.180 ± 0.018 (0.162–0.198) | 0.180 ± 0.000 (0.180–0.180) | 1.00 ± 0.10 (0.90–1.10) |" in out, out
    # No --case: the heat content's columns are blank and no comparison is made by them.
    assert "| bi-size | " in out and " | – | – | " in out and "per kelvin of heat taken" not in out, out
    # With each bed's case: by heat content the bi-size bed spreads 0.045 / 0.035429 = 1.27 per kelvin (r1).
    case(f"{d}/mono.toml", [("CA-3", 0.003, 1200.0)])
    case(f"{d}/bd.toml", [("CA-3", 0.003, 1200.0), ("PP-3", 0.003, 1200.0)])
    case(f"{d}/bs.toml", [("CA-2", 0.002, 1200.0), ("CA-3", 0.003, 1200.0)])
    cases = ["--case", f"mono|{d}/mono.toml", "--case", f"bi-density|{d}/bd.toml", "--case", f"bi-size|{d}/bs.toml"]
    h = run("--window", "2", *specs, *cases)
    assert h.returncode == 0, h.stderr
    rise_h = 9 * (0.02 + 3.375 * 0.04) / 4.375  # at the window's mean time, 9 s
    assert f"| {rise_h:.3f} ± 0.000 ({rise_h:.3f}–{rise_h:.3f}) | {0.045 * 9 / rise_h:.2f} ± " in h.stdout, h.stdout
    assert "per kelvin of heat taken (TSI / ΔT̄_H, the rise by heat content) it spreads 1.27 ± 0.08" in h.stdout, h.stdout
    bad_case = run("--window", "2", *specs, "--case", f"bi-size|{d}/none.toml")
    assert bad_case.returncode == 1 and "none.toml: no such file" in bad_case.stderr, bad_case.stderr
    one = run("--realization", specs[1])
    assert one.returncode == 0 and "not called (one realization)" in one.stdout and "larger" not in one.stdout, one.stdout
    bad = run("--window", "0", *specs)
    assert bad.returncode != 0 and "--window 0: must be a positive time in s" in bad.stderr, bad.stderr
print("ensemble_answer.py: slopes, shares and MSI′ as made up; larger beyond 2 SE, not distinguished within; one realization calls nothing")
