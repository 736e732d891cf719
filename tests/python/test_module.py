"""The Python module `tumble` (analysis/python/) against the programs, on a fresh run: its index
tables equal tumble-analyze's CSV (written with --digits 17, which round-trips every double) bit
for bit, over grids, frames of reference, populations, frame ranges and a heat variant; the per-
frame arrays match the log; errors carry the programs' one-line messages; arrays outlive the log;
a log still being written is read as far as it has got; the GIL is released during indices().

    TUMBLE_BIN=build/bin PYTHONPATH=build/python /usr/bin/python3 -m pytest tests/python/test_module.py
"""
import csv
import math
import os
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import tumble

BIN = os.environ["TUMBLE_BIN"]
SRC = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
TINY = ["--set", "drum.inner_diameter_m=0.1", "--set", "drum.depth_m=0.02", "--set", "drum.baffle_height_m=0.01",
        "--set", "settling.max_time_s=0.3", "--set", "populations.CA-3.count=435", "--set", "populations.PP-3.count=428"]


def sim(*args):
    subprocess.run([os.path.join(BIN, "tumble-sim"), os.path.join(SRC, "cases", "bi-density.toml"), *TINY, "--quiet", *args],
                   check=True, capture_output=True)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    d = tmp_path_factory.mktemp("run")
    log = str(d / "bd.h5")
    sim("--variant", "edem:heat.conductance_model=edem", "--out", log, "--duration", "0.5", "--threads", "1")
    return log


def analyze_csv(log, tmp, *args):
    out = str(tmp / "t.csv")
    subprocess.run([os.path.join(BIN, "tumble-analyze"), log, "--csv", out, "--digits", "17", "--force", "--quiet", *args],
                   check=True, capture_output=True)
    rows = list(csv.DictReader(line for line in open(out) if not line.startswith("#")))
    return rows


def assert_column_equals_csv(values, rows, column):
    """Each value of a column as the CSV's rows hold it: a word the same word, a number the same
    double bit for bit (the CSV at --digits 17), NaN where the CSV has nan."""
    for v, r in zip(values, rows):
        if isinstance(v, str):
            assert v == r[column], column
        else:
            want = float(r[column])
            assert (math.isnan(want) and math.isnan(v)) or float(v) == want, (column, v, r[column])


CASES = [
    ({}, []),
    ({"grid": "cartesian:5mm"}, ["--grid", "cartesian:5mm"]),
    ({"grid": "cylindrical:10mmx30deg", "frame_of_reference": "drum"}, ["--grid", "cylindrical:10mmx30deg", "--grid-frame", "drum"]),
    ({"populations": ["heavy=density>1000", "light=species=PP-3"]}, ["--population", "heavy=density>1000", "--population", "light=species=PP-3"]),
    ({"frames": "1:4", "every": 2, "min_beads": 5}, ["--frames", "1:4", "--every", "2", "--min-beads", "5"]),
    ({"heat_variant": "edem", "tsi_reference": "population"}, ["--heat-variant", "edem", "--tsi-reference", "population"]),
]


@pytest.mark.parametrize("kwargs,args", CASES)
def test_indices_equal_the_csv_bit_for_bit(run, tmp_path, kwargs, args):
    rows = analyze_csv(run, tmp_path, *args)
    with tumble.open(run) as log:
        table = log.indices(**kwargs)
    assert list(table) == [c for c in rows[0] if c != "log"]
    for column, values in table.items():
        assert len(values) == len(rows), column
        assert_column_equals_csv(values, rows, column)


def test_header_arrays_and_fields(run):
    log = tumble.open(run)
    h = log.header
    assert h["format"] == "1.3" and h["finished"]
    assert [v["name"] for v in h["heat_variants"]] == ["edem"]
    assert [s["name"] for s in h["species"]] == ["CA-3", "PP-3"]
    assert log.parameters["drum.inner_diameter_m"] == 0.1
    assert log.parameters["populations[0].count"] == 435 and isinstance(log.parameters["populations[0].count"], int)
    assert "[drum]" in log.case_text
    n = log.particle_count
    assert n == 863 and log.radius.shape == (n,) and log.species.shape == (n,)
    assert np.all(np.diff(log.times) > 0) and len(log.times) == log.frame_count == 6
    x = log.positions(-1)
    assert x.shape == (n, 3) and x.dtype == np.float32
    # The drum frame turns the lab's by -theta about z: the same distances from the axis.
    xd = log.positions(-1, "drum")
    assert np.allclose(np.hypot(x[:, 0], x[:, 1]), np.hypot(xd[:, 0], xd[:, 1]), atol=1e-6)
    theta = log.drum_angle[-1]
    assert np.allclose(xd[:, 0], x[:, 0] * np.cos(theta) + x[:, 1] * np.sin(theta), atol=1e-6)
    t = log.temperatures(-1)
    assert t.shape == (n,) and np.all(t >= 298.0)
    # The run's mean temperature observable against the beads' (quantized at 1 mK).
    assert abs(float(np.mean(t.astype(np.float64))) - log.observables()["mean_temperature"][-1]) < 1e-3
    te = log.temperatures(-1, heat_variant="edem")
    assert np.array_equal(te, log.field("temperature@edem", -1))
    assert not np.array_equal(te, t)
    episodes = log.field("wall_contact_episodes", -1)
    assert episodes.dtype == np.uint32 and episodes.shape == (n, len(h["wall_names"]))
    assert log.observables()["wall_heat"].shape == (log.frame_count, len(h["wall_names"]))


def test_arrays_outlive_the_log_and_a_closed_log_says_so(run):
    log = tumble.open(run)
    x, table = log.positions(0), log.indices(frames="last")
    log.close()
    del log
    assert x.shape[1] == 3 and np.isfinite(x).all() and len(table["tsi_k"]) == 1
    closed = tumble.open(run)
    closed.close()
    with pytest.raises(tumble.Error, match="the log is closed"):
        closed.positions(0)
    with pytest.raises(tumble.Error, match="the log is closed"):
        closed.indices()


def test_errors_are_the_programs_lines(run, tmp_path):
    with pytest.raises(tumble.Error, match=r"nope\.h5: no such file"):
        tumble.open(str(tmp_path / "nope.h5"))
    not_a_log = tmp_path / "text.h5"
    not_a_log.write_text("hello")
    with pytest.raises(tumble.Error, match="text.h5"):
        tumble.open(str(not_a_log))
    with tumble.open(run) as log:
        with pytest.raises(tumble.Error, match="cartesian:xmm"):
            log.indices(grid="cartesian:xmm")
        with pytest.raises(tumble.Error, match="frame 99: the log has 6 frames"):
            log.positions(99)
        with pytest.raises(tumble.Error, match="no per-bead field 'nope'"):
            log.field("nope", 0)
        with pytest.raises(tumble.Error, match="nope"):
            log.indices(heat_variant="nope")
    assert issubclass(tumble.Error, ValueError)


def test_low_level_functions_follow_their_equations():
    pop, cells = [5, 1, 10, 0], [10, 10, 20, 3]
    r = tumble.msi(pop, cells, 0.4, min_beads=10)
    c = np.array([0.5, 0.1, 0.5])
    assert r["cells_used"] == 3
    assert r["msi"] == pytest.approx(math.sqrt(np.sum((c - 0.4) ** 2) / 2), rel=1e-12)
    assert r["random_floor"] == pytest.approx(math.sqrt(0.4 * 0.6 * np.mean([0.1, 0.1, 0.05])), rel=1e-12)
    t = [300.0, 301.0, 303.0, 299.5]
    assert tumble.tsi(t) == pytest.approx(np.std(t, ddof=1), rel=1e-12)
    assert tumble.tsi_population([300.0, 302.0], 300.5) == pytest.approx(math.sqrt(0.25 + 2.25), rel=1e-12)
    v = tumble.variance_split([[300.0, 302.0], [310.0]])
    assert v["total"] == pytest.approx(np.var([300.0, 302.0, 310.0]), rel=1e-12)
    assert v["within"] + v["between"] == pytest.approx(v["total"], rel=1e-12)
    with pytest.raises(tumble.Error, match="differ in length"):
        tumble.msi([1], [1, 2], 0.5)
    assert "eq. 6" in tumble.msi.__doc__ and "eq. 7" in tumble.tsi.__doc__


def test_progress_and_the_gil(run):
    calls = []
    with tumble.open(run) as log:
        log.indices(progress=lambda done, total: calls.append((done, total)))
        assert calls == [(k, 6) for k in range(1, 7)]
        # indices() releases the GIL: this thread counts while another analyses.
        count, worker = 0, threading.Thread(target=lambda: [log.indices(grid="cartesian:2mm") for _ in range(20)])
        worker.start()
        while worker.is_alive():
            count += 1
        worker.join()
    assert count > 50


def test_a_log_being_written_is_read_as_far_as_it_has_got(tmp_path):
    log = str(tmp_path / "growing.h5")
    p = subprocess.Popen([os.path.join(BIN, "tumble-sim"), os.path.join(SRC, "cases", "bi-density.toml"), *TINY, "--quiet",
                          "--set", "time.frame_interval_s=0.02", "--out", log, "--duration", "3", "--threads", "1"])
    try:
        seen = 0
        deadline = time.time() + 300
        while seen < 3 and p.poll() is None and time.time() < deadline:
            time.sleep(0.2)
            try:
                with tumble.open(log) as growing:
                    seen = growing.frame_count
                    if seen >= 3:
                        table = growing.indices()
                        assert len(table["frame"]) == seen
                        assert not growing.header["finished"]
            except tumble.Error:
                pass  # not a log yet (settling)
        assert seen >= 3, "never saw the log grow"
    finally:
        p.wait()
    with tumble.open(log) as done:
        assert done.header["finished"] and done.frame_count > seen


def test_the_worked_example_runs_and_its_numbers_are_the_modules(run, tmp_path):
    out = str(tmp_path / "map")
    subprocess.run(["/usr/bin/python3", os.path.join(SRC, "docs", "examples", "msi_vs_cell_size.py"), run, out, "--sizes", "5,10"],
                   check=True, capture_output=True, env={**os.environ})
    assert os.path.getsize(out + ".png") > 1000
    rows = list(csv.reader(open(out + ".csv")))
    with tumble.open(run) as log:
        t = log.indices(grid="cartesian:10mm", min_beads=5)
    want = t["msi_CA-3"] - t["msi_floor_CA-3"]
    assert rows[2][0] == "10"
    assert [float(v) for v in rows[2][1:]] == pytest.approx(list(want), rel=1e-8, nan_ok=True)


def analyze_table(log, tmp, option, *args):
    """tumble-analyze's per-bead table (--bead-stats, --radial-profile, --field-map) at 17 digits."""
    prefix = str(tmp / "b")
    subprocess.run([os.path.join(BIN, "tumble-analyze"), log, option, prefix, "--digits", "17", "--force", "--quiet", *args],
                   check=True, capture_output=True)
    return list(csv.DictReader(line for line in open(prefix + ".csv") if not line.startswith("#")))


BEAD_CASES = [
    ("bead_stats", {}, "--bead-stats", []),
    ("bead_stats", {"frames": "2:5", "every": 2, "heat_variant": "edem"}, "--bead-stats", ["--frames", "2:5", "--every", "2", "--heat-variant", "edem"]),
    ("radial_profile", {}, "--radial-profile", []),
    ("radial_profile", {"bin_m": 0.004, "per_frame": True}, "--radial-profile", ["--radial-bin", "4mm", "--per-frame"]),
    ("field_map", {}, "--field-map", []),
    ("field_map", {"grid": "cylindrical:10mmx30deg", "frame_of_reference": "drum", "min_beads": 3},
     "--field-map", ["--grid", "cylindrical:10mmx30deg", "--grid-frame", "drum", "--min-beads", "3"]),
]


@pytest.mark.parametrize("method,kwargs,option,args", BEAD_CASES)
def test_bead_analyses_equal_the_csv_bit_for_bit(run, tmp_path, method, kwargs, option, args):
    rows = analyze_table(run, tmp_path, option, *args)
    with tumble.open(run) as log:
        table = getattr(log, method)(**kwargs)
    assert list(table) == list(rows[0])
    for column, values in table.items():
        assert len(values) == len(rows), column
        assert_column_equals_csv(values, rows, column)


def test_the_bead_analyses_report_progress(run):
    calls = []
    with tumble.open(run) as log:
        log.field_map(frames="1:3", progress=lambda done, total: calls.append((done, total)))
    assert calls == [(1, 3), (2, 3), (3, 3)]


# Every method of a freshly opened log from several threads at once, in a fresh interpreter each
# time (a static first made inside a call is made on the first call of a process: issue 45's
# deadlock was there), under a time-out; 20 times in a row, under python3 -X dev.
THREADS_SCRIPT = r"""
import sys, threading
import tumble
log = tumble.open(sys.argv[1])
calls = [
    lambda: log.indices(), lambda: log.temperatures(0), lambda: log.temperatures(-1, heat_variant="edem"),
    lambda: log.positions(0), lambda: log.positions(1, frame_of_reference="drum"), lambda: log.field("temperature", 0),
    lambda: log.observables(), lambda: log.header, lambda: log.parameters, lambda: log.times, lambda: log.steps,
    lambda: log.radius, lambda: log.species, lambda: log.drum_angle, lambda: log.frame_count, lambda: log.case_text,
    lambda: log.bead_stats(frames="last"), lambda: log.radial_profile(frames="last"), lambda: log.field_map(frames="last"),
    lambda: tumble.msi([1, 2], [3, 4], 0.5, 1), lambda: tumble.tsi([1.0, 2.0]),
]
errors = []
def work(k):
    try:
        for j in range(len(calls)):
            calls[(j + k) % len(calls)]()
    except Exception as e:
        errors.append(repr(e))
threads = [threading.Thread(target=work, args=(k,)) for k in range(8)]
for t in threads:
    t.start()
for t in threads:
    t.join()
print("errors:", errors)
sys.exit(1 if errors else 0)
"""


def test_every_method_from_many_threads_on_a_fresh_log_never_hangs(run):
    import sys
    for attempt in range(20):
        p = subprocess.run([sys.executable, "-X", "dev", "-c", THREADS_SCRIPT, run], capture_output=True, text=True, timeout=120)
        assert p.returncode == 0, f"try {attempt}: {p.stdout} {p.stderr}"


def test_bad_arguments_are_one_error(run):
    with pytest.raises(tumble.Error, match="NUL character"):
        tumble.open(run + "\x00x")
    with pytest.raises(tumble.Error, match="bed_fraction 2"):
        tumble.msi([1, 2], [3, 4], 2.0)
    with pytest.raises(tumble.Error, match="bed_fraction -1"):
        tumble.msi([1, 2], [3, 4], -1.0)
    with pytest.raises(tumble.Error, match="bed_fraction nan"):
        tumble.msi([1, 2], [3, 4], float("nan"))
    with pytest.raises(tumble.Error, match="cell 1: population_in_cell 9 is more than its beads_in_cell 4"):
        tumble.msi([1, 9], [3, 4], 0.5)


PANDAS_CASES = [("indices", None, "time_s"), ("bead_stats", "--bead-stats", "time_s"),
                ("radial_profile", "--radial-profile", None), ("field_map", "--field-map", "cell")]


@pytest.mark.parametrize("method,option,index", PANDAS_CASES)
def test_to_pandas_equals_the_csv_bit_for_bit(run, tmp_path, method, option, index):
    """Every table's DataFrame: the CSV's columns (Log.indices without the log's name), values bit
    for bit at --digits 17, counts as int64, indexed by the frame time (a field map by its cell)."""
    import pandas  # scripts/setup.sh installs python3-pandas: the tutorial needs it
    rows = analyze_csv(run, tmp_path) if option is None else analyze_table(run, tmp_path, option)
    with tumble.open(run) as log:
        table = getattr(log, method)()
    frame = table.to_pandas()
    assert isinstance(frame, pandas.DataFrame)
    assert frame.index.name == index
    flat = frame.reset_index() if index else frame
    columns = [c for c in rows[0] if c != "log"]
    assert list(frame.columns) == [c for c in columns if c != index]  # the index's column is the index
    assert sorted(flat.columns) == sorted(columns)
    assert len(flat) == len(rows)
    for column in columns:
        values = flat[column].tolist()
        if str(flat[column].dtype) == "int64":
            assert table.units[column] == "1", column
        assert_column_equals_csv(values, rows, column)
    assert table.units["time_s" if index == "time_s" else columns[1]] in ("s", "1", "m", "")


def test_pandas_is_optional_at_import(run):
    script = ("import sys; sys.modules['pandas'] = None\n"
              "import tumble\n"
              "t = tumble.open(sys.argv[1]).indices(frames='last')\n"
              "assert t['frame'][0] >= 0\n"
              "try:\n    t.to_pandas()\nexcept ImportError as e:\n    print(e)\n")
    r = subprocess.run([sys.executable, "-c", script, run], capture_output=True, text=True, env={**os.environ})
    assert r.returncode == 0, r.stderr
    assert "to_pandas needs pandas (Debian: apt-get install python3-pandas)" in r.stdout
