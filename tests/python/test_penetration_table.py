#!/usr/bin/env python3
"""scripts/penetration_table.py on made-up tumble-analyze --penetration tables: every number is the
table's own (means with their sd, the time constants and their ratios, the rises at the frame
nearest each time, '-' past the last frame); bad arguments get one line and exit 1."""
import os
import subprocess
import sys
import tempfile

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts", "penetration_table.py")
MEANS = ["half_angle_deg", "contact_time_s", "heated_area_m2", "solid_fraction", "coordination", "lambda_bed_w_mk",
         "heat_capacity_j_m3k", "alpha_ws_w_m2k", "alpha_bed_w_m2k", "alpha_ws_dem_w_m2k", "alpha_dem_w_m2k", "wall_episode_s"]


def run(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


with tempfile.TemporaryDirectory() as d:
    summary, frames = os.path.join(d, "s.csv"), os.path.join(d, "f.csv")
    cols = ["log", "heat", "conductance_model", "steady_from_s", "steady_frames", "thermal_mass_j_k", "t0_c", "tw_c"]
    vals = ["x.h5", "own", "paper", "2", "30", "1000", "25", "50"]
    for k, name in enumerate(MEANS):
        cols += [name + "_mean", name + "_sd"]
        vals += [str(10.0 + k), str(0.5 + k / 100)]
    cols += ["alpha_w_m2k", "tau_model_s", "tau_dem_s", "tau_dem_alpha_s", "alpha_bed_renewed_w_m2k", "alpha_renewed_w_m2k", "tau_renewed_s"]
    vals += ["12.5", "2000", "1600", "1610", "400", "14", "1700"]
    with open(summary, "w") as f:
        f.write("# made up\n" + ",".join(cols) + "\n" + ",".join(vals) + "\n")
    with open(frames, "w") as f:
        f.write("# made up\nframe,time_s,t_mean_c,t_model_c,t_renewed_c\n")
        for k in range(0, 101):  # 0 .. 10 s
            t = 0.1 * k
            f.write(f"{k},{t:.4f},{25 + 0.02 * t:.6f},{25 + 0.015 * t:.6f},{25 + 0.019 * t:.6f}\n")
    r = run("--bed", f"mono|{summary}|{frames}", "--times", "5,10,20")
    assert r.returncode == 0, r.stderr
    rows = [line for line in r.stdout.splitlines() if line.startswith("| mono |")]
    assert len(rows) == 2, r.stdout
    inputs = [c.strip() for c in rows[0].strip("|").split("|")]
    assert inputs[1] == "10 ± 0.5", inputs      # half_angle_deg
    assert inputs[3] == "1.2e+05 ± 5.2e+03", inputs  # the heated area in cm^2: 12 m^2 and 0.52 m^2 times 1e4
    assert inputs[7] == "1.6e-05 ± 5.6e-07", inputs  # (rho c) in MJ/m^3K
    assert inputs[10:13] == ["12.5", "20 ± 0.6", "19 ± 0.59"], inputs  # alpha; the DEM's; its wall-to-first-layer
    heat = [c.strip() for c in rows[1].strip("|").split("|")]
    assert heat[1:5] == ["2000", "1600", "1.25", "21 ± 0.61"], heat
    assert heat[5:7] == ["1700", "1.06"], heat
    assert heat[7] == "0.075 / 0.095 / 0.100", heat  # at 5 s
    assert heat[8] == "0.150 / 0.190 / 0.200", heat  # at 10 s
    assert heat[9] == "-", heat                       # past the last frame
    assert "from t = 2 s" in r.stdout
    for args, reason in [(["--bed", "mono|" + summary], "expected NAME|PREFIX-summary.csv|PREFIX.csv"),
                         (["--bed", f"mono|{os.path.join(d, 'none.csv')}|{frames}"], "none.csv: no such file"),
                         (["--bed", f"mono|{summary}|{frames}", "--times", "5,x"], "--times 5,x: expected seconds")]:
        r = run(*args)
        assert r.returncode == 1 and r.stderr.count("\n") == 1 and reason in r.stderr, (args, r.stderr)
print("penetration_table.py: every number the tables' own, the rises at the nearest frame, bad arguments refused")
