#pragma once
// A case's contact conductances, coefficient by coefficient (heat/conductance.h: K = coefficient
// * sqrt(delta) for the paper's and EDEM's laws, * a for LIGGGHTS's): per species pair and per
// species on a wall part, with the softened-modulus factor when the case applies it. The one
// place these are mixed from a case: the simulator's heat model (core/pair_mixing.cpp) and the
// analysis's penetration model (analysis/penetration) both call these.
#include <cstddef>

#include "case/case.h"
#include "contact/contact_law.h"
#include "heat/conductance.h"

namespace tumble {

// The softened-modulus factor c = (E*_sim / E*_real)^(1/3) (heat/conductance.h) of one bead-bead
// or bead-wall material pair, E* from each material's Young's modulus as simulated and as real.
inline double softened_modulus_factor(const Material& a, const Material& b) {
  return softened_modulus_factor(
      effective_modulus(a.youngs_modulus_pa, a.poisson_ratio, b.youngs_modulus_pa, b.poisson_ratio),
      effective_modulus(a.real_youngs_modulus_pa, a.poisson_ratio, b.real_youngs_modulus_pa, b.poisson_ratio));
}
// The same where a bead's heat is another material's (Population::thermal_material, issue 46):
// E*_sim from the materials as simulated (the beads' own mechanics), E*_real from the thermal
// materials' real moduli. With each bead's own material both ways, the factor above.
inline double softened_modulus_factor(const Material& mech_a, const Material& heat_a, const Material& mech_b, const Material& heat_b) {
  return softened_modulus_factor(
      effective_modulus(mech_a.youngs_modulus_pa, mech_a.poisson_ratio, mech_b.youngs_modulus_pa, mech_b.poisson_ratio),
      effective_modulus(heat_a.real_youngs_modulus_pa, heat_a.poisson_ratio, heat_b.real_youngs_modulus_pa, heat_b.poisson_ratio));
}

// The law's coefficient of a bead of species a whose heat is material ha's touching one of
// species b whose heat is material hb's: lambda_ij the harmonic mean of the two thermal
// materials' conductivities, R_i, R_j the species' radii (their mechanics).
inline double bead_bead_conductance_coefficient(const Case& c, std::size_t a, std::size_t ha, std::size_t b, std::size_t hb) {
  const Material& ma = c.material_of(c.populations[a]);
  const Material& mb = c.material_of(c.populations[b]);
  const Material& ta = c.materials[ha];
  const Material& tb = c.materials[hb];
  return conductance_coefficient(c.heat.conductance_model, ta.thermal_conductivity_w_mk, tb.thermal_conductivity_w_mk,
                                 c.populations[a].diameter_m / 2, c.populations[b].diameter_m / 2) *
         (c.heat.softened_modulus_correction ? softened_modulus_factor(ma, ta, mb, tb) : 1.0);
}
// Species a touching species b, each with its population's thermal material.
inline double bead_bead_conductance_coefficient(const Case& c, std::size_t a, std::size_t b) {
  return bead_bead_conductance_coefficient(c, a, c.populations[a].thermal_material, b, c.populations[b].thermal_material);
}

// The law's coefficient of a bead of species a whose heat is material ha's touching wall part
// `part`, whatever the part's thermal role: lambda_ij and R_j as the case reads a wall
// (heat.wall_conductivity, heat.wall_radius).
inline double bead_wall_conductance_coefficient(const Case& c, std::size_t a, std::size_t ha, WallPart part) {
  const Material& ma = c.material_of(c.populations[a]);
  const Material& ta = c.materials[ha];
  const Material& mw = c.materials[c.drum.walls[static_cast<std::size_t>(part)].material];
  const double r = c.populations[a].diameter_m / 2;
  const double lambda = wall_contact_conductivity(c.heat.wall_conductivity, ta.thermal_conductivity_w_mk, mw.thermal_conductivity_w_mk);
  const double r_wall = wall_radius_of(c.heat.wall_radius, part == WallPart::cylinder, r, c.drum.inner_radius_m);
  return law_coefficient(c.heat.conductance_model, lambda, r, r_wall) *
         (c.heat.softened_modulus_correction ? softened_modulus_factor(ma, ta, mw, mw) : 1.0);
}
// Species a, with its population's thermal material, touching wall part `part`.
inline double bead_wall_conductance_coefficient(const Case& c, std::size_t a, WallPart part) {
  return bead_wall_conductance_coefficient(c, a, c.populations[a].thermal_material, part);
}

} // namespace tumble
