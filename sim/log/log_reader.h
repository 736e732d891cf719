#pragma once
// Reads a tumble log (written by LogWriter, possibly still being written, possibly cut short by a
// kill). Everything it opens is checked: a file that is not a log, an unknown format version, a
// truncated or corrupted file, mismatched shapes: each is an InputError naming the file and the
// problem. Frames are read one at a time and one field at a time; nothing else is decompressed.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "log/frame_chunks.h"
#include "log/log_types.h"

namespace tumble {

struct DatasetSize {
  std::string name;
  std::uint64_t stored_bytes;
  std::uint64_t raw_bytes;
};

// The one check of a log's header that every reader runs (tumble-analyze, tumble-render, the
// Python module), before anything is drawn or computed from it: every number finite and within the
// case loader's physical bounds (temperatures above 0 K and at most 3000 C, the drum's radius
// and depth at most 100 m, its speed at most 1e4 rpm, baffles that fit it, precisions positive,
// densities 1..1e5 kg/m3), names printable, without '/', and unique within their kind (species,
// walls, heat variants). Returns what is wrong ("" when nothing is), to follow "PATH: ".
std::string header_problem(const LogHeader& h);

class LogReader {
public:
  explicit LogReader(const std::string& path);
  LogReader(LogReader&&) noexcept;
  ~LogReader();

  const std::string& path() const;
  const LogHeader& header() const; // radius, species, drum, case text...
  std::size_t particle_count() const;
  int format_version() const;
  bool finished() const;

  std::size_t frame_count(LogGroup group = LogGroup::run) const;
  const std::vector<double>& times(LogGroup group = LogGroup::run) const;
  const std::vector<std::int64_t>& steps(LogGroup group = LogGroup::run) const;

  // One frame's field, xyz interleaved (3N) or per bead (N).
  void read_position(std::size_t frame, std::vector<float>& xyz, LogGroup group = LogGroup::run) const;
  void read_temperature(std::size_t frame, std::vector<float>& kelvin) const;
  bool has_velocities() const;
  void read_velocity(std::size_t frame, std::vector<float>& xyz) const;
  void read_angular_velocity(std::size_t frame, std::vector<float>& xyz) const;

  // Per-bead wall exposure since t = 0 (format 1.1): contact time per wall part [N][walls] (s),
  // separate contact episodes per part [N][walls], heat from the walls [N] (J).
  bool has_wall_exposure() const;
  void read_wall_contact_time(std::size_t frame, std::vector<float>& seconds) const;
  void read_wall_contact_episodes(std::size_t frame, std::vector<std::uint32_t>& count) const;
  void read_wall_heat_received(std::size_t frame, std::vector<float>& joules) const;

  // Any per-bead series of the run frames, by its index in header().bead_series: values (N x
  // width, finite) or counts.
  void read_series(std::size_t series, std::size_t frame, std::vector<float>& values) const;
  void read_series_counts(std::size_t series, std::size_t frame, std::vector<std::uint32_t>& counts) const;

  // Per-frame observables of the run.
  std::vector<double> drum_angle() const;
  std::vector<double> kinetic_energy() const;
  std::vector<double> mean_temperature() const;
  std::vector<double> energy_residual() const;
  std::vector<std::int64_t> contacts() const;
  std::vector<std::vector<double>> wall_heat() const; // [frame][wall]

  // Heat variants (format 1.2; header().heat_variants): after select_heat_variant(NAME) every heat
  // read (temperature, heat from the walls, mean temperature, the walls' heat, the energy
  // residual) is that variant's, and header()'s heat values (conductance model, initial and wall
  // temperature, wall-heat precision) are its; "" goes back to the run's own. An unknown name is
  // an InputError naming the variants the log has. The mechanics are the run's either way.
  void select_heat_variant(const std::string& name);
  const std::string& heat_variant() const; // "" for the run's own

  // The per-bead frame datasets as a layout (log/frame_chunks.h; position, then header().bead_series
  // of the run's own), and one chunk of one as the file stores it: what a log cut back on resume
  // copies, undecoded, into a log of the same layout (same_encoding). The chunk's stored size is
  // checked against the most its values can take once filtered, and its Fletcher-32 checksum
  // against its bytes; either failing is an InputError naming the frame and the dataset.
  FrameChunkLayout chunk_layout() const;
  EncodedChunk read_chunk(LogGroup group, std::size_t dataset, std::size_t frame, std::size_t slab, std::size_t part) const;

  std::vector<DatasetSize> dataset_sizes() const;
  std::uint64_t file_bytes() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace tumble
