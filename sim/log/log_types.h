#pragma once
// The plain data that crosses the log library's boundary: no HDF5 types here.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "common/drum_geometry.h"
#include "common/named_table.h"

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
};

// One frame as the writer takes it: views on the simulator's arrays (xyz interleaved).
struct FrameView {
  std::int64_t step = 0;
  double time_s = 0;
  double drum_angle_rad = 0;
  const double* position = nullptr;         // 3N
  const double* temperature_k = nullptr;    // N (run group)
  const double* velocity = nullptr;         // 3N, when write_velocities
  const double* angular_velocity = nullptr; // 3N, when write_velocities
  const double* wall_contact_time = nullptr;          // N * walls, when wall_exposure
  const std::uint32_t* wall_contact_episodes = nullptr; // N * walls
  const double* wall_heat_received = nullptr;         // N
  double kinetic_energy_j = 0;
  double mean_temperature_k = 0;
  std::vector<double> wall_heat_j;          // one per wall name
  std::int64_t contacts = 0;
  double energy_residual_j = 0;
};

enum class LogGroup { run, settling };

} // namespace tumble
