"""scripts/campaign --status's pace of a running run (scripts/workflow/status.py): read from the
last progress line of RUN.out, shown only while that file is being written.

    /usr/bin/python3 -m pytest tests/python/test_campaign_status.py
"""
import os
import sys
import time
from types import SimpleNamespace

import pytest

SRC = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
sys.path.insert(0, os.path.join(SRC, "scripts", "workflow"))
import status  # noqa: E402

LINES = ("# campaign c.toml: tumble-sim --resume r.h5 --duration 10 --threads 1\n"
         "tumbling t = 2.000 s (20.0 %), 11 steps/s, 20000 s left\n"
         "tumbling t = 4.000 s (40.0 %), 12 steps/s, 12000 s left\n")


def test_pace_is_the_last_progress_lines_simulated_time_per_wall_second(tmp_path):
    out = tmp_path / "r.out"
    out.write_text(LINES)
    t, rate = status.pace(str(out))
    # 40 % of a segment ending at 10 s, its 6 s left in 12000 s.
    assert t == 4.0 and rate == pytest.approx(6 / 12000, rel=1e-12)
    run = SimpleNamespace(duration_s=120.0)
    assert "1.8 s of simulated time an hour" in status.pace_note(run, str(out))
    assert "ends in about 64 h" in status.pace_note(run, str(out))  # 116 s at 1.8 s an hour


def test_pace_reads_lines_a_terminal_would_overwrite(tmp_path):
    out = tmp_path / "r.out"
    out.write_text(LINES.replace("\n", "\r") + "tumbling t = 5.000 s (50.0 %), 12 steps/s, 10000 s left")
    assert status.pace(str(out))[0] == 5.0


@pytest.mark.parametrize("text", ["", "# nothing yet\n", "tumbling t = 0.000 s (0.0 %), 0 steps/s, 0 s left\n"])
def test_no_pace_without_a_progress_line_that_says_one(tmp_path, text):
    out = tmp_path / "r.out"
    out.write_text(text)
    assert status.pace(str(out)) is None
    assert status.pace_note(SimpleNamespace(duration_s=1.0), str(out)) == ""


def test_no_pace_for_a_run_not_written_lately_nor_for_a_missing_file(tmp_path):
    out = tmp_path / "r.out"
    out.write_text(LINES)
    old = time.time() - status.RUNNING_WITHIN_S - 60
    os.utime(out, (old, old))
    assert status.pace(str(out)) is None
    assert status.pace(str(tmp_path / "absent.out")) is None
