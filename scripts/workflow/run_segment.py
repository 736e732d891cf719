"""One job of a campaign: take a run to the end of a segment, in the runs folder (the job's working
directory), and leave the segment's marker file.

    run_segment.py --campaign FILE --root REPO --bin DIR --run NAME --end S --threads N --ranks N --marker FILE

- No log yet: a new run, `tumble-sim CASE --set ... --variant ... --out NAME.h5 --duration S`;
  NAME.run.json records the run's identity (case, seed, overrides, variants) beside it.
- A log that has reached S already: nothing to run; the marker takes the segment's closing line
  from runs.txt, where it was recorded when the segment ran, and the time of the frame the segment
  ended on, not the log's last.
- A log with checkpoints: `tumble-sim --resume NAME.h5 --duration S` (from its newest good one,
  extended when S grows): an interrupted campaign loses at most a checkpoint interval per run.
- A log this campaign made that never reached its first checkpoint: started again.
- A log made otherwise (no NAME.run.json), or with another identity: refused, one line, nothing
  touched: the user moves it away or renames the run.

Ranks > 1: tumble-sim under `mpirun -np N` (TUMBLE_MPIRUN names another launcher, e.g. srun).
tumble-sim's lines go to NAME.out; a failure prints the run's name and its last lines, exit 1.
Each finished segment adds a line to runs.txt (date, run, commit, command, rate).
"""
import argparse
import datetime
import glob
import json
import os
import re
import shlex
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import campaign as cp  # noqa: E402
from publish import FileRuleError, append_text, open_append, publish, publish_lines  # noqa: E402


# A log counts as having reached a segment's end S from its first frame at S - END_TOLERANCE_S
# on (tumble-sim ends a run on the step that reaches its duration, within a time step of it).
END_TOLERANCE_S = 0.01


def fail(message):
    print(f"campaign: {message}", file=sys.stderr)
    sys.exit(1)


def log_frames(bin_dir, log):
    """(the run frames' count, the last one's time) from tumble-analyze info, or None when the log
    is not there, has no frame or cannot be read."""
    if not os.path.exists(log):
        return None
    p = subprocess.run([os.path.join(bin_dir, "tumble-analyze"), "info", log], capture_output=True, text=True)
    m = re.search(r"^frames: (\d+), t = \S+ \.\. (\S+) s", p.stdout, re.M)
    return (int(m.group(1)), float(m.group(2))) if p.returncode == 0 and m else None


def reached(bin_dir, log):
    """The simulated time of the log's last frame, or None."""
    frames = log_frames(bin_dir, log)
    return frames[1] if frames else None


def segment_reached(log, end):
    """The time of the log's first frame at or past end - END_TOLERANCE_S, to tumble-analyze info's
    6 significant digits: the frame a segment to end stopped on, since tumble-sim ends a run on the
    frame at its duration. For the marker of a segment redone with the log already past its end:
    how far the segment went, not how far the log has gone since. None when the log has no such
    frame or cannot be read."""
    import h5py
    try:
        with h5py.File(log, "r") as f:
            times = f["particles/beads/position/time"][:]
    except (OSError, KeyError):
        return None
    past = times[times >= end - END_TOLERANCE_S]
    return float(f"{past[0]:g}") if len(past) else None


def recorded_summary(run_name, end, record="runs.txt"):
    """The closing line that runs.txt recorded for the run's segment to end (its last record: a
    line `DATE RUN commit C: COMMAND => SUMMARY` whose COMMAND has --duration END), or None. A
    segment redone with the log already past its end (Snakemake redoes a job whose command changed:
    another --bin, --threads) keeps the rate and residual it was run with."""
    found = None
    if not os.path.exists(record):
        return None
    with open(record, errors="replace") as f:
        for line in f:
            fields = line.rstrip("\n").split(" ", 2)
            if len(fields) < 3 or fields[1] != run_name or " => " not in fields[2] or ": " not in fields[2]:
                continue
            command, summary = fields[2].split(": ", 1)[1].split(" => ", 1)
            try:
                words = shlex.split(command)
                duration = float(words[words.index("--duration") + 1])
            except (ValueError, IndexError):
                continue
            if abs(duration - end) < 1e-9:
                found = summary
    return found


def main():
    try:
        segment()
    except FileRuleError as e:
        fail(str(e))


def check_identity(run, log, spec_file, where):
    """A log there must be this campaign's, made with the run's identity; else the job stops, the log untouched."""
    if not os.path.exists(log):
        return
    identity = run.identity()
    if not os.path.exists(spec_file):
        fail(f"run {run.name}: {where}/{log} exists and this campaign did not make it (no {spec_file} beside it); "
             "move it away or rename the run")
    with open(spec_file) as f:
        made = json.load(f)
    changed = [k for k in identity if made.get(k) != identity[k]]
    if changed:
        fail(f"run {run.name}: {where}/{log} was made with another {', '.join(changed)} "
             f"({'; '.join(f'{k}: {made.get(k)!r} then, {identity[k]!r} now' for k in changed)}); "
             "move it away or rename the run")


def run_command(a, run, command, out, where):
    """tumble-sim (under the launcher for ranks) with its lines into RUN.out; its summary line and
    the time its log reached, recorded in runs.txt; the job stops with its last lines if it fails."""
    if a.ranks > 1:
        command = shlex.split(os.environ.get("TUMBLE_MPIRUN", "mpirun")) + ["-np", str(a.ranks)] + command
    print(f"campaign: run {run.name} to {a.end:g} s: {shlex.join(command)}", flush=True)
    with os.fdopen(open_append(out), "a") as f:
        f.write(f"# campaign {os.path.basename(a.campaign)}: {shlex.join(command)}\n")
        f.flush()
        status = subprocess.run(command, stdout=f, stderr=subprocess.STDOUT).returncode
    if status != 0:
        with open(out, errors="replace") as f:
            last = f.readlines()[-5:]
        fail(f"run {run.name} failed (tumble-sim exit {status}); its last lines, from {where}/{out}:\n"
             + "".join("  " + line for line in last).rstrip())
    with open(out, errors="replace") as f:
        lines = [line for line in f if line.startswith("tumble-sim: simulated")]
    summary = lines[-1].strip().removeprefix("tumble-sim: ") if lines else "done"
    t = reached(a.bin, run.log())
    if t is None or t < a.end - END_TOLERANCE_S:
        fail(f"run {run.name}: tumble-sim ended at t = {t} s, short of the segment's {a.end:g} s")
    commit = subprocess.run(["git", "-C", a.root, "rev-parse", "--short", "HEAD"], capture_output=True,
                            text=True).stdout.strip() or "unknown"
    stamp = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    append_text("runs.txt", f"{stamp} {run.name} commit {commit}: {shlex.join(command)} => {summary}\n")
    return summary, t


def segment():
    ap = argparse.ArgumentParser()
    for key in ("campaign", "root", "bin", "run", "marker"):
        ap.add_argument(f"--{key}", required=True)
    ap.add_argument("--end", type=float, required=True)
    ap.add_argument("--threads", type=int, required=True)
    ap.add_argument("--ranks", type=int, required=True)
    a = ap.parse_args()
    try:
        run = cp.load(a.campaign, a.root).run(a.run)
    except cp.CampaignError as e:
        fail(str(e))
    log, spec_file, out = run.log(), f"{run.name}.run.json", f"{run.name}.out"
    where = os.getcwd()
    # The files this job appends to, refused before anything runs when a link or no regular file
    # stands at their names (it would be written through).
    for appended in (out, "runs.txt"):
        os.close(open_append(appended))
    check_identity(run, log, spec_file, where)
    t = reached(a.bin, log)
    sim = os.path.join(a.bin, "tumble-sim")
    if t is not None and t >= a.end - END_TOLERANCE_S:
        summary = recorded_summary(run.name, a.end) or f"reached t = {t:g} s already"
        t = segment_reached(log, a.end) or t
    else:
        if os.path.exists(log) and glob.glob(glob.escape(log) + ".ckpt.*"):
            command = [sim, "--resume", log, "--duration", f"{a.end:g}", "--threads", str(a.threads)]
        else:
            # A new run, or one of ours that never reached a checkpoint: it starts (again).
            publish(spec_file, lambda f: json.dump(run.identity(), f, indent=1, sort_keys=True))
            if run.variants:  # by file: a command line of any number of variants stays short
                publish_lines(run.variants_file(), run.variants)
            command = [sim] + run.sim_arguments(a.root) + ["--out", log, "--duration", f"{a.end:g}", "--threads",
                                                           str(a.threads)] + (["--force"] if os.path.exists(log) else [])
        summary, t = run_command(a, run, command, out, where)
    print(f"campaign: run {run.name}: {summary}")
    publish(a.marker, lambda f: f.write(json.dumps({"run": run.name, "end_s": a.end, "reached_s": t, "summary": summary}) + "\n"))


if __name__ == "__main__":
    main()
