#!/usr/bin/env python3
"""The penetration model (Schlünder and Mollekopf 1984, as applied to rotating drums by
Kwapinska, Saage and Tsotsas 2008) beside the DEM: the bed's mean temperature rise from the case
file alone, with the model's open quantities varied over stated ranges, and the DEM's.

    python3 scripts/penetration_model.py --bed NAME|CASE|INDICES.csv ... [--times 5,10,20,60]

CASE: a case file (cases/BED.toml), or a log (LOG.h5), whose resolved case (overrides and all) is
read through the tumble module. INDICES.csv: tumble-analyze's table of the same bed (- for none).

Prints Markdown. The model, for a bed heated only through solid contacts (no gas, as the DEM):

  the wetted wall: the bed fills a fraction f of the drum (beads' volume / bulk packing phi), a
    circular segment of half-angle eps, f = (2 eps - sin 2 eps) / (2 pi); a wall element stays
    under the bed for t_c = 2 eps / omega per revolution, after which the bed at the wall is renewed;
  the wall-to-first-layer coefficient (Schlünder's alpha_ws, here contacts only):
    alpha_ws = n_A <K_w>, n_A = phi_A / <pi R^2> beads touching a unit of wall, K_w = 2 lambda_ij
    sqrt(R_ij delta_w) (paper eq. 3, R_ij = 2R on a wall) at the Hertz overlap delta_w of the force
    p_w pi R^2 / phi_A that the bed's pressure p_w = rho_b g h_w puts on each bead, h_w the bed's
    mean depth over the wetted arc, R (sin eps / eps - cos eps);
  the penetration into the bed (a continuum over t_c): alpha_bed = 2 sqrt(lambda_bed rho_b c /
    (pi t_c)), lambda_bed = phi Z K_pp / (pi d) (the contact network's conductivity, isotropic
    packing), K_pp at the Hertz overlap of the mean contact force pi d^2 p / (phi Z) under the
    bed's mean pressure;
  1/alpha = 1/alpha_ws + 1/alpha_bed; the heated area A: the wetted arc of the cylinder and the
    baffles' faces while in the bed (and the rear plate if the case heats it);
  M c dT/dt = alpha A (T_w - T): T - T_0 = (T_w - T_0)(1 - exp(-alpha A t / (M c))).

Open quantities and their ranges (every combination is run; the table gives the nominal and the
span): the coordination number Z = 4, 4.6, 6 (4.6: the DEM's own, 2 x contacts / beads in the
three flowing beds at 20 s, 4.45-4.72; 6 a bed at rest); the wall layer's area coverage phi_A =
0.45, 0.55, 0.65; the pressures' factor against the hydrostatic 0.5, 1, 1.5 (a granular bed's wall stress is
not hydrostatic; K grows only as its cube root). Mixtures: the beads' number-weighted means.
"""
import argparse
import csv
import itertools
import math
import os
import sys
import tomllib

import numpy as np

G = 9.81


def youngs(m):
    return 2 * m["shear_modulus_pa"] * (1 + m["poisson_ratio"])


def e_star(a, b):
    return 1 / ((1 - a["poisson_ratio"] ** 2) / youngs(a) + (1 - b["poisson_ratio"] ** 2) / youngs(b))


def hertz_overlap(force, e, r_star):
    """F = 4/3 E* sqrt(R*) delta^(3/2) (Johnson 1985, eq. 4.23), solved for delta."""
    return (3 * force / (4 * e * math.sqrt(r_star))) ** (2 / 3)


def harmonic(a, b):
    return 2 * a * b / (a + b)


def half_angle(fill):
    """eps with (2 eps - sin 2 eps) / (2 pi) = fill (bisection)."""
    lo, hi = 0.0, math.pi
    for _ in range(80):
        mid = (lo + hi) / 2
        if (2 * mid - math.sin(2 * mid)) / (2 * math.pi) < fill:
            lo = mid
        else:
            hi = mid
    return (lo + hi) / 2


def model(case, z, coverage, pressure_factor):
    """alpha_ws, alpha_bed, alpha (W/m^2K), the rate alpha A / (M c) (1/s), t_c (s), fill."""
    drum, mats = case["drum"], case["materials"]
    r_d, depth = drum["inner_diameter_m"] / 2, drum["depth_m"]
    omega = drum["speed_rpm"] * 2 * math.pi / 60
    phi = drum.get("bulk_packing_fraction", 0.6)
    pops = case["populations"]
    n = np.array([p["count"] for p in pops], float)
    r = np.array([p["diameter_m"] / 2 for p in pops])
    mat = [mats[p["material"]] for p in pops]
    rho = np.array([m["density_kg_m3"] for m in mat])
    cap = np.array([m["heat_capacity_j_kgk"] for m in mat])
    lam = np.array([m["thermal_conductivity_w_mk"] for m in mat])
    vol = 4 / 3 * math.pi * r ** 3
    fill = float(np.sum(n * vol)) / phi / (math.pi * r_d ** 2 * depth)
    eps = half_angle(fill)
    t_c = 2 * eps / omega
    w = n / n.sum()
    rho_s = float(np.sum(n * vol * rho) / np.sum(n * vol))
    c_s = float(np.sum(n * vol * rho * cap) / np.sum(n * vol * rho))
    rho_b = phi * rho_s
    wall = mats[case["walls"]["cylinder"]["material"]]
    # The wall layer: the pressure over the wetted arc, each bead's share of it, its overlap and K.
    h_w = r_d * (math.sin(eps) / eps - math.cos(eps))
    p_w = pressure_factor * rho_b * G * h_w
    k_w = np.array([2 * harmonic(l, wall["thermal_conductivity_w_mk"]) *
                    math.sqrt(2 * ri * hertz_overlap(p_w * math.pi * ri ** 2 / coverage, e_star(m, wall), ri))
                    for ri, l, m in zip(r, lam, mat)])
    n_a = coverage / float(np.sum(w * math.pi * r ** 2))
    alpha_ws = n_a * float(np.sum(w * k_w))
    # The bed: its mean depth (the segment's centroid below the free surface), mean contact force,
    # overlap, K and the network's conductivity.
    h_mean = r_d * (4 * math.sin(eps) ** 3 / (3 * (2 * eps - math.sin(2 * eps))) - math.cos(eps))
    p = pressure_factor * rho_b * G * h_mean
    d_mean = float(np.sum(w * 2 * r))
    k_pp = 0.0
    for (i, j) in itertools.product(range(len(pops)), repeat=2):
        r_star = r[i] * r[j] / (r[i] + r[j])
        force = math.pi * d_mean ** 2 * p / (phi * z)
        k_pp += w[i] * w[j] * 2 * harmonic(lam[i], lam[j]) * math.sqrt(
            harmonic(r[i], r[j]) * hertz_overlap(force, e_star(mat[i], mat[j]), r_star))
    lambda_bed = phi * z * k_pp / (math.pi * d_mean)
    alpha_bed = 2 * math.sqrt(lambda_bed * rho_b * c_s / (math.pi * t_c))
    alpha = 1 / (1 / alpha_ws + 1 / alpha_bed)
    # The heated area: the wetted arc, the baffles while in the bed (both faces), the rear plate.
    walls = case["walls"]
    area = 0.0
    if walls["cylinder"]["thermal"] == "fixed":
        area += 2 * eps * r_d * depth
    if walls.get("baffles", {}).get("thermal") == "fixed":
        area += drum.get("baffle_count", 0) * (2 * eps / (2 * math.pi)) * 2 * drum.get("baffle_height_m", 0) * depth
    if walls.get("rear", {}).get("thermal") == "fixed":
        area += fill * math.pi * r_d ** 2
    mc = float(np.sum(n * vol * rho * cap))
    return dict(alpha_ws=alpha_ws, alpha_bed=alpha_bed, alpha=alpha, rate=alpha * area / mc, t_c=t_c, fill=fill,
                lambda_bed=lambda_bed, area=area)


def read_case(path):
    """A case file, or the resolved case a log keeps (through the tumble module)."""
    if path.endswith(".h5"):
        import tumble
        with tumble.open(path) as log:
            return tomllib.loads(log.case_text)
    with open(path, "rb") as f:
        return tomllib.load(f)


def bead_heat_capacities(case):
    """Each population's m c per bead (J/K), by name."""
    mats = case["materials"]
    return {p["name"]: mats[p["material"]]["density_kg_m3"] * 4 / 3 * math.pi * (p["diameter_m"] / 2) ** 3
            * mats[p["material"]]["heat_capacity_j_kgk"] for p in case["populations"]}


def dem_rise(path, t, case):
    """The DEM's mean temperature rise at t, by heat capacity (what M c dT/dt = alpha A (T_w - T)
    balances): the populations' means (t_mean_POP_c) weighted by their beads' count and m c. The
    table's t_mean_c, the count mean of paper eq. 7, differs from it where the populations' m c do
    (the bi-size bed: a large bead holds 3.4 times a small one's)."""
    rows = list(csv.DictReader(line for line in open(path) if not line.startswith("#")))
    times = np.array([float(r["time_s"]) for r in rows])
    mc = bead_heat_capacities(case)
    pops = [k[len("t_mean_"):-len("_c")] for k in rows[0]
            if k.startswith("t_mean_") and k.endswith("_c") and k != "t_mean_c" and "@" not in k]
    if not pops or any(p not in mc for p in pops):
        sys.exit(f"penetration_model.py: {path}: its populations ({', '.join(pops)}) are not the case's "
                 f"({', '.join(mc)}); the mean by heat capacity needs each one's")
    weight = {p: float(rows[0][f"count_{p}"]) * mc[p] for p in pops}
    temp = np.array([sum(weight[p] * float(r[f"t_mean_{p}_c"]) for p in pops) / sum(weight.values()) for r in rows])
    if t > times[-1] + 0.06:
        return None
    return float(np.interp(t, times, temp) - temp[0])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bed", action="append", required=True, help="NAME|CASE.toml|INDICES.csv (the CSV may be empty: -)")
    ap.add_argument("--times", default="5,10,20,60")
    a = ap.parse_args()
    times = [float(t) for t in a.times.split(",")]
    out = ["| bed | fill | t_c (s) | α_ws (W/m²K) | α_bed (W/m²K) | α (W/m²K) | "
           + " | ".join(f"rise at {t:g} s: model (span) / DEM (K)" for t in times) + " | DEM / model at the last |",
           "|---|---|---|---|---|---|" + "---|" * (len(times) + 1)]
    for spec in a.bed:
        parts = spec.split("|")
        if len(parts) != 3:
            sys.exit(f"--bed {spec}: expected NAME|CASE.toml|INDICES.csv")
        name, case_path, csv_path = parts
        case = read_case(case_path)
        t0 = case["heat"]["initial_temperature_c"]
        tw = case["walls"]["cylinder"]["temperature_c"]
        nominal = model(case, 4.6, 0.55, 1.0)
        spans = [model(case, z, c, pf) for z, c, pf in itertools.product((4.0, 4.6, 6.0), (0.45, 0.55, 0.65), (0.5, 1.0, 1.5))]
        cells, last_ratio = [], "-"
        for t in times:
            rise = lambda m: (tw - t0) * (1 - math.exp(-m["rate"] * t))
            lo, hi = min(rise(m) for m in spans), max(rise(m) for m in spans)
            dem = dem_rise(csv_path, t, case) if csv_path != "-" and os.path.exists(csv_path) else None
            cells.append(f"{rise(nominal):.3f} ({lo:.3f}–{hi:.3f}) / {'-' if dem is None else f'{dem:.3f}'}")
            if dem is not None:
                last_ratio = f"{dem / rise(nominal):.2f} ({dem / hi:.2f}–{dem / lo:.2f})"
        out.append(f"| {name} | {nominal['fill']:.3f} | {nominal['t_c']:.1f} | {nominal['alpha_ws']:.1f} | "
                   f"{nominal['alpha_bed']:.1f} | {nominal['alpha']:.1f} | " + " | ".join(cells) + f" | {last_ratio} |")
    print("\n".join(out))


if __name__ == "__main__":
    main()
