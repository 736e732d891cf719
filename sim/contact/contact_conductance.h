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

// The law's coefficient of a bead of species a touching one of species b: lambda_ij the harmonic
// mean of the two materials' conductivities, R_i, R_j their radii.
inline double bead_bead_conductance_coefficient(const Case& c, std::size_t a, std::size_t b) {
  const Material& ma = c.material_of(c.populations[a]);
  const Material& mb = c.material_of(c.populations[b]);
  return conductance_coefficient(c.heat.conductance_model, ma.thermal_conductivity_w_mk, mb.thermal_conductivity_w_mk,
                                 c.populations[a].diameter_m / 2, c.populations[b].diameter_m / 2) *
         (c.heat.softened_modulus_correction ? softened_modulus_factor(ma, mb) : 1.0);
}

// The law's coefficient of a bead of species a touching wall part `part`, whatever the part's
// thermal role: lambda_ij and R_j as the case reads a wall (heat.wall_conductivity, heat.wall_radius).
inline double bead_wall_conductance_coefficient(const Case& c, std::size_t a, WallPart part) {
  const Material& ma = c.material_of(c.populations[a]);
  const Material& mw = c.materials[c.drum.walls[static_cast<std::size_t>(part)].material];
  const double r = c.populations[a].diameter_m / 2;
  const double lambda = wall_contact_conductivity(c.heat.wall_conductivity, ma.thermal_conductivity_w_mk, mw.thermal_conductivity_w_mk);
  const double r_wall = wall_radius_of(c.heat.wall_radius, part == WallPart::cylinder, r, c.drum.inner_radius_m);
  return law_coefficient(c.heat.conductance_model, lambda, r, r_wall) *
         (c.heat.softened_modulus_correction ? softened_modulus_factor(ma, mw) : 1.0);
}

} // namespace tumble
