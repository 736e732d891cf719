#pragma once
// Contact parameters mixed once per species pair and per species-wall pair at set-up (LAMMPS
// GRANULAR's mixing, MercuryDPM's species): the inner loop reads only these tables.
#include <array>
#include <ostream>
#include <vector>

#include "case/case.h"
#include "contact/contact_law.h"
#include "walls/drum_walls.h"

namespace tumble {

struct PairTables {
  std::size_t species = 0;
  std::vector<ContactLaw> bead_bead;          // [a * species + b]
  std::vector<double> bead_bead_conductance;  // coefficient of the case's conductance law
                                              // (times the softened-modulus factor when it is on)
  std::vector<ContactLaw> bead_wall;          // [a * wall_part_count + part]
  std::vector<double> bead_wall_conductance;
  std::vector<double> radius, mass;           // per species

  const ContactLaw& pair(int a, int b) const { return bead_bead[a * species + b]; }
  const ContactLaw& wall(int a, WallPart p) const { return bead_wall[a * wall_part_count + static_cast<std::size_t>(p)]; }
};

PairTables make_pair_tables(const Case& c);

// The softened-modulus factor c (heat/conductance.h) of one bead-bead or bead-wall material pair.
double softened_modulus_factor(const Material& a, const Material& b);
// `tumble-sim --check`: c per species pair and species-wall pair, and whether the case applies it.
void print_softened_modulus_factors(std::ostream& out, const Case& c);

} // namespace tumble
