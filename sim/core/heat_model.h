#pragma once
// A thermal model of the bed, resolved once from a case (core/pair_mixing.h, heat_model_of):
// what the heat, and only the heat, depends on. The run's own model and each heat variant's
// (case/heat_variants.h) are made by that one function, and the contact loop and the heat step
// run every model through the same code (core/heat_channel.h), so that a variant's temperatures
// are those of a run of its own with the same overrides, bit for bit.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "case/models.h"

namespace tumble {

struct HeatModel {
  ConductanceModel conductance = ConductanceModel::paper;
  // The conductance law's coefficient (heat/conductance.h), times the softened-modulus factor
  // when the correction is on: per species pair [a * species + b], and per species and wall part
  // [a * wall_part_count + part] (0 on an adiabatic part).
  std::vector<double> bead_bead_conductance, bead_wall_conductance;
  std::array<bool, wall_part_count> wall_fixed{};           // at a fixed temperature (else adiabatic)
  std::array<double, wall_part_count> wall_temperature_k{}; // K on a fixed part (0 on an adiabatic one)
  std::vector<double> thermal_mass_j_k; // per species, m c (0 for a material without a heat capacity)
  double initial_temperature_k = 0;

  bool operator==(const HeatModel&) const = default;
  double thermal_mass(std::size_t species) const { return thermal_mass_j_k[species]; }
};

// A heat variant resolved: its name, its overrides as given, its model.
struct HeatVariant {
  std::string name;
  std::vector<std::string> overrides;
  HeatModel model;
};

} // namespace tumble
