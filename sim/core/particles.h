#pragma once
// Bead state as arrays per field (style.md; Chrono DEM-Engine's layout), named as in the paper.
#include <cstdint>
#include <vector>

#include "common/vec3.h"

namespace tumble {

struct Particles {
  std::vector<Vec3> position, velocity, angular_velocity;
  std::vector<Vec3> force, torque;       // this step's totals
  std::vector<double> radius, mass, inverse_mass, inverse_inertia; // I = 2/5 m R^2
  std::vector<double> temperature;       // K
  std::vector<double> heat_flow;         // W, sum of K_ij (T_j - T_i) this step
  std::vector<double> thermal_mass;      // m c, J/K
  std::vector<std::int32_t> species;     // population index

  std::size_t size() const { return position.size(); }
  void resize(std::size_t n) {
    for (auto* v : {&position, &velocity, &angular_velocity, &force, &torque}) v->assign(n, Vec3::Zero());
    for (auto* v : {&radius, &mass, &inverse_mass, &inverse_inertia, &temperature, &heat_flow, &thermal_mass})
      v->assign(n, 0.0);
    species.assign(n, 0);
  }
};

} // namespace tumble
