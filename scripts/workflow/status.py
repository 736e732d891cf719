"""Where a campaign's runs stand: per run, the time its log has reached (its last frame), the
segments done, and the run's duration; for a run going on now (its RUN.out written in the last
5 minutes), its pace and when it would end at that pace; then the analyses' outputs present.
Reads only. The pace is the last progress line's (over the present segment), scaled to the steps
a wall second between the run's two newest checkpoints where it has two: the pace of late.

    status.py CAMPAIGN.toml REPO BIN RUNS RESULTS [--only RUN,RUN] [--duration S]
"""
import glob
import os
import re
import signal
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import campaign as cp  # noqa: E402
from run_segment import reached  # noqa: E402


# tumble-sim's progress line (core/run_outputs.cpp, Progress::update), over the present segment.
PROGRESS = re.compile(r"tumbling t = ([0-9.]+) s \(([0-9.]+) %\), ([0-9]+) steps/s, ([0-9]+) s left")
RUNNING_WITHIN_S = 300


def recent_steps_per_s(log):
    """Steps a wall second between the log's two newest checkpoints (LOG.ckpt.STEP), or None."""
    points = []
    for path in glob.glob(glob.escape(log) + ".ckpt.*"):
        try:
            points.append((int(path.rsplit(".", 1)[1]), os.path.getmtime(path)))
        except (ValueError, OSError):
            continue
    points.sort()
    if len(points) < 2 or points[-1][1] - points[-2][1] < 1:
        return None
    return (points[-1][0] - points[-2][0]) / (points[-1][1] - points[-2][1])


def pace(out_path, log=None, segment_ends=()):
    """(t, simulated seconds per wall second) from a running run's last progress line, or None;
    with the log, scaled to its checkpoints' steps per second of late. The segment's end is the
    first of segment_ends past t, else the line's t over its per cent (printed to 0.1 %)."""
    try:
        if time.time() - os.path.getmtime(out_path) > RUNNING_WITHIN_S:
            return None
        with open(out_path, "rb") as f:
            f.seek(max(0, os.path.getsize(out_path) - 4096))
            tail = f.read().decode(errors="replace")
    except OSError:
        return None
    found = PROGRESS.findall(tail.replace("\r", "\n"))
    if not found:
        return None
    t, percent, steps_per_s, left = (float(v) for v in found[-1])
    if percent <= 0 or left <= 0:
        return None
    segment_end = min((e for e in segment_ends if e > t), default=t * 100 / percent)
    rate = (segment_end - t) / left
    recent = recent_steps_per_s(log) if log else None
    if recent and steps_per_s > 0:
        rate *= recent / steps_per_s  # the same time step: simulated time goes as the steps
    return t, rate


def pace_note(r, out_path, log=None):
    p = pace(out_path, log, r.segment_ends())
    if p is None:
        return ""
    t, rate = p
    hours = (r.duration_s - t) / rate / 3600 if rate > 0 else float("inf")
    return (f"; running: {rate * 3600:.3g} s of simulated time an hour of late, "
            f"at which pace it ends in about {hours:.2g} h")


def main():
    signal.signal(signal.SIGPIPE, signal.SIG_DFL)  # `--status | head` ends quietly
    file, root, bin_dir, runs, results = sys.argv[1:6]
    rest = sys.argv[6:]
    only = rest[rest.index("--only") + 1].split(",") if "--only" in rest else None
    duration = float(rest[rest.index("--duration") + 1]) if "--duration" in rest else None
    try:
        c = cp.load(file, root, only=only, duration_s=duration)
    except cp.CampaignError as e:
        print(e, file=sys.stderr)
        return 2
    print(f"campaign {os.path.basename(file)}: runs in {runs}, results in {results}")
    width = max(len(r.name) for r in c.runs)
    finished = 0
    for r in c.runs:
        log = os.path.join(runs, r.log())
        t = reached(bin_dir, log)
        ends = r.segment_ends()
        done = sum(os.path.exists(os.path.join(runs, r.marker(e))) for e in ends)
        state = "not started" if not os.path.exists(log) else f"t = {t:g} s" if t is not None else "no frame yet"
        whole = done == len(ends)
        finished += whole
        note = "  (done)" if whole else pace_note(r, os.path.join(runs, f"{r.name}.out"), log)
        print(f"  {r.name:<{width}}  {state:>14} of {r.duration_s:g} s, {done}/{len(ends)} segments" + note)
    outputs = [o for a in c.analyses for o in a.outputs]
    present = sum(os.path.exists(os.path.join(results, o)) for o in outputs)
    print(f"  {finished}/{len(c.runs)} runs done; {present}/{len(outputs)} analysis outputs present "
          "(an output older than its run's last segment is redone on the next run)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
