"""Where a campaign's runs stand: per run, the time its log has reached (its last frame), the
segments done, and the run's duration; then the analyses' outputs present. Reads only.

    status.py CAMPAIGN.toml REPO BIN RUNS RESULTS [--only RUN,RUN] [--duration S]
"""
import os
import signal
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import campaign as cp  # noqa: E402
from run_segment import reached  # noqa: E402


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
        finished += done == len(ends)
        print(f"  {r.name:<{width}}  {state:>14} of {r.duration_s:g} s, {done}/{len(ends)} segments"
              + ("  (done)" if done == len(ends) else ""))
    outputs = [o for a in c.analyses for o in a.outputs]
    present = sum(os.path.exists(os.path.join(results, o)) for o in outputs)
    print(f"  {finished}/{len(c.runs)} runs done; {present}/{len(outputs)} analysis outputs present "
          "(an output older than its run's last segment is redone on the next run)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
