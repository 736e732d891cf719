"""One analysis job of a campaign (campaign.py, ANALYSIS_KINDS), run in the runs folder so that the
tables name the logs by their file names; the results go to the results folder.

    analyse.py --campaign FILE --root REPO --bin DIR --results DIR --index N [--run NAME] [--only RUN,RUN]
        [--duration S]

(--only and --duration: as the campaign was cut and set for this invocation, scripts/campaign's.)
"""
import argparse
import csv
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import campaign as cp  # noqa: E402
from publish import publish, publish_lines  # noqa: E402
from run_segment import log_frames  # noqa: E402


def program(a, name, *args):
    command = [os.path.join(a.bin, name), *map(str, args)]
    p = subprocess.run(command, capture_output=True, text=True)
    if p.returncode != 0:
        print(f"campaign: {' '.join(command)} failed:\n{p.stderr.strip()}", file=sys.stderr)
        sys.exit(1)
    return p.stdout


def run_script(a, script, args):
    """One of scripts/, with the Python module of the programs' build where there is one beside
    them; its standard output, or the campaign stops with its error."""
    command = [sys.executable, os.path.join(a.root, "scripts", script), *args]
    module = os.path.join(a.bin, "..", "python")
    env = dict(os.environ)
    if os.path.isdir(module):
        env["PYTHONPATH"] = os.pathsep.join(filter(None, [os.path.abspath(module), env.get("PYTHONPATH")]))
    p = subprocess.run(command, capture_output=True, text=True, env=env)
    if p.returncode != 0:
        print(f"campaign: scripts/{script} failed:\n{p.stderr.strip()}", file=sys.stderr)
        sys.exit(1)
    return p.stdout


def python(a, script, args, out):
    """A script whose standard output is the result file out."""
    text = run_script(a, script, args)
    publish(out, lambda f: f.write(text))


def frames_of(a, log):
    """(frame count, last frame's time) from tumble-analyze info."""
    frames = log_frames(a.bin, log)
    if not frames:
        sys.exit(f"campaign: {log}: tumble-analyze info gave no frame count")
    return frames


def result(a, name):
    return os.path.join(a.results, name)


def cut_table(lines, until_s):
    """An index table's lines cut at until_s: its comments and header, then the frames up to the
    one nearest until_s (t <= until_s + half the frame interval, the median step of its times),
    with a comment saying so (nothing in it depends on how far the log has gone past until_s, so
    the table is the same, byte for byte, however far the run is extended). A run's segment ends
    within a step or so of its end time, so the frame a segment to until_s ended on is kept, and
    none of a later segment's."""
    comments = [ln for ln in lines if ln.startswith("#")]
    body = [ln for ln in lines if not ln.startswith("#")]
    if not body:
        sys.exit("campaign: an index table without a header")
    header, rows = body[0], body[1:]
    column = header.rstrip("\n").split(",").index("time_s")
    times = [float(r.split(",")[column]) for r in rows]
    steps = sorted(b - a for a, b in zip(times, times[1:]))
    half = steps[len(steps) // 2] / 2 if steps else 0.0
    kept = [r for r, t in zip(rows, times) if t <= until_s + half]
    note = f"# cut at t = {until_s:g} s: the frames with t <= {until_s:g} s + half the frame interval, {len(kept)} frames\n"
    return comments + [note, header] + kept


def indices(a, s):
    for run in s["runs"]:
        out = result(a, cp.in_folder(s["folder"], f"{run}-{s['suffix']}.csv"))
        if "until_s" in s:  # the whole log's table into a unique temporary, then its frames to until_s
            fd, whole = tempfile.mkstemp(prefix=f".{os.path.basename(out)}.", suffix=".whole", dir=os.path.dirname(out))
            os.close(fd)
            try:
                program(a, "tumble-analyze", f"{run}.h5", "--grid", s["grid"], "--csv", whole, *(
                    ["--heat-variant", s["heat_variant"]] if s["heat_variant"] else []), *(
                    ["--every", s["every"]] if s["every"] else []), "--force", "--quiet")
                with open(whole, newline="") as f:
                    lines = cut_table(f.readlines(), s["until_s"])
            finally:
                os.unlink(whole)
            publish(out, lambda f: f.writelines(lines))
            continue
        args = [f"{run}.h5", "--grid", s["grid"], "--csv", out]
        if s["plot"]:
            args += ["--plot", result(a, cp.in_folder(s["folder"], run))]
        if s["heat_variant"]:
            args += ["--heat-variant", s["heat_variant"]]
        if s["every"]:
            args += ["--every", s["every"]]
        program(a, "tumble-analyze", *args, "--force", "--quiet")


def info(a, s):
    for run in s["runs"]:
        text = program(a, "tumble-analyze", "info", f"{run}.h5").splitlines()[:12]
        publish(result(a, f"{run}-info.txt"), lambda f: f.write("".join(line + "\n" for line in text if not line.startswith("  made by"))))


def exposure(a, s):
    for run in s["runs"]:
        program(a, "tumble-analyze", f"{run}.h5", "--every", s["every"], "--bead-stats", result(a, f"{run}-exposure"),
                "--force", "--quiet")


def position_response(a, s):
    for run in s["runs"]:
        prefix = result(a, f"{run}-position-response")
        variant = s["heat_variant"] if s["heat_variant"] != "all" or s["variants_of"][run] else None
        args = [f"{run}.h5", "--grid", s["grid"], "--digits", "17"] + (["--heat-variant", variant] if variant else [])
        if "until_s" in s:  # the frames up to until_s (a frame of a segment to it ends within a step of it)
            import h5py
            with h5py.File(f"{run}.h5", "r") as f:
                times = f["particles/beads/position/time"][:]
            last = int((times <= s["until_s"] + 0.01).sum()) - 1
            args += ["--frames", f"0:{max(last, 0)}"]
        program(a, "tumble-analyze", *args, "--position-response", prefix, "--force", "--quiet")


def field_map(a, s):
    for run in s["runs"]:
        n, _ = frames_of(a, f"{run}.h5")
        program(a, "tumble-analyze", f"{run}.h5", "--frames", f"{int(n * s['from_fraction'])}:", "--grid", s["grid"],
                "--field-map", result(a, f"{run}-map"), "--radial-profile", result(a, f"{run}-radial"), "--force", "--quiet")


def run_temperature_range(log):
    """--range for all of a run's images alike: the beds' initial temperature to the 99th
    percentile of the last frame's (so that a bed warmed by under 1 K is not uniformly dark)."""
    import h5py
    import numpy as np
    with h5py.File(log, "r") as f:
        last = f["particles/beads/temperature/value"][-1].astype(np.float64)
        t0 = float(f["parameters/tumble"].attrs["initial_temperature_k"])
    hi = max(float(np.percentile(last, 99)), t0 + 0.01)
    return f"{t0 - 273.15:.3f}:{hi - 273.15:.3f}"


def images(a, s):
    for run in s["runs"]:
        n, t_last = frames_of(a, f"{run}.h5")
        t_range = run_temperature_range(f"{run}.h5") if s["temperature_range"] == "run" else s["temperature_range"]
        for t in s["times"][run]:
            frame = min(n - 1, round(t / t_last * (n - 1))) if t_last > 0 else 0  # frames evenly spaced in time
            for colour in s["colors"]:
                args = [f"{run}.h5", "--frame", frame, "--color", colour, "--size", s["size"],
                        "--out", result(a, f"{run}-{colour}-t{t:g}.png"), "--force", "--quiet"]
                if colour == "temperature" and t_range:
                    args += ["--range", t_range]
                program(a, "tumble-render", *args)


def runs_plot(a, s):
    program(a, "tumble-analyze", *[f"{r}.h5" for r in s["runs"]], "--grid", s["grid"], "--plot", result(a, s["prefix"]),
            "--force", "--quiet")


def report(a, s):
    for run in s["runs"]:
        os.makedirs(result(a, f"{run}-report"), exist_ok=True)
        program(a, "tumble-analyze", f"{run}.h5", "--grid", s["grid"], "--report", result(a, f"{run}-report"),
                "--force", "--quiet")


def runs_table(a, s):
    args = ["--campaign", a.campaign, "--root", a.root] + (["--until", f"{s['until_s']:g}"] if "until_s" in s else [])
    python(a, "runs_table.py", args + (["--duration", f"{a.duration:g}"] if a.duration else []) + s["runs"],
           result(a, a.outputs[0]))


def claims(a, s):
    b = s["beds"]
    python(a, "paper_claims.py", [result(a, f"{b[k]}-indices.csv") for k in ("mono", "bi_density", "bi_size")],
           result(a, "claims.md"))


def heat_variant_table(a, s):
    campaign = a.campaign_loaded
    args = ["--duration", f"{s['duration_s']:g}"]
    with tempfile.TemporaryDirectory(prefix="tumble-variants.") as scratch:  # each run's variants, a line each
        for run, csv in zip(s["runs"], s["csvs"]):
            variants = os.path.join(scratch, f"{run}.txt")
            publish_lines(variants, campaign.run(run).variants)
            args += ["--heat-variants", f"{s['beds'][run]}|{result(a, csv)}|{variants}"]
        python(a, "sensitivity_tables.py", args, result(a, a.outputs[0]))


def sensitivity_table(a, s):
    args = ["--duration", f"{s['duration_s']:g}"]
    for v in s["variants"]:
        name, bed, overrides, csv = v.split("|")
        args += ["--variant", f"{name}|{bed}|{overrides}|{result(a, csv)}"]
    for b in s["bases"]:
        bed, csv = b.split("|")
        args += ["--base", f"{bed}|{result(a, csv)}"]
    for g in s["grids"]:
        bed, grid, csv = g.split("|")
        args += ["--grid", f"{bed}|{grid}|{result(a, csv)}"]
    python(a, "sensitivity_tables.py", args, result(a, a.outputs[0]))


def sweep_figure(a, s):
    args = ["--x", s["x"], "--series", s["series"], "--x-label", s["x_label"], "--series-label", s["series_label"],
            "--population", s["population"],
            "--out", result(a, s["prefix"])]
    for run, axes in s["runs"].items():
        args += ["--run", f"{run}|{axes[s['x']]}|{axes[s['series']]}|{result(a, s['csvs'][run])}"]
    run_script(a, "sweep_figure.py", args)


def ensemble_stats(a, s):
    run_script(a, "ensemble_stats.py", ["--bed", s["bed"], "--out", result(a, f"ensemble-{s['bed']}"),
                                        *[result(a, c) for c in s["csvs"]]])


def triple_args(a, option, triples):
    """NAME|MONO|BI-DENSITY|BI-SIZE triples (campaign.bed_triples') as the scripts' options, with
    the tables' paths in the results folder."""
    args = []
    for r in triples:
        name, *csvs = r.split("|")
        args += [option, "|".join([name] + [result(a, c) for c in csvs])]
    return args


def ensemble_claims(a, s):
    args = ["--initial", f"{s['initial_s']:g}"] + triple_args(a, "--realization", s["realizations"])
    python(a, "ensemble_claims.py", args, result(a, a.outputs[0]))


def case_args(s):
    """--case BED|LOG.h5 for each bed: its m c from its run's resolved case."""
    return [x for bed, run in s.get("cases", {}).items() for x in ("--case", f"{bed}|{os.path.abspath(run + '.h5')}")]


def ensemble_answer(a, s):
    args = ["--window", f"{s['window_s']:g}"] + triple_args(a, "--realization", s["realizations"]) + case_args(s)
    python(a, "ensemble_answer.py", args, result(a, a.outputs[0]))


def normalised_answer(a, s):
    args = ["--window", f"{s['window_s']:g}"] + triple_args(a, "--realization", s["realizations"]) + case_args(s)
    if "until_s" in s:
        args += ["--until", f"{s['until_s']:g}"]
    if s.get("counterfactual"):
        args += ["--counterfactual", s["counterfactual"]]
    for split in s.get("splits", []):
        name, *csvs = split.split("|")
        args += ["--split", "|".join([name] + [result(a, c) for c in csvs])]
    python(a, "normalised_answer.py", args, result(a, a.outputs[0]))


def claims_robustness(a, s):
    args = ["--initial", f"{s['initial_s']:g}"] + triple_args(a, "--realization", s["realizations"])
    python(a, "claims_robustness.py", args, result(a, a.outputs[0]))


def counterfactual_effect(a, s):
    args = ["--window", f"{s['window_s']:g}"] + [x for t in s["at_s"] for x in ("--at", f"{t:g}")]
    args += [x for cf in s["counterfactuals"] for x in ("--counterfactual", cf)]
    for r in s["realizations"]:
        name, *csvs = r.split("|")
        args += ["--realization", "|".join([name] + [result(a, c) for c in csvs])]
    python(a, "counterfactual_effect.py", args, result(a, a.outputs[0]))


def reading_claims(a, s):
    args = ["--initial", f"{s['initial_s']:g}"] + (["--until", f"{s['until_s']:g}"] if "until_s" in s else [])
    python(a, "reading_claims.py", args + triple_args(a, "--reading", s["readings"]), result(a, a.outputs[0]))


def reading_combinations(a, s):
    with tempfile.TemporaryDirectory(prefix="tumble-variants.") as scratch:  # the variants by file, a line each
        variants = os.path.join(scratch, "variants.txt")
        publish_lines(variants, s["variants"])
        args = ["--initial", f"{s['initial_s']:g}", "--variants", variants]
        args += triple_args(a, "--realization", s["realizations"]) + [f"--check={result(a, c)}" for c in s["checks"]]
        python(a, "reading_combinations.py", args, result(a, a.outputs[0]))


def last_frame_of(table):
    """The frame index of an index table's last row (a table cut at until_s ends there)."""
    with open(table, newline="") as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    if not rows or "frame" not in rows[0]:
        sys.exit(f"campaign: {table}: no frames (is it tumble-analyze's index table?)")
    return int(rows[-1]["frame"])


def penetration_model(a, s):
    args = ["--times", s["times"]]
    measured = ["--times", s["times"]]
    for run, table in zip(s["runs"], s["csvs"]):
        args += ["--bed", f"{run}|{os.path.abspath(run + '.h5')}|{result(a, table)}"]
        for channel in s.get("channels", {}).get(run, [""]):
            name = run + (f"@{channel}" if channel else "")
            prefix = result(a, f"{name}-penetration")
            program(a, "tumble-analyze", f"{run}.h5", "--frames", f"0:{last_frame_of(result(a, table))}", "--penetration",
                    prefix, "--steady-from", f"{s['steady_from_s']:g}", *(["--heat-variant", channel] if channel else []),
                    "--force", "--quiet")
            measured += ["--bed", f"{name}|{prefix}-summary.csv|{prefix}.csv"]
    python(a, "penetration_model.py", args, result(a, a.outputs[0]))
    python(a, "penetration_table.py", measured, result(a, a.outputs[1]))


def indices_table(a, s):
    args = ["--times", s["times"]]
    for run, csv in zip(s["runs"], s["csvs"]):
        args += ["--bed", f"{run}|{result(a, csv)}"]
    python(a, "indices_table.py", args, result(a, a.outputs[0]))


def exposure_tables(a, s):
    args = ["--times", s["times"]]
    for run, csv in zip(s["runs"], s["csvs"]):
        args += ["--bed", f"{run}|{result(a, csv)}"]
    python(a, "exposure_tables.py", args, result(a, a.outputs[0]))


def main():
    ap = argparse.ArgumentParser()
    for key in ("campaign", "root", "bin", "results"):
        ap.add_argument(f"--{key}", required=True)
    ap.add_argument("--index", type=int, required=True)
    ap.add_argument("--duration", type=float)
    ap.add_argument("--only", default="")
    ap.add_argument("--run", help="an analysis of each run on its own: this run's part")
    a = ap.parse_args()
    try:
        campaign = cp.load(a.campaign, a.root, only=[n for n in a.only.split(",") if n], duration_s=a.duration)
    except cp.CampaignError as e:
        sys.exit(f"campaign: {e}")
    an = [x for x in campaign.analyses if x.index == a.index][0]
    s = dict(an.spec)
    a.outputs = an.outputs
    if a.run:
        s["runs"] = [a.run]
        a.outputs = an.per_run[a.run]
    for o in a.outputs:
        os.makedirs(os.path.dirname(result(a, o)) or a.results, exist_ok=True)
    a.campaign_loaded = campaign  # (heat_variant_table reads the runs' variants)
    getattr(sys.modules[__name__], cp.ANALYSIS_KINDS[an.kind].runner)(a, s)
    missing = [o for o in a.outputs if not os.path.exists(result(a, o))]
    if missing:
        sys.exit(f"campaign: analysis {an.index} ({an.kind}) did not write {', '.join(missing)}")


if __name__ == "__main__":
    main()
