// The case resolved into a run's parameters, once (core/run_parameters.h).
#include "core/run_parameters.h"

#include <algorithm>
#include <cmath>

#include "case/case.h"
#include "case/case_keys.h"
#include "case/case_loader.h"
#include "case/derived.h"
#include "common/error.h"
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

RunSchedule schedule_of(const Case& c) {
  RunSchedule s;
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

// Each heat variant's model, from its own case (the run's with its overrides), the way the run's
// is made; a model the same as the run's or as an earlier variant's is refused: it would only
// repeat it.
void resolve_heat_variants(const Case& c, RunParameters& r) {
  for (const HeatVariantSpec& v : c.heat.variants) {
    const Case own = load_case_text(v.case_text, c.source_path + " (heat variant " + v.name + ")");
    HeatVariant variant{v.name, v.overrides, heat_model_of(own)};
    const std::string where =
        c.source_path + ": " + key_pattern(case_keys::heat_variants) + "." + v.name + ": ";
    if (variant.model == r.heat) throw InputError(where + "the same heat model as the run's own (its overrides change nothing)");
    for (const HeatVariant& earlier : r.heat_variants)
      if (variant.model == earlier.model) throw InputError(where + "the same heat model as the variant " + earlier.name);
    const LogHeader h = header_of(own);
    r.header.heat_variants.push_back({v.name, v.overrides, h.conductance_model, h.initial_temperature_k, h.wall_temperature_k, 0.0,
                                      h.case_text, h.case_values, variant.model});
    r.heat_variants.push_back(std::move(variant));
  }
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
  r.clip_attractive_normal_force = c.contact.clip_attractive_normal_force;
  r.heat_enabled = c.heat.enabled;
  r.heat = heat_model_of(c);
  r.neighbor_skin_m = c.contact.neighbor_skin_m;
  r.sort_interval_steps = c.contact.sort_interval_steps;
  for (std::size_t s = 0; s < c.populations.size(); ++s)
    r.species.push_back({r.tables.radius[s], r.tables.mass[s], c.populations[s].count});
  const DerivedCase d = derive(c);
  r.solid_volume_m3 = d.solid_volume_m3;
  r.time_step_s = d.time_step_s;
  r.schedule = schedule_of(c);
  r.header = header_of(c);
  r.header.heat_model = r.heat; // the log records the thermal model (format 1.3)
  resolve_heat_variants(c, r);
  return r;
}

double BedParameters::max_diameter_m() const {
  double d = 0;
  for (const auto& s : species) d = std::max(d, 2 * s.radius_m);
  return d;
}

} // namespace tumble
