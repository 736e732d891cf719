#pragma once
// Populations: by default each species of the log; or named by the user with a rule,
//   NAME=COND[&COND...],  COND = FIELD OP VALUE,  OP one of < <= > >= = !=
//   FIELD: diameter, radius (lengths: 2.5mm, 0.001m), density (kg/m3), material, species
//          (a name, or names separated by |), id (a bead index, or a range A..B inclusive)
// e.g. small=diameter<2.5mm, heavy=density>1000, ca3=species=CA-3, first=id=0..999.
#include <string>
#include <vector>

#include "log/log_types.h"

namespace tumble {

// A population chosen by a rule over a log's beads (not the case's tumble::Population, which is
// what the simulator inserts; the two once shared a name, a one-definition-rule violation).
struct PopulationSelection {
  std::string name;
  std::string rule;             // as given, or "species = NAME"
  std::vector<char> member;     // per bead
  std::size_t count = 0;
};

// Parses the rules against a log's header; throws InputError naming the option. With
// `allow_empty` (several logs analysed together) a rule may select no bead of this log, and the
// default populations are the species named in `species_names` (all the logs' species).
std::vector<PopulationSelection> select_populations(const std::vector<std::string>& rules, const LogHeader& header,
                                           const std::string& log_path, bool allow_empty = false,
                                           const std::vector<std::string>& species_names = {});

// Whether the populations partition the bed (each bead in exactly one).
bool is_partition(const std::vector<PopulationSelection>& pops, std::size_t beads);

} // namespace tumble
