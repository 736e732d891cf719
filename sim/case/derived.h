#pragma once
// Values derived from a case once, shown by `tumble-sim --check` and used by the simulator.
#include <cmath>
#include <vector>

#include "case/case.h"

namespace tumble {

// design.md, Time step: Rayleigh time T_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766).
inline double rayleigh_time_s(double radius_m, double density_kg_m3, double shear_modulus_pa,
                              double poisson_ratio) {
  constexpr double pi = 3.14159265358979323846;
  return pi * radius_m * std::sqrt(density_kg_m3 / shear_modulus_pa) /
         (0.1631 * poisson_ratio + 0.8766);
}

struct DerivedCase {
  std::vector<double> rayleigh_time_s; // per population
  double time_step_s;
  double solid_volume_m3;
  double drum_volume_m3;    // cylinder minus baffles
  double fill_fraction;     // bulk bed volume (solid / packing) over drum volume
  std::size_t bead_count;
  double steps_per_revolution; // 0 when the drum is still
  double drum_speed_rad_s;
};

DerivedCase derive(const Case& c);

} // namespace tumble
