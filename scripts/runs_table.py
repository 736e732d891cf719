#!/usr/bin/env python3
"""A campaign's runs as a table, from the markers its segments left in the runs folder (the
current folder): per run its case, seed and overrides, the segments done, the time reached, the
time step, the speed and the energy balance.

    python3 scripts/runs_table.py --campaign FILE --root REPO [--until S] [--duration S] RUN ...

Each marker (RUN.to-Ts.done, run_segment.py's) holds the closing line of the invocation that
ended its segment: a segment resumed after an interruption reports only the part after its
checkpoint. With --until, only the segments ending by S count, so that a run extended past S
leaves the table as it was. --duration: as the campaign was run (scripts/campaign --duration).
Prints Markdown; a run without a marker is listed as not started.
"""
import argparse
import json
import os
import re
import statistics
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "workflow"))
import campaign as cp  # noqa: E402

SUMMARY = re.compile(r"simulated (?P<sim>[0-9.e+-]+) s in (?P<steps>\d+) steps of (?P<dt>[0-9.e+-]+) s, "
                     r"(?P<wall>[0-9.e+-]+) s wall: (?P<rate>[0-9.e+-]+) particle-steps/s on (?P<on>[^(]+?) \(.*"
                     r"energy balance residual (?P<residual>[0-9.e+-]+)")


def segments(run, until):
    """The run's markers up to until (all with None), read: [(end, reached, the summary's fields or None)]."""
    found = []
    for end in run.segment_ends():
        if until is not None and end > until + 1e-9:
            break
        marker = run.marker(end)
        if not os.path.exists(marker):
            break
        with open(marker) as f:
            m = json.load(f)
        fields = SUMMARY.search(m.get("summary", ""))
        found.append((end, float(m["reached_s"]), fields.groupdict() if fields else None))
    return found


def row(run, until):
    done = segments(run, until)
    ends = [e for e in run.segment_ends() if until is None or e <= until + 1e-9]
    overrides = ", ".join(f"`{o}`" for o in run.overrides) or "–"
    head = f"| {run.name} | `cases/{run.case}` | {run.seed if run.seed is not None else 'the case’s'} | {overrides} |"
    if not done:
        return head + f" 0/{len(ends)} | not started | – | – | – | – |"
    ran = [f for _, _, f in done if f]
    rates = [float(f["rate"]) for f in ran]
    rate = f"{statistics.median(rates):.3g} ({min(rates):.3g}–{max(rates):.3g})" if rates else "–"
    dts = sorted({f["dt"] for f in ran})
    on = " / ".join(sorted({f["on"] for f in ran})) or "–"
    residual = f"{max(float(f['residual']) for f in ran):.2g}" if ran else "–"
    return (head + f" {len(done)}/{len(ends)} | {done[-1][1]:g} | {', '.join(dts) or '–'} | {rate} | {on} | "
            f"{residual} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--campaign", required=True)
    ap.add_argument("--root", required=True)
    ap.add_argument("--until", type=float)
    ap.add_argument("--duration", type=float)
    ap.add_argument("runs", nargs="+")
    a = ap.parse_args()
    try:
        c = cp.load(a.campaign, a.root, duration_s=a.duration)
        runs = [c.run(n) for n in a.runs]
    except cp.CampaignError as e:
        sys.exit(f"runs_table.py: {e}")
    except KeyError as e:
        sys.exit(f"runs_table.py: {a.campaign}: no run {e}")
    span = f", their segments to {a.until:g} s" if a.until is not None else ""
    lines = [f"The runs of `{c.file}`{span}, from the markers their segments left (each segment's "
             "closing line: a segment resumed after an interruption reports only its part after the checkpoint).", "",
             "| run | case | seed | overrides | segments | reached (s) | time step (s) | particle-steps/s, median "
             "(min–max) | on | energy balance residual, max |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    lines += [row(r, a.until) for r in runs]
    print("\n".join(lines))


if __name__ == "__main__":
    main()
