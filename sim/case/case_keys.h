#pragma once
// Every key of a case file, declared once (issue 47, item 2): its place, its type, its unit, its
// bounds, its default, whether it touches only the heat, and one line of doc. The loader reads
// each key through its record (case/case_loader.cpp), `--set` and `--variant` find their keys here,
// the heat-variant rule is the records' heat_only flag, and `tumble-sim --case-keys` prints the
// table that docs/case-keys.md is (a test regenerates it). No key's name is written anywhere else
// in sim/. The model tables a choice key takes its values from are physics/models.h's.
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/drum_geometry.h" // max_baffles

namespace tumble {

// What a key holds. A section is a table (`time`), a table of named tables (`materials.NAME`,
// `walls.PART`), or an array of tables (`populations[i]`); the rest are values.
enum class KeyType {
  table,
  named_tables,
  table_array,
  number,
  integer,
  text,
  boolean,
  choice,
  material,
  materials_pair,
  strings
};

// How a value is checked, each with its message (the bounds lo, hi in the record):
//   positive         > 0 (and <= hi when hi is finite)   "must be positive (got v)"
//   non_negative     >= 0 (and <= hi when hi is finite)  "must not be negative (got v)"
//   within           lo <= v <= hi                        "must lie in lo..hi unit (got v)"
//   open_range       lo < v < hi                          "must lie in (lo, hi) (got v)"
//   half_open_range  lo < v <= hi                         "must lie in (lo, hi] (got v)"
//   celsius          above absolute zero, at most hi C    (the value is stored in kelvin)
//   power_of_ten     positive, a power of ten in lo..hi
//   whole_range      an integer in lo..hi                 "must be in lo..hi (got n)"
enum class KeyCheck {
  none,
  positive,
  non_negative,
  within,
  open_range,
  half_open_range,
  celsius,
  power_of_ten,
  whole_range
};

struct CaseKey {
  const CaseKey* parent; // the section it is in (nullptr: the file's top level)
  std::string_view name;
  KeyType type;
  std::string_view unit;
  KeyCheck check;
  double lo, hi;
  // Absent: the default_value when it is a number (NaN: none), else what default_text says
  // ("" = required; a choice's or a boolean's default by its name; or how it is derived).
  double default_value;
  std::string_view default_text;
  bool heat_only; // may be set by a heat variant (it touches the heat and nothing else)
  std::string_view doc;

  bool required() const { return default_text.empty(); }
  bool has_default_value() const { return !std::isnan(default_value); }
};

// The longest a run may be (116 days of drum time): beyond it a value is a typo.
inline constexpr double max_case_time_s = 1e7;

namespace case_keys {
inline constexpr double no_value = std::numeric_limits<double>::quiet_NaN();
inline constexpr double inf = std::numeric_limits<double>::infinity();
using enum KeyType;
using enum KeyCheck;

// X(id, parent, name, type, unit, check, lo, hi, default value, default text, heat only, doc)
// clang-format off
#define TUMBLE_CASE_KEYS(X) \
  X(case_, nullptr, "case", table, "", none, 0, 0, no_value, "", false, "the case's name, seed and gravity") \
  X(case_name, &case_, "name", text, "", none, 0, 0, no_value, "", false, "the case's name, in the log, its tables and the file names it suggests") \
  X(case_seed, &case_, "seed", integer, "", whole_range, 0, 9e18, 1, "1", false, "the seed of the beads' insertion") \
  X(case_gravity, &case_, "gravity_m_s2", number, "m/s2", non_negative, 0, 1000, 9.81, "9.81", false, "gravity, along -y") \
  X(time, nullptr, "time", table, "", none, 0, 0, no_value, "", false, "the run's time step and schedule") \
  X(time_rayleigh_fraction, &time, "rayleigh_fraction", number, "", half_open_range, 0, 1, 0.4, "0.4", false, "the time step as a fraction of the smallest Rayleigh time") \
  X(time_duration, &time, "duration_s", number, "s", non_negative, 0, max_case_time_s, no_value, "", false, "the rotation's simulated time after settling") \
  X(time_frame_interval, &time, "frame_interval_s", number, "s", positive, 0, max_case_time_s, 0.1, "0.1", false, "the simulated time between the log's frames") \
  X(settling, nullptr, "settling", table, "", none, 0, 0, no_value, "(optional)", false, "the still drum's settling of the inserted beads") \
  X(settling_max_time, &settling, "max_time_s", number, "s", positive, 0, max_case_time_s, 3.0, "3", false, "the longest the beads may settle") \
  X(settling_kinetic_energy, &settling, "kinetic_energy_per_bead_j", number, "J", positive, 0, inf, 1e-9, "1e-09", false, "settled once the mean kinetic energy per bead is below this") \
  X(settling_frame_interval, &settling, "frame_interval_s", number, "s", positive, 0, max_case_time_s, 0.1, "0.1", false, "the time between the settling's frames") \
  X(materials, nullptr, "materials", named_tables, "", none, 0, 0, no_value, "", false, "the materials by name (the paper's Table 2); E is derived from G and nu") \
  X(material_density, &materials, "density_kg_m3", number, "kg/m3", within, 1, 1e5, no_value, "", false, "density") \
  X(material_poisson_ratio, &materials, "poisson_ratio", number, "", open_range, 0, 0.5, no_value, "", false, "Poisson's ratio") \
  X(material_shear_modulus, &materials, "shear_modulus_pa", number, "Pa", within, 1e4, 1e13, no_value, "", false, "the shear modulus as simulated") \
  X(material_real_shear_modulus, &materials, "real_shear_modulus_pa", number, "Pa", within, 1e4, 1e13, no_value, "the simulated one", true, "the real shear modulus, for heat.softened_modulus_correction") \
  X(material_thermal_conductivity, &materials, "thermal_conductivity_w_mk", number, "W/m K", within, 1e-3, 1e4, no_value, "", true, "thermal conductivity") \
  X(material_heat_capacity, &materials, "heat_capacity_j_kgk", number, "J/kg K", within, 10, 1e5, no_value, "(needed by a bead material when heat is on)", true, "specific heat capacity") \
  X(material_rolling_friction, &materials, "rolling_friction", number, "", non_negative, 0, 10, no_value, "", false, "rolling friction (a pair's default is the two materials' mean)") \
  X(material_restitution, &materials, "restitution", number, "", half_open_range, 0, 1, no_value, "", false, "restitution (a pair's default is the two materials' mean)") \
  X(populations, nullptr, "populations", table_array, "", none, 0, 0, no_value, "", false, "the bed's populations (the paper's Table 1)") \
  X(population_name, &populations, "name", text, "", none, 0, 0, no_value, "", false, "the population's name (species names in the log, CSV columns)") \
  X(population_material, &populations, "material", material, "", none, 0, 0, no_value, "", false, "its material") \
  X(population_diameter, &populations, "diameter_m", number, "m", positive, 0, 1, no_value, "", false, "the beads' diameter") \
  X(population_count, &populations, "count", integer, "", whole_range, 1, 1e8, no_value, "", false, "the number of beads") \
  X(population_thermal_material, &populations, "thermal_material", material, "", none, 0, 0, no_value, "its material", true, "the material whose thermal properties its beads carry (the counterfactual)") \
  X(drum, nullptr, "drum", table, "", none, 0, 0, no_value, "", false, "the drum's size, speed and baffles") \
  X(drum_inner_diameter, &drum, "inner_diameter_m", number, "m", positive, 0, 100, no_value, "", false, "the cylinder's inner diameter") \
  X(drum_depth, &drum, "depth_m", number, "m", positive, 0, 100, no_value, "", false, "the slice's depth, plate to plate") \
  X(drum_speed, &drum, "speed_rpm", number, "rpm", non_negative, 0, 1e4, no_value, "", false, "the rotation speed, about +z") \
  X(drum_baffle_count, &drum, "baffle_count", integer, "", whole_range, 0, max_baffles, no_value, "", false, "straight baffles on the cylinder, evenly spaced") \
  X(drum_baffle_height, &drum, "baffle_height_m", number, "m", non_negative, 0, 100, 0.0, "0", false, "each baffle's height from the cylinder (positive with baffles)") \
  X(drum_baffle_thickness, &drum, "baffle_thickness_m", number, "m", non_negative, 0, 100, 0.002, "0.002", false, "each baffle's thickness") \
  X(drum_bulk_packing, &drum, "bulk_packing_fraction", number, "", half_open_range, 0, 0.74, 0.6, "0.6", false, "the packing the fill fraction is reckoned at") \
  X(walls, nullptr, "walls", named_tables, "", none, 0, 0, no_value, "", false, "each wall part (cylinder, baffles, front, rear): its material and thermal role") \
  X(wall_material, &walls, "material", material, "", none, 0, 0, no_value, "", false, "its material") \
  X(wall_thermal, &walls, "thermal", choice, "", none, 0, 0, no_value, "", true, "its thermal role") \
  X(wall_temperature, &walls, "temperature_c", number, "C", celsius, 0, 3000, no_value, "(needed by a fixed wall)", true, "its temperature, held") \
  X(heat, nullptr, "heat", table, "", none, 0, 0, no_value, "", false, "the heat: the conductance law, the beads' start, the counterfactual identities") \
  X(heat_enabled, &heat, "enabled", boolean, "", none, 0, 0, no_value, "true", false, "whether heat is conducted at all") \
  X(heat_conductance_model, &heat, "conductance_model", choice, "", none, 0, 0, no_value, "paper", true, "the contact conductance law") \
  X(heat_initial_temperature, &heat, "initial_temperature_c", number, "C", celsius, 0, 3000, no_value, "", true, "every bead's temperature at t = 0") \
  X(heat_softened_modulus, &heat, "softened_modulus_correction", boolean, "", none, 0, 0, no_value, "false", true, "scale each contact's conductance to the real moduli, (E*_sim / E*_real)^(1/3)") \
  X(heat_wall_conductivity, &heat, "wall_conductivity", choice, "", none, 0, 0, no_value, "harmonic", true, "a bead-wall contact's lambda_ij") \
  X(heat_wall_radius, &heat, "wall_radius", choice, "", none, 0, 0, no_value, "plane", true, "a bead-wall contact's R_j") \
  X(heat_thermal_identity, &heat, "thermal_identity", choice, "", none, 0, 0, no_value, "species", true, "whose thermal properties a bead carries") \
  X(heat_thermal_identity_seed, &heat, "thermal_identity_seed", integer, "", whole_range, 0, 9e18, 1, "1", true, "the seed of the shuffled identities' permutation") \
  X(heat_variants, &heat, "variants", table_array, "", none, 0, 0, no_value, "(none)", false, "thermal models riding on the run's trajectory (heat-only keys)") \
  X(heat_variant_name, &heat_variants, "name", text, "", none, 0, 0, no_value, "", false, "the variant's name (log series NAME@variant, CSV columns)") \
  X(heat_variant_set, &heat_variants, "set", strings, "", none, 0, 0, no_value, "", false, "its overrides, \"KEY=VALUE\", heat-only keys") \
  X(contact, nullptr, "contact", table, "", none, 0, 0, no_value, "(optional)", false, "the contact model's options and the neighbour list") \
  X(contact_clip, &contact, "clip_attractive_normal_force", boolean, "", none, 0, 0, no_value, "false", false, "clip the damped normal force at zero (no attraction)") \
  X(contact_coulomb_limit, &contact, "coulomb_limit", choice, "", none, 0, 0, no_value, "total", false, "what Coulomb's limit caps") \
  X(contact_neighbor_skin, &contact, "neighbor_skin_m", number, "m", positive, 0, inf, no_value, "0.2 x the smallest diameter", false, "the neighbour list's skin, at most the largest diameter") \
  X(contact_sort_interval, &contact, "sort_interval_steps", integer, "", whole_range, 0, 1e9, 1000, "1000", false, "re-sort the beads in cell order every this many steps (0: never)") \
  X(log, nullptr, "log", table, "", none, 0, 0, no_value, "(optional)", false, "how the log stores its frames") \
  X(log_mode, &log, "mode", choice, "", none, 0, 0, no_value, "quantized", false, "the frames' storage") \
  X(log_position_precision, &log, "position_precision_m", number, "m", power_of_ten, 1e-9, 0.1, 1e-6, "1e-06", false, "quantized positions' precision") \
  X(log_temperature_precision, &log, "temperature_precision_k", number, "K", power_of_ten, 1e-9, 0.1, 1e-3, "0.001", false, "quantized temperatures' precision") \
  X(log_write_velocities, &log, "write_velocities", boolean, "", none, 0, 0, no_value, "false", false, "log velocities and angular velocities too") \
  X(checkpoint, nullptr, "checkpoint", table, "", none, 0, 0, no_value, "(optional)", false, "the checkpoints a run can be resumed from") \
  X(checkpoint_interval, &checkpoint, "interval_s", number, "s", non_negative, 0, max_case_time_s, 1.0, "1", false, "simulated time between checkpoints (0: off)") \
  X(checkpoint_wall_interval, &checkpoint, "wall_interval_s", number, "s", non_negative, 0, max_case_time_s, 600.0, "600", false, "wall-clock time between checkpoints (0: off)") \
  X(interactions, nullptr, "interactions", table_array, "", none, 0, 0, no_value, "", false, "each material pair that can meet (the paper's Table 3)") \
  X(interaction_materials, &interactions, "materials", materials_pair, "", none, 0, 0, no_value, "", false, "the pair's two materials") \
  X(interaction_static_friction, &interactions, "static_friction", number, "", non_negative, 0, inf, no_value, "", false, "static friction") \
  X(interaction_rolling_friction, &interactions, "rolling_friction", number, "", non_negative, 0, inf, no_value, "the two materials' mean", false, "rolling friction") \
  X(interaction_restitution, &interactions, "restitution", number, "", half_open_range, 0, 1, no_value, "the two materials' mean", false, "restitution")
// clang-format on

#define TUMBLE_DECLARE_CASE_KEY(id, parent, name, type, unit, check, lo, hi, value, text,          \
                                heat_only, doc)                                                    \
  inline constexpr CaseKey id{parent, name, type, unit, check, lo, hi, value, text, heat_only, doc};
TUMBLE_CASE_KEYS(TUMBLE_DECLARE_CASE_KEY)
#undef TUMBLE_DECLARE_CASE_KEY

#define TUMBLE_LIST_CASE_KEY(id, ...) &id,
inline constexpr std::array all{TUMBLE_CASE_KEYS(TUMBLE_LIST_CASE_KEY)};
#undef TUMBLE_LIST_CASE_KEY
} // namespace case_keys

// A key's place as the docs write it: "time.duration_s", "materials.NAME.density_kg_m3",
// "populations[].count", "walls.PART.thermal", "heat.variants[].set".
std::string key_pattern(const CaseKey& k);

// The key a dotted --set path names ("heat.wall_radius", "materials.CA.thermal_conductivity_w_mk",
// "populations.large.count", "populations.0.count", "walls.cylinder.temperature_c"), or nullptr.
const CaseKey* find_case_key(const std::string& dotted);

// The choice key's values and their docs (physics/models.h's tables), "a | b | c".
std::string choices_of(const CaseKey& k);

// The keys a case file left out and the defaults they took, "time.frame_interval_s = 0.1", one
// per instance of their section (each material, population, wall part), from the case's own text
// (`tumble-sim --check` lists them). A wall part with none of its own, such as a drum's absent
// baffles, has none listed.
std::vector<std::string> defaults_taken(const std::string& toml_text);

// The whole table as markdown (docs/case-keys.md, `tumble-sim --case-keys`).
std::string case_keys_markdown();

} // namespace tumble
