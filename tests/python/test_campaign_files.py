"""The campaign scripts (scripts/campaign, scripts/workflow/) keep the programs' file rule (issue 45):
every path a campaign writes lies inside its folders and is never a run's own file; nothing is
written through a planted link; no file of a log another process is writing is replaced; the
plan is bounded before it is made; any path or name reaches Snakemake as it is. Each bad row: exit
2 (or 1 once running), one line, and no entry of the folder changed.

    TUMBLE_BIN=build/bin /usr/bin/python3 -m pytest tests/python/test_campaign_files.py
"""
import fcntl
import os
import struct
import subprocess
import sys

import pytest

SRC = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
BIN = os.environ.get("TUMBLE_BIN", os.path.join(SRC, "build", "bin"))
sys.path.insert(0, os.path.join(SRC, "scripts", "workflow"))
import publish  # noqa: E402

TINY = ('set = ["drum.inner_diameter_m=0.1", "drum.depth_m=0.02", "drum.baffle_height_m=0.01", "settling.max_time_s=0.3", '
        '"checkpoint.interval_s=0.05", "populations.CA-3.count=870"]\n')
CAMPAIGN = ('[campaign]\ndescription = "one tiny run"\nduration_s = 0.1\nthreads = 1\nmemory_mb = 500\n\n'
            '[[runs]]\nname = "mono"\ncase = "mono.toml"\n' + TINY + 'variants = ["edem:heat.conductance_model=edem"]\n\n'
            '[[analyses]]\nkind = "info"\nruns = ["mono"]\n')


def snapshot(folder):
    """Every entry under folder, not following links: kind, size, mtime, link target, bytes."""
    out = {}
    for top, dirs, files in os.walk(folder):
        for name in dirs + files:
            p = os.path.join(top, name)
            st = os.lstat(p)
            entry = (st.st_mode, st.st_size, st.st_mtime_ns)
            if os.path.islink(p):
                entry += (os.readlink(p),)
            elif os.path.isfile(p):
                with open(p, "rb") as f:
                    entry += (f.read(),)
            out[p] = entry
    return out


def campaign(path, *args, timeout=300):
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    return subprocess.run([os.path.join(SRC, "scripts", "campaign"), str(path), "--bin", BIN, *args], capture_output=True,
                          text=True, timeout=timeout, env=env)


def refused(tmp_path, text, expected, *args, status=2, name="c.toml"):
    """A campaign file refused in one line matching expected, nothing in tmp_path changed."""
    f = tmp_path / name
    f.write_text(text)
    (tmp_path / "precious.txt").write_text("the user's own")
    before = snapshot(tmp_path)
    p = campaign(f, "--runs", str(tmp_path / "runs"), "--results", str(tmp_path / "results"), *args, timeout=60)
    lines = p.stderr.strip().splitlines()
    assert p.returncode == status, p.stdout + p.stderr
    assert len(lines) == 1, p.stderr
    assert expected in lines[0], lines[0]
    assert snapshot(tmp_path) == before


ANALYSIS = '\n[[analyses]]\nkind = "{kind}"\nruns = ["mono"{more}]\n{key} = "{value}"\n'
CONFINED = [
    ("runs-table", "", "out", "../a.h5", "analyses[1].out: '../a.h5': leads out of the results folder"),
    ("runs-table", "", "out", "{tmp}/precious.txt", "an absolute path; a campaign writes only inside its results folder"),
    ("runs-table", "", "out", "mono.h5", "has the name of a run's own file"),
    ("runs-table", "", "out", "runs.txt", "has the name of a run's own file"),
    ("runs-table", "", "out", "x/../../up.md", "leads out of the results folder"),
    ("runs-table", "", "out", ".snakemake/log.md", "inside Snakemake's own folder"),
    ("indices", "", "suffix", "../../x", "analyses[1].suffix: '../../x': leads out of the results folder"),
    ("indices", "", "folder", "../up", "analyses[1].folder: '../up': a folder inside the results folder"),
    ("runs-plot", ', "mono"', "prefix", "../y", "analyses[1].prefix: '../y': leads out of the results folder"),
]


@pytest.mark.parametrize("kind,more,key,value,expected", CONFINED)
def test_every_path_a_campaign_writes_lies_inside_its_folders(tmp_path, kind, more, key, value, expected):
    text = CAMPAIGN + ANALYSIS.format(kind=kind, more=more, key=key, value=value.format(tmp=tmp_path))
    refused(tmp_path, text, expected)


BOUNDS = [
    (CAMPAIGN.replace("duration_s = 0.1", "duration_s = 1e7\nsegment_s = 1e-6"), (),
     "runs[0].segment_s: 1e-06 s cuts 1e+07 s into 1e+13 segments; at most 10000"),
    (CAMPAIGN.replace("duration_s = 0.1", "duration_s = 1e8"), (), "runs[0].duration_s: 1e+08 s: at most 1e+07"),
    (CAMPAIGN, ("--duration", "99999999999999999999"), "--duration 1e+20: expected seconds in (0, 1e+07]"),
    (CAMPAIGN.replace("duration_s = 0.1", "duration_s = 1\nsegment_s = 0.001"), ("--duration", "1000"),
     "--duration 1000: cuts the run 'mono' into more than 10000 segments of 0.001 s"),
    (CAMPAIGN + '\n[[analyses]]\nkind = "images"\nruns = ["mono"]\nevery_s = 1e-12\n', (),
     "analyses[1].every_s: 1e-12 s makes 1e+11 images of the run 'mono'; at most 10000"),
    (CAMPAIGN.split("[[runs]]")[0] + '[[sweeps]]\nname = "a{a}b{b}c{c}d{d}e{e}f{f}"\ncase = "mono.toml"\n'
     + "".join(f"[sweeps.axes.{x}]\n" + "".join(f'"{k}" = []\n' for k in range(40)) for x in "abcdef"), (),
     "sweeps[0].axes: the sweep makes 4096000000 runs (40 x 40 x 40 x 40 x 40 x 40); a campaign has at most 1000"),
]


@pytest.mark.parametrize("text,args,expected", BOUNDS)
def test_the_plan_is_bounded_before_it_is_made(tmp_path, text, args, expected):
    refused(tmp_path, text, expected, *args)
    # --status reads the same file and says the same, as fast.
    refused(tmp_path, text, expected, "--status", *args)


def test_a_long_run_name_is_refused_before_anything_runs(tmp_path):
    refused(tmp_path, CAMPAIGN.replace('name = "mono"', f'name = "{"m" * 300}"').replace('runs = ["mono"]', f'runs = ["{"m" * 300}"]'),
            "characters; at most 100 (it names the run's files)")
    refused(tmp_path, CAMPAIGN, "holds a control character", "--results", str(tmp_path / "res\nx"))


@pytest.mark.parametrize("name,results", [("c #x.toml", "results"), ("c: x.toml", "results"), ("c.toml", "res: x #y")])
def test_any_path_reaches_snakemake_as_it_is(tmp_path, name, results):
    f = tmp_path / name
    f.write_text(CAMPAIGN)
    p = campaign(f, "--runs", str(tmp_path / "runs"), "--results", str(tmp_path / results), "--dry-run")
    assert p.returncode == 0, p.stdout + p.stderr
    assert "run mono to 0.1 s" in p.stdout, p.stdout
    assert f"results in {tmp_path / results}" in p.stdout
    assert not list((tmp_path / "runs").glob(".campaign-config.*")), "the configuration was left behind"


needs_root = pytest.mark.skipif(os.geteuid() != 0, reason="planted links matter as root (CI runs as root)")


def planted(tmp_path, names):
    """A campaign file, its runs folder and the user's file, with links to it at `names` there."""
    f = tmp_path / "c.toml"
    f.write_text(CAMPAIGN)
    runs = tmp_path / "runs"
    runs.mkdir()
    precious = tmp_path / "precious.txt"
    precious.write_text("the user's own")
    for name in names:
        os.symlink(precious, runs / name)
    return f, runs, precious


@needs_root
@pytest.mark.parametrize("planted_at", ["mono.out", "runs.txt", ".campaign.lock"])
def test_a_planted_link_is_never_written_through(tmp_path, planted_at):
    f, runs, precious = planted(tmp_path, [planted_at])
    planted_name = planted_at
    p = campaign(f, "--runs", str(runs), "--results", str(tmp_path / "results"))
    assert p.returncode == 2, p.stdout + p.stderr
    assert len(p.stderr.strip().splitlines()) == 1, p.stderr  # refused before anything runs
    assert f"{planted_name}: is a symbolic link; a campaign never writes through one" in p.stderr
    assert precious.read_text() == "the user's own"
    assert os.readlink(runs / planted_name) == str(precious)
    assert not (runs / "mono.h5").exists()


def test_a_variants_file_of_20000_lines_is_one_line_not_a_command_line(tmp_path):
    variants = tmp_path / "many.txt"
    variants.write_text("".join(f"v{k}:heat.initial_temperature_c={20 + k * 1e-4:.4f}\n" for k in range(20000)))
    text = CAMPAIGN.replace('variants = ["edem:heat.conductance_model=edem"]', f'variants_file = "{os.path.relpath(variants, SRC)}"')
    refused(tmp_path, text, "20000 heat variants with --variant's; at most 64")


@needs_root
def test_links_at_the_files_a_campaign_replaces_are_replaced_not_written_through(tmp_path):
    f, runs, precious = planted(tmp_path, ["mono.run.json", "mono.variants.txt"])
    p = campaign(f, "--runs", str(runs), "--results", str(tmp_path / "results"))
    assert p.returncode == 0, p.stdout + p.stderr
    assert precious.read_text() == "the user's own"
    for name in ("mono.run.json", "mono.variants.txt"):
        assert not os.path.islink(runs / name)
    assert (runs / "mono.variants.txt").read_text() == "edem:heat.conductance_model=edem\n"
    assert (tmp_path / "results" / "mono-info.txt").exists()


def hold_lock(path):
    """An open-file-description write lock on path, as tumble-sim holds its log's; its descriptor."""
    fd = os.open(path, os.O_RDWR)
    fcntl.fcntl(fd, getattr(fcntl, "F_OFD_SETLK", 37), struct.pack("hhqqi4x", fcntl.F_WRLCK, os.SEEK_SET, 0, 0, 0))
    return fd


def test_the_scripts_never_replace_a_running_logs_files(tmp_path):
    log = tmp_path / "run.h5"
    log.write_text("a log being written")
    for other in ("run.xmf", "run.h5.ckpt.120"):
        (tmp_path / other).write_text("its file")
    before = snapshot(tmp_path)
    fd = hold_lock(log)
    try:
        for target, expected in ((log, "is being written by another tumble-sim now"),
                                 (tmp_path / "run.xmf", "is the XDMF sidecar of run.h5"),
                                 (tmp_path / "run.h5.ckpt.120", "is a checkpoint of run.h5")):
            with pytest.raises(publish.FileRuleError, match=expected):
                publish.publish(str(target), lambda f: f.write("a table"))
        assert snapshot(tmp_path) == before
    finally:
        os.close(fd)
    publish.publish(str(tmp_path / "run.xmf"), lambda f: f.write("now it may"))
    assert (tmp_path / "run.xmf").read_text() == "now it may"


def test_appends_refuse_links_and_special_files(tmp_path):
    precious = tmp_path / "precious.txt"
    precious.write_text("the user's own")
    os.symlink(precious, tmp_path / "link.out")
    os.mkfifo(tmp_path / "fifo.out")
    with pytest.raises(publish.FileRuleError, match="is a symbolic link"):
        publish.append_text(str(tmp_path / "link.out"), "x\n")
    with pytest.raises(publish.FileRuleError, match="is not a regular file"):
        publish.append_text(str(tmp_path / "fifo.out"), "x\n")
    assert precious.read_text() == "the user's own"
    publish.append_text(str(tmp_path / "new.out"), "a\n")
    publish.append_text(str(tmp_path / "new.out"), "b\n")
    assert (tmp_path / "new.out").read_text() == "a\nb\n"


def test_every_analysis_kind_is_declared_once_with_its_runner():
    """campaign.ANALYSIS_KINDS is the one table: each kind's reader and the analyse.py function
    that makes it (taking the job's options and the spec)."""
    import inspect
    import analyse
    import campaign as cp
    for name, kind in cp.ANALYSIS_KINDS.items():
        runner = getattr(analyse, kind.runner, None)
        assert callable(runner), f"{name}: no analyse.{kind.runner}"
        assert list(inspect.signature(runner).parameters) == ["a", "s"], f"{name}: analyse.{kind.runner} takes (a, s)"
        assert callable(kind.reader) and isinstance(kind.reads_results, bool), name
