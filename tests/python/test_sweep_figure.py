"""scripts/sweep_figure.py on four made-up runs of a 2 x 2 sweep: "final" is the mean and sd over
the last 10 % of the frames (at least 3), the same numbers in the CSV and the Markdown table, the
figure written; a run of too few frames or without the population is refused."""
import csv
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(os.path.dirname(os.path.dirname(HERE)), "scripts", "sweep_figure.py")


def table(path, msi, tsi, frames=30):
    with open(path, "w") as f:
        f.write("# made up\nlog,frame,time_s,tsi_k,msi_small,msi_floor_small\n")
        for k in range(frames):
            late = k >= frames - 3  # the last 10 % of 30 frames: 3, at msi +- 0.01 and tsi +- 0.001
            d = (k - (frames - 2)) if late else 0
            f.write(f"x.h5,{k},{0.2 * k:g},{tsi + 0.001 * d if late else 0},{msi + 0.01 * d if late else 0},0.04\n")


with tempfile.TemporaryDirectory() as d:
    runs = []
    for fill in (15, 35):
        for rpm in (15, 30):
            name = f"fill{fill}-rpm{rpm}"
            table(f"{d}/{name}.csv", msi=fill / 100, tsi=rpm / 100)
            runs += ["--run", f"{name}|{fill}|{rpm}|{d}/{name}.csv"]
    out = f"{d}/sweep"
    p = subprocess.run([sys.executable, SCRIPT, "--x", "fill", "--series", "rpm", "--x-label", "fill (%)", "--series-label", "rpm",
                        "--out", out, *runs], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    md = open(out + ".md").read()
    assert md.startswith("| fill (%) | rpm | final MSI′ small (sd), floor | final TSI (sd), K |\n|---|---|---|---|\n"), md
    for line in ("| 15 | 15 | 0.150 (0.010), 0.040 | 0.150 (0.001) |", "| 35 | 30 | 0.350 (0.010), 0.040 | 0.300 (0.001) |"):
        assert line in md, (line, md)
    rows = list(csv.DictReader(l for l in open(out + ".csv") if not l.startswith("#")))
    assert len(rows) == 4 and abs(float(rows[0]["msi"]) - 0.15) < 1e-12 and abs(float(rows[0]["msi_sd"]) - 0.01) < 1e-12, rows[0]
    assert os.path.getsize(out + ".png") > 1000
    table(f"{d}/short.csv", 0.1, 0.1, frames=2)
    bad = subprocess.run([sys.executable, SCRIPT, "--x", "fill", "--series", "rpm", "--out", f"{d}/b", "--run", f"s|1|1|{d}/short.csv"],
                         capture_output=True, text=True)
    assert bad.returncode != 0 and "2 frames; the sweep figure needs 3 or more" in bad.stderr, bad.stderr
    bad = subprocess.run([sys.executable, SCRIPT, "--x", "fill", "--series", "rpm", "--population", "large", "--out", f"{d}/b",
                          *runs[:2]], capture_output=True, text=True)
    assert bad.returncode != 0 and "no population 'large' (has: small)" in bad.stderr, bad.stderr
print("sweep_figure.py: final means and sds over the last 10 % of frames, in the CSV and the table; bad runs refused")
