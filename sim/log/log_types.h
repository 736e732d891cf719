#pragma once
// The plain data that crosses the log library's boundary: no HDF5 types here.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "common/drum_geometry.h"
#include "common/named_table.h"
#include "physics/heat_model.h"

namespace tumble {

// How frames are stored, with its one name table (the case's [log] mode, the log's log_mode
// attribute, `info`).
enum class LogStorage { lossless, quantized };
inline constexpr std::array<NamedValue<LogStorage>, 2> log_storage_modes{{
    {LogStorage::lossless, "lossless", "float32 with shuffle + deflate"},
    {LogStorage::quantized, "quantized", "scale-offset at the stated precision, then deflate"},
}};

struct SpeciesInfo {
  std::string name;       // the population's name, e.g. "CA-3"
  std::string population; // population it belongs to
  std::string material;
  double density_kg_m3 = 0;
};

// A per-bead series of the run frames beyond position (/particles/beads/<name>): float32 values
// or uint32 counts, one, three (x, y, z) or one per wall part a bead, with its unit, quantized in
// quantized storage to `precision` (0: kept as float32). The simulator says which of its fields
// are logged (state/bead_fields.h); the log library writes and reads whatever is listed.
enum class SeriesShape { scalar, vector, per_wall }; // [N], [N][3], [N][walls]
struct BeadSeries {
  std::string name;
  bool counts = false; // uint32 (else float32)
  SeriesShape shape = SeriesShape::scalar;
  std::string unit;
  double precision = 0;
};

// A heat variant (a thermal model that rode along the run's trajectory) as the log keeps it
// (format 1.2): its name, its overrides as given, and the header's heat values for it. Its per-bead
// series and observables are the run's own names with "@" and its name (variant_name below).
struct HeatVariantInfo {
  std::string name;
  std::vector<std::string> overrides;
  std::string conductance_model;
  double initial_temperature_k = 0;
  double wall_temperature_k = 0;
  double wall_heat_precision_j = 0; // its wall_heat_received's quantization (its own beads' m c)
  std::string case_text;                // its own case: the run's with its overrides, as TOML
  std::vector<std::string> case_values; // the same flattened, "key = value"
  HeatModel heat_model;                 // its thermal model as resolved (format 1.3; classes 0 before)
};
// A series' or observable's name for a heat variant: "temperature@edem-law"; and back, the
// quantity and the variant of a name ("" for the run's own).
inline std::string variant_name(const std::string& name, const std::string& variant) { return name + "@" + variant; }
// The same in heat channel `channel` ("" the run's own, which keeps the plain name; else a
// variant's).
inline std::string channel_name(const std::string& name, const std::string& channel) {
  return channel.empty() ? name : variant_name(name, channel);
}
inline std::string quantity_of(const std::string& name) { return name.substr(0, name.find('@')); }
inline std::string variant_of(const std::string& name) {
  const auto at = name.find('@');
  return at == std::string::npos ? std::string() : name.substr(at + 1);
}

// Everything written once, at creation.
struct LogHeader {
  std::string program_version;
  std::string command_line;
  std::string case_name;
  std::string case_text;                 // the resolved case as TOML
  std::string run_id;                    // the run's identity, shared with its checkpoints ("" before 1.2)
  std::vector<std::string> case_values;  // "key = value" lines, flattened
  LogStorage storage = LogStorage::quantized;
  double position_precision_m = 1e-6;
  double temperature_precision_k = 1e-3;
  bool write_velocities = false;
  // Beads per chunk of the per-bead frame datasets (the bed, when it has fewer): a decomposed
  // run's frames are written by slabs of as many beads (log/frame_chunks.h). Not a case setting:
  // the file holds it in each dataset's chunk; tests make it small to have several slabs.
  std::uint64_t frame_chunk_beads = 1u << 18;
  // Per-bead wall exposure (contact time and episodes per wall part, heat from the walls); false
  // for a 1.0 log. Quantized at these precisions in quantized mode.
  bool wall_exposure = true;
  double wall_contact_time_precision_s = 1e-5;
  double wall_heat_precision_j = 1e-6;
  int format_minor_version = 0;          // as read (the writer writes the current one)
  std::string normal_force_model;
  std::string conductance_model;
  DrumGeometry drum;
  double initial_temperature_k = 0;
  double wall_temperature_k = 0;         // the heated walls' temperature (for color ranges)
  std::vector<std::string> wall_names;
  std::vector<SpeciesInfo> species;
  std::vector<double> radius_m;          // per bead
  std::vector<std::int32_t> species_of;  // per bead
  // The run frames' per-bead series beyond position, in order (as read: what the file holds).
  std::vector<BeadSeries> bead_series;
  std::vector<HeatVariantInfo> heat_variants; // (format 1.2; none before)
  // The run's own thermal model as the simulator resolved it (format 1.3): the conductance law's
  // coefficients per class pair and class-wall pair, the walls' roles and temperatures, each
  // class's m c and the dealt materials; what an analysis needs of the heat without the case.
  // classes == 0 in an older log.
  HeatModel heat_model;
  // A variant's index by name, or -1.
  std::ptrdiff_t heat_variant_index(const std::string& name) const {
    for (std::size_t k = 0; k < heat_variants.size(); ++k)
      if (heat_variants[k].name == name) return static_cast<std::ptrdiff_t>(k);
    return -1;
  }
  // The series' index by name, or -1.
  std::ptrdiff_t series_index(const std::string& name) const {
    for (std::size_t k = 0; k < bead_series.size(); ++k)
      if (bead_series[k].name == name) return static_cast<std::ptrdiff_t>(k);
    return -1;
  }
};

// One frame as the writer takes it: views on the simulator's arrays (xyz interleaved).
struct FrameView {
  std::int64_t step = 0;
  double time_s = 0;
  double drum_angle_rad = 0;
  const double* position = nullptr;         // 3N
  // Run frames: one per header.bead_series, in its order, N x width values: doubles, or
  // std::uint32_t for a count series.
  std::vector<const void*> bead_values;
  double kinetic_energy_j = 0;
  double mean_temperature_k = 0;
  std::vector<double> wall_heat_j;          // one per wall name
  std::int64_t contacts = 0;
  double energy_residual_j = 0;
  // Each heat variant's (header.heat_variants order): its mean temperature, walls' heat, residual.
  struct HeatObservables {
    double mean_temperature_k = 0;
    std::vector<double> wall_heat_j;
    double energy_residual_j = 0;
  };
  std::vector<HeatObservables> heat_variants;
};

enum class LogGroup { run, settling };

} // namespace tumble
