#include "info/log_info.h"

#include <iomanip>
#include <map>
#include <sstream>

#include "log/checkpoint_file.h"

namespace tumble {

namespace {

// Who made the log, its frames, particles and populations.
void print_origin_and_beads(std::ostream& out, const LogReader& log) {
  const LogHeader& h = log.header();
  const std::size_t n = log.particle_count(), frames = log.frame_count();
  out << "log " << log.path() << " (format " << log.format_version() << "." << log.header().format_minor_version << ", "
      << (log.finished() ? "finished" : "not finished: still being written, or cut short") << ")\n";
  out << "  made by tumble " << h.program_version << ": " << h.command_line << "\n";
  out << "  case " << h.case_name << "; normal force: " << h.normal_force_model
      << "; conductance: " << h.conductance_model << "\n";
  for (const HeatVariantInfo& v : h.heat_variants) {
    out << "  heat variant " << v.name << " (the same trajectory; read it with --heat-variant " << v.name << "):";
    for (const auto& o : v.overrides) out << " " << o;
    out << "; conductance: " << v.conductance_model << "\n";
  }
  out << "frames: " << frames;
  if (frames > 0)
    out << ", t = " << log.times().front() << " .. " << log.times().back() << " s, steps "
        << log.steps().front() << " .. " << log.steps().back();
  out << "; settling frames: " << log.frame_count(LogGroup::settling) << "\n";
  out << "particles: " << n << "\n";
  std::map<std::int32_t, std::size_t> counts;
  for (auto s : h.species_of) ++counts[s];
  out << "populations (species):\n";
  for (std::size_t s = 0; s < h.species.size(); ++s) {
    const auto& sp = h.species[s];
    out << "  " << sp.name << ": " << counts[static_cast<std::int32_t>(s)] << " beads, population "
        << sp.population << ", material " << sp.material << " (" << sp.density_kg_m3 << " kg/m3)\n";
  }
}

// The fields per frame, how they are stored and how many bytes they take.
void print_fields_and_storage(std::ostream& out, const LogReader& log) {
  const LogHeader& h = log.header();
  const std::size_t n = log.particle_count(), frames = log.frame_count();
  out << "fields per frame: position";
  for (const BeadSeries& b : h.bead_series) out << ", " << b.name;
  out << "; observables: drum_angle, kinetic_energy, mean_temperature, wall_heat (";
  for (std::size_t i = 0; i < h.wall_names.size(); ++i) out << (i ? ", " : "") << h.wall_names[i];
  out << "), contacts, energy_residual\n";
  out << "storage: " << name_of(log_storage_modes, h.storage)
      << ", position precision " << h.position_precision_m << " m, temperature precision "
      << h.temperature_precision_k << " K";
  if (log.has_wall_exposure())
    out << ", wall contact time " << h.wall_contact_time_precision_s << " s, wall heat " << h.wall_heat_precision_j << " J";
  out << "\n";
  std::uint64_t total = 0;
  for (const auto& d : log.dataset_sizes()) {
    out << "  " << std::left << std::setw(21) << d.name << std::right << " " << d.stored_bytes << " bytes stored";
    if (d.raw_bytes > 0)
      out << " (" << std::setprecision(3) << 100.0 * static_cast<double>(d.stored_bytes) / static_cast<double>(d.raw_bytes)
          << " % of float32)";
    out << "\n";
    if (d.name == "position" || d.name == "temperature") total += d.stored_bytes;
  }
  if (frames > 0)
    out << "  position + temperature: " << std::setprecision(4)
        << static_cast<double>(total) / static_cast<double>(frames * n) << " bytes per particle-frame\n";
  out << "  file: " << log.file_bytes() << " bytes\n";
}

// The checkpoints beside the log, each good, of another run, damaged, or not one.
void print_checkpoints(std::ostream& out, const LogReader& log) {
  const auto checkpoints = list_checkpoints(log.path());
  out << "checkpoints: " << (checkpoints.empty() ? "none" : std::to_string(checkpoints.size())) << "\n";
  for (const auto& c : checkpoints) {
    std::string state = "not a tumble checkpoint";
    if (c.tumble_file) {
      try {
        const auto records = read_checkpoint(c.path, checkpoint_size_bound(log.particle_count()));
        state = checkpoint_run_id(records) == log.header().run_id ? "good" : "good, but of another run";
      } catch (const InputError& e) {
        state = std::string("damaged: ") + e.what();
      }
    }
    out << "  " << c.path << ": step " << c.step << ", " << state << "\n";
  }
}

} // namespace

void print_log_info(std::ostream& out, const LogReader& log) {
  print_origin_and_beads(out, log);
  print_fields_and_storage(out, log);
  print_checkpoints(out, log);
  out << "case text:\n";
  std::istringstream text(log.header().case_text);
  for (std::string line; std::getline(text, line);) out << "  | " << line << "\n";
}

} // namespace tumble
