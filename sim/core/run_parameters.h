#pragma once
// A run's parameters, resolved once from its case (run_case and resume_run, at the run's edge):
// the bed's (BedParameters: the pair tables, the walls, the heat model and its variants, the
// species, the time step), which the simulation holds, and the run's own beside them (the
// schedule and the log's header), which the driver holds (core/run.cpp). The simulation, the
// insertion and the run's outputs read these, never the case.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "physics/models.h"
#include "common/drum_geometry.h"
#include "common/vec3.h"
#include "core/heat_variant.h"
#include "core/pair_tables.h"
#include "log/log_types.h"

namespace tumble {

struct Case;

// One species (a population of the case): what each of its beads starts with.
struct SpeciesParameters {
  double radius_m, mass_kg;
  std::size_t count; // beads of it in the bed
};

// When the run does what, in simulated seconds (0: never).
struct RunSchedule {
  double duration_s, frame_interval_s;
  double settling_max_time_s, settling_kinetic_energy_per_bead_j, settling_frame_interval_s;
  double checkpoint_interval_s, checkpoint_wall_interval_s;
  bool write_velocities;
};

// What the simulation holds: the bed, its walls, its models and its time step.
struct BedParameters {
  std::string source;    // the case file, named in messages
  std::uint64_t seed;
  double gravity_m_s2;   // its magnitude
  Vec3 gravity;          // m/s^2, along -y
  DrumGeometry drum;
  double drum_speed_rad_s;
  PairTables tables;
  bool clip_attractive_normal_force;
  bool heat_enabled;
  HeatModel heat;                        // the run's own thermal model
  std::vector<HeatVariant> heat_variants; // the models that ride along (case/heat_variants.h)
  double neighbor_skin_m;
  std::int64_t sort_interval_steps; // re-sort the beads in cell order this often (0: never)
  std::vector<SpeciesParameters> species;
  double solid_volume_m3; // of the whole bed
  double time_step_s;

  double max_diameter_m() const;
};

// The bed's parameters and the run's own: when it does what and what its log's header says.
struct RunParameters : BedParameters {
  RunSchedule schedule;
  LogHeader
      header; // the log's header as far as the case gives it (the beads' part at insertion);
              // its case_text, the case as TOML after its overrides, goes into checkpoints too
};

RunParameters resolve_run(const Case& c);

} // namespace tumble
