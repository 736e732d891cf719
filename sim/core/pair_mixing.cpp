#include "core/pair_mixing.h"

#include <cmath>
#include <iomanip>
#include <limits>

#include "case/case_keys.h"
#include "contact/contact_law.h"
#include "core/random.h"
#include "physics/conductance.h"

namespace tumble {

namespace {
// A case's contact conductances, coefficient by coefficient (physics/conductance.h: K =
// coefficient * sqrt(delta) for the paper's and EDEM's laws, * a for LIGGGHTS's): per species pair
// and per species on a wall part, with the softened-modulus factor when the case applies it. The
// one place they are mixed from a case; the log records the result (physics/heat_model.h), which
// is what the analysis reads.

// The softened-modulus factor c = (E*_sim / E*_real)^(1/3) (physics/conductance.h) of one bead-bead
// or bead-wall material pair, E* from each material's Young's modulus as simulated and as real.
double softened_modulus_factor(const Material& a, const Material& b) {
  return tumble::softened_modulus_factor(
      effective_modulus(a.youngs_modulus_pa, a.poisson_ratio, b.youngs_modulus_pa, b.poisson_ratio),
      effective_modulus(a.real_youngs_modulus_pa, a.poisson_ratio, b.real_youngs_modulus_pa, b.poisson_ratio));
}
// The same where a bead's heat is another material's (Population::thermal_material, issue 46):
// E*_sim from the materials as simulated (the beads' own mechanics), E*_real from the thermal
// materials' real moduli. With each bead's own material both ways, the factor above.
double softened_modulus_factor(const Material& mech_a, const Material& heat_a, const Material& mech_b, const Material& heat_b) {
  return tumble::softened_modulus_factor(
      effective_modulus(mech_a.youngs_modulus_pa, mech_a.poisson_ratio, mech_b.youngs_modulus_pa, mech_b.poisson_ratio),
      effective_modulus(heat_a.real_youngs_modulus_pa, heat_a.poisson_ratio, heat_b.real_youngs_modulus_pa, heat_b.poisson_ratio));
}

// The law's coefficient of a bead of species a whose heat is material ha's touching one of
// species b whose heat is material hb's: lambda_ij the harmonic mean of the two thermal
// materials' conductivities, R_i, R_j the species' radii (their mechanics).
double bead_bead_conductance_coefficient(const Case& c, std::size_t a, std::size_t ha, std::size_t b, std::size_t hb) {
  const Material& ma = c.material_of(c.populations[a]);
  const Material& mb = c.material_of(c.populations[b]);
  const Material& ta = c.materials[ha];
  const Material& tb = c.materials[hb];
  return conductance_coefficient(c.heat.conductance_model, ta.thermal_conductivity_w_mk, tb.thermal_conductivity_w_mk,
                                 c.populations[a].diameter_m / 2, c.populations[b].diameter_m / 2) *
         (c.heat.softened_modulus_correction ? softened_modulus_factor(ma, ta, mb, tb) : 1.0);
}

// The law's coefficient of a bead of species a whose heat is material ha's touching wall part
// `part`, whatever the part's thermal role: lambda_ij and R_j as the case reads a wall
// (heat.wall_conductivity, heat.wall_radius).
double bead_wall_conductance_coefficient(const Case& c, std::size_t a, std::size_t ha, WallPart part) {
  const Material& ma = c.material_of(c.populations[a]);
  const Material& ta = c.materials[ha];
  const Material& mw = c.materials[c.drum.walls[static_cast<std::size_t>(part)].material];
  const double r = c.populations[a].diameter_m / 2;
  const double lambda = wall_contact_conductivity(c.heat.wall_conductivity, ta.thermal_conductivity_w_mk, mw.thermal_conductivity_w_mk);
  const double r_wall = wall_radius_of(c.heat.wall_radius, part == WallPart::cylinder, r, c.drum.inner_radius_m);
  return law_coefficient(c.heat.conductance_model, lambda, r, r_wall) *
         (c.heat.softened_modulus_correction ? softened_modulus_factor(ma, ta, mw, mw) : 1.0);
}

} // namespace

void print_softened_modulus_factors(std::ostream& out, const Case& c) {
  out << "softened-modulus correction of conductance ("
      << key_pattern(case_keys::heat_softened_modulus)
      << "): " << (c.heat.softened_modulus_correction ? "on" : "off, factors shown for reference")
      << "\n";
  const std::size_t n = c.populations.size();
  for (std::size_t a = 0; a < n; ++a) {
    const Material& ma = c.material_of(c.populations[a]);
    for (std::size_t b = a; b < n; ++b)
      out << "  " << c.populations[a].name << "-" << c.populations[b].name << ": c = " << std::setprecision(4)
          << softened_modulus_factor(ma, c.material_of(c.populations[b])) << "\n";
    for (const auto& part : wall_parts) {
      const WallSpec& w = c.drum.walls[static_cast<std::size_t>(part.value)];
      if (w.thermal != WallThermal::fixed || (part.value == WallPart::baffles && c.drum.baffle_count == 0)) continue;
      out << "  " << c.populations[a].name << "-" << part.name << ": c = " << std::setprecision(4)
          << softened_modulus_factor(ma, c.materials[w.material]) << "\n";
    }
  }
}

namespace {
constexpr double pi = 3.14159265358979323846;
double species_mass(const Case& c, const Population& p) {
  const double r = p.diameter_m / 2;
  return c.material_of(p).density_kg_m3 * 4.0 / 3.0 * pi * r * r * r;
}
} // namespace

PairTables make_pair_tables(const Case& c) {
  PairTables t;
  t.species = c.populations.size();
  for (const auto& p : c.populations) {
    t.radius.push_back(p.diameter_m / 2);
    t.mass.push_back(species_mass(c, p));
  }
  for (std::size_t a = 0; a < t.species; ++a) {
    const Material& ma = c.material_of(c.populations[a]);
    for (std::size_t b = 0; b < t.species; ++b) {
      const Material& mb = c.material_of(c.populations[b]);
      const PairProperties& pp = c.pair(c.populations[a].material, c.populations[b].material);
      t.bead_bead.push_back(make_contact_law(
          effective_modulus(ma.youngs_modulus_pa, ma.poisson_ratio, mb.youngs_modulus_pa, mb.poisson_ratio),
          effective_shear_modulus(ma.youngs_modulus_pa, ma.poisson_ratio, mb.youngs_modulus_pa, mb.poisson_ratio),
          effective_of(t.radius[a], t.radius[b]), effective_of(t.mass[a], t.mass[b]), pp.restitution,
          pp.static_friction, pp.rolling_friction));
      t.bead_bead.back().cap_whole_tangential_force = c.contact.coulomb_limit == CoulombLimit::total;
    }
    for (const auto& part : wall_parts) {
      const WallSpec& w = c.drum.walls[static_cast<std::size_t>(part.value)];
      const Material& mw = c.materials[w.material];
      const PairProperties& pp = c.pair(c.populations[a].material, w.material);
      t.bead_wall.push_back(make_contact_law(
          effective_modulus(ma.youngs_modulus_pa, ma.poisson_ratio, mw.youngs_modulus_pa, mw.poisson_ratio),
          effective_shear_modulus(ma.youngs_modulus_pa, ma.poisson_ratio, mw.youngs_modulus_pa, mw.poisson_ratio),
          t.radius[a], t.mass[a], pp.restitution > 0 ? pp.restitution : 1.0, pp.static_friction,
          pp.rolling_friction));
      t.bead_wall.back().cap_whole_tangential_force = c.contact.coulomb_limit == CoulombLimit::total;
    }
  }
  return t;
}

// The bed's thermal materials dealt to its bead ids (heat.thermal_identity = "shuffled"): the list
// of every bead's thermal material, population by population, permuted by Fisher-Yates with the
// seed's own generator (core/random.h: the same on every platform), element id for bead id. It
// depends on the case alone, so it is the same on any thread count, rank layout and resume.
std::vector<std::uint8_t> dealt_thermal_materials(const Case& c) {
  std::vector<std::uint8_t> dealt;
  for (const Population& p : c.populations) dealt.insert(dealt.end(), p.count, static_cast<std::uint8_t>(p.thermal_material));
  Random rng(c.heat.thermal_identity_seed);
  for (std::size_t i = dealt.size(); i > 1; --i) std::swap(dealt[i - 1], dealt[rng.below(i)]);
  return dealt;
}

namespace {
// m c of a bead of population p whose heat is material m's: its volume times m's rho c (under its
// own material, its mass times c, as ever).
double thermal_mass_of(const Case& c, const Population& p, std::size_t m) {
  const Material& t = c.materials[m];
  if (std::isnan(t.heat_capacity_j_kgk)) return 0.0;
  if (m == p.material) return species_mass(c, p) * t.heat_capacity_j_kgk;
  const double r = p.diameter_m / 2;
  return t.density_kg_m3 * 4.0 / 3.0 * pi * r * r * r * t.heat_capacity_j_kgk;
}

// A class's species and the material whose heat it carries: with dealt materials every (species,
// material) pair of the case, used or not (a few materials: the tables stay small); else each
// species with its population's thermal material.
std::pair<std::size_t, std::size_t> class_members(const Case& c, const HeatModel& h, std::size_t k) {
  return h.dealt() ? std::pair{k / h.materials, k % h.materials} : std::pair{k, c.populations[k].thermal_material};
}
} // namespace

// A wall part without a role in the run (the baffles of a drum without any) counts as adiabatic,
// so that two models differing only there are the same model.
HeatModel heat_model_of(const Case& c) {
  HeatModel h;
  h.conductance_model = c.heat.conductance_model;
  h.initial_temperature_k = c.heat.initial_temperature_k;
  for (const auto& part : wall_parts) {
    const auto p = static_cast<std::size_t>(part.value);
    const WallSpec& w = c.drum.walls[p];
    h.wall_fixed[p] = w.thermal == WallThermal::fixed && !(part.value == WallPart::baffles && c.drum.baffle_count == 0);
    h.wall_temperature_k[p] = h.wall_fixed[p] ? w.temperature_k : 0.0;
  }
  if (c.heat.thermal_identity == ThermalIdentity::shuffled) {
    h.dealt_material = dealt_thermal_materials(c);
    h.materials = c.materials.size();
  }
  h.classes = h.dealt() ? c.populations.size() * h.materials : c.populations.size();
  for (std::size_t ka = 0; ka < h.classes; ++ka) {
    const auto [a, ha] = class_members(c, h, ka);
    h.thermal_mass_j_k.push_back(thermal_mass_of(c, c.populations[a], ha));
    for (std::size_t kb = 0; kb < h.classes; ++kb) {
      const auto [b, hb] = class_members(c, h, kb);
      h.bead_bead_conductance.push_back(bead_bead_conductance_coefficient(c, a, ha, b, hb));
    }
    for (const auto& part : wall_parts)
      h.bead_wall_conductance.push_back(h.wall_fixed[static_cast<std::size_t>(part.value)]
                                            ? bead_wall_conductance_coefficient(c, a, ha, part.value)
                                            : 0.0);
  }
  return h;
}

} // namespace tumble
