#pragma once
// Synthetic logs for tests: known beads at known places with known temperatures.
#include <cmath>
#include <string>
#include <vector>

#include "log/log_types.h"
#include "log/log_writer.h"

namespace tumble::test {

// The per-bead series tumble-sim logs (state/bead_fields.h's frame fields): temperature, the
// velocities with h.write_velocities, the wall exposure; quantized as the simulator quantizes them.
inline void set_standard_series(LogHeader& h) {
  h.bead_series = {{"temperature", false, SeriesShape::scalar, "K", h.temperature_precision_k}};
  if (h.write_velocities)
    h.bead_series.insert(h.bead_series.end(), {{"velocity", false, SeriesShape::vector, "m s-1", 0},
                                               {"angular_velocity", false, SeriesShape::vector, "rad s-1", 0}});
  h.bead_series.insert(h.bead_series.end(), {{"wall_contact_time", false, SeriesShape::per_wall, "s", h.wall_contact_time_precision_s},
                                             {"wall_contact_episodes", true, SeriesShape::per_wall, "1", 0},
                                             {"wall_heat_received", false, SeriesShape::scalar, "J", h.wall_heat_precision_j}});
}

// A thermal model as the simulator records it (format 1.3): per species, the cylinder and baffles
// held at wall_k, the plates adiabatic.
inline HeatModel synthetic_heat_model(std::size_t species, double initial_k, double wall_k) {
  HeatModel m;
  m.conductance_model = ConductanceModel::paper;
  m.classes = species;
  m.initial_temperature_k = initial_k;
  for (std::size_t a = 0; a < species; ++a) {
    m.thermal_mass_j_k.push_back(0.01 * static_cast<double>(a + 1));
    for (std::size_t b = 0; b < species; ++b) m.bead_bead_conductance.push_back(0.02 + 0.001 * static_cast<double>(a + b));
    for (std::size_t w = 0; w < wall_part_count; ++w) m.bead_wall_conductance.push_back(w < 2 ? 0.05 : 0.0);
  }
  m.wall_fixed = {true, true, false, false};
  m.wall_temperature_k = {wall_k, wall_k, 0.0, 0.0};
  return m;
}

inline LogHeader synthetic_header(std::size_t n, LogStorage storage = LogStorage::lossless,
                                  std::vector<SpeciesInfo> species = {{"A", "A", "CA", 1280}, {"B", "B", "PP", 910}}) {
  LogHeader h;
  h.program_version = "test";
  h.command_line = "synthetic";
  h.case_name = "synthetic";
  h.case_text = "[case]\nname = \"synthetic\"\n";
  h.case_values = {"case.name = synthetic"};
  h.storage = storage;
  h.normal_force_model = "hertz-mindlin, attractive damping kept";
  h.conductance_model = "paper";
  h.drum = {0.15, 0.042, 0.314159, 4, 0.015, 0.002};
  h.initial_temperature_k = 298.15;
  h.wall_temperature_k = 323.15;
  h.wall_names = {"cylinder", "baffles", "front", "rear"};
  h.species = std::move(species);
  for (std::size_t i = 0; i < n; ++i) {
    h.radius_m.push_back(i % 2 ? 0.0015 : 0.001);
    h.species_of.push_back(static_cast<std::int32_t>(i % h.species.size()));
  }
  h.heat_model = synthetic_heat_model(h.species.size(), h.initial_temperature_k, h.wall_temperature_k);
  set_standard_series(h);
  return h;
}

// Frame data that owns its arrays.
struct OwnedFrame {
  std::vector<double> position, temperature, velocity, angular_velocity;
  std::vector<double> wall_contact_time, wall_heat_received; // N * 4, N
  std::vector<std::uint32_t> wall_contact_episodes;         // N * 4
  FrameView view;
  // The series in set_standard_series's order (the velocities when there are any).
  void bind() {
    view.position = position.data();
    view.bead_values = {temperature.data()};
    if (!velocity.empty()) view.bead_values.insert(view.bead_values.end(), {velocity.data(), angular_velocity.data()});
    view.bead_values.insert(view.bead_values.end(), {wall_contact_time.data(), wall_contact_episodes.data(), wall_heat_received.data()});
  }
};

// Deterministic, frame-dependent values inside the drum.
inline OwnedFrame synthetic_frame(std::size_t n, std::size_t frame, bool velocities = false) {
  OwnedFrame f;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 0.37 * static_cast<double>(i) + 0.05 * static_cast<double>(frame);
    const double r = 0.12 * std::fmod(0.618 * static_cast<double>(i + 1), 1.0);
    f.position.insert(f.position.end(), {r * std::cos(a), r * std::sin(a), 0.002 + 0.038 * std::fmod(0.31 * i, 1.0)});
    f.temperature.push_back(298.15 + 20.0 * std::fmod(0.013 * static_cast<double>(i * (frame + 1)), 1.0));
    // Exposure growing with the frame: contact time t_w = 0.01 s (i % 7) per frame on the
    // cylinder, 0.002 s (i % 3) on the baffles; one episode per 3 frames; wall heat 1e-4 J per unit of t_w.
    const double cyl = 0.01 * static_cast<double>(i % 7) * static_cast<double>(frame);
    const double baf = 0.002 * static_cast<double>(i % 3) * static_cast<double>(frame);
    f.wall_contact_time.insert(f.wall_contact_time.end(), {cyl, baf, 0.0, 0.0});
    f.wall_contact_episodes.insert(f.wall_contact_episodes.end(),
                                   {static_cast<std::uint32_t>((i % 7) ? frame / 3 + 1 : 0),
                                    static_cast<std::uint32_t>((i % 3) ? frame / 3 + 1 : 0), 0u, 0u});
    f.wall_heat_received.push_back(1e-2 * (cyl + baf));
    if (velocities) {
      f.velocity.insert(f.velocity.end(), {0.01 * i, -0.02, 0.003 * frame});
      f.angular_velocity.insert(f.angular_velocity.end(), {1.0, 2.0, -3.0 * frame});
    }
  }
  f.view.step = static_cast<std::int64_t>(frame * 100);
  f.view.time_s = 0.1 * static_cast<double>(frame);
  f.view.drum_angle_rad = 0.0314159 * static_cast<double>(frame);
  f.view.kinetic_energy_j = 1e-3 * static_cast<double>(frame);
  f.view.mean_temperature_k = 300.0 + static_cast<double>(frame);
  f.view.wall_heat_j = {1.0 * frame, 0.5 * frame, 0.0, 0.0};
  f.view.contacts = static_cast<std::int64_t>(3 * frame);
  f.view.energy_residual_j = 0;
  f.bind();
  return f;
}

inline void write_synthetic_log(const std::string& path, std::size_t n, std::size_t frames,
                                LogStorage storage = LogStorage::lossless) {
  LogWriter w = LogWriter::create(path, synthetic_header(n, storage), true);
  for (std::size_t k = 0; k < frames; ++k) {
    OwnedFrame f = synthetic_frame(n, k);
    w.append(LogGroup::run, f.view);
  }
  w.close(true);
}

// The same with its header edited first (a crafted log: the writer stores what it is given).
template <class Edit>
inline void write_synthetic_log_with(const std::string& path, std::size_t n, std::size_t frames, Edit edit) {
  LogHeader h = synthetic_header(n);
  edit(h);
  LogWriter w = LogWriter::create(path, h, true);
  for (std::size_t k = 0; k < frames; ++k) {
    OwnedFrame f = synthetic_frame(n, k);
    w.append(LogGroup::run, f.view);
  }
  w.close(true, false); // (no sidecar: it is made by reading the log back, which its header may fail)
}

// The same with one heat variant, "warm" (format 1.2): its temperatures 1 K above the run's, its
// wall heat received and its walls' heat twice the run's.
inline void write_synthetic_variant_log(const std::string& path, std::size_t n, std::size_t frames,
                                        LogStorage storage = LogStorage::lossless) {
  LogHeader h = synthetic_header(n, storage);
  h.heat_variants.push_back({"warm", {"heat.initial_temperature_c=26"}, "edem", 299.15, 323.15, h.wall_heat_precision_j,
                             "[case]\nname = \"synthetic\"\n", {"case.name = synthetic", "walls.cylinder.thermal = \"fixed\""},
                             synthetic_heat_model(h.species.size(), 299.15, 323.15)});
  h.bead_series.push_back({"temperature@warm", false, SeriesShape::scalar, "K", h.temperature_precision_k});
  h.bead_series.push_back({"wall_heat_received@warm", false, SeriesShape::scalar, "J", h.wall_heat_precision_j});
  LogWriter w = LogWriter::create(path, h, true);
  for (std::size_t k = 0; k < frames; ++k) {
    OwnedFrame f = synthetic_frame(n, k);
    std::vector<double> warm = f.temperature, received = f.wall_heat_received;
    for (double& t : warm) t += 1.0;
    for (double& q : received) q *= 2.0;
    f.view.bead_values.push_back(warm.data());
    f.view.bead_values.push_back(received.data());
    std::vector<double> walls = f.view.wall_heat_j;
    for (double& q : walls) q *= 2.0;
    f.view.heat_variants.push_back({f.view.mean_temperature_k + 1.0, walls, 0.0});
    w.append(LogGroup::run, f.view);
  }
  w.close(true);
}

} // namespace tumble::test
