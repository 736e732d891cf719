// The log writer. Creation lays out every group and dataset first (SWMR forbids creating objects
// later), then switches to SWMR-write; each append extends the value datasets, then step and
// time (a frame exists once they grow), then flushes the file.
// This file is long (about 630 lines) because creation lays out the whole H5MD tree in one place
// (write_parameters, create_particle_group for both groups with their linked step/time and the
// header's per-bead series, create_observables with each heat variant's), reopening must find
// the same datasets, the heat variants' among them, and a frame is written either whole (append)
// or as chunks encoded elsewhere (begin_frame, write_chunk, end_frame: log/frame_chunks.h); the
// header's attribute names and fields are log_schema's tables, shared with the reader.
#include "log/log_writer.h"

#include "log/bead_series.h"
#include "log/frame_chunks.h"

#include "common/output_path.h"
#include "common/safe_files.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <fcntl.h>
#include <unistd.h>

#include "common/error.h"
#include "log/h5_handle.h"
#include "log/log_schema.h"

namespace tumble {
namespace fs = std::filesystem;
namespace ls = log_schema;
using h5::check;
using h5::check_status;
using h5::Handle;

namespace {

constexpr hsize_t scalar_chunk = 256;

// A per-frame dataset: value [frames][inner...], appended one frame at a time.
struct Series {
  Handle value;
  std::vector<hsize_t> inner; // dims after the frame axis
  std::vector<hsize_t> chunk; // the dataset's chunk shape, read at its first write_chunk
};

Handle file_access() {
  Handle fapl = check(H5Pcreate(H5P_FILE_ACCESS), "fapl");
  check_status(H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST), "libver");
  return fapl;
}

int decimal_digits(double precision) { return static_cast<int>(std::lround(-std::log10(precision))); }

Handle create_series_dataset(hid_t group, const char* name, hid_t file_type,
                             const std::vector<hsize_t>& inner, const std::vector<hsize_t>& chunk_inner,
                             hsize_t frame_chunk, int filter_digits, bool compress) {
  std::vector<hsize_t> dims{0}, maxdims{H5S_UNLIMITED}, chunk{frame_chunk};
  for (std::size_t i = 0; i < inner.size(); ++i) {
    dims.push_back(inner[i]);
    maxdims.push_back(inner[i]);
    chunk.push_back(std::max<hsize_t>(1, chunk_inner[i]));
  }
  Handle space = check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), maxdims.data()), "space");
  Handle dcpl = check(H5Pcreate(H5P_DATASET_CREATE), "dcpl");
  check_status(H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data()), "chunk");
  H5Pset_obj_track_times(dcpl, false);
  if (filter_digits >= 0) {
    check_status(H5Pset_scaleoffset(dcpl, H5Z_SO_FLOAT_DSCALE, filter_digits), "scaleoffset");
  } else if (compress) {
    check_status(H5Pset_shuffle(dcpl), "shuffle");
  }
  if (compress) check_status(H5Pset_deflate(dcpl, 4), "deflate");
  check_status(H5Pset_fletcher32(dcpl), "fletcher32");
  return check(H5Dcreate2(group, name, file_type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT),
               std::string("create dataset ") + name);
}

void extend_to(Series& s, std::size_t frames) {
  std::vector<hsize_t> dims{frames};
  for (auto d : s.inner) dims.push_back(d);
  check_status(H5Dset_extent(s.value, dims.data()), "extend dataset");
}

// Frame `frame`'s row, the dataset extended to hold it.
void append_rows(Series& s, std::size_t frame, hid_t mem_type, const void* data) {
  std::vector<hsize_t> start{frame}, count{1};
  for (auto d : s.inner) start.push_back(0), count.push_back(d);
  extend_to(s, frame + 1);
  Handle fspace = check(H5Dget_space(s.value), "space");
  check_status(H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
               "select");
  Handle mspace = check(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), "space");
  check_status(H5Dwrite(s.value, mem_type, mspace, fspace, H5P_DEFAULT, data), "write frame");
}

} // namespace

struct LogWriter::Impl {
  std::string path;
  Handle file;
  std::size_t particles = 0;
  std::size_t walls = 0;
  // run group: position, then the per-bead series the header lists (or the file holds)
  Series run_step, run_time, position;
  std::vector<BeadSeries> series_info;
  std::vector<Series> series;
  Series drum_angle, kinetic_energy, mean_temperature, wall_heat, contacts, energy_residual;
  struct VariantSeries {
    Series mean_temperature, wall_heat, energy_residual;
  };
  std::vector<std::string> variant_names;
  std::vector<VariantSeries> variants; // each heat variant's observables
  // settling group
  Series settle_step, settle_time, settle_position;
  WriterLock lock;            // held while the log is written (a second writer is refused)
  std::string target;         // until publish(): the name the log will have; `path` is its temporary
  bool replace_sidecar = false; // the .xmf beside it may be replaced (--force, or it is ours)
  std::string run_id;
  std::size_t run_frames = 0, settle_frames = 0;

  void open_datasets() {
    auto open = [&](const std::string& p, std::vector<hsize_t> inner) {
      Series s;
      s.value = check(H5Dopen2(file, p.c_str(), H5P_DEFAULT), "open " + p);
      s.inner = std::move(inner);
      return s;
    };
    const std::string run = std::string(ls::particles) + "/" + ls::run_group + "/";
    const std::string set = std::string(ls::particles) + "/" + ls::settling_group + "/";
    const std::string obs = std::string(ls::observables) + "/";
    const hsize_t n = particles;
    position = open(run + ls::position + "/value", {n, 3});
    run_step = open(run + ls::position + "/step", {});
    run_time = open(run + ls::position + "/time", {});
    series.clear();
    for (const BeadSeries& b : series_info) series.push_back(open(run + b.name + "/value", series_dims(b, n, walls)));
    drum_angle = open(obs + ls::drum_angle + "/value", {});
    kinetic_energy = open(obs + ls::kinetic_energy + "/value", {});
    mean_temperature = open(obs + ls::mean_temperature + "/value", {});
    wall_heat = open(obs + ls::wall_heat + "/value", {static_cast<hsize_t>(walls)});
    contacts = open(obs + ls::contacts + "/value", {});
    energy_residual = open(obs + ls::energy_residual + "/value", {});
    variants.clear();
    for (const std::string& v : variant_names)
      variants.push_back({open(obs + variant_name(ls::mean_temperature, v) + "/value", {}),
                          open(obs + variant_name(ls::wall_heat, v) + "/value", {static_cast<hsize_t>(walls)}),
                          open(obs + variant_name(ls::energy_residual, v) + "/value", {})});
    settle_position = open(set + ls::position + "/value", {n, 3});
    settle_step = open(set + ls::position + "/step", {});
    settle_time = open(set + ls::position + "/time", {});
    run_frames = h5::dims_of(run_step.value)[0];
    settle_frames = h5::dims_of(settle_step.value)[0];
  }

  void start_swmr() { check_status(H5Fstart_swmr_write(file), "start SWMR write"); }
  // A log never published: closed and its temporary removed.
  void discard() {
    close_all();
    if (!target.empty()) ::unlink(path.c_str());
    target.clear();
  }
  void close_all() {
    for (Series* s : {&run_step, &run_time, &position, &drum_angle, &kinetic_energy, &mean_temperature, &wall_heat, &contacts,
                      &energy_residual, &settle_step, &settle_time, &settle_position})
      s->value.reset();
    for (Series& s : series) s.value.reset();
    for (VariantSeries& v : variants) v.mean_temperature.value.reset(), v.wall_heat.value.reset(), v.energy_residual.value.reset();
    file.reset();
  }
};

LogWriter::LogWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
LogWriter::LogWriter(LogWriter&&) noexcept = default;
LogWriter& LogWriter::operator=(LogWriter&&) noexcept = default;
LogWriter::~LogWriter() {
  if (impl_ && !impl_->target.empty()) {
    impl_->discard();
    return;
  }
  if (impl_ && impl_->file.valid()) {
    try {
      close(false);
    } catch (...) {
    }
  }
}

const std::string& LogWriter::path() const { return impl_->path; }
const std::string& LogWriter::run_id() const { return impl_->run_id; }
const std::vector<BeadSeries>& LogWriter::bead_series() const { return impl_->series_info; }
std::size_t LogWriter::frame_count(LogGroup g) const {
  return g == LogGroup::run ? impl_->run_frames : impl_->settle_frames;
}

namespace {

// /h5md: the H5MD version, author and creator.
void write_h5md_group(hid_t f, const LogHeader& h) {
  Handle g = check(H5Gcreate2(f, ls::h5md, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "h5md");
  h5::write_int_array_attr(g, "version", {1, 1});
  Handle author = check(H5Gcreate2(g, "author", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "author");
  h5::write_string_attr(author, "name", "tumble user");
  Handle creator = check(H5Gcreate2(g, "creator", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "creator");
  h5::write_string_attr(creator, "name", "tumble-sim");
  h5::write_string_attr(creator, "version", h.program_version);
}

// A 1-D dataset of per-bead or per-species constants, with Fletcher-32 like every frame (a flipped
// byte must not change a bead).
Handle write_checked_1d(hid_t group, const char* name, hid_t file_type, hid_t mem_type, hsize_t n, const void* data) {
  Handle s = check(H5Screate_simple(1, &n, nullptr), "space");
  Handle dcpl = check(H5Pcreate(H5P_DATASET_CREATE), "dcpl");
  const hsize_t chunk = std::max<hsize_t>(1, n);
  check_status(H5Pset_chunk(dcpl, 1, &chunk), "chunk");
  check_status(H5Pset_fletcher32(dcpl), "fletcher32");
  Handle d = check(H5Dcreate2(group, name, file_type, s, H5P_DEFAULT, dcpl, H5P_DEFAULT), name);
  if (n) check_status(H5Dwrite(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), name);
  return d;
}

void write_heat_variants(hid_t t, const LogHeader& h);

// A thermal model as resolved (format 1.3, log_schema.h): a group `heat_model` in `parent`.
void write_heat_model(hid_t parent, const HeatModel& m) {
  Handle g = check(H5Gcreate2(parent, ls::heat_model, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "heat_model");
  h5::write_string_attr(g, ls::attr_conductance,
                        std::string(name_of(conductance_models, m.conductance_model)));
  h5::write_int_attr(g, ls::attr_classes, static_cast<long long>(m.classes));
  h5::write_int_attr(g, ls::attr_materials, static_cast<long long>(m.materials));
  h5::write_double_attr(g, ls::initial_temperature, m.initial_temperature_k);
  write_checked_1d(g, ls::bead_bead_conductance, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, m.bead_bead_conductance.size(),
                   m.bead_bead_conductance.data());
  write_checked_1d(g, ls::bead_wall_conductance, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, m.bead_wall_conductance.size(),
                   m.bead_wall_conductance.data());
  write_checked_1d(g, ls::thermal_mass, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, m.thermal_mass_j_k.size(), m.thermal_mass_j_k.data());
  std::array<std::int32_t, wall_part_count> fixed{};
  for (std::size_t p = 0; p < wall_part_count; ++p) fixed[p] = m.wall_fixed[p] ? 1 : 0;
  write_checked_1d(g, ls::wall_fixed, H5T_STD_I32LE, H5T_NATIVE_INT32, fixed.size(), fixed.data());
  write_checked_1d(g, ls::wall_temperature, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, m.wall_temperature_k.size(),
                   m.wall_temperature_k.data());
  if (m.dealt())
    write_checked_1d(g, ls::dealt_material, H5T_STD_U8LE, H5T_NATIVE_UINT8, m.dealt_material.size(), m.dealt_material.data());
}

// /parameters/tumble: the format, the header's attributes (log_schema's tables), the case, the
// species, the walls and the drum.
void write_parameters(hid_t f, const LogHeader& h) {
  Handle p = check(H5Gcreate2(f, ls::parameters, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "parameters");
  Handle t = check(H5Gcreate2(p, "tumble", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "tumble");
  h5::write_int_attr(t, ls::attr_format_version, ls::format_version);
  if (h.wall_exposure) { // a log cut back from a 1.0 log stays 1.0: it has no exposure fields
    // A log copied from a 1.2 log (no thermal models) stays 1.2.
    h5::write_int_attr(t, ls::attr_format_minor_version,
                       h.heat_model.classes > 0 ? ls::format_minor_version : ls::heat_model_minor_version - 1);
    h5::write_double_attr(t, ls::attr_wall_contact_time_precision, h.wall_contact_time_precision_s);
    h5::write_double_attr(t, ls::attr_wall_heat_precision, h.wall_heat_precision_j);
  }
  for (const auto& a : ls::header_strings) h5::write_string_attr(t, a.name, h.*a.field);
  for (const auto& a : ls::header_numbers) h5::write_double_attr(t, a.name, h.*a.field);
  h5::write_string_attr(t, ls::attr_log_mode, std::string(name_of(log_storage_modes, h.storage)));
  h5::write_int_attr(t, ls::attr_finished, 0);
  if (!h.run_id.empty()) h5::write_string_attr(t, ls::attr_run_id, h.run_id);
  h5::write_string_dataset(t, ls::case_text, h.case_text);
  h5::write_string_list_dataset(t, ls::case_values, h.case_values);
  std::vector<std::string> names, pops, mats;
  std::vector<double> dens;
  for (const auto& s : h.species) {
    names.push_back(s.name), pops.push_back(s.population), mats.push_back(s.material);
    dens.push_back(s.density_kg_m3);
  }
  h5::write_string_list_dataset(t, ls::species_names, names);
  h5::write_string_list_dataset(t, ls::species_population, pops);
  h5::write_string_list_dataset(t, ls::species_material, mats);
  write_checked_1d(t, ls::species_density, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, dens.size(), dens.data());
  h5::write_string_list_dataset(t, ls::wall_names, h.wall_names);
  Handle d = check(H5Gcreate2(t, ls::drum, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "drum");
  for (const auto& a : ls::drum_numbers) h5::write_double_attr(d, a.name, h.drum.*a.field);
  h5::write_int_attr(d, ls::baffle_count, h.drum.baffle_count);
  if (h.wall_exposure) write_heat_variants(t, h);
  if (h.wall_exposure && h.heat_model.classes > 0) write_heat_model(t, h.heat_model);
}

// The heat variants (format 1.2): their names in order, and a group each.
void write_heat_variants(hid_t t, const LogHeader& h) {
  std::vector<std::string> names;
  for (const HeatVariantInfo& v : h.heat_variants) names.push_back(v.name);
  h5::write_string_list_dataset(t, ls::heat_variant_names, names);
  Handle all = check(H5Gcreate2(t, ls::heat_variants, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "heat_variants");
  for (const HeatVariantInfo& v : h.heat_variants) {
    Handle g = check(H5Gcreate2(all, v.name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "heat variant " + v.name);
    h5::write_string_list_dataset(g, ls::overrides, v.overrides);
    h5::write_string_attr(g, ls::attr_conductance, v.conductance_model);
    h5::write_double_attr(g, ls::initial_temperature, v.initial_temperature_k);
    h5::write_double_attr(g, ls::wall_temperature, v.wall_temperature_k);
    h5::write_double_attr(g, ls::attr_wall_heat_precision, v.wall_heat_precision_j);
    h5::write_string_dataset(g, ls::case_text, v.case_text);
    h5::write_string_list_dataset(g, ls::case_values, v.case_values);
    if (h.heat_model.classes > 0) write_heat_model(g, v.heat_model);
  }
}

// A group under /particles: its box, its position series (the step and time every other element
// of the group links to), and for the run group the per-frame fields and the per-bead constants.
// Returns the position group.
Handle create_particle_group(hid_t particles, const char* name, bool run, const LogHeader& h, hsize_t walls) {
  const std::size_t n = h.radius_m.size();
  const bool quantized = h.storage == LogStorage::quantized;
  auto digits = [&](double precision) { return quantized ? decimal_digits(precision) : -1; };
  const hsize_t nc = std::min<hsize_t>(n, std::max<std::uint64_t>(1, h.frame_chunk_beads));
  Handle g = check(H5Gcreate2(particles, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), name);
  Handle box = check(H5Gcreate2(g, ls::box, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "box");
  h5::write_int_attr(box, "dimension", 3);
  h5::write_string_array_attr(box, "boundary", {"none", "none", "none"});
  Handle pos = check(H5Gcreate2(g, ls::position, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "position");
  Handle v = create_series_dataset(pos, ls::value, H5T_IEEE_F32LE, {n, 3}, {nc, 1}, 1, digits(h.position_precision_m), true);
  h5::write_string_attr(v, "unit", "m");
  create_series_dataset(pos, ls::step, H5T_STD_I64LE, {}, {}, scalar_chunk, -1, false);
  Handle tm = create_series_dataset(pos, ls::time, H5T_IEEE_F64LE, {}, {}, scalar_chunk, -1, false);
  h5::write_string_attr(tm, "unit", "s");
  if (!run) return pos;
  // An element: its value series, its step and time linked to position's.
  auto element = [&](const char* elem, hid_t type, std::vector<hsize_t> inner, std::vector<hsize_t> chunk, int precision_digits,
                     const char* unit) {
    Handle e = check(H5Gcreate2(g, elem, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), elem);
    check_status(H5Lcreate_hard(pos, ls::step, e, ls::step, H5P_DEFAULT, H5P_DEFAULT), "link step");
    check_status(H5Lcreate_hard(pos, ls::time, e, ls::time, H5P_DEFAULT, H5P_DEFAULT), "link time");
    Handle ev = create_series_dataset(e, ls::value, type, inner, chunk, 1, precision_digits, true);
    h5::write_string_attr(ev, "unit", unit);
  };
  for (const BeadSeries& b : h.bead_series)
    element(b.name.c_str(), b.counts ? H5T_STD_U32LE : H5T_IEEE_F32LE, series_dims(b, n, walls), series_chunk(b, nc, walls),
            b.counts || !(b.precision > 0) ? -1 : digits(b.precision), b.unit.c_str());
  Handle radius = write_checked_1d(g, ls::radius, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, n, h.radius_m.data());
  h5::write_string_attr(radius, "unit", "m");
  write_checked_1d(g, ls::species, H5T_STD_I32LE, H5T_NATIVE_INT32, n, h.species_of.data());
  return pos;
}

// /observables: each an H5MD element whose step and time are the run's.
void create_observables(hid_t f, hid_t run_position, hsize_t walls, const std::vector<HeatVariantInfo>& variants) {
  Handle obs = check(H5Gcreate2(f, ls::observables, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "observables");
  auto element = [&](const char* name, hid_t type, std::vector<hsize_t> inner, const char* unit) {
    Handle e = check(H5Gcreate2(obs, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), name);
    check_status(H5Lcreate_hard(run_position, ls::step, e, ls::step, H5P_DEFAULT, H5P_DEFAULT), "link step");
    check_status(H5Lcreate_hard(run_position, ls::time, e, ls::time, H5P_DEFAULT, H5P_DEFAULT), "link time");
    Handle v = create_series_dataset(e, ls::value, type, inner, inner, scalar_chunk, -1, false);
    h5::write_string_attr(v, "unit", unit);
  };
  element(ls::drum_angle, H5T_IEEE_F64LE, {}, "rad");
  element(ls::kinetic_energy, H5T_IEEE_F64LE, {}, "J");
  element(ls::mean_temperature, H5T_IEEE_F64LE, {}, "K");
  element(ls::wall_heat, H5T_IEEE_F64LE, {walls}, "J");
  element(ls::contacts, H5T_STD_I64LE, {}, "1");
  element(ls::energy_residual, H5T_IEEE_F64LE, {}, "J");
  for (const HeatVariantInfo& v : variants) {
    element(variant_name(ls::mean_temperature, v.name).c_str(), H5T_IEEE_F64LE, {}, "K");
    element(variant_name(ls::wall_heat, v.name).c_str(), H5T_IEEE_F64LE, {walls}, "J");
    element(variant_name(ls::energy_residual, v.name).c_str(), H5T_IEEE_F64LE, {}, "J");
  }
}

} // namespace

// A new log: the H5MD group, the parameters, the two particle groups and the observables, then
// SWMR mode, in which a kill leaves every flushed frame readable.
LogWriter LogWriter::create(const std::string& path, const LogHeader& h, bool overwrite) {
  // Nothing at the name is touched until the new log replaces it: a log being written there by
  // another process is refused, and a file there is kept unless `overwrite`.
  std::error_code ec;
  if (fs::exists(fs::symlink_status(path, ec)) && !overwrite) throw InputError(path + ": exists already (use --force to replace it)");
  // Held until the new log has taken the name (the old file then has none).
  const WriterLock target_lock = overwrite ? WriterLock::lock(path, path) : WriterLock{};
  LogWriter w = create_unpublished(path, h);
  w.publish(overwrite);
  return w;
}

LogWriter LogWriter::create_unpublished(const std::string& path, const LogHeader& h) {
  h5::silence_errors();
  const std::size_t n = h.radius_m.size();
  if (n == 0 || h.species_of.size() != n) throw std::invalid_argument("log header: radius/species size");
  auto impl = std::make_unique<Impl>();
  impl->target = path;
  impl->particles = n;
  impl->walls = h.wall_names.size();
  impl->series_info = h.bead_series;
  impl->run_id = h.run_id;
  for (const HeatVariantInfo& v : h.heat_variants) impl->variant_names.push_back(v.name);

  // The new log under a name of its own, made exclusively (O_CREAT | O_EXCL | O_NOFOLLOW).
  Handle fapl = file_access();
  // The name is taken by our own exclusive create (a name someone has is passed over); HDF5 then
  // writes the file at that name, ours, and a failure there (a full disk) removes it and says so:
  // a failed HDF5 create leaves its empty file behind, which must not read as a name taken.
  const ExclusiveFile taken = create_exclusive_beside(path, ".h5.tmp");
  ::close(taken.fd);
  impl->file = Handle(H5Fcreate(taken.path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl));
  if (!impl->file.valid()) {
    ::unlink(taken.path.c_str());
    throw InputError(write_failure(path, "cannot create the log file"));
  }
  impl->path = taken.path;
  try {
    impl->lock = WriterLock::lock(impl->path, path);
    const hid_t f = impl->file;
    write_h5md_group(f, h);
    write_parameters(f, h);
    Handle particles = check(H5Gcreate2(f, ls::particles, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "particles");
    Handle run_position = create_particle_group(particles, ls::run_group, true, h, impl->walls);
    { Handle settle_position = create_particle_group(particles, ls::settling_group, false, h, impl->walls); }
    create_observables(f, run_position, impl->walls, h.heat_variants);
    impl->open_datasets();
    check_status(H5Fflush(f, H5F_SCOPE_GLOBAL), "flush");
    impl->start_swmr();
  } catch (const std::exception& e) {
    impl->discard();
    if (dynamic_cast<const InputError*>(&e)) throw;
    throw InputError(write_failure(path, std::string("creating the log: ") + e.what()));
  }
  return LogWriter(std::move(impl));
}

// Frames appended before it (a log cut back on resume) were not flushed one by one: the file is
// flushed and synced here, then renamed, and the folder synced, so that the log it replaces is gone
// only once the new one is on disk, a power loss included.
void LogWriter::publish(bool replace) {
  Impl& m = *impl_;
  if (m.target.empty()) return;
  try {
    check_status(H5Fflush(m.file, H5F_SCOPE_GLOBAL), "flush log");
    void* handle = nullptr;
    if (H5Fget_vfd_handle(m.file, H5P_DEFAULT, &handle) < 0 || !handle || ::fsync(*static_cast<int*>(handle)) != 0)
      throw std::runtime_error(std::string("syncing the log to disk: ") + std::strerror(errno));
  } catch (const std::exception& e) {
    const std::string target = m.target;
    m.discard(); // closed, and the temporary removed
    throw InputError(write_failure(target, e.what()));
  }
  try {
    publish_file(m.path, m.target, replace, "");
  } catch (...) {
    m.target.clear(); // publish_file removed the temporary
    m.close_all();
    throw;
  }
  const std::string folder = fs::path(m.target).parent_path().empty() ? "." : fs::path(m.target).parent_path().string();
  if (const int dfd = ::open(folder.c_str(), O_RDONLY | O_CLOEXEC); dfd >= 0) ::fsync(dfd), ::close(dfd);
  m.path = m.target;
  m.target.clear();
  m.replace_sidecar = replace;
}

LogWriter LogWriter::reopen(const std::string& path) {
  h5::silence_errors();
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->lock = WriterLock::lock(path, path);
  impl->replace_sidecar = true; // the log's own (tumble-sim --resume checks it is a sidecar)
  Handle fapl = file_access();
  impl->file = Handle(H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl));
  if (!impl->file.valid())
    throw InputError(path + ": cannot open the log for appending (missing, not a log, or not closed cleanly)");
  try {
    const std::string run = std::string(ls::particles) + "/" + ls::run_group;
    Handle radius = check(H5Dopen2(impl->file, (run + "/" + ls::radius).c_str(), H5P_DEFAULT), "radius");
    impl->particles = h5::dims_of(radius)[0];
    Handle t = check(H5Gopen2(impl->file, ls::tumble, H5P_DEFAULT), "parameters");
    impl->walls = h5::read_string_list_dataset(t, ls::wall_names).size();
    impl->series_info = list_bead_series(impl->file, run + "/", impl->walls);
    if (h5::has_attr(t, ls::attr_run_id)) impl->run_id = h5::read_string_attr(t, ls::attr_run_id);
    if (h5::has_link(t, ls::heat_variant_names)) impl->variant_names = h5::read_string_list_dataset(t, ls::heat_variant_names);
    impl->open_datasets();
    // The run is going on again: no longer finished.
    Handle a = check(H5Aopen(t, ls::attr_finished, H5P_DEFAULT), "finished");
    long long zero = 0;
    check_status(H5Awrite(a, H5T_NATIVE_LLONG, &zero), "finished");
  } catch (const std::runtime_error& e) {
    throw InputError(path + ": not a tumble log that can be appended to (" + e.what() + ")");
  }
  check_status(H5Fflush(impl->file, H5F_SCOPE_GLOBAL), "flush");
  impl->start_swmr();
  return LogWriter(std::move(impl));
}

void LogWriter::append(LogGroup group, const FrameView& fr) {
  try {
    append_frame(group, fr);
  } catch (const std::runtime_error& e) { // an HDF5 write failed: the disk, not our code
    if (dynamic_cast<const InputError*>(&e)) throw;
    throw InputError(write_failure(impl_->path, std::string("log frame: ") + e.what()));
  }
}

void LogWriter::append_frame(LogGroup group, const FrameView& fr) {
  Impl& m = *impl_;
  if (group == LogGroup::settling) {
    append_rows(m.settle_position, m.settle_frames, H5T_NATIVE_DOUBLE, fr.position);
  } else {
    if (fr.bead_values.size() != m.series.size()) throw std::invalid_argument("frame: per-bead series count");
    for (const void* v : fr.bead_values)
      if (!v) throw std::invalid_argument("frame: a per-bead series is missing");
    const std::size_t k = m.run_frames;
    append_rows(m.position, k, H5T_NATIVE_DOUBLE, fr.position);
    for (std::size_t s = 0; s < m.series.size(); ++s)
      append_rows(m.series[s], k, m.series_info[s].counts ? H5T_NATIVE_UINT32 : H5T_NATIVE_DOUBLE, fr.bead_values[s]);
  }
  finish_frame(group, fr);
}

// ---- a frame whose per-bead chunks were encoded elsewhere (log/frame_chunks.h) ------------------

FrameChunkLayout LogWriter::chunk_layout() const {
  const Impl& m = *impl_;
  FrameChunkLayout l;
  l.beads = m.particles;
  auto describe = [](const std::string& name, const Series& s) {
    return describe_frame_dataset(name, s.value, std::vector<std::uint64_t>(s.inner.begin(), s.inner.end()));
  };
  l.run.push_back(describe(ls::position, m.position));
  for (std::size_t s = 0; s < m.series.size(); ++s) l.run.push_back(describe(m.series_info[s].name, m.series[s]));
  l.settling.push_back(describe(ls::position, m.settle_position));
  l.slab_beads = common_slab_beads(l);
  if (l.slab_beads == 0) throw std::runtime_error(m.path + ": the frame datasets' chunks differ in beads");
  return l;
}

void LogWriter::begin_frame(LogGroup group) {
  Impl& m = *impl_;
  try {
    if (group == LogGroup::settling) return extend_to(m.settle_position, m.settle_frames + 1);
    extend_to(m.position, m.run_frames + 1);
    for (Series& s : m.series) extend_to(s, m.run_frames + 1);
  } catch (const std::runtime_error& e) {
    throw InputError(write_failure(m.path, std::string("log frame: ") + e.what()));
  }
}

void LogWriter::write_chunk(LogGroup group, std::size_t d, std::size_t slab, std::size_t part, const EncodedChunk& c) {
  Impl& m = *impl_;
  Series* s = group == LogGroup::settling ? (d == 0 ? &m.settle_position : nullptr)
              : d == 0                    ? &m.position
              : d <= m.series.size()      ? &m.series[d - 1]
                                          : nullptr;
  if (!s) throw std::invalid_argument("log chunk: no dataset " + std::to_string(d));
  if (s->chunk.empty()) {
    std::vector<hsize_t> shape(s->inner.size() + 1);
    Handle dcpl = check(H5Dget_create_plist(s->value), "dcpl");
    if (H5Pget_chunk(dcpl, static_cast<int>(shape.size()), shape.data()) != static_cast<int>(shape.size()))
      throw InputError(write_failure(m.path, "log frame: a per-bead dataset's chunk shape"));
    s->chunk = std::move(shape);
  }
  const std::vector<hsize_t>& chunk = s->chunk;
  std::vector<hsize_t> offset{group == LogGroup::settling ? m.settle_frames : m.run_frames, slab * chunk[1]};
  if (s->inner.size() > 1) offset.push_back(part * chunk[2]);
  if (offset[1] >= s->inner[0] || (offset.size() > 2 && offset[2] >= s->inner[1]))
    throw std::invalid_argument("log chunk: slab or part out of range");
  if (H5Dwrite_chunk(s->value, H5P_DEFAULT, c.filter_mask, offset.data(), c.bytes.size(), c.bytes.data()) < 0)
    throw InputError(write_failure(m.path, "log frame: a chunk"));
}

void LogWriter::end_frame(LogGroup group, const FrameView& fr) {
  try {
    finish_frame(group, fr);
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const InputError*>(&e)) throw;
    throw InputError(write_failure(impl_->path, std::string("log frame: ") + e.what()));
  }
}

// The frame's step, time and observables (its per-bead rows written), then the flush.
void LogWriter::finish_frame(LogGroup group, const FrameView& fr) {
  Impl& m = *impl_;
  if (group == LogGroup::settling) {
    const std::size_t k = m.settle_frames;
    append_rows(m.settle_step, k, H5T_NATIVE_INT64, &fr.step);
    append_rows(m.settle_time, k, H5T_NATIVE_DOUBLE, &fr.time_s);
    m.settle_frames = k + 1;
  } else {
    if (fr.wall_heat_j.size() != m.walls) throw std::invalid_argument("frame: wall heat count");
    if (fr.heat_variants.size() != m.variants.size()) throw std::invalid_argument("frame: heat variant count");
    for (const auto& v : fr.heat_variants)
      if (v.wall_heat_j.size() != m.walls) throw std::invalid_argument("frame: a heat variant's wall heat count");
    const std::size_t k = m.run_frames;
    append_rows(m.drum_angle, k, H5T_NATIVE_DOUBLE, &fr.drum_angle_rad);
    append_rows(m.kinetic_energy, k, H5T_NATIVE_DOUBLE, &fr.kinetic_energy_j);
    append_rows(m.mean_temperature, k, H5T_NATIVE_DOUBLE, &fr.mean_temperature_k);
    append_rows(m.wall_heat, k, H5T_NATIVE_DOUBLE, fr.wall_heat_j.data());
    append_rows(m.contacts, k, H5T_NATIVE_INT64, &fr.contacts);
    append_rows(m.energy_residual, k, H5T_NATIVE_DOUBLE, &fr.energy_residual_j);
    for (std::size_t v = 0; v < m.variants.size(); ++v) {
      append_rows(m.variants[v].mean_temperature, k, H5T_NATIVE_DOUBLE, &fr.heat_variants[v].mean_temperature_k);
      append_rows(m.variants[v].wall_heat, k, H5T_NATIVE_DOUBLE, fr.heat_variants[v].wall_heat_j.data());
      append_rows(m.variants[v].energy_residual, k, H5T_NATIVE_DOUBLE, &fr.heat_variants[v].energy_residual_j);
    }
    // Last: step and time. A frame exists once they grow.
    append_rows(m.run_step, k, H5T_NATIVE_INT64, &fr.step);
    append_rows(m.run_time, k, H5T_NATIVE_DOUBLE, &fr.time_s);
    m.run_frames = k + 1;
  }
  // A frame is in the log once flushed; an unpublished log (a cut back one) is flushed whole when
  // it is published.
  if (m.target.empty()) check_status(H5Fflush(m.file, H5F_SCOPE_GLOBAL), "flush log");
}

void LogWriter::close(bool finished, bool xdmf) {
  Impl& m = *impl_;
  if (!m.file.valid()) return;
  // Close every dataset, then the file, so nothing stays open when we reopen to mark it.
  m.close_all();
  if (finished) {
    Handle fapl = file_access();
    Handle f(H5Fopen(m.path.c_str(), H5F_ACC_RDWR, fapl));
    if (!f.valid()) throw std::runtime_error(m.path + ": cannot reopen to mark finished");
    Handle t = check(H5Gopen2(f, ls::tumble, H5P_DEFAULT), "parameters");
    Handle a = check(H5Aopen(t, ls::attr_finished, H5P_DEFAULT), "finished");
    long long one = 1;
    check_status(H5Awrite(a, H5T_NATIVE_LLONG, &one), "finished");
  }
  if (xdmf) {
    write_xdmf(m.path, m.replace_sidecar);
    m.replace_sidecar = true; // ours now
  }
}

} // namespace tumble
