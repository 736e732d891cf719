#pragma once
// Every name in a tumble log, defined once. The layout is H5MD 1.1
// (https://nongnu.org/h5md/h5md.html) with the DEM fields beside the standard ones:
//
//   /h5md                      version = [1, 1]; author/name; creator/{name, version}
//   /particles/beads/          the run, t >= 0 (t = 0: rotation and heating start)
//       box                    dimension = 3, boundary = none (the drum is not periodic)
//       position/{step,time,value}      value float32 [frames][N][3], m
//       temperature/{step,time,value}   value float32 [frames][N], K
//       velocity/..., angular_velocity/...   optional, float32 [frames][N][3]
//       wall_contact_time/...      float32 [frames][N][walls], s in contact with each wall part
//       wall_contact_episodes/...  uint32 [frames][N][walls], separate contacts with each part
//       wall_heat_received/...     float32 [frames][N], J the bead got from the walls
//           (the three since t = 0; format 1.1, absent in 1.0 logs)
//       radius                 float64 [N], m (time-independent)
//       species                int32 [N], index into /parameters/tumble/species_names
//   /particles/settling/position/...   the settling, time since insertion
//   /observables/<name>/{step,time,value}   drum_angle (rad), kinetic_energy (J),
//       mean_temperature (K), wall_heat ([frames][walls], J given to the bed since t = 0),
//       contacts, energy_residual (J)
//   /parameters/tumble         format_version, program_version, command_line, case_text, ...
//       heat_variant_names     the heat variants in order (format 1.2), each a group
//       heat_variants/<name>/  overrides [strings], case_text, case_values (its own case);
//                              conductance_model, initial_temperature_k, wall_temperature_k,
//                              wall_heat_precision_j
//       heat_model/            the run's thermal model as resolved (format 1.3), and one in each
//                              heat variant's group: attributes conductance_model, classes,
//                              materials, initial_temperature_k; bead_bead_conductance
//                              [classes^2], bead_wall_conductance [classes][wall parts],
//                              thermal_mass_j_k [classes], wall_fixed int32 [wall parts],
//                              wall_temperature_k [wall parts], dealt_material uint8 [N] (with
//                              dealt thermal materials: materials > 0)
//   A heat variant's per-bead series (temperature, wall_heat_received) and observables
//   (mean_temperature, wall_heat, energy_residual) are the run's own names with "@<name>".
//
// step and time of every element in a particles group or in observables are hard links to
// the ones of position (or drum_angle): one copy on disk, and a frame exists once they grow.
#include <array>
#include <string>

#include "log/log_types.h"

namespace tumble::log_schema {

inline constexpr int format_version = 1;
// Minor versions add fields a reader of the same major version may ignore: 1 = wall exposure,
// 2 = heat variants, 3 = the thermal models as resolved (heat_model). A log without the attribute
// is 1.0. A log copied from one without heat models stays 1.2 (log/log_writer.cpp).
inline constexpr int format_minor_version = 3;
inline constexpr int heat_model_minor_version = 3;

inline constexpr const char* h5md = "/h5md";
inline constexpr const char* particles = "/particles";
inline constexpr const char* run_group = "beads";
inline constexpr const char* settling_group = "settling";
inline constexpr const char* observables = "/observables";
inline constexpr const char* parameters = "/parameters";
inline constexpr const char* tumble = "/parameters/tumble";

inline constexpr const char* position = "position";
inline constexpr const char* temperature = "temperature";
inline constexpr const char* velocity = "velocity";
inline constexpr const char* angular_velocity = "angular_velocity";
inline constexpr const char* wall_contact_time = "wall_contact_time";
inline constexpr const char* wall_contact_episodes = "wall_contact_episodes";
inline constexpr const char* wall_heat_received = "wall_heat_received";
inline constexpr const char* radius = "radius";
inline constexpr const char* species = "species";
inline constexpr const char* box = "box";
inline constexpr const char* step = "step";
inline constexpr const char* time = "time";
inline constexpr const char* value = "value";

inline constexpr const char* drum_angle = "drum_angle";
inline constexpr const char* kinetic_energy = "kinetic_energy";
inline constexpr const char* mean_temperature = "mean_temperature";
inline constexpr const char* wall_heat = "wall_heat";
inline constexpr const char* contacts = "contacts";
inline constexpr const char* energy_residual = "energy_residual";

// /parameters/tumble attributes and datasets.
inline constexpr const char* attr_format_version = "format_version";
inline constexpr const char* attr_format_minor_version = "format_minor_version";
inline constexpr const char* attr_wall_contact_time_precision = "wall_contact_time_precision_s";
inline constexpr const char* attr_wall_heat_precision = "wall_heat_precision_j";
inline constexpr const char* attr_program_version = "program_version";
inline constexpr const char* attr_command_line = "command_line";
inline constexpr const char* attr_case_name = "case_name";
inline constexpr const char* attr_log_mode = "log_mode";
inline constexpr const char* attr_position_precision = "position_precision_m";
inline constexpr const char* attr_temperature_precision = "temperature_precision_k";
inline constexpr const char* attr_normal_force = "normal_force_model";
inline constexpr const char* attr_conductance = "conductance_model";
inline constexpr const char* attr_finished = "finished";
inline constexpr const char* attr_run_id = "run_id"; // optional: the run's identity, in its checkpoints too
inline constexpr const char* case_text = "case_text";
inline constexpr const char* case_values = "case_values";
inline constexpr const char* species_names = "species_names";
inline constexpr const char* species_population = "species_population";
inline constexpr const char* species_material = "species_material";
inline constexpr const char* species_density = "species_density_kg_m3";
inline constexpr const char* wall_names = "wall_names";
inline constexpr const char* drum = "drum";  // group with the drum's geometry as attributes
inline constexpr const char* drum_radius = "inner_radius_m";
inline constexpr const char* drum_depth = "depth_m";
inline constexpr const char* drum_speed = "speed_rad_s";
inline constexpr const char* baffle_count = "baffle_count";
inline constexpr const char* baffle_height = "baffle_height_m";
inline constexpr const char* baffle_thickness = "baffle_thickness_m";
inline constexpr const char* initial_temperature = "initial_temperature_k";
inline constexpr const char* wall_temperature = "wall_temperature_k";
inline constexpr const char* heat_variant_names = "heat_variant_names";
inline constexpr const char* heat_variants = "heat_variants";
inline constexpr const char* overrides = "overrides";
inline constexpr const char* heat_model = "heat_model";
inline constexpr const char* attr_classes = "classes";
inline constexpr const char* attr_materials = "materials";
inline constexpr const char* bead_bead_conductance = "bead_bead_conductance";
inline constexpr const char* bead_wall_conductance = "bead_wall_conductance";
inline constexpr const char* thermal_mass = "thermal_mass_j_k";
inline constexpr const char* wall_fixed = "wall_fixed";
inline constexpr const char* dealt_material = "dealt_material";
// A heat variant's own series and observables (log_types.h, variant_name).
inline constexpr std::array<const char*, 2> variant_bead_series{temperature, wall_heat_received};

// The header's plain attributes, each with the LogHeader (or DrumGeometry) field it holds: the
// writer and the reader both walk these tables, so the mapping is said once. (The format versions,
// the storage mode, the precisions of the exposure fields and the datasets have their own rules.)
template <class Owner, class T> struct AttributeField {
  const char* name;
  T Owner::*field;
};
inline constexpr std::array<AttributeField<LogHeader, std::string>, 5> header_strings{{
    {attr_program_version, &LogHeader::program_version},
    {attr_command_line, &LogHeader::command_line},
    {attr_case_name, &LogHeader::case_name},
    {attr_normal_force, &LogHeader::normal_force_model},
    {attr_conductance, &LogHeader::conductance_model},
}};
inline constexpr std::array<AttributeField<LogHeader, double>, 4> header_numbers{{
    {attr_position_precision, &LogHeader::position_precision_m},
    {attr_temperature_precision, &LogHeader::temperature_precision_k},
    {initial_temperature, &LogHeader::initial_temperature_k},
    {wall_temperature, &LogHeader::wall_temperature_k},
}};
inline constexpr std::array<AttributeField<DrumGeometry, double>, 5> drum_numbers{{
    {drum_radius, &DrumGeometry::inner_radius_m},
    {drum_depth, &DrumGeometry::depth_m},
    {drum_speed, &DrumGeometry::speed_rad_s},
    {baffle_height, &DrumGeometry::baffle_height_m},
    {baffle_thickness, &DrumGeometry::baffle_thickness_m},
}};

} // namespace tumble::log_schema
