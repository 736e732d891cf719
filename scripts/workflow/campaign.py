"""A campaign: a table of named runs and the analyses to make from them (cases/campaigns/*.toml).

The Snakefile beside this module turns a campaign into jobs: one per run segment (run_segment.py)
and one per analysis (analyse.py). Everything a campaign file can say is read and checked here,
once, before anything runs: a bad file is one line naming the file, the field and the reason
(CampaignError), as a bad case is.

    /usr/bin/python3 scripts/workflow/campaign.py check CAMPAIGN.toml   the plan, or the one line

The schema (every key is checked; an unknown one is named with the nearest known):

    [campaign]   description; runs_folder, results_folder (relative to the repository); and the
                 runs' defaults: duration_s, segment_s, threads, ranks, memory_mb
    [[runs]]     name, case (in cases/), and optionally duration_s, seed, set = ["KEY=VALUE"],
                 variants = ["NAME:KEY=VALUE,..."], variants_file (a file of such lines, or a
                 list of files), segment_s, threads, ranks,
                 memory_mb
    [[sweeps]]   the runs of a grid: name = "fill{fill}-rpm{rpm}", the keys of a run, and
                 [sweeps.axes.AXIS] tables of VALUE = ["KEY=VALUE", ...] (every combination)
    [[analyses]] kind (ANALYSIS_KINDS) and its keys

A run whose duration_s is past the campaign's extends it: its segments past the campaign's
duration go after every run's segments up to it, and an analysis can read a run to a time
(indices, penetration-model: until_s), waiting only for the segment that reaches it. An analysis
that reads index tables takes the first over cartesian:10mm, or the one of the given suffix.
"""
import difflib
import hashlib
import json
import math
import os
import re
import sys
import tomllib

NAME_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]*$")

# The campaign layer's bounds, checked up front as the programs check theirs, so that no plan
# grows past what a machine holds: a run's duration as tumble-sim's, the segments of a run, the
# images of an analysis, the runs of a sweep and of a campaign, the analyses, a name's length.
MAX_DURATION_S = 1e7
MAX_SEGMENTS = 10000
MAX_IMAGES = 10000
MAX_RUNS = 1000
MAX_ANALYSES = 1000
MAX_NAME = 100
MAX_PATH = 1024

# What a campaign writes lies inside its results folder (or its runs folder, for a run's own
# files) and is never one of a run's own files there: its log, sidecar, checkpoints, marker,
# identity, output, variants, the runs' record, the campaign's lock, Snakemake's folder.
RUN_FILE_RE = re.compile(r"(\.h5|\.xmf|\.done|\.run\.json|\.out|\.variants\.txt|\.ckpt\.[0-9]+)$|^runs\.txt$|^\.campaign\.lock$")
GRID_RE = re.compile(r"^(cartesian:[0-9.]+mm|cylindrical:[0-9.]+mmx[0-9.]+deg|cells:.+)$")


class CampaignError(Exception):
    """One line: FILE: FIELD: REASON."""


class Run:
    """One named run: a bed case with its overrides, cut into segments (one job each)."""

    def __init__(self, name, case, duration_s, segment_s, seed, overrides, variants, threads, ranks, memory_mb,
                 axes=None, sweep=None):
        self.name, self.case, self.duration_s, self.segment_s = name, case, duration_s, segment_s
        self.seed, self.overrides, self.variants = seed, overrides, variants
        self.threads, self.ranks, self.memory_mb = threads, ranks, memory_mb
        self.axes, self.sweep = axes or {}, sweep

    def identity(self):
        """What makes the run's trajectory and heat: the same identity, the same log (run_segment.py
        refuses to continue a log made with another)."""
        return {"case": self.case, "seed": self.seed, "set": self.overrides, "variants": self.variants}

    def digest(self):
        return hashlib.sha256(json.dumps(self.identity(), sort_keys=True).encode()).hexdigest()[:16]

    def segment_ends(self):
        """The simulated times the segments end at: every segment_s, and the duration."""
        if not self.segment_s or self.segment_s >= self.duration_s:
            return [self.duration_s]
        n = math.ceil(self.duration_s / self.segment_s - 1e-9)
        return [round(min(self.duration_s, k * self.segment_s), 9) for k in range(1, n + 1)]

    def marker(self, end_s):
        """The file a segment leaves when it has reached end_s (in the runs folder)."""
        return f"{self.name}.to-{end_s:g}s.done"

    def marker_by(self, until_s=None):
        """The marker of the first segment that reaches until_s (None: the last segment's)."""
        ends = self.segment_ends()
        if until_s is not None:
            ends = [e for e in ends if e >= until_s - 1e-9] or ends[-1:]
        return self.marker(ends[0] if until_s is not None else ends[-1])

    def log(self):
        return f"{self.name}.h5"

    def sim_arguments(self, root, variants_file=None):
        """tumble-sim's arguments for a new run (the case, overrides, seed, variants): the variants
        by the file variants_file (default: variants_file()), which the caller writes."""
        args = [os.path.join(root, "cases", self.case)]
        for o in self.overrides:
            args += ["--set", o]
        if self.seed is not None:
            args += ["--set", f"case.seed={self.seed}"]
        if self.variants:
            args += ["--variants-file", variants_file or self.variants_file()]
        return args

    def variant_names(self):
        """The names of the heat variants the run carries (each tumble-sim --variant line's NAME)."""
        return [v.split(":", 1)[0] for v in self.variants]

    def variants_file(self):
        """The file of the run's heat variants, a --variant line each (in the runs folder), that
        tumble-sim reads with --variants-file: a command line of any number stays short."""
        return f"{self.name}.variants.txt"


class Analysis:
    """One analysis job: its kind, the runs it reads, the files it writes (relative to the results
    folder) and the result files of other analyses it reads."""

    def __init__(self, index, kind, spec, runs, outputs, inputs, per_run=None):
        self.index, self.kind, self.spec = index, kind, spec
        self.runs, self.outputs, self.inputs, self.per_run = runs, outputs, inputs, per_run
        self.until_s = spec.get("until_s")  # it reads its runs to this time: waits for that segment only

    def jobs(self):
        """(rule name, runs read, outputs, the run it is cut to or None): an analysis of each run
        on its own is one job per run, so that a run's analyses wait for that run alone."""
        kind = re.sub('[^A-Za-z0-9]', '_', self.kind)
        if self.per_run:
            return [(f"analysis_{self.index}_{kind}_{re.sub('[^A-Za-z0-9]', '_', n)}", [n], self.per_run[n], n)
                    for n in self.runs]
        return [(f"analysis_{self.index}_{kind}", self.runs, self.outputs, None)]

    def digest(self):
        return hashlib.sha256(json.dumps(self.spec, sort_keys=True).encode()).hexdigest()[:16]


class Campaign:
    def __init__(self, path, file, root, description, runs_folder, results_folder, runs, analyses, duration_s=None):
        self.path, self.file, self.root, self.description = path, file, root, description
        self.runs_folder, self.results_folder = runs_folder, results_folder
        self.runs, self.analyses = runs, analyses
        self.duration_s = duration_s  # the campaign's own: a run's segments past it are its extension

    def extends(self, end_s):
        """Whether a segment ending at end_s extends its run past the campaign's duration: such
        segments go after every run's segments up to it."""
        return self.duration_s is not None and end_s > self.duration_s + 1e-9

    def run(self, name):
        for r in self.runs:
            if r.name == name:
                return r
        raise KeyError(name)


# ------------------------------------------------------------------------------------------------
# Reading, with one-line errors.

class Reader:
    """A table's keys read by name; whatever was not asked for is an error naming the nearest key."""

    def __init__(self, file, where, table, keep=None):
        self.file, self.where, self.table, self.asked, self.keep = file, where, table, set(), keep
        if not isinstance(table, dict):
            self.fail(None, "expected a table")

    def fail(self, key, reason):
        field = ".".join(p for p in (self.where, key) if p)
        raise CampaignError(f"{self.file}: {field or '(top level)'}: {reason}")

    def get(self, key, kind, default=None, required=False):
        self.asked.add(key)
        if key not in self.table:
            if required:
                self.fail(key, "missing (required)")
            return default
        value = self.table[key]
        ok = {
            "str": isinstance(value, str) and value != "",
            "int": isinstance(value, int) and not isinstance(value, bool),
            "number": isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value),
            "bool": isinstance(value, bool),
            "strings": isinstance(value, list) and all(isinstance(v, str) for v in value),
            "table": isinstance(value, dict),
            "tables": isinstance(value, list) and all(isinstance(v, dict) for v in value),
        }[kind]
        if not ok:
            self.fail(key, f"expected {dict(str='a non-empty string', int='a whole number', number='a number', bool='true or false', strings='a list of strings', table='a table', tables='an array of tables')[kind]}, got {value!r}")
        return value

    def positive(self, key, kind, default=None, required=False):
        value = self.get(key, kind, default, required)
        if value is not None and value <= 0:
            self.fail(key, f"expected a positive {'whole number' if kind == 'int' else 'number'}, got {value!r}")
        return value

    def at_most(self, key, value, bound, what):
        if value is not None and value > bound:
            self.fail(key, f"{value:g} {what}: at most {bound:g}")
        return value

    def result_name(self, key, default=None, required=False):
        """A name of files the analysis writes inside the results folder (out, prefix, suffix,
        folder, measured_out): relative, staying inside after normalisation, printable."""
        value = self.get(key, "str", default, required)
        if value is None:
            return value
        problem = result_path_problem(value)
        if problem:
            self.fail(key, f"{value!r}: {problem}")
        return value

    def done(self):
        for key in self.table:
            if key not in self.asked:
                near = difflib.get_close_matches(key, sorted(self.asked), n=1)
                self.fail(key, "unknown key" + (f" (did you mean '{near[0]}'?)" if near else
                                                f" (known: {', '.join(sorted(self.asked))})"))


def result_path_problem(path):
    """Why path (relative to the results folder) may not be written by a campaign, or None."""
    if any(ord(ch) < 0x20 or ord(ch) == 0x7f for ch in path):
        return "holds a control character"
    if path.startswith("/"):
        return "an absolute path; a campaign writes only inside its results folder"
    normal = os.path.normpath(path)
    if normal == ".." or normal.startswith("../") or normal == ".":
        return "leads out of the results folder; a campaign writes only inside it"
    if len(path) > MAX_PATH or any(len(part) > 200 for part in normal.split("/")):
        return f"longer than {MAX_PATH} characters, or a part of it longer than 200"
    parts = normal.split("/")
    if ".snakemake" in parts:
        return "inside Snakemake's own folder"
    if RUN_FILE_RE.search(parts[-1]):
        return "has the name of a run's own file (a log, sidecar, checkpoint, marker or record)"
    return None


def check_name_length(reader, name):
    if len(name) > MAX_NAME:
        reader.fail("name", f"'{name[:40]}...': {len(name)} characters; at most {MAX_NAME} (it names the run's files)")


def check_override(reader, key, text, index):
    if not re.match(r"^[A-Za-z0-9_.-]+=.+$", text):
        reader.fail(f"{key}[{index}]", f"expected KEY=VALUE (tumble-sim --set), got {text!r}")


def check_variant(reader, key, text, index=None):
    m = re.match(r"^([^:]+):(.+)$", text)
    if not m or not NAME_RE.match(m.group(1)) or any(not re.match(r"^[A-Za-z0-9_.-]+=.+$", p) for p in m.group(2).split(",")):
        reader.fail(key if index is None else f"{key}[{index}]", f"expected NAME:KEY=VALUE[,KEY=VALUE...] (tumble-sim --variant), got {text!r}")


def read_variants_file(reader, root, rel):
    path = os.path.join(root, rel)
    if not os.path.isfile(path):
        reader.fail("variants_file", f"no file {rel} (relative to the repository)")
    lines = []
    with open(path, encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            line = line.strip()
            if line and not line.startswith("#"):
                check_variant(Reader(rel, "", {}), f"line {n}", line)
                lines.append(line)
    if not lines:
        reader.fail("variants_file", f"{rel} lists no variant")
    return lines


def read_run_keys(r, root, defaults, name):
    """The keys a run and a sweep share."""
    case = r.get("case", "str", required=True)
    if not os.path.isfile(os.path.join(root, "cases", case)):
        r.fail("case", f"no case file cases/{case}")
    duration = r.at_most("duration_s", r.positive("duration_s", "number", defaults["duration_s"]), MAX_DURATION_S, "s")
    if duration is None:
        r.fail("duration_s", "missing (give it here or in [campaign])")
    segment_s = r.positive("segment_s", "number", defaults["segment_s"])
    if segment_s and duration / segment_s > MAX_SEGMENTS:
        r.fail("segment_s", f"{segment_s:g} s cuts {duration:g} s into {duration / segment_s:.3g} segments; at most {MAX_SEGMENTS}")
    seed = r.get("seed", "int")
    if seed is not None and seed < 0:
        r.fail("seed", f"expected a whole number >= 0, got {seed}")
    overrides = r.get("set", "strings", [])
    for i, o in enumerate(overrides):
        check_override(r, "set", o, i)
        if o.startswith("case.seed=") and seed is not None:
            r.fail(f"set[{i}]", "the seed is given twice (seed and set)")
    variants = list(r.get("variants", "strings", []))
    for i, v in enumerate(variants):
        check_variant(r, "variants", v, i)
    # variants_file: one file of tumble-sim --variant lines, or a list of them.
    vfiles = r.get("variants_file", "strings" if isinstance(r.table.get("variants_file"), list) else "str")
    for vfile in [vfiles] if isinstance(vfiles, str) else vfiles or []:
        variants += read_variants_file(r, root, vfile)
    names = [v.split(":", 1)[0] for v in variants]
    for v in names:
        if names.count(v) > 1:
            r.fail("variants", f"the heat variant '{v}' is given twice")
    return dict(case=case, duration_s=float(duration), seed=seed, overrides=list(overrides), variants=variants,
                segment_s=segment_s,
                threads=r.positive("threads", "int", defaults["threads"]),
                ranks=r.positive("ranks", "int", defaults["ranks"]),
                memory_mb=r.positive("memory_mb", "int", defaults["memory_mb"]))


def read_runs(file, root, doc, defaults):
    runs = []
    if len(doc.get("runs", [])) > MAX_RUNS:
        raise CampaignError(f"{file}: runs: {len(doc['runs'])} runs; a campaign has at most {MAX_RUNS}")
    for i, table in enumerate(doc.get("runs", [])):
        r = Reader(file, f"runs[{i}]", table)
        name = r.get("name", "str", required=True)
        if not NAME_RE.match(name):
            r.fail("name", f"'{name}': letters, digits, '.', '_' and '-' only, not first")
        check_name_length(r, name)
        keys = read_run_keys(r, root, defaults, name)
        r.done()
        runs.append(Run(name, **keys))
    for i, table in enumerate(doc.get("sweeps", [])):
        r = Reader(file, f"sweeps[{i}]", table)
        template = r.get("name", "str", required=True)
        keys = read_run_keys(r, root, defaults, template)
        axes_table = r.get("axes", "table", required=True)
        r.done()
        if not axes_table:
            r.fail("axes", "no axis")
        axes = []
        for axis, values in axes_table.items():
            a = Reader(file, f"sweeps[{i}].axes.{axis}", values)
            if not re.match(r"^[A-Za-z_][A-Za-z0-9_]*$", axis):
                a.fail(None, "an axis name is letters, digits and '_'")
            if "{" + axis + "}" not in template:
                r.fail("name", f"'{template}' does not contain {{{axis}}} (each axis must name its runs)")
            if not values:
                a.fail(None, "no value")
            for value in values:
                for j, o in enumerate(a.get(value, "strings")):
                    check_override(a, value, o, j)
            axes.append((axis, list(values.items())))
        unknown = [p for p in re.findall(r"{([^}]*)}", template) if p not in axes_table]
        if unknown:
            r.fail("name", f"'{template}' names {{{unknown[0]}}}, which is no axis")
        size = math.prod(len(values) for _, values in axes)
        if size + len(runs) > MAX_RUNS:
            r.fail("axes", f"the sweep makes {size} runs ({' x '.join(str(len(v)) for _, v in axes)}); a campaign has at most {MAX_RUNS}")
        combos = [({}, [])]
        for axis, values in axes:
            combos = [({**chosen, axis: value}, sets + list(extra)) for chosen, sets in combos for value, extra in values]
        for chosen, sets in combos:
            name = template.format(**chosen)
            if not NAME_RE.match(name):
                r.fail("name", f"'{name}': letters, digits, '.', '_' and '-' only")
            check_name_length(r, name)
            k = dict(keys)
            k["overrides"] = keys["overrides"] + sets
            runs.append(Run(name, axes=chosen, sweep=i, **k))
    seen = set()
    for run in runs:
        if run.name in seen:
            raise CampaignError(f"{file}: runs: the run name '{run.name}' is used twice")
        seen.add(run.name)
    return runs


# ------------------------------------------------------------------------------------------------
# The analyses. Each kind: its keys (read by the reader), the runs it reads, the files it writes
# and the result files it reads; analyse.py does the work.

def runs_of(a, campaign_runs, key="runs", required=True, per_run=False):
    """The runs an analysis names ("*": all), checked against the campaign's. When the campaign is
    cut to some runs (load's only), an analysis short of any of them is left out, unless it writes
    each run's files apart (per_run), when it is cut to the runs kept (and left out with none). A
    table over several runs cut to some would be a part of the table under the whole one's name,
    which the uncut campaign would then take as up to date: so that is the default."""
    names = a.get(key, "strings", None, required=required)
    if names is None:
        return []
    if names == ["*"]:
        names = [r.name for r in campaign_runs]
    known = {r.name for r in campaign_runs}
    for n in names:
        if n not in known:
            near = difflib.get_close_matches(n, sorted(known), n=1)
            a.fail(key, f"no run '{n}' in the campaign" + (f" (did you mean '{near[0]}'?)" if near else ""))
    if not names:
        a.fail(key, "no run")
    if a.keep is not None:
        kept = [n for n in names if n in a.keep]
        if not kept or (not per_run and len(kept) < len(names)):
            raise LeftOut()
        names = kept
    return list(names)


class LeftOut(Exception):
    """An analysis that a campaign cut to some runs cannot make."""


def grid_of(a, default="cartesian:10mm"):
    g = a.get("grid", "str", default)
    if not GRID_RE.match(g):
        a.fail("grid", f"'{g}': expected cartesian:Nmm, cylindrical:NmmxMdeg or cells:FILE (tumble-analyze --grid)")
    return g


def folder_of(a):
    folder = a.get("folder", "str", "")
    if folder and (".." in folder.split("/") or result_path_problem(folder + "/x")):
        a.fail("folder", f"'{folder}': a folder inside the results folder")
    return folder


def in_folder(folder, name):
    return f"{folder}/{name}" if folder else name


def analysis_indices(a, runs, by_name):
    names = runs_of(a, runs, per_run=True)
    spec = dict(runs=names, grid=grid_of(a), plot=a.get("plot", "bool", False), heat_variant=a.get("heat_variant", "str"),
                every=a.positive("every", "int"), suffix=a.result_name("suffix", "indices"), folder=folder_of(a))
    if spec["plot"] and spec["heat_variant"] == "all":
        a.fail("plot", "no figures with heat_variant = \"all\" (tumble-analyze draws the run's own heat)")
    until_of(a, names, by_name, spec)
    if "until_s" in spec and spec["plot"]:
        a.fail("plot", "no figures with until_s (tumble-analyze draws the whole log)")
    outs = {}
    for n in names:
        outs[n] = [in_folder(spec["folder"], f"{n}-{spec['suffix']}.csv")]
        if spec["plot"]:
            outs[n] += [in_folder(spec["folder"], f"{n}-{s}.png") for s in ("indices", "populations", "temperatures")]
    return spec, names, outs, []


def until_of(a, names, by_name, spec):
    """The optional until_s: the analysis reads its runs to that time (a shorter run to its end), so
    that a run extended past it (a longer duration_s) leaves the result as it was; it waits for
    the segment reaching it. Past every run's end it would cut nothing: refused."""
    until = a.positive("until_s", "number")
    if until is None:
        return
    longest = max(names, key=lambda n: by_name[n].duration_s)
    if until > by_name[longest].duration_s + 1e-9:
        a.fail("until_s", f"{until:g} s: past every run's end (the longest, '{longest}', has duration_s "
                          f"{by_name[longest].duration_s:g} s)")
    spec["until_s"] = until


def analysis_info(a, runs, by_name):
    names = runs_of(a, runs, per_run=True)
    return dict(runs=names), names, {n: [f"{n}-info.txt"] for n in names}, []


def analysis_exposure(a, runs, by_name):
    names = runs_of(a, runs, per_run=True)
    spec = dict(runs=names, every=a.positive("every", "int", 5))
    return spec, names, {n: [f"{n}-exposure.csv"] for n in names}, []


def analysis_field_map(a, runs, by_name):
    names = runs_of(a, runs, per_run=True)
    spec = dict(runs=names, grid=grid_of(a), from_fraction=a.get("from_fraction", "number", 0.5))
    if not 0 <= spec["from_fraction"] < 1:
        a.fail("from_fraction", "expected a fraction of the frames in [0, 1)")
    outs = {n: [f"{n}-map.csv", f"{n}-map-temperature.png", f"{n}-radial.csv", f"{n}-radial.png"] for n in names}
    return spec, names, outs, []


def analysis_position_response(a, runs, by_name):
    """Where each run's populations sit against how they respond (tumble-analyze
    --position-response over the grid, every heat variant's columns beside the run's): RUN-position-response.csv."""
    names = runs_of(a, runs, per_run=True)
    spec = dict(runs=names, grid=grid_of(a), heat_variant=a.get("heat_variant", "str"))
    # heat_variant = "all" reads every variant a run carries: a run without any, its own heat.
    spec["variants_of"] = {n: bool(by_name[n].variants) for n in names}
    until_of(a, names, by_name, spec)
    return spec, names, {n: [f"{n}-position-response.csv"] for n in names}, []


def analysis_images(a, runs, by_name):
    names = runs_of(a, runs, per_run=True)
    every = a.positive("every_s", "number", 20.0)
    for n in names:
        if by_name[n].duration_s / every + 1 > MAX_IMAGES:
            a.fail("every_s", f"{every:g} s makes {by_name[n].duration_s / every + 1:.3g} images of the run '{n}'; at most {MAX_IMAGES}")
    colours = a.get("colors", "strings", ["species", "temperature"])
    for c in colours:
        if c not in ("species", "temperature"):
            a.fail("colors", f"'{c}': species or temperature")
    t_range = a.get("temperature_range", "str")
    if t_range and t_range not in ("auto", "run") and not re.match(r"^-?[0-9.]+:-?[0-9.]+$", t_range):
        a.fail("temperature_range", f"'{t_range}': T0:T1 in C, auto (each image's own) or run (one range for the run's images)")
    spec = dict(runs=names, every_s=every, colors=colours, size=a.get("size", "str", "800x640"), temperature_range=t_range)
    outs = {}
    for n in names:
        run = by_name[n]
        times = [k * every for k in range(int(run.duration_s / every + 1e-9) + 1)]
        spec.setdefault("times", {})[n] = times
        outs[n] = [f"{n}-{c}-t{t:g}.png" for t in times for c in colours]
    return spec, names, outs, []


def analysis_runs_plot(a, runs, by_name):
    names = runs_of(a, runs)
    if len(names) < 2:
        a.fail("runs", "a plot of several runs needs two or more")
    prefix = a.result_name("prefix", required=True)
    spec = dict(runs=names, grid=grid_of(a), prefix=prefix)
    return spec, names, [f"{prefix}-{s}.png" for s in ("indices", "populations", "temperatures")], []


def indices_tables(analyses, run):
    """The index tables earlier indices analyses write for run: (the analysis's spec, the table's
    path in the results folder), in the campaign's order."""
    return [(o.spec, in_folder(o.spec["folder"], f"{run}-{o.spec['suffix']}.csv"))
            for o in analyses if o.kind == "indices" and run in o.runs]


def no_table(a, key, reason):
    """An analysis without the table it reads: left out of a campaign cut to some runs (the table's
    analysis was), else the campaign file's error."""
    if a.keep is not None:
        raise LeftOut()
    a.fail(key, reason)


def indices_csv_of(analyses, run, a, key):
    """The CSV an earlier indices analysis writes for run (with no heat variant, suffix 'indices')."""
    for spec, path in indices_tables(analyses, run):
        if spec["suffix"] == "indices" and not spec["heat_variant"] and not spec["folder"]:
            return path
    no_table(a, key, f"the run '{run}' has no indices analysis before this one (kind = \"indices\", no heat_variant)")


def analysis_claims(a, runs, by_name, analyses):
    beds = {}
    for bed in ("mono", "bi_density", "bi_size"):
        beds[bed] = a.get(bed, "str", required=True)
        if beds[bed] not in by_name:
            a.fail(bed, f"no run '{beds[bed]}' in the campaign")
    if a.keep is not None and any(b not in a.keep for b in beds.values()):
        raise LeftOut()
    ins = [indices_csv_of(analyses, beds[b], a, b) for b in ("mono", "bi_density", "bi_size")]
    return dict(beds=beds), [], ["claims.md"], ins


def analysis_heat_variant_table(a, runs, by_name, analyses):
    names = runs_of(a, runs)
    out = a.result_name("out", "sensitivity-heat-variants.md")
    ins, beds = [], {}
    for n in names:
        if not by_name[n].variants:
            a.fail("runs", f"the run '{n}' has no heat variants")
        every_reading = [path for spec, path in indices_tables(analyses, n) if spec["heat_variant"] == "all"]
        if not every_reading:
            no_table(a, "runs", f"the run '{n}' has no indices analysis with heat_variant = \"all\" before this one")
        ins.append(every_reading[-1])
        beds[n] = os.path.splitext(os.path.basename(by_name[n].case))[0]
    spec = dict(runs=names, beds=beds, csvs=ins, duration_s=max(by_name[n].duration_s for n in names))
    return spec, [], [out], ins


def analysis_sensitivity_table(a, runs, by_name, analyses):
    """sensitivity_tables.py's mechanical variants (each beside its base) and grids."""
    out = a.result_name("out", "sensitivity.md")
    spec = dict(variants=[], grids=[], bases=[])
    ins = []

    def csv_for(run, key):
        for spec, path in indices_tables(analyses, run):
            if not spec["heat_variant"]:
                return path
        no_table(a, key, f"the run '{run}' has no indices analysis before this one")

    for i, t in enumerate(a.get("compare", "tables", [])):
        c = Reader(a.file, f"{a.where}.compare[{i}]", t)
        run, base = c.get("run", "str", required=True), c.get("base", "str", required=True)
        c.done()
        for key, n in (("run", run), ("base", base)):
            if n not in by_name:
                c.fail(key, f"no run '{n}' in the campaign")
        if a.keep is not None and (run not in a.keep or base not in a.keep):
            raise LeftOut()  # one table over every comparison: not a part of it under its name
        bed = os.path.splitext(os.path.basename(by_name[base].case))[0]
        extra = [o for o in by_name[run].overrides if o not in by_name[base].overrides]
        rcsv, bcsv = csv_for(run, "compare"), csv_for(base, "compare")
        spec["variants"].append(f"{run}|{bed}|{' '.join(extra)}|{rcsv}")
        spec["bases"].append(f"{bed}|{bcsv}")
        ins += [rcsv, bcsv]
    grid_runs = runs_of(a, runs, "grid_runs", required=False)
    for n in grid_runs:
        bed = os.path.splitext(os.path.basename(by_name[n].case))[0]
        grids = set()  # each grid once: the run's first table over it
        for table, csv in indices_tables(analyses, n):
            if not table["heat_variant"] and (table["suffix"] == "indices" or table["suffix"].startswith("grid-")) \
                    and table["grid"] not in grids:
                grids.add(table["grid"])
                spec["grids"].append(f"{bed}|{table['grid']}|{csv}")
                ins.append(csv)
    if not spec["variants"] and not spec["grids"]:
        if a.keep is not None:
            raise LeftOut()
        a.fail("compare", "nothing to tabulate (no compare and no grid_runs)")
    spec["bases"] = sorted(set(spec["bases"]))
    spec["duration_s"] = a.positive("duration_s", "number", max(r.duration_s for r in runs))
    return spec, [], [out], sorted(set(ins))


def analysis_sweep_figure(a, runs, by_name, analyses):
    sweep = a.get("sweep", "int", 0)
    members = [r for r in runs if r.sweep == sweep]
    if not members:
        a.fail("sweep", f"no sweep {sweep} in the campaign (sweeps are counted from 0)")
    if a.keep is not None and any(r.name not in a.keep for r in members):
        raise LeftOut()
    axes = list(members[0].axes)
    if len(axes) != 2:
        a.fail("sweep", f"the figure takes a sweep of two axes (this one has {len(axes)})")
    x = a.get("x", "str", axes[0])
    if x not in axes:
        a.fail("x", f"'{x}' is no axis of the sweep ({', '.join(axes)})")
    prefix = a.result_name("prefix", required=True)
    ins = [indices_csv_of(analyses, r.name, a, "sweep") for r in members]
    spec = dict(sweep=sweep, x=x, series=[ax for ax in axes if ax != x][0], prefix=prefix,
                x_label=a.get("x_label", "str", x), population=a.get("population", "str", ""), series_label=a.get("series_label", "str", ""),
                runs={r.name: r.axes for r in members}, csvs=dict(zip([r.name for r in members], ins)))
    return spec, [], [f"{prefix}.png", f"{prefix}.csv", f"{prefix}.md"], ins


def readings_csv_of(analyses, run, a, key, suffix=None):
    """The index table of run with every heat variant's columns (an earlier indices analysis with
    heat_variant = "all"), or else its plain one; over cartesian:10mm; the first such, or the one
    with the given suffix."""
    tables = [(spec, path) for spec, path in indices_tables(analyses, run)
              if spec["grid"] == "cartesian:10mm" and suffix in (None, spec["suffix"])]
    for wanted in ("all", None):
        for spec, path in tables:
            if spec["heat_variant"] == wanted:
                return path
    no_table(a, key, f"the run '{run}' has no indices analysis over cartesian:10mm"
             + (f" with suffix '{suffix}'" if suffix else "") + " before this one")


def analysis_ensemble_stats(a, runs, by_name, analyses):
    bed = a.get("bed", "str", required=True)
    names = runs_of(a, runs)
    if len(names) < 2:
        a.fail("runs", "an ensemble needs two or more realizations")
    cases = {by_name[n].case for n in names}
    if len(cases) > 1:
        a.fail("runs", f"the realizations of one bed share its case (these have {', '.join(sorted(cases))})")
    suffix = a.get("suffix", "str")
    ins = [readings_csv_of(analyses, n, a, "runs", suffix) for n in names]
    return dict(bed=bed, runs=names, csvs=ins), [], [f"ensemble-{bed}.csv", f"ensemble-{bed}.png"], ins


def bed_triples(a, key, by_name, analyses):
    """The analysis's list `key` of {name, mono, bi_density, bi_size} (one run of each bed) as
    ["NAME|MONO.csv|BI-DENSITY.csv|BI-SIZE.csv"] over the runs' index tables, those tables, and
    each triple's runs ({"mono": RUN, "bi-density": RUN, "bi-size": RUN})."""
    triples, ins, runs_of_triples = [], [], []
    suffix = a.get("suffix", "str")
    for i, t in enumerate(a.get(key, "tables", required=True)):
        r = Reader(a.file, f"{a.where}.{key}[{i}]", t, a.keep)
        name = r.get("name", "str", required=True)
        beds = [r.get(k, "str", required=True) for k in ("mono", "bi_density", "bi_size")]
        r.done()
        if "|" in name:
            r.fail("name", "must not hold '|'")
        for k, n in zip(("mono", "bi_density", "bi_size"), beds):
            if n not in by_name:
                r.fail(k, f"no run '{n}' in the campaign")
        if a.keep is not None and any(n not in a.keep for n in beds):
            raise LeftOut()
        csvs = [readings_csv_of(analyses, n, r, "runs", suffix) for n in beds]
        triples.append(f"{name}|" + "|".join(csvs))
        ins += csvs
        runs_of_triples.append(dict(zip(("mono", "bi-density", "bi-size"), beds)))
    if not triples:
        a.fail(key, "none")
    return triples, ins, runs_of_triples


def analysis_ensemble_claims(a, runs, by_name, analyses):
    out = a.result_name("out", "ensemble-claims.md")
    realizations, ins, _ = bed_triples(a, "realizations", by_name, analyses)
    return dict(realizations=realizations, initial_s=a.positive("initial_s", "number", 2.0)), [], [out], ins


def analysis_answer(a, runs, by_name, analyses):
    """The paper's question on the ensemble (scripts/ensemble_answer.py): one paragraph and a table."""
    out = a.result_name("out", "answer.md")
    realizations, ins, triples_runs = bed_triples(a, "realizations", by_name, analyses)
    # Each bed's populations' m c, for the rise by heat content: from its first realization's log.
    spec = dict(realizations=realizations, window_s=a.positive("window_s", "number", 5.0), cases=triples_runs[0])
    # (The logs are read for their cases alone, written when they were made: the tables, which
    # exist only once their logs do, are the inputs, so the answer waits for no extension.)
    return spec, [], [out], ins


def analysis_normalised_answer(a, runs, by_name, analyses):
    """The question under every normalisation (scripts/normalised_answer.py), with the bi-density
    tables' counterfactual variant beside it when one is named."""
    out = a.result_name("out", "normalised-answer.md")
    realizations, ins, triples_runs = bed_triples(a, "realizations", by_name, analyses)
    spec = dict(realizations=realizations, window_s=a.positive("window_s", "number", 5.0), cases=triples_runs[0])
    until = a.positive("until_s", "number")  # the tables cut there (the window its last window_s)
    if until is not None:
        if until <= spec["window_s"]:
            a.fail("until_s", f"{until:g} s: must be past the window's {spec['window_s']:g} s")
        spec["until_s"] = until
    counterfactual = a.get("counterfactual", "str")
    if counterfactual is not None:
        for t in triples_runs:
            if counterfactual not in by_name[t["bi-density"]].variant_names():
                a.fail("counterfactual", f"the run '{t['bi-density']}' carries no heat variant '{counterfactual}'")
        spec["counterfactual"] = counterfactual
    # split: the bi-beds' position-response tables (an earlier position-response analysis of each).
    if a.get("split", "bool", False):
        spec["splits"] = []
        for name, t in zip([r.split("|", 1)[0] for r in realizations], triples_runs):
            tables = []
            for bed in ("bi-density", "bi-size"):
                if not any(o.kind == "position-response" and t[bed] in o.runs for o in analyses):
                    no_table(a, "split", f"the run '{t[bed]}' has no position-response analysis before this one")
                tables.append(f"{t[bed]}-position-response.csv")
            spec["splits"].append("|".join([name] + tables))
            ins += tables
    return spec, [], [out], ins


def analysis_counterfactual_effect(a, runs, by_name, analyses):
    """What the segregation's link to the thermal materials does to the bi-density bed's spread
    (scripts/counterfactual_effect.py): own against each counterfactual heat variant the runs
    carry, at chosen times, on the bi-density realizations alone (so that it waits for no other bed)."""
    out = a.result_name("out", "counterfactual-effect.md")
    names = runs_of(a, runs)
    counterfactuals = a.get("counterfactuals", "strings", required=True)
    if not counterfactuals:
        a.fail("counterfactuals", "none")
    for n in names:
        carried = by_name[n].variant_names()
        for cf in counterfactuals:
            if cf not in carried:
                a.fail("counterfactuals", f"the run '{n}' carries no heat variant '{cf}'")
    at = a.get("at_s", "str", "")
    try:
        ends = [float(x) for x in at.split(",")] if at else []
    except ValueError:
        a.fail("at_s", f"expected times in s separated by commas, got {at!r}")
    if any(not (math.isfinite(t) and t > 0) for t in ends):
        a.fail("at_s", f"expected positive times in s, got {at!r}")
    ins = [readings_csv_of(analyses, n, a, "runs") for n in names]
    realizations = [f"{n}|{c}" for n, c in zip(names, ins)]
    if a.get("split", "bool", False):
        for k, n in enumerate(names):
            if not any(o.kind == "position-response" and n in o.runs for o in analyses):
                no_table(a, "split", f"the run '{n}' has no position-response analysis before this one")
            realizations[k] += f"|{n}-position-response.csv"
            ins.append(f"{n}-position-response.csv")
    spec = dict(realizations=realizations, counterfactuals=counterfactuals, at_s=ends,
                window_s=a.positive("window_s", "number", 5.0))
    return spec, [], [out], ins


def analysis_claims_robustness(a, runs, by_name, analyses):
    """Each claim's verdict over its thresholds' ranges, MSI′ smoothed, the beds lined up by time and
    by frame (scripts/claims_robustness.py)."""
    out = a.result_name("out", "claims-robustness.md")
    realizations, ins, _ = bed_triples(a, "realizations", by_name, analyses)
    return dict(realizations=realizations, initial_s=a.positive("initial_s", "number", 2.0)), [], [out], ins


def analysis_reading_claims(a, runs, by_name, analyses):
    """Readings with runs of their own (a mechanical input) beside the case's own, over one span."""
    out = a.result_name("out", "reading-claims.md")
    readings, ins, _ = bed_triples(a, "readings", by_name, analyses)
    if len(readings) < 2:
        a.fail("readings", "two or more (the case's own and the readings beside it)")
    spec = dict(readings=readings, initial_s=a.positive("initial_s", "number", 2.0))
    until = a.positive("until_s", "number", None)
    if until is not None:
        spec["until_s"] = until
    return spec, [], [out], ins


def analysis_reading_combinations(a, runs, by_name, analyses):
    """Every combination of the thermal readings the realizations carry, estimated from the single
    readings (scripts/reading_combinations.py); checked against the runs that carry a combination as
    a heat variant of its own (checks)."""
    out = a.result_name("out", "reading-combinations.md")
    realizations, ins, _ = bed_triples(a, "realizations", by_name, analyses)
    checks = a.get("checks", "strings", [])
    for i, n in enumerate(checks):
        if n not in by_name:
            a.fail(f"checks[{i}]", f"no run '{n}' in the campaign")
        if not by_name[n].variants:
            a.fail(f"checks[{i}]", f"the run '{n}' carries no heat variant")
    if a.keep is not None and any(n not in a.keep for n in checks):
        raise LeftOut()
    check_csvs = [readings_csv_of(analyses, n, a, "checks") for n in checks]
    names = [t.split("|", 1)[0] for t in realizations]
    beds = [n for t in a.get("realizations", "tables") for n in (t["mono"], t["bi_density"], t["bi_size"])]
    # The readings as the runs carry them (tumble-sim --variant lines), each once.
    variants = sorted({v for n in beds + checks for v in by_name[n].variants})
    if not variants:
        a.fail("realizations", f"the runs of {', '.join(names)} carry no heat variant")
    spec = dict(realizations=realizations, checks=check_csvs, variants=variants,
                initial_s=a.positive("initial_s", "number", 2.0))
    return spec, [], [out], ins + check_csvs


def analysis_penetration_model(a, runs, by_name, analyses):
    """The penetration model beside the DEM: from each case alone over its open quantities' ranges
    (scripts/penetration_model.py, `out`), and from each log's own bed (tumble-analyze --penetration
    over the frames of its index table: RUN-penetration.csv, -summary.csv, .png; their table
    `measured_out`, scripts/penetration_table.py)."""
    names = runs_of(a, runs)
    suffix = a.get("suffix", "str")
    ins = [readings_csv_of(analyses, n, a, "runs", suffix) for n in names]
    spec = dict(runs=names, csvs=ins, times=a.get("times", "str", "5,10,20,60"),
                steady_from_s=a.get("steady_from_s", "number", 2.0))
    if spec["steady_from_s"] < 0:
        a.fail("steady_from_s", f"expected a time >= 0, got {spec['steady_from_s']!r}")
    until_of(a, names, by_name, spec)  # the log is read for its case; the tables, cut or not, are ins
    # heat_variants: the measured model under these heat variants of each run too ("all": every one).
    wanted = a.get("heat_variants", "strings", [])
    channels = {n: [""] for n in names}
    for n in names:
        carried = by_name[n].variant_names()
        for v in (carried if wanted == ["all"] else wanted):
            if v not in carried:
                a.fail("heat_variants", f"the run '{n}' carries no heat variant '{v}'")
            channels[n].append(v)
    spec["channels"] = channels
    outs = [a.result_name("out", "penetration-model.md"), a.result_name("measured_out", "penetration-measured.md")]
    outs += [f"{n}{'@' + v if v else ''}-penetration{x}" for n in names for v in channels[n]
             for x in (".csv", "-summary.csv", ".png")]
    return spec, names, outs, ins


def analysis_indices_table(a, runs, by_name, analyses):
    """The runs' indices at chosen times, a table each (scripts/indices_table.py)."""
    names = runs_of(a, runs)
    suffix = a.get("suffix", "str")
    ins = [readings_csv_of(analyses, n, a, "runs", suffix) for n in names]
    spec = dict(runs=names, csvs=ins, times=a.get("times", "str", "10,20,40,60"))
    return spec, [], [a.result_name("out", "indices-tables.md")], ins


def analysis_exposure_tables(a, runs, by_name, analyses):
    names = runs_of(a, runs)
    ins = []
    for n in names:
        if not any(o.kind == "exposure" and n in o.runs for o in analyses):
            if a.keep is not None:
                raise LeftOut()
            a.fail("runs", f"the run '{n}' has no exposure analysis before this one")
        ins.append(f"{n}-exposure.csv")
    spec = dict(runs=names, csvs=ins, times=a.get("times", "str", "10,20,40,60"))
    return spec, [], [a.result_name("out", "exposure-tables.md")], ins


def analysis_runs_table(a, runs, by_name):
    """The runs as a table, from their segments' markers (scripts/runs_table.py)."""
    names = runs_of(a, runs)
    spec = dict(runs=names)
    until_of(a, names, by_name, spec)
    return spec, names, [a.result_name("out", "runs.md")], []


def analysis_report(a, runs, by_name):
    names = runs_of(a, runs, per_run=True)
    spec = dict(runs=names, grid=grid_of(a))
    return spec, names, {n: [f"{n}-report/report.html"] for n in names}, []


class Kind:
    """An analysis kind, declared once: `reader` reads its table of the campaign file (its spec, the
    runs it reads, the files it writes, the result files it reads: the plan's), `reads_results`
    whether it reads other analyses' results (the reader then takes the analyses before it), and
    `runner` names the function of analyse.py that makes its files (the job's)."""

    def __init__(self, reader, reads_results, runner):
        self.reader, self.reads_results, self.runner = reader, reads_results, runner


# The one table of the analysis kinds.
ANALYSIS_KINDS = {
    "indices": Kind(analysis_indices, False, "indices"),
    "info": Kind(analysis_info, False, "info"),
    "exposure": Kind(analysis_exposure, False, "exposure"),
    "field-map": Kind(analysis_field_map, False, "field_map"),
    "position-response": Kind(analysis_position_response, False, "position_response"),
    "images": Kind(analysis_images, False, "images"),
    "runs-plot": Kind(analysis_runs_plot, False, "runs_plot"),
    "report": Kind(analysis_report, False, "report"),
    "runs-table": Kind(analysis_runs_table, False, "runs_table"),
    "claims": Kind(analysis_claims, True, "claims"),
    "heat-variant-table": Kind(analysis_heat_variant_table, True, "heat_variant_table"),
    "sensitivity-table": Kind(analysis_sensitivity_table, True, "sensitivity_table"),
    "sweep-figure": Kind(analysis_sweep_figure, True, "sweep_figure"),
    "ensemble-stats": Kind(analysis_ensemble_stats, True, "ensemble_stats"),
    "answer": Kind(analysis_answer, True, "ensemble_answer"),
    "normalised-answer": Kind(analysis_normalised_answer, True, "normalised_answer"),
    "claims-robustness": Kind(analysis_claims_robustness, True, "claims_robustness"),
    "counterfactual-effect": Kind(analysis_counterfactual_effect, True, "counterfactual_effect"),
    "ensemble-claims": Kind(analysis_ensemble_claims, True, "ensemble_claims"),
    "reading-claims": Kind(analysis_reading_claims, True, "reading_claims"),
    "reading-combinations": Kind(analysis_reading_combinations, True, "reading_combinations"),
    "penetration-model": Kind(analysis_penetration_model, True, "penetration_model"),
    "exposure-tables": Kind(analysis_exposure_tables, True, "exposure_tables"),
    "indices-table": Kind(analysis_indices_table, True, "indices_table"),
}


def read_analyses(file, doc, runs, keep=None):
    """The analyses; with keep (a set of run names), only those that these runs can make."""
    by_name = {r.name: r for r in runs}
    analyses, written = [], {}
    if len(doc.get("analyses", [])) > MAX_ANALYSES:
        raise CampaignError(f"{file}: analyses: {len(doc['analyses'])} analyses; a campaign has at most {MAX_ANALYSES}")
    for i, table in enumerate(doc.get("analyses", [])):
        a = Reader(file, f"analyses[{i}]", table, keep)
        kind = a.get("kind", "str", required=True)
        if kind not in ANALYSIS_KINDS:
            near = difflib.get_close_matches(kind, ANALYSIS_KINDS, n=1)
            a.fail("kind", f"unknown kind '{kind}'" + (f" (did you mean '{near[0]}'?)" if near else
                                                       f" (known: {', '.join(ANALYSIS_KINDS)})"))
        reader, reads_results = ANALYSIS_KINDS[kind].reader, ANALYSIS_KINDS[kind].reads_results
        try:
            spec, names, outs, ins = reader(a, runs, by_name, analyses) if reads_results else reader(a, runs, by_name)
        except LeftOut:
            continue
        a.done()
        per_run = outs if isinstance(outs, dict) else None
        outs = [o for n in names for o in per_run[n]] if per_run else outs
        for o in outs:
            problem = result_path_problem(o)
            if problem:
                a.fail(None, f"writes {o!r}, which {problem}")
            if o in written:
                a.fail(None, f"writes {o}, which analyses[{written[o]}] writes too")
            written[o] = i
        analyses.append(Analysis(i, kind, spec, names, outs, ins, per_run))
    return analyses


def load(path, root, only=None, duration_s=None, threads=None):
    """The campaign in path (root: the repository), optionally cut to the runs named in only (and
    the analyses that need no other run), every duration replaced by duration_s, every run's threads
    by threads."""
    file = os.path.relpath(path, root) if os.path.isabs(path) and path.startswith(root + os.sep) else path
    try:
        with open(path, "rb") as f:
            doc = tomllib.load(f)
    except FileNotFoundError:
        raise CampaignError(f"{file}: no such campaign file")
    except tomllib.TOMLDecodeError as e:
        raise CampaignError(f"{file}: not TOML: {e}")
    top = Reader(file, "", doc)
    c = Reader(file, "campaign", top.get("campaign", "table", required=True))
    for key in ("runs", "sweeps", "analyses"):
        top.get(key, "tables", [])
    top.done()
    stem = os.path.splitext(os.path.basename(path))[0]
    description = c.get("description", "str", required=True)
    runs_folder = c.get("runs_folder", "str", f"out/campaigns/{stem}")
    results_folder = c.get("results_folder", "str", f"{runs_folder}/results")
    for key, folder in (("runs_folder", runs_folder), ("results_folder", results_folder)):
        if any(ord(ch) < 0x20 or ord(ch) == 0x7f for ch in folder) or len(folder) > MAX_PATH:
            c.fail(key, f"{folder!r}: a folder name without control characters, of at most {MAX_PATH} characters")
    defaults = dict(duration_s=c.positive("duration_s", "number"), segment_s=c.positive("segment_s", "number"),
                    threads=c.positive("threads", "int", 1), ranks=c.positive("ranks", "int", 1),
                    memory_mb=c.positive("memory_mb", "int", 2000))
    c.done()
    runs = read_runs(file, root, doc, defaults)
    if not runs:
        raise CampaignError(f"{file}: runs: the campaign has no run ([[runs]] or [[sweeps]])")
    analyses = read_analyses(file, doc, runs)
    main_s = defaults["duration_s"]
    if duration_s is not None:
        if not (0 < float(duration_s) <= MAX_DURATION_S):
            raise CampaignError(f"{file}: --duration {float(duration_s):g}: expected seconds in (0, {MAX_DURATION_S:g}]")
        for r in runs:
            if r.segment_s and float(duration_s) / r.segment_s > MAX_SEGMENTS:
                raise CampaignError(f"{file}: --duration {float(duration_s):g}: cuts the run '{r.name}' into more than {MAX_SEGMENTS} "
                                    f"segments of {r.segment_s:g} s")
        main_s = float(duration_s)
        for r in runs:
            r.duration_s = float(duration_s)
    if threads is not None:
        for r in runs:
            r.threads = int(threads)
    if only:
        known = {r.name for r in runs}
        for n in only:
            if n not in known:
                raise CampaignError(f"{file}: --only: no run '{n}' in the campaign (runs: {', '.join(sorted(known))})")
        analyses = read_analyses(file, doc, runs, keep=set(only))
        runs = [r for r in runs if r.name in only]
    return Campaign(path, file, root, description, runs_folder, results_folder, runs, analyses, main_s)


def describe(c):
    lines = [f"campaign {os.path.basename(c.path)}: {c.description}",
             f"  runs in {c.runs_folder}, results in {c.results_folder}"]
    for r in c.runs:
        ends = r.segment_ends()
        lines.append(f"  run {r.name}: cases/{r.case}, {r.duration_s:g} s in {len(ends)} segment(s), "
                     f"{r.threads} thread(s) x {r.ranks} rank(s), {r.memory_mb} MB"
                     + (f", seed {r.seed}" if r.seed is not None else "")
                     + (f", set {' '.join(r.overrides)}" if r.overrides else "")
                     + (f", {len(r.variants)} heat variant(s)" if r.variants else "")
                     + (f"; past the campaign's {c.duration_s:g} s after every other run" if c.extends(ends[-1]) else ""))
    for a in c.analyses:
        lines.append(f"  analysis {a.index} ({a.kind}): {', '.join(a.outputs[:3])}{' ...' if len(a.outputs) > 3 else ''}"
                     + (f" (its runs to {a.until_s:g} s)" if a.until_s is not None else ""))
    return "\n".join(lines)


def check_path(option, path):
    """A path the front end is given (the campaign file, --runs, --results): printable, of at most
    MAX_PATH characters and 255 a part, as the file system takes it; CampaignError otherwise."""
    if any(ord(ch) < 0x20 or ord(ch) == 0x7f for ch in path):
        raise CampaignError(f"{option} {path!r}: holds a control character")
    if len(os.path.abspath(path)) > MAX_PATH or any(len(part.encode()) > 255 for part in path.split("/")):
        raise CampaignError(f"{option} {path[:60]!r}...: longer than {MAX_PATH} characters, or a part of it longer than 255")


def check_runs_folder(c, runs):
    """The files a campaign appends to or locks in its runs folder (each run's RUN.out, runs.txt,
    .campaign.lock): a link or anything but a regular file there is refused before anything runs
    (it would be written through), one line naming it."""
    for name in [f"{r.name}.out" for r in c.runs] + ["runs.txt", ".campaign.lock"]:
        path = os.path.join(runs, name)
        if os.path.islink(path):
            raise CampaignError(f"{path}: is a symbolic link; a campaign never writes through one (remove it)")
        if os.path.lexists(path) and not os.path.isfile(path):
            raise CampaignError(f"{path}: is not a regular file; a campaign appends only to its own files (remove it)")


def main(argv):
    """campaign.py check CAMPAIGN.toml [--runs DIR] [--results DIR] [--duration S] [--only RUN,RUN]:
    the plan as the front end was asked for it, or the one line."""
    usage = "usage: campaign.py check CAMPAIGN.toml [--runs DIR] [--results DIR] [--duration S] [--only RUN,RUN]"
    if len(argv) < 3 or argv[1] != "check" or len(argv) % 2 == 0:
        sys.exit(usage)
    here = os.path.dirname(os.path.abspath(__file__))
    options = dict(zip(argv[3::2], argv[4::2]))
    if any(o not in ("--runs", "--results", "--duration", "--only") for o in options):
        sys.exit(usage)
    try:
        check_path("campaign", argv[2])
        for option in ("--runs", "--results"):
            if options.get(option):
                check_path(option, options[option])
        duration = options.get("--duration") or None
        if duration is not None:
            try:
                duration = float(duration)
            except ValueError:
                raise CampaignError(f"--duration {options['--duration']}: expected seconds")
        only = [n for n in (options.get("--only") or "").split(",") if n] or None
        c = load(argv[2], os.path.dirname(os.path.dirname(here)), only=only, duration_s=duration)
        check_runs_folder(c, options.get("--runs") or os.path.join(os.path.dirname(os.path.dirname(here)), c.runs_folder))
        # The longest name a run's files take in the runs folder, checked against the system's.
        longest = max(len(r.name) for r in c.runs) + len(".h5.ckpt.9999999999999")
        if longest > 255:
            raise CampaignError(f"{c.file}: runs: a run's name makes file names longer than 255 characters")
        print(describe(c))
    except CampaignError as e:
        print(e, file=sys.stderr)
        sys.exit(2)


if __name__ == "__main__":
    main(sys.argv)
