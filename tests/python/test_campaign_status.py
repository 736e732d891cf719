"""scripts/campaign --status's pace of a running run (scripts/workflow/status.py): read from the
last progress line of RUN.out, scaled to the steps a second between the log's two newest
checkpoints, shown only while that file is being written.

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
    # The segment's end from the campaign where it is known (the line's per cent is rounded).
    assert status.pace(str(out), None, (0.0, 10.0, 20.0))[1] == pytest.approx(6 / 12000, rel=1e-12)
    out.write_text(LINES + "tumbling t = 0.043 s (0.4 %), 90 steps/s, 2306 s left\n")
    assert status.pace(str(out), None, (10.0, 20.0))[1] == pytest.approx((10 - 0.043) / 2306, rel=1e-12)
    out.write_text(LINES)
    run = SimpleNamespace(duration_s=120.0, segment_ends=lambda: [10.0 * k for k in range(1, 13)])
    assert "1.8 s of simulated time an hour of late" in status.pace_note(run, str(out))
    assert "ends in about 64 h" in status.pace_note(run, str(out))  # 116 s at 1.8 s an hour


def test_pace_of_late_is_the_checkpoints_steps_a_second_against_the_segments(tmp_path):
    out, log = tmp_path / "r.out", tmp_path / "r.h5"
    out.write_text(LINES)  # 12 steps/s over the segment
    now = time.time()
    for step, age in ((1000, 500), (3000, 400), (2000, 450)):  # the two newest: 2000 steps in 100 s
        (tmp_path / f"r.h5.ckpt.{step:012d}").write_bytes(b"")
        os.utime(tmp_path / f"r.h5.ckpt.{step:012d}", (now - age, now - age))
    t, rate = status.pace(str(out), str(log))
    assert t == 4.0 and rate == pytest.approx(6 / 12000 * 20 / 12, rel=1e-9)
    # One checkpoint, or none: the segment's pace.
    for step in (1000, 2000):
        os.remove(tmp_path / f"r.h5.ckpt.{step:012d}")
    assert status.pace(str(out), str(log))[1] == pytest.approx(6 / 12000, rel=1e-12)
    assert status.recent_steps_per_s(str(tmp_path / "none.h5")) is None


def test_pace_reads_lines_a_terminal_would_overwrite(tmp_path):
    out = tmp_path / "r.out"
    out.write_text(LINES.replace("\n", "\r") + "tumbling t = 5.000 s (50.0 %), 12 steps/s, 10000 s left")
    assert status.pace(str(out))[0] == 5.0


@pytest.mark.parametrize("text", ["", "# nothing yet\n", "tumbling t = 0.000 s (0.0 %), 0 steps/s, 0 s left\n"])
def test_no_pace_without_a_progress_line_that_says_one(tmp_path, text):
    out = tmp_path / "r.out"
    out.write_text(text)
    assert status.pace(str(out)) is None
    assert status.pace_note(SimpleNamespace(duration_s=1.0, segment_ends=lambda: [1.0]), str(out)) == ""


def test_no_pace_for_a_run_not_written_lately_nor_for_a_missing_file(tmp_path):
    out = tmp_path / "r.out"
    out.write_text(LINES)
    old = time.time() - status.RUNNING_WITHIN_S - 60
    os.utime(out, (old, old))
    assert status.pace(str(out)) is None
    assert status.pace(str(tmp_path / "absent.out")) is None
