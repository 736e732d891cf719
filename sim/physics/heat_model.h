#pragma once
// A thermal model of the bed, resolved once from a case (core/pair_mixing.h, heat_model_of):
// what the heat, and only the heat, depends on. The run's own model and each heat variant's
// (case/heat_variants.h) are made by that one function, and the contact loop and the heat step
// run every model through the same code (core/heat_channel.h), so that a variant's temperatures
// are those of a run of its own with the same overrides, bit for bit. It sits in the lowest
// physics library because the log records it, the run's own and each heat variant's (format 1.3,
// log/log_schema.h), and the analysis reads it there (analysis/penetration), never the case.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "physics/models.h"

namespace tumble {

struct HeatModel {
  ConductanceModel conductance_model = ConductanceModel::paper; // heat.conductance_model
  // The beads' thermal classes. With no dealt materials (the default, heat.thermal_identity =
  // "species"), a bead's class is its species: the tables below are per species, each with its
  // population's thermal material. With heat.thermal_identity = "shuffled" (issue 46), the bead
  // numbered `id` carries the thermal material dealt_material[id] (a seeded permutation of the
  // bed's thermal materials over the bead ids, each material keeping its count) and its class is
  // species * materials + that material: the tables are per class.
  std::vector<std::uint8_t> dealt_material;
  std::size_t materials = 0; // the case's materials (a class's stride), with dealt materials
  std::size_t classes = 0;   // the tables' classes: the species', or species x materials
  // The conductance law's coefficient (physics/conductance.h), times the softened-modulus factor
  // when the correction is on: per class pair [a * classes + b], and per class and wall part
  // [a * wall_part_count + part] (0 on an adiabatic part).
  std::vector<double> bead_bead_conductance, bead_wall_conductance;
  std::array<bool, wall_part_count> wall_fixed{};           // at a fixed temperature (else adiabatic)
  std::array<double, wall_part_count> wall_temperature_k{}; // K on a fixed part (0 on an adiabatic one)
  // Per class, m c: the bead's volume times its thermal material's rho c (0 for a material without
  // a heat capacity). Under its own material, the bead's mass times c.
  std::vector<double> thermal_mass_j_k;
  double initial_temperature_k = 0;

  bool operator==(const HeatModel&) const = default;
  bool dealt() const { return !dealt_material.empty(); }
  // The class of a bead of `species` numbered `id`.
  std::size_t thermal_class(std::size_t species, std::uint32_t id) const {
    return dealt() ? species * materials + dealt_material[id] : species;
  }
  double thermal_mass(std::size_t species, std::uint32_t id) const { return thermal_mass_j_k[thermal_class(species, id)]; }
};

} // namespace tumble
