#pragma once
// Contact parameters mixed once per species pair and per species-wall pair at set-up (LAMMPS
// GRANULAR's mixing, MercuryDPM's species): the inner loop reads only these tables (the heat's
// are a heat model's, physics/heat_model.h).
#include <array>
#include <vector>

#include "physics/models.h"
#include "contact/contact_law.h"

namespace tumble {

struct PairTables {
  std::size_t species = 0;
  std::vector<ContactLaw> bead_bead;          // [a * species + b]
  std::vector<ContactLaw> bead_wall;          // [a * wall_part_count + part]
  std::vector<double> radius, mass;           // per species

  const ContactLaw& pair(int a, int b) const { return bead_bead[a * species + b]; }
  const ContactLaw& wall(int a, WallPart p) const { return bead_wall[a * wall_part_count + static_cast<std::size_t>(p)]; }
};

// Made from a case by core/pair_mixing.h, once, when the run's parameters are resolved.

} // namespace tumble
