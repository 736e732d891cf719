#include "case/case_report.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "case/case_keys.h"
#include "case/derived.h"

namespace tumble {

namespace {

std::string g(double v) {
  std::ostringstream s;
  s << std::setprecision(4) << v;
  return s.str();
}

void print_materials(std::ostream& out, const Case& c) {
  out << "materials:\n";
  for (const auto& m : c.materials) {
    out << "  " << std::left << std::setw(8) << m.name << std::right << " rho " << g(m.density_kg_m3)
        << " kg/m3, nu " << g(m.poisson_ratio) << ", G " << g(m.shear_modulus_pa) << " Pa, E "
        << g(m.youngs_modulus_pa) << " Pa (derived)"
        << (m.real_shear_modulus_pa != m.shear_modulus_pa ? ", real G " + g(m.real_shear_modulus_pa) + " Pa" : std::string())
        << ", lambda " << g(m.thermal_conductivity_w_mk)
        << " W/(m K), c " << (std::isnan(m.heat_capacity_j_kgk) ? std::string("-") : g(m.heat_capacity_j_kgk))
        << " J/(kg K), mu_r " << g(m.rolling_friction) << ", e " << g(m.restitution) << "\n";
  }
  out << "interactions (static friction, rolling friction, restitution):\n";
  for (std::size_t a = 0; a < c.materials.size(); ++a)
    for (std::size_t b = a; b < c.materials.size(); ++b) {
      const auto& p = c.pair(a, b);
      if (p.static_friction == 0 && p.restitution == 0) continue; // pair never given
      out << "  " << c.materials[a].name << "-" << c.materials[b].name << ": mu_s "
          << g(p.static_friction) << ", mu_r " << g(p.rolling_friction) << ", e " << g(p.restitution)
          << "\n";
    }
}

void print_populations_and_drum(std::ostream& out, const Case& c, const DerivedCase& d) {
  out << "populations:\n";
  for (std::size_t i = 0; i < c.populations.size(); ++i) {
    const auto& p = c.populations[i];
    out << "  " << p.name << ": " << p.count << " x " << c.material_of(p).name << " "
        << g(p.diameter_m * 1e3) << " mm, Rayleigh time " << g(d.rayleigh_time_s[i]) << " s"
        << (p.thermal_material != p.material ? ", its heat as " + c.thermal_material_of(p).name + "'s" : std::string()) << "\n";
  }
  const Drum& dr = c.drum;
  out << "drum: D " << g(2 * dr.inner_radius_m) << " m, depth " << g(dr.depth_m) << " m, "
      << g(rpm_of_rad_s(dr.speed_rad_s)) << " rpm, " << dr.baffle_count << " baffles " << g(dr.baffle_height_m)
      << " m x " << g(dr.baffle_thickness_m) << " m\n";
  for (const auto& part : wall_parts) {
    const WallSpec& w = dr.walls[static_cast<std::size_t>(part.value)];
    if (part.value == WallPart::baffles && dr.baffle_count == 0) continue;
    out << "  wall " << part.name << ": " << c.materials[w.material].name << ", "
        << name_of(wall_thermal_modes, w.thermal);
    if (w.thermal == WallThermal::fixed) out << " at " << g(w.temperature_k - kelvin_offset) << " C";
    out << "\n";
  }
}

void print_models(std::ostream& out, const Case& c) {
  out << "heat: " << (c.heat.enabled ? "on" : "off") << ", conductance "
      << name_of(conductance_models, c.heat.conductance_model) << " (walls: lambda "
      << name_of(wall_conductivities, c.heat.wall_conductivity) << ", radius " << name_of(wall_radii, c.heat.wall_radius)
      << "), beads start at "
      << g(c.heat.initial_temperature_k - kelvin_offset) << " C"
      << (c.heat.thermal_identity == ThermalIdentity::shuffled
              ? ", thermal identities shuffled (seed " + std::to_string(c.heat.thermal_identity_seed) + ")"
              : std::string())
      << "\n";
  out << "contact: attractive damped normal force "
      << (c.contact.clip_attractive_normal_force ? "clipped at zero" : "kept")
      << ", Coulomb limit on "
      << (c.contact.coulomb_limit == CoulombLimit::total ? "the whole tangential force"
                                                         : "the tangential spring alone")
      << " (" << case_keys::contact_coulomb_limit.name << " = "
      << name_of(coulomb_limits, c.contact.coulomb_limit) << "), neighbour skin "
      << g(c.contact.neighbor_skin_m) << " m, beads re-sorted in cell order "
      << (c.contact.sort_interval_steps > 0
              ? "every " + std::to_string(c.contact.sort_interval_steps) + " steps"
              : std::string("never"))
      << "\n";
  out << "log: " << name_of(log_modes, c.log.mode) << ", position precision "
      << g(c.log.position_precision_m) << " m, temperature precision "
      << g(c.log.temperature_precision_k) << " K, velocities "
      << (c.log.write_velocities ? "yes" : "no") << "\n";
  out << "checkpoints: every " << g(c.checkpoint.interval_s) << " s simulated, "
      << g(c.checkpoint.wall_interval_s) << " s wall clock (0 = off)\n";
}

void print_derived(std::ostream& out, const Case& c, const DerivedCase& d) {
  out << "derived:\n";
  out << "  time step " << g(d.time_step_s) << " s (" << g(c.time.rayleigh_fraction)
      << " of the smallest Rayleigh time)\n";
  out << "  beads " << d.bead_count << ", solid volume " << g(d.solid_volume_m3) << " m3, drum volume "
      << g(d.drum_volume_m3) << " m3, fill " << g(d.fill_fraction * 100) << " % (bulk, packing "
      << g(c.drum.bulk_packing_fraction) << ")\n";
  out << "  duration " << g(c.time.duration_s) << " s = " << std::llround(c.time.duration_s / d.time_step_s)
      << " steps, frames every " << g(c.time.frame_interval_s) << " s";
  if (d.steps_per_revolution > 0) out << ", " << std::llround(d.steps_per_revolution) << " steps per revolution";
  out << "\n";
}

} // namespace

void print_case_report(std::ostream& out, const Case& c) {
  const DerivedCase d = derive(c);
  out << "case " << c.name << " (" << c.source_path << ")\n";
  out << "  seed " << c.seed << ", gravity " << g(c.gravity_m_s2) << " m/s^2\n";
  print_materials(out, c);
  print_populations_and_drum(out, c, d);
  print_models(out, c);
  print_derived(out, c, d);
}

} // namespace tumble
