// The Python module `tumble` (pybind11): tumble's log reader and analysis libraries, the same code
// as tumble-analyze, for notebooks and scripts. docs/python.md is its guide.
//   log = tumble.open("run.h5")             the header, parameters, frame times, per-frame arrays
//   log.indices(grid="cartesian:10mm")      tumble-analyze's index table as named numpy columns
//   tumble.msi(...), tumble.tsi(...)        the index functions on plain arrays
// Errors are tumble.Error (a ValueError) with the programs' one-line messages. Arrays are numpy's
// own (each owns a buffer the reader filled, moved, not copied): they outlive the log.
// This file is long (about 540 lines) because it is the module's whole binding, and pybind11 wants
// one PYBIND11_MODULE: the Log class's reading, its analyses, the index functions and their
// docstrings, each bound by a short function of its own; none of it is tumble's logic, which the
// pipeline and the log reader keep.
#include <pybind11/eval.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "common/error.h"
#include "indices/segregation_indices.h"
#include "log/h5_handle.h"
#include "log/log_reader.h"
#include "pipeline/analyze_logs.h"
#include "pipeline/bead_analyses.h"
#include "tumble/version.h"

namespace py = pybind11;
using namespace tumble;

namespace {

// A vector handed to numpy without a copy: numpy's array owns it through a capsule.
template <typename T>
py::array_t<T> to_numpy(std::vector<T>&& values, std::vector<py::ssize_t> shape) {
  auto* owned = new std::vector<T>(std::move(values));
  py::capsule free_it(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(shape, owned->data(), free_it);
}
template <typename T>
py::array_t<T> to_numpy(std::vector<T>&& values) {
  const auto n = static_cast<py::ssize_t>(values.size());
  return to_numpy(std::move(values), {n});
}

// "key = value" lines (the log's case_values) as a dict of whole numbers, numbers, booleans and
// strings ("populations[0].count": 870, "drum.speed_rpm": 2.0).
py::dict parameters_of(const std::vector<std::string>& lines) {
  py::dict out;
  for (const auto& line : lines) {
    const auto eq = line.find(" = ");
    if (eq == std::string::npos) continue;
    const std::string key = line.substr(0, eq), value = line.substr(eq + 3);
    if (value == "true" || value == "false") {
      out[py::str(key)] = value == "true";
      continue;
    }
    if (value.size() >= 2 && value.front() == '"' && value.back() == '"') {
      out[py::str(key)] = value.substr(1, value.size() - 2);
      continue;
    }
    try {
      std::size_t used = 0;
      if (value.find_first_not_of("-0123456789") == std::string::npos) { // a whole number stays one
        const long long whole = std::stoll(value, &used);
        if (used == value.size()) {
          out[py::str(key)] = whole;
          continue;
        }
      }
      const double number = std::stod(value, &used);
      if (used == value.size()) {
        out[py::str(key)] = number;
        continue;
      }
    } catch (const std::exception&) {
    }
    out[py::str(key)] = value;
  }
  return out;
}

// A log opened for reading; close() (or leaving a `with` block) releases the file.
class Log {
public:
  explicit Log(const std::string& path) : reader_(std::make_unique<LogReader>(path)), path_(path) {}

  const LogReader& reader() const {
    if (!reader_) throw InputError(path_ + ": the log is closed");
    return *reader_;
  }
  LogReader& reader() {
    if (!reader_) throw InputError(path_ + ": the log is closed");
    return *reader_;
  }
  void close() { reader_.reset(); }
  bool closed() const { return !reader_; }
  const std::string& path() const { return path_; }

  std::size_t frame_index(long long frame, LogGroup group = LogGroup::run) const {
    const auto n = static_cast<long long>(reader().frame_count(group));
    const long long f = frame < 0 ? n + frame : frame;
    if (f < 0 || f >= n)
      throw InputError(path_ + ": frame " + std::to_string(frame) + ": the log has " + std::to_string(n) +
                       " frames (0 .. " + std::to_string(n - 1) + ", or -1 for the last)");
    return static_cast<std::size_t>(f);
  }

private:
  std::unique_ptr<LogReader> reader_;
  std::string path_;
};

py::dict header_of(const LogReader& r) {
  const LogHeader& h = r.header();
  py::dict d;
  d["program_version"] = h.program_version;
  d["command_line"] = h.command_line;
  d["case_name"] = h.case_name;
  d["run_id"] = h.run_id;
  d["format"] = std::to_string(r.format_version()) + "." + std::to_string(h.format_minor_version);
  d["finished"] = r.finished();
  d["storage"] = std::string(name_of(log_storage_modes, h.storage));
  d["position_precision_m"] = h.position_precision_m;
  d["temperature_precision_k"] = h.temperature_precision_k;
  d["normal_force_model"] = h.normal_force_model;
  d["conductance_model"] = h.conductance_model;
  d["initial_temperature_k"] = h.initial_temperature_k;
  d["wall_temperature_k"] = h.wall_temperature_k;
  d["wall_names"] = h.wall_names;
  py::dict drum;
  drum["inner_radius_m"] = h.drum.inner_radius_m;
  drum["depth_m"] = h.drum.depth_m;
  drum["speed_rad_s"] = h.drum.speed_rad_s;
  drum["baffle_count"] = h.drum.baffle_count;
  drum["baffle_height_m"] = h.drum.baffle_height_m;
  drum["baffle_thickness_m"] = h.drum.baffle_thickness_m;
  d["drum"] = drum;
  py::list species;
  for (const auto& s : h.species) {
    py::dict sp;
    sp["name"] = s.name, sp["population"] = s.population, sp["material"] = s.material, sp["density_kg_m3"] = s.density_kg_m3;
    species.append(sp);
  }
  d["species"] = species;
  py::list variants;
  for (const auto& v : h.heat_variants) {
    py::dict hv;
    hv["name"] = v.name, hv["overrides"] = v.overrides, hv["conductance_model"] = v.conductance_model;
    hv["parameters"] = parameters_of(v.case_values);
    variants.append(hv);
  }
  d["heat_variants"] = variants;
  py::list series;
  for (const auto& s : h.bead_series) series.append(s.name);
  d["fields"] = series;
  return d;
}

// A typed result table (table/result_table.h) as numpy columns, straight from the analyses' own
// values: a count as int64, a number as float64, a word column (a field map's cell shape) as a
// list of strings; `skip` leaves a column out (Log.indices: the log's name).
py::object columns_of(const ResultTable& t, const std::string& skip = "") {
  py::dict out, units;
  for (const ResultColumn& c : t.columns) {
    if (c.name != skip)
      units[py::str(c.name)] = c.unit;
    if (c.name == skip)
      continue;
    if (c.kind == ColumnKind::text) {
      out[py::str(c.name)] = c.texts;
    } else if (c.kind == ColumnKind::count) {
      std::vector<std::int64_t> ints(c.numbers.begin(), c.numbers.end());
      out[py::str(c.name)] = to_numpy(std::move(ints));
    } else {
      out[py::str(c.name)] = to_numpy(std::vector<double>(c.numbers));
    }
  }
  return py::module_::import("tumble").attr("Table")(out, units);
}

// tumble.Table: a dict of the columns (what the module's tables have always been), with each
// column's unit and .to_pandas(); defined in Python so that pandas stays optional at import.
const char* table_class = R"py(
class Table(dict):
    """A tumble table: its columns by name (numpy arrays; a count column int64, a word column a
    list), in tumble-analyze's CSV order and with its names, units in the names as in the CSV and
    in .units (column -> unit). .to_pandas() gives it as a pandas DataFrame."""

    def __init__(self, columns, units):
        super().__init__(columns)
        self.units = dict(units)

    def to_pandas(self):
        """The table as a pandas.DataFrame, its columns as in the CSV; indexed by the frame time
        (time_s) where the table has one, else by the cell (a field map), else by row."""
        try:
            import pandas
        except ImportError as e:
            raise ImportError("tumble.Table.to_pandas needs pandas (Debian: apt-get install python3-pandas)") from e
        frame = pandas.DataFrame({name: values for name, values in self.items()}, columns=list(self))
        for index in ("time_s", "cell"):
            if index in self:
                return frame.set_index(index)
        return frame
)py";

// progress(done, total) after each frame, with the GIL taken back for the call.
ProgressFn progress_of(const std::optional<py::function>& progress) {
  if (!progress) return {};
  return [progress](std::size_t done, std::size_t total) {
    py::gil_scoped_acquire hold;
    (*progress)(done, total);
  };
}

const char* module_doc = R"doc(tumble: DEM logs of beads in a rotating, contact-heated drum, read and analysed from Python.

The same C++ libraries as tumble-analyze (not a reimplementation): the numbers are the program's.

    import tumble
    log = tumble.open("run.h5")        # a Log: header, parameters, times, per-frame arrays
    t = log.indices(grid="cartesian:10mm", frame_of_reference="drum")   # numpy columns, as the CSV
    tumble.msi(pop_counts, cell_counts, bed_fraction)      # the index functions on plain arrays

Errors are tumble.Error (a ValueError) carrying the programs' one-line messages.
)doc";

// Bead centres of a run frame in the lab or the drum's turning frame (rotated by -theta, as
// analysis/grid does).
py::array_t<float> positions_of(const Log& l, long long frame, const std::string& in_frame) {
  const std::size_t f = l.frame_index(frame);
  if (in_frame != "lab" && in_frame != "drum") throw InputError("positions: frame of reference '" + in_frame + "': lab or drum");
  std::vector<float> xyz;
  l.reader().read_position(f, xyz);
  if (in_frame == "drum") {
    const double theta = l.reader().drum_angle()[f], c = std::cos(theta), s = std::sin(theta);
    for (std::size_t i = 0; i + 2 < xyz.size(); i += 3) {
      const double x = xyz[i], y = xyz[i + 1];
      xyz[i] = static_cast<float>(x * c + y * s), xyz[i + 1] = static_cast<float>(-x * s + y * c);
    }
  }
  const auto n = static_cast<py::ssize_t>(xyz.size() / 3);
  return to_numpy(std::move(xyz), {n, 3});
}

py::array_t<float> temperatures_of(Log& l, long long frame, const std::optional<std::string>& heat_variant) {
  const std::size_t f = l.frame_index(frame);
  l.reader().select_heat_variant(heat_variant.value_or(""));
  std::vector<float> kelvin;
  l.reader().read_temperature(f, kelvin);
  l.reader().select_heat_variant("");
  return to_numpy(std::move(kelvin));
}

// Any per-bead series by name: float32 or uint32 counts, N, N x 3 or N x walls.
py::object field_of(const Log& l, const std::string& name, long long frame) {
  const LogHeader& h = l.reader().header();
  const std::ptrdiff_t k = h.series_index(name);
  if (k < 0) throw InputError(l.path() + ": no per-bead field '" + name + "' (header['fields'] lists them)");
  const std::size_t f = l.frame_index(frame);
  const BeadSeries& s = h.bead_series[static_cast<std::size_t>(k)];
  const auto n = static_cast<py::ssize_t>(l.reader().particle_count());
  const py::ssize_t width = s.shape == SeriesShape::scalar   ? 1
                            : s.shape == SeriesShape::vector ? 3
                                                             : static_cast<py::ssize_t>(h.wall_names.size());
  const std::vector<py::ssize_t> shape = width == 1 ? std::vector<py::ssize_t>{n} : std::vector<py::ssize_t>{n, width};
  if (s.counts) {
    std::vector<std::uint32_t> counts;
    l.reader().read_series_counts(static_cast<std::size_t>(k), f, counts);
    return to_numpy(std::move(counts), shape);
  }
  std::vector<float> values;
  l.reader().read_series(static_cast<std::size_t>(k), f, values);
  return to_numpy(std::move(values), shape);
}

py::dict observables_of(const Log& l) {
  py::dict d;
  d["drum_angle"] = to_numpy(l.reader().drum_angle());
  d["kinetic_energy"] = to_numpy(l.reader().kinetic_energy());
  d["mean_temperature"] = to_numpy(l.reader().mean_temperature());
  d["energy_residual"] = to_numpy(l.reader().energy_residual());
  d["contacts"] = to_numpy(l.reader().contacts());
  const auto walls = l.reader().wall_heat();
  const auto parts = static_cast<py::ssize_t>(l.reader().header().wall_names.size());
  std::vector<double> flat;
  for (const auto& row : walls) flat.insert(flat.end(), row.begin(), row.end());
  d["wall_heat"] = to_numpy(std::move(flat), {static_cast<py::ssize_t>(walls.size()), parts});
  return d;
}

// Log.indices: the options as tumble-analyze's, the pipeline run without the GIL.
py::object indices_of(const Log& l, const std::string& grid, const std::string& frame_of_reference,
                      const std::string& box, const std::vector<std::string>& populations,
                      const std::string& frames, std::size_t every, std::size_t min_beads,
                      const std::optional<std::string>& heat_variant,
                      const std::string& tsi_reference,
                      const std::optional<py::function>& progress) {
  AnalysisOptions o;
  o.grid = grid, o.grid_frame = frame_of_reference, o.grid_box = box, o.populations = populations;
  o.frames = frames, o.every = every, o.min_beads = min_beads, o.heat_variant = heat_variant.value_or("");
  if (tsi_reference != "bed" && tsi_reference != "population")
    throw InputError("indices: tsi_reference '" + tsi_reference + "': bed or population");
  o.tsi_around_population_mean = tsi_reference == "population";
  if (o.heat_variant == "all")
    throw InputError("indices: heat_variant='all': give one variant's name (header['heat_variants']) a call");
  const ProgressFn report = progress_of(progress);
  l.reader(); // refuses a closed log
  std::vector<LogAnalysis> results;
  {
    py::gil_scoped_release free;
    results = analyze_logs({l.path()}, o, report);
  }
  return columns_of(index_table(results, o), "log");
}

// Log.bead_stats, .radial_profile, .field_map: one per-bead analysis (pipeline/bead_analyses.h),
// without the GIL, its table as tumble-analyze writes it.
py::object bead_table(const Log& l, AnalysisOptions o, const BeadAnalysisRequest& request,
                      ResultTable (*table)(const BeadAnalyses&),
                      const std::optional<py::function>& progress) {
  o.csv_digits = 17;
  if (o.heat_variant == "all") throw InputError("heat_variant='all': give one variant's name a call");
  l.reader(); // refuses a closed log
  const ProgressFn report = progress_of(progress);
  ResultTable t;
  {
    py::gil_scoped_release free;
    t = table(run_bead_analyses(l.path(), o, request, report));
  }
  return columns_of(t);
}

AnalysisOptions frame_options(const std::vector<std::string>& populations, const std::string& frames, std::size_t every,
                              const std::optional<std::string>& heat_variant) {
  AnalysisOptions o;
  o.populations = populations, o.frames = frames, o.every = every, o.heat_variant = heat_variant.value_or("");
  return o;
}

py::object bead_stats_of(const Log& l, const std::vector<std::string>& populations,
                         const std::string& frames, std::size_t every,
                         const std::optional<std::string>& heat_variant,
                         const std::optional<py::function>& progress) {
  BeadAnalysisRequest r;
  r.bead_stats = true;
  return bead_table(l, frame_options(populations, frames, every, heat_variant), r,
                    &bead_stats_table, progress);
}

py::object radial_profile_of(const Log& l, double bin_m, bool per_frame,
                             const std::vector<std::string>& populations, const std::string& frames,
                             std::size_t every, const std::optional<std::string>& heat_variant,
                             const std::optional<py::function>& progress) {
  if (!(bin_m > 0)) throw InputError("radial_profile: bin_m " + std::to_string(bin_m) + ": expected a positive width, m");
  BeadAnalysisRequest r;
  r.radial_profile = true, r.radial_bin_m = bin_m, r.radial_per_frame = per_frame;
  return bead_table(l, frame_options(populations, frames, every, heat_variant), r,
                    &radial_profile_table, progress);
}

py::object field_map_of(const Log& l, const std::string& grid,
                        const std::string& frame_of_reference, const std::string& box,
                        std::size_t min_beads, const std::vector<std::string>& populations,
                        const std::string& frames, std::size_t every,
                        const std::optional<std::string>& heat_variant,
                        const std::optional<py::function>& progress) {
  AnalysisOptions o = frame_options(populations, frames, every, heat_variant);
  o.grid = grid, o.grid_frame = frame_of_reference, o.grid_box = box, o.min_beads = min_beads;
  BeadAnalysisRequest r;
  r.field_map = true;
  return bead_table(l, o, r, &field_map_table, progress);
}

// The Log class: the per-bead analyses, each tumble-analyze's table as numpy columns.
void bind_log_bead_analyses(py::class_<Log>& c) {
  c.def("bead_stats", &bead_stats_of, py::arg("populations") = std::vector<std::string>{}, py::arg("frames") = "all",
        py::arg("every") = 1, py::arg("heat_variant") = py::none(), py::arg("progress") = py::none(),
        "tumble-analyze --bead-stats: per population and frame the wall exposure (contact time t_w, episodes n_w, "
        "heat from the walls Q_w), the heat content H = m c dT, the wall's share, and Pearson's r, Spearman's rho "
        "and the least-squares slope of dT against t_w; a dict of numpy columns, as its CSV")
      .def("radial_profile", &radial_profile_of, py::arg("bin_m") = 0.005, py::arg("per_frame") = false,
           py::arg("populations") = std::vector<std::string>{}, py::arg("frames") = "all", py::arg("every") = 1,
           py::arg("heat_variant") = py::none(), py::arg("progress") = py::none(),
           "tumble-analyze --radial-profile: number fraction of each population and mean temperature against the "
           "distance from the bed's centroid, pooled over the frames (or per frame); a dict of numpy columns")
      .def("field_map", &field_map_of, py::arg("grid") = "cartesian:10mm", py::arg("frame_of_reference") = "lab",
           py::arg("box") = "", py::arg("min_beads") = 10, py::arg("populations") = std::vector<std::string>{},
           py::arg("frames") = "all", py::arg("every") = 1, py::arg("heat_variant") = py::none(),
           py::arg("progress") = py::none(),
           "tumble-analyze --field-map: per cell of the grid, C' of each population and the mean temperature pooled "
           "over the frames; a dict of numpy columns (shape: box or sector, a0 a1 b0 b1 its bounds)");
}

const char* indices_doc = R"doc(The index table of tumble-analyze (the same code, the same numbers): a dict of numpy columns,
one row per frame, named and ordered as the CSV's (frame, time_s, ..., msi_<pop>, tsi_<pop>_k).

grid: cartesian:Nmm | cylindrical:NmmxMdeg | cells:FILE; frame_of_reference: lab | drum; box: the
grid's box as tumble-analyze --box; populations: NAME=RULE strings (default: one per species);
frames: all | last | N | A:B; every: every Nth; min_beads: a cell counts from this many beads;
heat_variant: a variant's name; tsi_reference: TSI' around the bed's mean (paper eq. 8 read
literally) or the population's. The GIL is released while it runs; progress(done, total) is
called after each frame.
  MSI' (paper eq. 6) = sqrt(1/(N-1) sum_i (C'_i - <C>)^2) over the N cells with >= min_beads beads;
  TSI (eq. 7) the beds' temperatures' sample standard deviation; TSI' (eq. 8) a population's.)doc";

// The Log class: what the file holds (header, parameters, per-bead constants, times).
void bind_log_header(py::class_<Log>& c) {
  c.def_property_readonly("path", &Log::path, "the file's path as given")
      .def_property_readonly("closed", &Log::closed)
      .def("close", &Log::close, "release the file; arrays already returned stay valid")
      .def("__enter__", [](Log& l) -> Log& { return l; }, py::return_value_policy::reference)
      .def("__exit__", [](Log& l, py::args) { l.close(); })
      .def_property_readonly("header", [](const Log& l) { return header_of(l.reader()); },
                             "dict: program, command line, format, storage, precisions, models, drum, species, "
                             "heat variants, the per-bead fields")
      .def_property_readonly("parameters", [](const Log& l) { return parameters_of(l.reader().header().case_values); },
                             "dict: every key of the resolved case (\"drum.speed_rpm\": 2.0, ...)")
      .def_property_readonly("case_text", [](const Log& l) { return l.reader().header().case_text; },
                             "the resolved case as TOML: rerun with tumble-sim")
      .def_property_readonly("particle_count", [](const Log& l) { return l.reader().particle_count(); })
      .def_property_readonly("frame_count", [](const Log& l) { return l.reader().frame_count(); })
      .def_property_readonly("times", [](const Log& l) { return to_numpy(std::vector<double>(l.reader().times())); },
                             "the run frames' simulated times, s (after settling)")
      .def_property_readonly("steps", [](const Log& l) { return to_numpy(std::vector<std::int64_t>(l.reader().steps())); })
      .def_property_readonly("radius", [](const Log& l) { return to_numpy(std::vector<double>(l.reader().header().radius_m)); },
                             "per bead, m")
      .def_property_readonly("species", [](const Log& l) { return to_numpy(std::vector<std::int32_t>(l.reader().header().species_of)); },
                             "per bead: the index into header['species']")
      .def_property_readonly("drum_angle", [](const Log& l) { return to_numpy(l.reader().drum_angle()); }, "per run frame, rad");
}

// The Log class: per-frame arrays and the analyses.
void bind_log_frames(py::class_<Log>& c) {
  c.def("positions", &positions_of, py::arg("frame"), py::arg("frame_of_reference") = "lab",
        "bead centres of a run frame (-1: the last), m, float32 N x 3, in the lab or the drum's turning frame")
      .def("temperatures", &temperatures_of, py::arg("frame"), py::arg("heat_variant") = py::none(),
           "bead temperatures of a run frame, K, float32; heat_variant: a variant's (header['heat_variants'])")
      .def("field", &field_of, py::arg("name"), py::arg("frame"),
           "any per-bead field of a run frame by its name (header['fields']: wall_contact_time, wall_heat_received, "
           "temperature@VARIANT, ...): float32, or uint32 counts; one column per wall part where it has them")
      .def("observables", &observables_of,
           "per run frame: drum angle (rad), kinetic energy (J), mean temperature (K), energy-balance residual (J), "
           "contacts, and each wall part's heat given (J, frames x parts, header['wall_names'])")
      .def("indices", &indices_of, py::arg("grid") = "cartesian:10mm", py::arg("frame_of_reference") = "lab",
           py::arg("box") = "", py::arg("populations") = std::vector<std::string>{}, py::arg("frames") = "all",
           py::arg("every") = 1, py::arg("min_beads") = 10, py::arg("heat_variant") = py::none(),
           py::arg("tsi_reference") = "bed", py::arg("progress") = py::none(), indices_doc);
}

py::dict msi_of(const std::vector<std::size_t>& population_in_cell, const std::vector<std::size_t>& beads_in_cell,
                double bed_fraction, std::size_t min_beads) {
  if (population_in_cell.size() != beads_in_cell.size())
    throw InputError("msi: population_in_cell and beads_in_cell differ in length (" + std::to_string(population_in_cell.size()) +
                     " and " + std::to_string(beads_in_cell.size()) + ")");
  if (!(bed_fraction >= 0 && bed_fraction <= 1))
    throw InputError("msi: bed_fraction " + std::to_string(bed_fraction) + ": expected the population's share of the bed's beads, in 0..1");
  if (min_beads < 1) throw InputError("msi: min_beads 0: expected at least 1");
  for (std::size_t i = 0; i < beads_in_cell.size(); ++i)
    if (population_in_cell[i] > beads_in_cell[i])
      throw InputError("msi: cell " + std::to_string(i) + ": population_in_cell " + std::to_string(population_in_cell[i]) +
                       " is more than its beads_in_cell " + std::to_string(beads_in_cell[i]));
  const MixingIndex x = mixing_index(population_in_cell, beads_in_cell, bed_fraction, min_beads);
  py::dict d;
  d["msi"] = x.msi, d["random_floor"] = x.random_floor, d["cells_used"] = x.cells_used;
  d["mean_beads"] = x.mean_beads, d["min_beads"] = x.min_beads;
  return d;
}

py::dict variance_split_of(const std::vector<std::vector<double>>& populations) {
  const VarianceSplit v = variance_split(populations);
  py::dict d;
  d["total"] = v.total, d["within"] = v.within, d["between"] = v.between;
  return d;
}

// The index functions on plain arrays (indices/segregation_indices.h), with their equations.
void bind_index_functions(py::module_& m) {
  m.def("msi", &msi_of, py::arg("population_in_cell"), py::arg("beads_in_cell"), py::arg("bed_fraction"),
        py::arg("min_beads") = 10,
        R"doc(MSI' of one population (paper eq. 6) from per-cell counts:
    MSI' = sqrt( 1/(N-1) sum_i (C'_i - <C>)^2 ),  C'_i = n_pop,i / n_i,
over the N cells holding at least min_beads beads, <C> the population's fraction in the whole bed;
with the random-mixture floor sqrt(<C>(1-<C>) mean(1/n_i)) over the same cells. A dict: msi,
random_floor, cells_used, mean_beads, min_beads (msi NaN when fewer than two cells count).)doc");
  m.def(
      "tsi", [](const std::vector<double>& temperatures) { return spread(temperatures).std_dev; }, py::arg("temperatures"),
      "TSI (paper eq. 7): the sample standard deviation (N-1) of the bead temperatures, K");
  m.def("tsi_population", &tsi_population, py::arg("temperatures"), py::arg("reference"),
        "TSI' (paper eq. 8): sqrt( 1/(M-1) sum_j (T_j - reference)^2 ) over one population's M beads; the paper's "
        "reference read literally is the bed's mean temperature");
  m.def("variance_split", &variance_split_of, py::arg("populations"),
        "the bed's temperature variance (dividing by N) split exactly: sigma^2 = sum_k w_k sigma_k^2 + "
        "sum_k w_k (Tbar_k - Tbar)^2, w_k = M_k / N; a dict total, within, between");
}

// Every function-local static the module's calls reach is made here, at import, under the import's
// GIL: numpy's C API table (pybind11's npy_api, whose first use imports numpy.core.multiarray and so
// runs Python code that lets other threads take the GIL) and each dtype the module hands out, and
// the log library's own (HDF5's set-up). A static first made inside a call would let two threads
// deadlock: one in the initialiser waiting for the GIL, the other holding the GIL at its guard.
void make_statics_at_import() {
  py::module_::import("numpy");
  (void)py::detail::npy_api::get();
  (void)py::array_t<float>(0), (void)py::array_t<double>(0), (void)py::array_t<std::uint32_t>(0);
  (void)py::array_t<std::int32_t>(0), (void)py::array_t<std::int64_t>(0), (void)py::array_t<std::uint64_t>(0);
  h5::silence_errors();
}

// A path from Python: a str without NUL (C's file calls would read it cut at the NUL).
std::string path_argument(const std::string& path, const char* call) {
  if (path.find('\0') != std::string::npos)
    throw InputError(std::string(call) + ": the path holds a NUL character (" + std::to_string(path.find('\0')) +
                     " characters in); a file name cannot");
  if (path.empty()) throw InputError(std::string(call) + ": an empty path");
  return path;
}

} // namespace

PYBIND11_MODULE(tumble, m) {
  make_statics_at_import();
  m.doc() = module_doc;
  m.attr("__version__") = version_string;
  py::exec(table_class, m.attr("__dict__"));
  m.attr("Table").attr("__module__") = "tumble";
  auto error = py::register_exception<InputError>(m, "Error", PyExc_ValueError);
  error.doc() = "A bad log, path, grid or option: the message is tumble's one line (file, field, reason).";
  py::class_<Log> log(m, "Log", "A tumble log (HDF5, H5MD layout) opened for reading: tumble.open(path).");
  bind_log_header(log);
  bind_log_frames(log);
  bind_log_bead_analyses(log);
  m.def(
      "open", [](const std::string& path) { return Log(path_argument(path, "open")); }, py::arg("path"),
      "open a tumble log for reading (a log still being written is read as far as it has got)");
  bind_index_functions(m);
}
