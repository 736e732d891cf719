#pragma once
// A case resolved and validated once at load (style.md): typed structs, SI units, kelvin inside.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "log/log_types.h" // LogStorage: the case's log.mode
#include "physics/models.h"
#include "common/units.h"

namespace tumble {

// The log's storage modes are the log library's (log/log_types.h): one enum, one name table.
using LogMode = LogStorage;
inline constexpr const auto& log_modes = log_storage_modes;

struct Material {
  std::string name;
  double density_kg_m3;
  double poisson_ratio;
  double shear_modulus_pa;
  double youngs_modulus_pa; // derived: E = 2 G (1 + nu) (design.md, Table 2 labels)
  // The material's real shear modulus (beds are simulated softened, ~1000x below it); the
  // softened-modulus correction of conductance uses it. Equal to shear_modulus_pa when not given.
  double real_shear_modulus_pa;
  double real_youngs_modulus_pa; // derived like E
  double thermal_conductivity_w_mk;
  double heat_capacity_j_kgk; // NaN when not given (allowed for wall-only materials)
  double rolling_friction;
  double restitution;
};

// Per material pair (Table 3 frictions; restitution and rolling friction default to the mean of
// the two materials' Table 2 values unless the interaction gives them).
struct PairProperties {
  double static_friction;
  double rolling_friction;
  double restitution;
};

struct Population {
  std::string name;
  std::size_t material;
  double diameter_m;
  std::size_t count;
  // Whose conductivity, rho c and real modulus its beads carry in the heat (a heat-only key,
  // populations.NAME.thermal_material; its own material unless given). Its mechanics stay its own.
  std::size_t thermal_material;
};

struct WallSpec {
  std::size_t material;
  WallThermal thermal;
  double temperature_k; // meaningful when thermal == fixed
};

// The case's drum: the shared geometry (common/drum_geometry.h), the packing the fill is estimated
// with, and each wall part's material and thermal condition.
struct Drum : DrumGeometry {
  double bulk_packing_fraction;
  std::array<WallSpec, wall_part_count> walls; // indexed by WallPart
};

struct TimeSettings {
  double rayleigh_fraction;
  double duration_s;
  double frame_interval_s;
};

struct SettlingSettings {
  double max_time_s;
  double kinetic_energy_per_bead_j;
  double frame_interval_s;
};

// A heat variant (sim/case/heat_variants.h): a thermal model that rides along the run's one
// trajectory, named, with its overrides in --set form (heat-only keys); `case_text` is the run's
// case with them applied and its own variants left out, resolved like any case (and refused the
// same way) before anything runs.
struct HeatVariantSpec {
  std::string name;
  std::vector<std::string> overrides;
  std::string case_text;
};

struct HeatSettings {
  bool enabled;
  ConductanceModel conductance_model;
  double initial_temperature_k;
  // Scale the contact radius used for heat from the simulated to the real modulus
  // (physics/conductance.h, softened_modulus_factor); off as in the paper.
  bool softened_modulus_correction;
  // What a wall contributes to a bead-wall contact's lambda_ij and R_ij (physics/models.h).
  WallConductivity wall_conductivity;
  WallRadius wall_radius;
  // Whose thermal properties each bead carries (physics/models.h) and the permutation's seed.
  ThermalIdentity thermal_identity;
  std::uint64_t thermal_identity_seed;
  std::vector<HeatVariantSpec> variants; // [[heat.variants]] and --variant, in that order
};

struct ContactSettings {
  bool clip_attractive_normal_force;
  CoulombLimit coulomb_limit;       // what mu_s |F_n| caps
  double neighbor_skin_m;
  std::int64_t sort_interval_steps; // re-sort the beads in cell order this often (0: never)
};

struct LogSettings {
  LogMode mode;
  double position_precision_m;
  double temperature_precision_k;
  bool write_velocities;
};

struct CheckpointSettings {
  double interval_s;      // simulated time between checkpoints; 0 = off
  double wall_interval_s; // wall-clock seconds between checkpoints; 0 = off
};

struct Case {
  std::string source_path;
  std::string name;
  std::uint64_t seed;
  double gravity_m_s2;
  TimeSettings time;
  SettlingSettings settling;
  Drum drum;
  HeatSettings heat;
  ContactSettings contact;
  LogSettings log;
  CheckpointSettings checkpoint;
  std::vector<Material> materials;
  std::vector<Population> populations;
  std::vector<PairProperties> pairs; // [a * materials.size() + b], symmetric
  std::string effective_toml;        // the case after --set overrides, as TOML text

  const PairProperties& pair(std::size_t a, std::size_t b) const {
    return pairs[a * materials.size() + b];
  }
  const Material& material_of(const Population& p) const { return materials[p.material]; }
  // The material whose thermal properties a population's beads carry (heat only).
  const Material& thermal_material_of(const Population& p) const { return materials[p.thermal_material]; }
  std::size_t bead_count() const;
};


} // namespace tumble
