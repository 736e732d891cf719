// The case resolved into a run's parameters, once (core/run_parameters.h).
#include "core/run_parameters.h"

#include <algorithm>
#include <cmath>

#include "case/case.h"
#include "case/case_loader.h"
#include "case/derived.h"
#include "core/pair_mixing.h"
#include "tumble/version.h"

namespace tumble {

namespace {

// The log's header as far as the case gives it; the run adds its identity, its command line, the
// beads and the exposure's quantization (core/run_outputs.cpp, make_header).
LogHeader header_of(const Case& c) {
  LogHeader h;
  h.program_version = version_string;
  h.case_name = c.name;
  h.case_text = c.effective_toml;
  h.case_values = flatten_case_values(c);
  h.storage = c.log.mode;
  h.position_precision_m = c.log.position_precision_m;
  h.temperature_precision_k = c.log.temperature_precision_k;
  h.write_velocities = c.log.write_velocities;
  h.wall_exposure = true;
  h.normal_force_model = std::string("hertz-mindlin (EDEM damping); attractive damped normal force ") +
                         (c.contact.clip_attractive_normal_force ? "clipped at zero" : "kept") +
                         "; Coulomb caps " + (c.contact.coulomb_limit == CoulombLimit::total ? "the whole tangential force" : "the tangential spring alone");
  h.conductance_model = std::string(name_of(conductance_models, c.heat.conductance_model));
  h.drum = c.drum; // the shared geometry, without the case's packing and walls
  h.initial_temperature_k = c.heat.initial_temperature_k;
  const WallSpec& cyl = c.drum.walls[static_cast<std::size_t>(WallPart::cylinder)];
  h.wall_temperature_k = cyl.thermal == WallThermal::fixed ? cyl.temperature_k : c.heat.initial_temperature_k;
  for (const auto& part : wall_parts) h.wall_names.emplace_back(part.name);
  for (const auto& p : c.populations)
    h.species.push_back({p.name, p.name, c.material_of(p).name, c.material_of(p).density_kg_m3});
  return h;
}

RunSchedule schedule_of(const Case& c, const DerivedCase& d) {
  RunSchedule s;
  s.time_step_s = d.time_step_s;
  s.duration_s = c.time.duration_s;
  s.frame_interval_s = c.time.frame_interval_s;
  s.settling_max_time_s = c.settling.max_time_s;
  s.settling_kinetic_energy_per_bead_j = c.settling.kinetic_energy_per_bead_j;
  s.settling_frame_interval_s = c.settling.frame_interval_s;
  s.checkpoint_interval_s = c.checkpoint.interval_s;
  s.checkpoint_wall_interval_s = c.checkpoint.wall_interval_s;
  s.write_velocities = c.log.write_velocities;
  return s;
}

} // namespace

RunParameters resolve_run(const Case& c) {
  RunParameters r;
  r.source = c.source_path;
  r.seed = c.seed;
  r.gravity_m_s2 = c.gravity_m_s2;
  r.gravity = Vec3(0, -c.gravity_m_s2, 0);
  r.drum = c.drum; // the shared geometry, without the case's packing and walls
  r.drum_speed_rad_s = c.drum.speed_rad_s;
  r.tables = make_pair_tables(c);
  for (const auto& part : wall_parts) {
    const auto p = static_cast<std::size_t>(part.value);
    r.wall_fixed[p] = c.drum.walls[p].thermal == WallThermal::fixed;
    r.wall_temperature_k[p] = c.drum.walls[p].temperature_k;
  }
  r.clip_attractive_normal_force = c.contact.clip_attractive_normal_force;
  r.conductance = c.heat.conductance_model;
  r.heat_enabled = c.heat.enabled;
  r.initial_temperature_k = c.heat.initial_temperature_k;
  r.neighbor_skin_m = c.contact.neighbor_skin_m;
  r.sort_interval_steps = c.contact.sort_interval_steps;
  for (std::size_t s = 0; s < c.populations.size(); ++s) {
    const Population& pop = c.populations[s];
    const double mass = r.tables.mass[s], heat_capacity = c.material_of(pop).heat_capacity_j_kgk;
    r.species.push_back({r.tables.radius[s], mass, std::isnan(heat_capacity) ? 0.0 : mass * heat_capacity, pop.count});
  }
  const DerivedCase d = derive(c);
  r.solid_volume_m3 = d.solid_volume_m3;
  r.schedule = schedule_of(c, d);
  r.header = header_of(c);
  return r;
}

double RunParameters::max_diameter_m() const {
  double d = 0;
  for (const auto& s : species) d = std::max(d, 2 * s.radius_m);
  return d;
}

} // namespace tumble
