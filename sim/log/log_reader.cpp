// The log reader: opens any tumble log (finished, being written, or cut short by a kill) and
// checks it before anything is sized by it. This file is long (about 780 lines) because the
// checks live beside what they guard: the layout, version and shapes of every series, that the
// file stores what its header declares (and every header number and name, header_problem), every
// value a frame read returns, and every stored chunk a resume's copy reads as it is (its size and
// checksum: read_chunk).
#include "log/log_reader.h"

#include "log/bead_series.h"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "common/error.h"
#include "common/safe_files.h"
#include "log/h5_handle.h"
#include "log/log_schema.h"

namespace tumble {
namespace fs = std::filesystem;
namespace ls = log_schema;
using h5::check;
using h5::Handle;

struct LogReader::Impl {
  std::string path;
  Handle file;
  LogHeader header;
  int format_version = 0;
  bool finished = false;
  std::vector<std::pair<std::string, std::size_t>> series_frames; // each frame series and the frames it holds
  std::size_t n = 0;
  std::size_t run_frames = 0, settle_frames = 0;
  std::vector<double> run_times, settle_times;
  std::vector<std::int64_t> run_steps, settle_steps;
  Handle position, settle_position;
  std::vector<Handle> series; // one per header.bead_series
  LogHeader own_header;       // the header as the file holds it (`header` is a variant's view of it)
  std::string variant;        // the heat variant the heat is read for ("": the run's own)

  // The name of a heat series or observable as the selected heat variant has it.
  std::string heat_name(const char* name) const { return channel_name(name, variant); }

  // The index of the series named so, or fails saying the log lacks it.
  std::size_t series_named(const char* name) const {
    const std::ptrdiff_t k = header.series_index(name);
    if (k < 0) fail(std::string("has no per-bead series '") + name + "'");
    return static_cast<std::size_t>(k);
  }

  [[noreturn]] void fail(const std::string& what) const { throw InputError(path + ": " + what); }

  Handle open_dataset(const std::string& p) const {
    if (!h5::has_link(file, p)) fail("not a tumble log: " + p + " is missing");
    Handle d(H5Dopen2(file, p.c_str(), H5P_DEFAULT));
    if (!d.valid()) fail("cannot open " + p + " (file truncated or corrupted)");
    return d;
  }

  // A per-frame dataset must be [>= frames][inner...] of the expected class.
  std::size_t check_series(hid_t d, const std::string& p, const std::vector<hsize_t>& inner,
                           H5T_class_t cls) const {
    std::vector<hsize_t> dims;
    try {
      dims = h5::dims_of(d);
    } catch (const std::runtime_error&) {
      fail(p + ": unreadable shape (file corrupted)");
    }
    if (dims.size() != inner.size() + 1) fail(p + ": has rank " + std::to_string(dims.size()) + ", expected " + std::to_string(inner.size() + 1));
    for (std::size_t i = 0; i < inner.size(); ++i)
      if (dims[i + 1] != inner[i])
        fail(p + ": dimension " + std::to_string(i + 1) + " is " + std::to_string(dims[i + 1]) +
             ", expected " + std::to_string(inner[i]));
    Handle t(H5Dget_type(d));
    if (!t.valid() || H5Tget_class(t) != cls) fail(p + ": has the wrong data type");
    return static_cast<std::size_t>(dims[0]);
  }

  // A frame series checked as check_series does, its frame count recorded (series_frames).
  std::size_t frame_series(hid_t d, const std::string& p, const std::vector<hsize_t>& inner, H5T_class_t cls) {
    const std::size_t frames = check_series(d, p, inner, cls);
    series_frames.emplace_back(p, frames);
    return frames;
  }

  template <class T>
  std::vector<T> read_all_1d(const std::string& p, hid_t mem_type, std::size_t count) const {
    Handle d = open_dataset(p);
    std::vector<T> out(count);
    if (count == 0) return out;
    hsize_t start = 0, cnt = count;
    Handle fs_(H5Dget_space(d));
    Handle ms(H5Screate_simple(1, &cnt, nullptr));
    if (H5Sselect_hyperslab(fs_, H5S_SELECT_SET, &start, nullptr, &cnt, nullptr) < 0 ||
        H5Dread(d, mem_type, ms, fs_, H5P_DEFAULT, out.data()) < 0)
      fail("cannot read " + p + " (file truncated or corrupted)");
    return out;
  }

  template <class T>
  void read_frame(hid_t d, const char* what, std::size_t frame, std::size_t frames,
                  std::size_t per_bead, std::vector<T>& out, hid_t mem_type = H5T_NATIVE_FLOAT) const {
    h5::silence_errors(); // this may be another thread than the one that opened the log
    if (frame >= frames)
      fail(std::string(what) + ": no frame " + std::to_string(frame) + " (the log has " + std::to_string(frames) + ")");
    out.resize(n * per_bead);
    std::vector<hsize_t> start{frame, 0}, count{1, n};
    if (per_bead > 1) start.push_back(0), count.push_back(per_bead);
    Handle fsp(H5Dget_space(d));
    Handle ms(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr));
    if (!fsp.valid() || !ms.valid() ||
        H5Sselect_hyperslab(fsp, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr) < 0 ||
        H5Dread(d, mem_type, ms, fsp, H5P_DEFAULT, out.data()) < 0)
      fail(std::string("cannot read frame ") + std::to_string(frame) + " of " + what +
           " (data corrupted: checksum or decompression failed)");
  }

  // Opens the file, checks it is a tumble log of a version this reads, reads its header and opens
  // every series, counting the frames that are complete in all of them.
  void load() {
    open_file();
    read_parameters();
    const std::string run = std::string(ls::particles) + "/" + ls::run_group + "/";
    const std::string set = std::string(ls::particles) + "/" + ls::settling_group + "/";
    read_bead_constants(run);
    open_frame_series(run, set);
    own_header = header;
  }

  void open_file() {
    h5::silence_errors();
    // No such file, a folder, a FIFO or a device (HDF5 would wait on it): one line, never opened.
    require_regular_file(path, "log");
    if (H5Fis_hdf5(path.c_str()) <= 0) fail("not an HDF5 file (or truncated before its superblock)");
    Handle fapl(H5Pcreate(H5P_FILE_ACCESS));
    // SWMR readers retry a metadata read whose checksum fails (it may be a write in flight),
    // sleeping between tries; a few tries serve a live log, and a corrupted one fails fast.
    H5Pset_metadata_read_attempts(fapl, 3);
    file = Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, fapl));
    if (!file.valid()) file = Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl));
    if (!file.valid()) fail("cannot open the HDF5 file (truncated or corrupted)");
  }

  // /parameters/tumble: the format version, the header (log_schema's attribute tables), the
  // species, the walls and the drum.
  void read_parameters() {
    if (!h5::has_link(file, ls::h5md) || !h5::has_link(file, ls::tumble))
      fail("not a tumble log (no /h5md or /parameters/tumble group)");
    Handle t(H5Gopen2(file, ls::tumble, H5P_DEFAULT));
    if (!t.valid()) fail("cannot open /parameters/tumble (file corrupted)");
    try {
      format_version = static_cast<int>(h5::read_int_attr(t, ls::attr_format_version));
      if (format_version < 1 || format_version > ls::format_version)
        fail("log format version " + std::to_string(format_version) + " is not one this tumble reads (1.." +
             std::to_string(ls::format_version) + ")");
      LogHeader& h = header;
      h.format_minor_version = h5::has_attr(t, ls::attr_format_minor_version)
                                   ? static_cast<int>(h5::read_int_attr(t, ls::attr_format_minor_version))
                                   : 0;
      if (h.format_minor_version < 0) fail("log format minor version " + std::to_string(h.format_minor_version) + " is not valid");
      if (h5::has_attr(t, ls::attr_wall_contact_time_precision))
        h.wall_contact_time_precision_s = h5::read_double_attr(t, ls::attr_wall_contact_time_precision);
      if (h5::has_attr(t, ls::attr_wall_heat_precision))
        h.wall_heat_precision_j = h5::read_double_attr(t, ls::attr_wall_heat_precision);
      for (const auto& a : ls::header_strings) h.*a.field = h5::read_string_attr(t, a.name);
      for (const auto& a : ls::header_numbers) h.*a.field = h5::read_double_attr(t, a.name);
      const std::string mode = h5::read_string_attr(t, ls::attr_log_mode);
      const auto storage = value_of(log_storage_modes, mode);
      if (!storage) fail("unknown log mode '" + mode + "'");
      h.storage = *storage;
      finished = h5::read_int_attr(t, ls::attr_finished) != 0;
      if (h5::has_attr(t, ls::attr_run_id)) h.run_id = h5::read_string_attr(t, ls::attr_run_id);
      h.case_text = h5::read_string_dataset(t, ls::case_text);
      h.case_values = h5::read_string_list_dataset(t, ls::case_values);
      const auto names = h5::read_string_list_dataset(t, ls::species_names);
      const auto pops = h5::read_string_list_dataset(t, ls::species_population);
      const auto mats = h5::read_string_list_dataset(t, ls::species_material);
      if (pops.size() != names.size() || mats.size() != names.size())
        fail("species tables have different lengths");
      std::vector<double> dens = read_all_1d<double>(std::string(ls::tumble) + "/" + ls::species_density,
                                                     H5T_NATIVE_DOUBLE, names.size());
      for (std::size_t i = 0; i < names.size(); ++i) h.species.push_back({names[i], pops[i], mats[i], dens[i]});
      h.wall_names = h5::read_string_list_dataset(t, ls::wall_names);
      Handle d(H5Gopen2(t, ls::drum, H5P_DEFAULT));
      if (!d.valid()) fail("cannot open /parameters/tumble/drum");
      for (const auto& a : ls::drum_numbers) h.drum.*a.field = h5::read_double_attr(d, a.name);
      const auto baffles = h5::read_int_attr(d, ls::baffle_count);
      h.drum.baffle_count = baffles < 0 || baffles > max_baffles ? -1 : static_cast<int>(baffles);
      if (h.format_minor_version >= 2 && h5::has_link(t, ls::heat_variant_names)) read_heat_variants(t);
      if (h.format_minor_version >= ls::heat_model_minor_version) {
        h.heat_model = read_heat_model(t, ls::tumble);
        for (HeatVariantInfo& v : h.heat_variants) {
          const std::string p = std::string(ls::heat_variants) + "/" + v.name;
          Handle g(H5Gopen2(t, p.c_str(), H5P_DEFAULT));
          v.heat_model = read_heat_model(g, std::string(ls::tumble) + "/" + p);
        }
      }
      if (const std::string problem = header_problem(h); !problem.empty()) fail(problem + " (file corrupted or crafted)");
    } catch (const std::runtime_error& e) {
      if (dynamic_cast<const InputError*>(&e)) throw;
      fail(std::string("bad /parameters/tumble: ") + e.what());
    }
  }

  // The heat variants (format 1.2): names in order, each group's overrides and heat values.
  void read_heat_variants(hid_t t) {
    for (const std::string& name : h5::read_string_list_dataset(t, ls::heat_variant_names)) {
      if (name.empty() || name.find_first_of("/@") != std::string::npos ||
          std::any_of(name.begin(), name.end(), [](char ch) { return static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f; }))
        fail("a heat variant name is empty or holds '/', '@' or a control character (file corrupted or crafted)");
      if (header.heat_variant_index(name) >= 0) fail("the heat variant name '" + name + "' is given twice (file corrupted or crafted)");
      const std::string p = std::string(ls::heat_variants) + "/" + name;
      if (!h5::has_link(t, p)) fail(std::string(ls::tumble) + "/" + p + " is missing (file corrupted)");
      Handle g(H5Gopen2(t, p.c_str(), H5P_DEFAULT));
      if (!g.valid()) fail("cannot open " + std::string(ls::tumble) + "/" + p);
      HeatVariantInfo v;
      v.name = name;
      v.overrides = h5::read_string_list_dataset(g, ls::overrides);
      v.conductance_model = h5::read_string_attr(g, ls::attr_conductance);
      v.initial_temperature_k = h5::read_double_attr(g, ls::initial_temperature);
      v.wall_temperature_k = h5::read_double_attr(g, ls::wall_temperature);
      v.wall_heat_precision_j = h5::read_double_attr(g, ls::attr_wall_heat_precision);
      v.case_text = h5::read_string_dataset(g, ls::case_text);
      v.case_values = h5::read_string_list_dataset(g, ls::case_values);
      header.heat_variants.push_back(std::move(v));
    }
  }

  // A dataset of exactly `count` values (a table the header sizes: never read by the file's word).
  template <class T> std::vector<T> read_exact_1d(const std::string& p, hid_t mem_type, std::size_t count) const {
    Handle d = open_dataset(p);
    std::vector<hsize_t> dims;
    try {
      dims = h5::dims_of(d);
    } catch (const std::runtime_error&) {
      fail(p + ": unreadable shape");
    }
    if (dims != std::vector<hsize_t>{count}) fail(p + ": holds other than the " + std::to_string(count) + " values its header implies (file corrupted or crafted)");
    return read_all_1d<T>(p, mem_type, count);
  }

  // A thermal model as resolved (format 1.3, log_schema.h): the group heat_model in `parent` (at
  // path `where`), each table of the size its classes give (species, or species x materials with
  // dealt materials); the dealt materials are read with the beads (read_dealt_materials).
  HeatModel read_heat_model(hid_t parent, const std::string& where) {
    const std::string p = where + "/" + ls::heat_model;
    if (!h5::has_link(parent, ls::heat_model))
      fail("not a tumble log: " + p + " is missing (format 1." + std::to_string(header.format_minor_version) + " has it)");
    Handle g(H5Gopen2(parent, ls::heat_model, H5P_DEFAULT));
    if (!g.valid()) fail("cannot open " + p);
    HeatModel m;
    const std::string law = h5::read_string_attr(g, ls::attr_conductance);
    const auto model = value_of(conductance_models, law);
    if (!model) fail(p + ": unknown conductance model '" + law + "'");
    m.conductance_model = *model;
    const long long classes = h5::read_int_attr(g, ls::attr_classes), materials = h5::read_int_attr(g, ls::attr_materials);
    const auto species = static_cast<long long>(header.species.size());
    if (materials < 0 || materials > 256 || classes != (materials > 0 ? species * materials : species))
      fail(p + ": " + std::to_string(classes) + " classes and " + std::to_string(materials) + " dealt materials do not fit its " +
           std::to_string(species) + " species (file corrupted or crafted)");
    m.classes = static_cast<std::size_t>(classes), m.materials = static_cast<std::size_t>(materials);
    m.initial_temperature_k = h5::read_double_attr(g, ls::initial_temperature);
    m.bead_bead_conductance = read_exact_1d<double>(p + "/" + ls::bead_bead_conductance, H5T_NATIVE_DOUBLE, m.classes * m.classes);
    m.bead_wall_conductance =
        read_exact_1d<double>(p + "/" + ls::bead_wall_conductance, H5T_NATIVE_DOUBLE, m.classes * wall_part_count);
    m.thermal_mass_j_k = read_exact_1d<double>(p + "/" + ls::thermal_mass, H5T_NATIVE_DOUBLE, m.classes);
    const auto fixed = read_exact_1d<std::int32_t>(p + "/" + ls::wall_fixed, H5T_NATIVE_INT32, wall_part_count);
    const auto temperature = read_exact_1d<double>(p + "/" + ls::wall_temperature, H5T_NATIVE_DOUBLE, wall_part_count);
    for (std::size_t w = 0; w < wall_part_count; ++w) {
      if (fixed[w] != 0 && fixed[w] != 1) fail(p + "/" + ls::wall_fixed + ": a value other than 0 or 1 (file corrupted or crafted)");
      m.wall_fixed[w] = fixed[w] == 1, m.wall_temperature_k[w] = temperature[w];
    }
    return m;
  }

  // A model's dealt thermal materials (format 1.3, with materials > 0): one per bead, each one
  // of its materials.
  void read_dealt_materials(HeatModel& m, const std::string& where) {
    if (m.materials == 0) return;
    const std::string p = where + "/" + ls::heat_model + "/" + ls::dealt_material;
    m.dealt_material = read_exact_1d<std::uint8_t>(p, H5T_NATIVE_UINT8, n);
    for (std::uint8_t k : m.dealt_material)
      if (k >= m.materials) fail(p + ": a material index beyond its " + std::to_string(m.materials) + " (file corrupted or crafted)");
  }

  // The run group's per-bead radius and species, each value checked.
  void read_bead_constants(const std::string& run) {
    Handle r = open_dataset(run + ls::radius);
    std::vector<hsize_t> dims;
    try {
      dims = h5::dims_of(r);
    } catch (const std::runtime_error&) {
      fail("radius: unreadable shape");
    }
    if (dims.size() != 1 || dims[0] == 0 || dims[0] > (1ull << 31)) fail(run + ls::radius + ": bad shape");
    n = dims[0];
    // The bead count is the header's word: the file must hold every bead's radius (8 bytes each)
    // before anything is sized by it (a 159 kB file declaring 2^28 beads would take 3 GB).
    if (H5Dget_storage_size(r) < 8 * static_cast<hsize_t>(n))
      fail("declares " + std::to_string(n) + " beads but holds the radii of fewer (file corrupted or truncated)");
    header.radius_m = read_all_1d<double>(run + ls::radius, H5T_NATIVE_DOUBLE, n);
    for (double rr : header.radius_m)
      if (!(rr > 0 && rr < 1)) fail("radius: value out of range (file corrupted)");
    Handle s = open_dataset(run + ls::species);
    if (h5::dims_of(s) != std::vector<hsize_t>{n}) fail(run + ls::species + ": shape differs from radius");
    header.species_of = read_all_1d<std::int32_t>(run + ls::species, H5T_NATIVE_INT32, n);
    for (auto sp : header.species_of)
      if (sp < 0 || static_cast<std::size_t>(sp) >= header.species.size())
        fail("species: index " + std::to_string(sp) + " has no species name");
    read_dealt_materials(header.heat_model, ls::tumble);
    for (HeatVariantInfo& v : header.heat_variants)
      read_dealt_materials(v.heat_model, std::string(ls::tumble) + "/" + ls::heat_variants + "/" + v.name);
  }

  // Every frame series of the run and settling groups and the observables, checked for shape
  // and type; the frames are those complete in all of them.
  // Every series of a finished log holds every frame of its clock: one that holds fewer is damage,
  // never a shorter table. (A log still being written is read to the frames all its series hold:
  // a flush in flight may have grown one before another.)
  void open_frame_series(const std::string& run, const std::string& set) {
    std::size_t frames = open_bead_series(run);
    frames = std::min(frames, open_observables());
    read_run_clock(run, finished ? SIZE_MAX : frames);
    if (finished && frames < run_frames)
      for (const auto& [name, held] : series_frames)
        if (held < run_frames)
          fail(name + " holds " + std::to_string(held) + " frames, fewer than the finished log's " + std::to_string(run_frames) +
               " (file damaged or crafted)");
    read_settling_clock(set);
  }

  // The run group's per-bead series: format 1.1's with their shapes and types as it wrote them
  // (temperature always; both velocities or neither; the three wall-exposure series from 1.1
  // on), any other as the file holds it; the frames all of them hold.
  std::size_t open_bead_series(const std::string& run) {
    position = open_dataset(run + ls::position + "/value");
    std::size_t frames = frame_series(position, "position", {n, 3}, H5T_FLOAT);
    const std::size_t walls = header.wall_names.size();
    header.bead_series = list_bead_series(file, run, walls);
    auto require = [&](const char* name, SeriesShape shape, bool counts) {
      const std::ptrdiff_t k = header.series_index(name);
      if (k < 0) open_dataset(run + name + "/value"), fail(run + name + ": is not a per-bead series"); // fails: "... is missing"
      BeadSeries& b = header.bead_series[static_cast<std::size_t>(k)];
      b.shape = shape, b.counts = counts;
    };
    require(ls::temperature, SeriesShape::scalar, false);
    header.write_velocities = header.series_index(ls::velocity) >= 0;
    if (header.write_velocities) {
      require(ls::velocity, SeriesShape::vector, false);
      require(ls::angular_velocity, SeriesShape::vector, false);
    }
    // Format 1.1: the wall exposure; a 1.0 log has none, a newer minor version must have it.
    header.wall_exposure = header.series_index(ls::wall_contact_time) >= 0;
    if (header.format_minor_version >= 1 && !header.wall_exposure)
      fail("not a tumble log: " + run + ls::wall_contact_time + " is missing (format 1." +
           std::to_string(header.format_minor_version) + " has it)");
    if (header.wall_exposure) {
      require(ls::wall_contact_time, SeriesShape::per_wall, false);
      require(ls::wall_contact_episodes, SeriesShape::per_wall, true);
      require(ls::wall_heat_received, SeriesShape::scalar, false);
    }
    for (const HeatVariantInfo& v : header.heat_variants)
      for (const char* name : ls::variant_bead_series) require(variant_name(name, v.name).c_str(), SeriesShape::scalar, false);
    series.clear();
    for (const BeadSeries& b : header.bead_series) {
      series.push_back(open_dataset(run + b.name + "/value"));
      frames = std::min(frames, frame_series(series.back(), b.name, series_dims(b, n, walls), b.counts ? H5T_INTEGER : H5T_FLOAT));
    }
    return frames;
  }

  // The observables' series; the frames all of them hold.
  std::size_t open_observables() {
    const std::string obs = std::string(ls::observables) + "/";
    std::size_t frames = SIZE_MAX;
    for (const char* o : {ls::drum_angle, ls::kinetic_energy, ls::mean_temperature, ls::energy_residual}) {
      Handle d = open_dataset(obs + o + "/value");
      frames = std::min(frames, frame_series(d, o, {}, H5T_FLOAT));
    }
    Handle d = open_dataset(obs + ls::contacts + "/value");
    frames = std::min(frames, frame_series(d, ls::contacts, {}, H5T_INTEGER));
    const hsize_t walls = header.wall_names.size();
    Handle w = open_dataset(obs + ls::wall_heat + "/value");
    frames = std::min(frames, frame_series(w, ls::wall_heat, {walls}, H5T_FLOAT));
    for (const HeatVariantInfo& v : header.heat_variants)
      for (const char* o : {ls::mean_temperature, ls::energy_residual, ls::wall_heat}) {
        const std::string name = variant_name(o, v.name);
        Handle d = open_dataset(obs + name + "/value");
        const bool per_wall = std::string_view(o) == ls::wall_heat;
        frames = std::min(frames, frame_series(d, name, per_wall ? std::vector<hsize_t>{walls} : std::vector<hsize_t>{}, H5T_FLOAT));
      }
    return frames;
  }

  // Reads the heat as variant `name` has it ("" : the run's own), the header's heat values its.
  void select_heat_variant(const std::string& name) {
    header = own_header;
    variant.clear();
    if (name.empty()) return;
    const std::ptrdiff_t k = own_header.heat_variant_index(name);
    if (k < 0) {
      std::string known;
      for (const HeatVariantInfo& v : own_header.heat_variants) known += (known.empty() ? "" : ", ") + v.name;
      fail("has no heat variant '" + name + "' (" + (known.empty() ? std::string("it has none") : "it has: " + known) + ")");
    }
    const HeatVariantInfo& v = own_header.heat_variants[static_cast<std::size_t>(k)];
    variant = name;
    header.conductance_model = v.conductance_model;
    header.initial_temperature_k = v.initial_temperature_k;
    header.wall_temperature_k = v.wall_temperature_k;
    header.wall_heat_precision_j = v.wall_heat_precision_j;
    header.case_text = v.case_text;
    header.case_values = v.case_values;
  }

  // A group's frame clock: its steps and times, as many frames as `frames` and both hold (every
  // frame's step stored: 8 bytes each, uncompressed); the frame count.
  std::size_t read_clock(const std::string& group, const std::string& label, std::size_t frames,
                         std::vector<std::int64_t>& steps, std::vector<double>& times) const {
    {
      Handle st = open_dataset(group + ls::position + "/step");
      Handle tm = open_dataset(group + ls::position + "/time");
      frames = std::min(frames, check_series(st, label + "step", {}, H5T_INTEGER));
      frames = std::min(frames, check_series(tm, label + "time", {}, H5T_FLOAT));
      if (H5Dget_storage_size(st) < 8 * static_cast<hsize_t>(frames))
        fail("declares " + std::to_string(frames) + " " + label + "frames but holds the steps of fewer (file corrupted or truncated)");
    }
    steps = read_all_1d<std::int64_t>(group + ls::position + "/step", H5T_NATIVE_INT64, frames);
    times = read_all_1d<double>(group + ls::position + "/time", H5T_NATIVE_DOUBLE, frames);
    return frames;
  }

  // The run frames' clock, times increasing.
  void read_run_clock(const std::string& run, std::size_t frames) {
    run_frames = read_clock(run, "", frames, run_steps, run_times);
    for (std::size_t i = 0; i < run_frames; ++i)
      if (!std::isfinite(run_times[i]) || (i > 0 && !(run_times[i] > run_times[i - 1])))
        fail("frame times are not increasing (file corrupted)");
  }

  // The settling group: its positions and clock.
  void read_settling_clock(const std::string& set) {
    settle_position = open_dataset(set + ls::position + "/value");
    const std::size_t sf = check_series(settle_position, "settling position", {n, 3}, H5T_FLOAT);
    settle_frames = read_clock(set, "settling ", sf, settle_steps, settle_times);
  }

  std::vector<double> observable(const char* name) const {
    auto v = read_all_1d<double>(std::string(ls::observables) + "/" + name + "/value", H5T_NATIVE_DOUBLE, run_frames);
    for (std::size_t k = 0; k < v.size(); ++k)
      if (!std::isfinite(v[k])) fail(std::string(name) + " of frame " + std::to_string(k) + " is not finite (the log is damaged)");
    return v;
  }

  // Every value a frame holds must be possible: `ok(value)` for each, else one line naming the
  // frame, the bead and the value (a log damaged, or written by a run that failed).
  template <class T, class Ok>
  void check_values(const std::vector<T>& v, const char* what, std::size_t frame, std::size_t per_bead, Ok ok,
                    const char* expected) const {
    for (std::size_t i = 0; i < v.size(); ++i)
      if (!ok(v[i])) {
        std::ostringstream s;
        s << what << " of frame " << frame << ": bead " << i / per_bead << " holds " << v[i] << ", not " << expected
          << " (the log is damaged or was written by a failing run)";
        fail(s.str());
      }
  }
  // Positions: finite, and within the drum (with room for roundoff and a bead's radius).
  void check_positions(const std::vector<float>& xyz, const char* what, std::size_t frame) const {
    const double r_max = 1.5 * header.drum.inner_radius_m + 0.01, depth = header.drum.depth_m;
    for (std::size_t i = 0; i < n; ++i) {
      const double x = xyz[3 * i], y = xyz[3 * i + 1], z = xyz[3 * i + 2];
      if (!(x * x + y * y <= r_max * r_max) || !(z >= -0.5 * depth - 0.01 && z <= 1.5 * depth + 0.01)) {
        std::ostringstream s;
        s << what << " of frame " << frame << ": bead " << i << " is at (" << x << ", " << y << ", " << z
          << ") m, outside the drum (the log is damaged or was written by a failing run)";
        fail(s.str());
      }
    }
  }
};

LogReader::LogReader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->load();
}
LogReader::LogReader(LogReader&&) noexcept = default;
LogReader::~LogReader() = default;

const std::string& LogReader::path() const { return impl_->path; }
const LogHeader& LogReader::header() const { return impl_->header; }
std::size_t LogReader::particle_count() const { return impl_->n; }
int LogReader::format_version() const { return impl_->format_version; }
bool LogReader::finished() const { return impl_->finished; }
std::size_t LogReader::frame_count(LogGroup g) const {
  return g == LogGroup::run ? impl_->run_frames : impl_->settle_frames;
}
const std::vector<double>& LogReader::times(LogGroup g) const {
  return g == LogGroup::run ? impl_->run_times : impl_->settle_times;
}
const std::vector<std::int64_t>& LogReader::steps(LogGroup g) const {
  return g == LogGroup::run ? impl_->run_steps : impl_->settle_steps;
}
namespace {
// A name that becomes a file name, a CSV column and a terminal line: printable, no path in it.
bool printable_name(const std::string& name) {
  return !name.empty() && std::none_of(name.begin(), name.end(), [](char ch) {
    return static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f || ch == '/';
  });
}
// `list`'s first name that is not printable or is given twice, as the problem, or "".
std::string names_problem(const std::vector<std::string>& list, const char* what, bool unique) {
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (!printable_name(list[i])) return std::string("a ") + what + " name is empty or holds a control character or '/'";
    if (unique && std::find(list.begin(), list.begin() + static_cast<std::ptrdiff_t>(i), list[i]) != list.begin() + static_cast<std::ptrdiff_t>(i))
      return std::string("the ") + what + " name '" + list[i] + "' is given twice";
  }
  return "";
}
// A header number's problem: not finite, or outside lo..hi (in `unit`).
std::string number_problem(const char* what, double v, double lo, double hi, const char* unit, bool lo_open = false) {
  if (!std::isfinite(v)) return std::string(what) + " is not a finite number";
  if (v < lo || (lo_open && v == lo) || v > hi) {
    std::ostringstream s;
    s << what << " " << v << " " << unit << " lies outside " << (lo_open ? "(" : "[") << lo << ", " << hi << "]";
    return s.str();
  }
  return "";
}

constexpr double hottest_k = 3000 + 273.15; // the case loader's bound on a temperature

// A thermal model's numbers (format 1.3; none to check in an older log's): coefficients and m c
// finite and not negative, temperatures those of a case.
std::string heat_model_problem(const HeatModel& m, const std::string& what) {
  if (m.classes == 0) return "";
  std::string p = number_problem((what + ": the initial temperature").c_str(), m.initial_temperature_k, 0, hottest_k, "K", true);
  const auto each = [&](const std::vector<double>& v, const char* name) {
    for (double x : v)
      if (p.empty()) p = number_problem((what + ": " + name).c_str(), x, 0, 1e30, "");
  };
  each(m.bead_bead_conductance, "a bead-bead conductance coefficient");
  each(m.bead_wall_conductance, "a bead-wall conductance coefficient");
  each(m.thermal_mass_j_k, "a thermal mass");
  for (std::size_t w = 0; w < wall_part_count && p.empty(); ++w)
    if (m.wall_fixed[w]) p = number_problem((what + ": a wall temperature").c_str(), m.wall_temperature_k[w], 0, hottest_k, "K", true);
  return p;
}

} // namespace

std::string header_problem(const LogHeader& h) {
  std::vector<std::string> checks = {
      number_problem("the initial temperature", h.initial_temperature_k, 0, hottest_k, "K", true),
      number_problem("the wall temperature", h.wall_temperature_k, 0, hottest_k, "K", true),
      number_problem("the position precision", h.position_precision_m, 0, 1, "m", true),
      number_problem("the temperature precision", h.temperature_precision_k, 0, 100, "K", true),
      number_problem("the wall contact time precision", h.wall_contact_time_precision_s, 0, 1e3, "s", true),
      number_problem("the wall heat precision", h.wall_heat_precision_j, 0, 1e6, "J", true),
      number_problem("the drum radius", h.drum.inner_radius_m, 0, 50, "m", true),
      number_problem("the drum depth", h.drum.depth_m, 0, 100, "m", true),
      number_problem("the drum speed", h.drum.speed_rad_s, 0, rad_s_of_rpm(1e4), "rad/s"),
      number_problem("the baffle thickness", h.drum.baffle_thickness_m, 0, 100, "m"),
      number_problem("the baffle height", h.drum.baffle_height_m, 0, h.drum.inner_radius_m, "m"),
      h.drum.baffle_count < 0 || h.drum.baffle_count > max_baffles ? "the baffle count lies outside 0.." + std::to_string(max_baffles) : "",
      h.drum.baffle_count > 0 && !(h.drum.baffle_height_m < h.drum.inner_radius_m) ? "the baffles are as high as the drum's radius" : "",
  };
  std::vector<std::string> species, populations, materials, variants;
  for (const SpeciesInfo& s : h.species) {
    species.push_back(s.name), populations.push_back(s.population), materials.push_back(s.material);
    checks.push_back(number_problem(("the density of species '" + s.name + "'").c_str(), s.density_kg_m3, 1, 1e5, "kg/m3"));
  }
  checks.push_back(names_problem(species, "species", true));
  checks.push_back(names_problem(populations, "population", false));
  checks.push_back(names_problem(materials, "material", false));
  checks.push_back(names_problem(h.wall_names, "wall", true));
  for (const HeatVariantInfo& v : h.heat_variants) {
    variants.push_back(v.name);
    checks.push_back(number_problem(("heat variant '" + v.name + "': the initial temperature").c_str(), v.initial_temperature_k, 0, hottest_k, "K", true));
    checks.push_back(number_problem(("heat variant '" + v.name + "': the wall temperature").c_str(), v.wall_temperature_k, 0, hottest_k, "K", true));
  }
  checks.push_back(names_problem(variants, "heat variant", true));
  checks.push_back(heat_model_problem(h.heat_model, "the heat model"));
  for (const HeatVariantInfo& v : h.heat_variants)
    checks.push_back(heat_model_problem(v.heat_model, "heat variant '" + v.name + "': the heat model"));
  for (const std::string& c : checks)
    if (!c.empty()) return c;
  return "";
}

namespace {
bool finite_value(float v) { return std::isfinite(v); }
} // namespace

void LogReader::read_position(std::size_t frame, std::vector<float>& xyz, LogGroup g) const {
  if (g == LogGroup::run)
    impl_->read_frame(impl_->position, "position", frame, impl_->run_frames, 3, xyz);
  else
    impl_->read_frame(impl_->settle_position, "settling position", frame, impl_->settle_frames, 3, xyz);
  impl_->check_positions(xyz, g == LogGroup::run ? "position" : "settling position", frame);
}
void LogReader::read_temperature(std::size_t frame, std::vector<float>& t) const {
  read_series(impl_->series_named(impl_->heat_name(log_schema::temperature).c_str()), frame, t);
}
bool LogReader::has_velocities() const { return impl_->header.write_velocities; }
void LogReader::read_velocity(std::size_t frame, std::vector<float>& xyz) const {
  if (!has_velocities()) impl_->fail("velocities were not logged (log.write_velocities)");
  read_series(impl_->series_named(log_schema::velocity), frame, xyz);
}
void LogReader::read_angular_velocity(std::size_t frame, std::vector<float>& xyz) const {
  if (!has_velocities()) impl_->fail("velocities were not logged (log.write_velocities)");
  read_series(impl_->series_named(log_schema::angular_velocity), frame, xyz);
}
bool LogReader::has_wall_exposure() const { return impl_->header.wall_exposure; }
void LogReader::read_wall_contact_time(std::size_t frame, std::vector<float>& seconds) const {
  if (!has_wall_exposure()) impl_->fail("has no wall exposure (a log of format 1.0; rerun it with this tumble-sim)");
  read_series(impl_->series_named(log_schema::wall_contact_time), frame, seconds);
}
void LogReader::read_wall_contact_episodes(std::size_t frame, std::vector<std::uint32_t>& count) const {
  if (!has_wall_exposure()) impl_->fail("has no wall exposure (a log of format 1.0; rerun it with this tumble-sim)");
  read_series_counts(impl_->series_named(log_schema::wall_contact_episodes), frame, count);
}
void LogReader::read_wall_heat_received(std::size_t frame, std::vector<float>& joules) const {
  if (!has_wall_exposure()) impl_->fail("has no wall exposure (a log of format 1.0; rerun it with this tumble-sim)");
  read_series(impl_->series_named(impl_->heat_name(log_schema::wall_heat_received).c_str()), frame, joules);
}
void LogReader::read_series(std::size_t k, std::size_t frame, std::vector<float>& values) const {
  const BeadSeries& b = impl_->header.bead_series.at(k);
  if (b.counts) impl_->fail(b.name + ": holds counts, not values");
  const std::size_t width = series_width(b, impl_->header.wall_names.size());
  impl_->read_frame(impl_->series[k], b.name.c_str(), frame, impl_->run_frames, width, values);
  // Format 1.1's bounded fields keep their bounds whoever reads them (an analysis, a resume's
  // copy); any other series must be finite.
  const std::string quantity = quantity_of(b.name); // a heat variant's keeps its run's bounds
  if (quantity == log_schema::temperature)
    impl_->check_values(values, "temperature", frame, 1, [](float v) { return v > 0 && v < 1e5; },
                        "a temperature above 0 K (and below 1e5 K)");
  else if (b.name == log_schema::wall_contact_time)
    impl_->check_values(values, "wall_contact_time", frame, std::max<std::size_t>(1, width),
                        [](float v) { return v >= 0 && v < 1e7; }, "a contact time of 0 or more seconds");
  else
    impl_->check_values(values, b.name.c_str(), frame, std::max<std::size_t>(1, width), finite_value, "a finite number");
}
void LogReader::read_series_counts(std::size_t k, std::size_t frame, std::vector<std::uint32_t>& counts) const {
  const BeadSeries& b = impl_->header.bead_series.at(k);
  if (!b.counts) impl_->fail(b.name + ": holds values, not counts");
  impl_->read_frame(impl_->series[k], b.name.c_str(), frame, impl_->run_frames, series_width(b, impl_->header.wall_names.size()),
                    counts, H5T_NATIVE_UINT32);
}
std::vector<double> LogReader::drum_angle() const { return impl_->observable(log_schema::drum_angle); }
std::vector<double> LogReader::kinetic_energy() const { return impl_->observable(log_schema::kinetic_energy); }
std::vector<double> LogReader::mean_temperature() const {
  return impl_->observable(impl_->heat_name(log_schema::mean_temperature).c_str());
}
std::vector<double> LogReader::energy_residual() const {
  return impl_->observable(impl_->heat_name(log_schema::energy_residual).c_str());
}
void LogReader::select_heat_variant(const std::string& name) { impl_->select_heat_variant(name); }
const std::string& LogReader::heat_variant() const { return impl_->variant; }
std::vector<std::int64_t> LogReader::contacts() const {
  return impl_->read_all_1d<std::int64_t>(std::string(log_schema::observables) + "/" + log_schema::contacts + "/value",
                                          H5T_NATIVE_INT64, impl_->run_frames);
}
std::vector<std::vector<double>> LogReader::wall_heat() const {
  const std::size_t w = impl_->header.wall_names.size(), f = impl_->run_frames;
  std::vector<double> flat(w * f);
  const std::string p = std::string(log_schema::observables) + "/" + impl_->heat_name(log_schema::wall_heat) + "/value";
  if (w > 0 && f > 0) {
    Handle d = impl_->open_dataset(p);
    hsize_t start[2] = {0, 0}, count[2] = {f, w};
    Handle fsp(H5Dget_space(d));
    Handle ms(H5Screate_simple(2, count, nullptr));
    if (H5Sselect_hyperslab(fsp, H5S_SELECT_SET, start, nullptr, count, nullptr) < 0 ||
        H5Dread(d, H5T_NATIVE_DOUBLE, ms, fsp, H5P_DEFAULT, flat.data()) < 0)
      impl_->fail("cannot read " + p + " (file truncated or corrupted)");
  }
  std::vector<std::vector<double>> out(f);
  for (std::size_t i = 0; i < f; ++i) out[i].assign(flat.begin() + i * w, flat.begin() + (i + 1) * w);
  return out;
}

FrameChunkLayout LogReader::chunk_layout() const {
  const Impl& m = *impl_;
  FrameChunkLayout l;
  l.beads = m.n;
  const std::uint64_t n = m.n, walls = m.own_header.wall_names.size();
  try {
    l.run.push_back(describe_frame_dataset(log_schema::position, m.position, {n, 3}));
    for (std::size_t k = 0; k < m.own_header.bead_series.size(); ++k) {
      const BeadSeries& b = m.own_header.bead_series[k];
      const std::vector<hsize_t> inner = series_dims(b, n, walls);
      l.run.push_back(describe_frame_dataset(b.name, m.series[k], std::vector<std::uint64_t>(inner.begin(), inner.end())));
    }
    l.settling.push_back(describe_frame_dataset(log_schema::position, m.settle_position, {n, 3}));
  } catch (const std::runtime_error& e) {
    m.fail(std::string("its frame datasets' layout: ") + e.what() + " (file corrupted)");
  }
  l.slab_beads = common_slab_beads(l);
  if (l.slab_beads == 0) m.fail("its frame datasets' chunks differ in beads (not a log this tumble wrote)");
  return l;
}

EncodedChunk LogReader::read_chunk(LogGroup g, std::size_t d, std::size_t frame, std::size_t slab, std::size_t part) const {
  const Impl& m = *impl_;
  h5::silence_errors();
  const bool run = g == LogGroup::run;
  const std::size_t datasets = run ? 1 + m.own_header.bead_series.size() : 1;
  if (d >= datasets) throw std::invalid_argument("log chunk: no dataset " + std::to_string(d));
  const hid_t dataset = d == 0 ? (run ? hid_t(m.position) : hid_t(m.settle_position)) : hid_t(m.series[d - 1]);
  const std::string what = d == 0 ? std::string(run ? "position" : "settling position") : m.own_header.bead_series[d - 1].name;
  const std::size_t frames = run ? m.run_frames : m.settle_frames;
  if (frame >= frames) m.fail(what + ": no frame " + std::to_string(frame) + " (the log has " + std::to_string(frames) + ")");
  Handle dcpl(H5Dget_create_plist(dataset)), type(H5Dget_type(dataset)), space(H5Dget_space(dataset));
  hsize_t chunk[3] = {0, 0, 0}, dims[3] = {0, 0, 0};
  const int rank = space.valid() ? H5Sget_simple_extent_dims(space, dims, nullptr) : -1;
  if (!dcpl.valid() || !type.valid() || rank < 2 || rank > 3 || H5Pget_chunk(dcpl, rank, chunk) != rank || chunk[1] == 0 ||
      (rank == 3 && chunk[2] == 0))
    m.fail(what + ": cannot read its chunk layout (file corrupted)");
  std::vector<hsize_t> offset{frame, slab * chunk[1]};
  if (rank == 3) offset.push_back(part * chunk[2]);
  if (offset[1] >= dims[1] || (rank == 3 ? offset[2] >= dims[2] : part != 0))
    throw std::invalid_argument("log chunk: slab or part out of range");
  // Filtered, a chunk is at most its values' bytes plus the filters' headers (deflate's worst
  // case adds 5 bytes in 16 KiB; scale-offset about 21 bytes; the checksum 4).
  const std::uint64_t values = chunk[0] * chunk[1] * (rank == 3 ? chunk[2] : 1) * H5Tget_size(type);
  const std::uint64_t bound = values + values / 256 + 1024;
  hsize_t size = 0;
  const std::string where = what + " of frame " + std::to_string(frame) + ", slab " + std::to_string(slab);
  if (H5Dget_chunk_storage_size(dataset, offset.data(), &size) < 0 || size == 0)
    m.fail("cannot find the chunk of " + where + " (file truncated or corrupted)");
  if (size > bound)
    m.fail("the chunk of " + where + " claims " + std::to_string(size) + " bytes, more than its values can take (" +
           std::to_string(bound) + "): file corrupted");
  EncodedChunk out;
  out.bytes.resize(size);
  if (H5Dread_chunk(dataset, H5P_DEFAULT, offset.data(), &out.filter_mask, out.bytes.data()) < 0)
    m.fail("cannot read the chunk of " + where + " (file truncated or corrupted)");
  // The checksum is the last filter's (log_writer.cpp), unless the chunk skipped it.
  const int filters = H5Pget_nfilters(dcpl);
  unsigned flags = 0, config = 0;
  std::size_t elements = 0;
  const bool checksummed = filters > 0 && !(out.filter_mask & (1u << (filters - 1))) &&
                           H5Pget_filter2(dcpl, static_cast<unsigned>(filters - 1), &flags, &elements, nullptr, 0, nullptr, &config) ==
                               H5Z_FILTER_FLETCHER32;
  if (checksummed && !fletcher32_matches(out.bytes))
    m.fail("the chunk of " + where + " fails its checksum (data corrupted)");
  return out;
}

std::vector<DatasetSize> LogReader::dataset_sizes() const {
  std::vector<DatasetSize> out;
  auto add = [&](const char* label, hid_t d, std::size_t elem_bytes) {
    if (!d || d < 0) return;
    std::uint64_t raw = elem_bytes;
    for (auto x : h5::dims_of(d)) raw *= x;
    // A damaged chunk index reads as 0 bytes stored: say it is damaged instead.
    const hsize_t stored = H5Dget_storage_size(d);
    hsize_t chunks = 0;
    const Handle space(H5Dget_space(d));
    if (stored == 0 && raw > 0 && (!space.valid() || H5Dget_num_chunks(d, space, &chunks) < 0))
      throw InputError(impl_->path + ": dataset " + label + " is damaged (its chunk index cannot be read)");
    out.push_back({label, stored, raw});
  };
  add("position", impl_->position, 4);
  for (std::size_t k = 0; k < impl_->series.size(); ++k) add(impl_->header.bead_series[k].name.c_str(), impl_->series[k], 4);
  add("settling position", impl_->settle_position, 4);
  return out;
}

std::uint64_t LogReader::file_bytes() const {
  std::error_code ec;
  auto s = fs::file_size(impl_->path, ec);
  return ec ? 0 : s;
}

} // namespace tumble
