"""Every run of a campaign checked by tumble-sim --check (its case with the run's overrides, seed
and heat variants), so that a bad run is the case loader's own one line, before anything runs.

    check_runs.py CAMPAIGN.toml REPO TUMBLE_SIM [--only RUN,RUN]
"""
import os
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import campaign as cp  # noqa: E402
from publish import publish_lines  # noqa: E402


def main():
    file, root, sim = sys.argv[1:4]
    only = sys.argv[5].split(",") if len(sys.argv) > 5 and sys.argv[4] == "--only" else None
    try:
        c = cp.load(file, root, only=only)
    except cp.CampaignError as e:
        print(e, file=sys.stderr)
        return 2

    def check(run):
        variants = os.path.join(scratch, f"{run.name}.variants.txt")
        publish_lines(variants, run.variants)
        p = subprocess.run([sim, *run.sim_arguments(root, variants), "--check"], capture_output=True, text=True)
        return run, p

    with tempfile.TemporaryDirectory(prefix="tumble-check.") as scratch, \
            ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
        for run, p in pool.map(check, c.runs):
            if p.returncode != 0:
                line = (p.stderr.strip().splitlines() or ["tumble-sim --check failed"])[0]
                print(f"{c.file}: runs: {run.name}: {line}", file=sys.stderr)
                return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
