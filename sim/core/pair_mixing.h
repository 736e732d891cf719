#pragma once
// The case's materials and interactions mixed once into the pair tables (core/pair_tables.h), when
// a run's parameters are resolved (core/run_parameters.cpp), and the softened-modulus factors
// `tumble-sim --check` shows.
#include <ostream>

#include "case/case.h"
#include "core/heat_variant.h"
#include "core/pair_tables.h"

namespace tumble {

PairTables make_pair_tables(const Case& c);
// The case's heat model (physics/heat_model.h): its conductance law mixed per species pair and
// species-wall pair, its walls' thermal roles, each species' m c, its initial temperature.
HeatModel heat_model_of(const Case& c);
// The bed's thermal materials dealt to its bead ids (heat.thermal_identity = "shuffled"): element id
// the material index bead id carries in the heat; each material keeps its bead count.
std::vector<std::uint8_t> dealt_thermal_materials(const Case& c);

// `tumble-sim --check`: c per species pair and species-wall pair, and whether the case applies it.
void print_softened_modulus_factors(std::ostream& out, const Case& c);

} // namespace tumble
