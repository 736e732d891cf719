#pragma once
// The whole bed's observables, read from a simulation's public state (its bead store, its heat
// channels, its link): functions of the state, not members of the simulation (HOOMD's
// ThermodynamicQuantities compute beside its system). With a DomainLink attached each is a
// collective call (every rank calls it, in the same order), summed over the ranks' owned beads.
// The heat's are in heat channel c (0: the run's own; core/heat_channel.h).
#include <array>
#include <cstddef>
#include <cstdint>

#include "core/simulation.h"

namespace tumble {

// m c of the bead at index i (in beads()) in heat channel c's model, J/K. Not collective.
double thermal_mass(const Simulation& sim, std::size_t i, std::size_t c = 0);
// J each wall part gave this rank's beads since t = 0, in heat channel c. Not collective.
const std::array<double, wall_part_count>& wall_heat(const Simulation& sim, std::size_t c = 0);

double kinetic_energy(const Simulation& sim);                      // translational + rotational, J
double mean_temperature(const Simulation& sim, std::size_t c = 0); // K
double bed_heat_content(const Simulation& sim, std::size_t c = 0); // sum m c (T - T0), J
// design.md, Heat: sum m c (T - T0) over the beads minus the heat the walls gave, J.
double energy_residual(const Simulation& sim, std::size_t c = 0);
std::size_t bead_count(const Simulation& sim); // every bead of the bed
double highest_bead(const Simulation& sim);    // the largest y of a bead centre, m
std::size_t total_contacts(const Simulation& sim);
std::array<double, wall_part_count> total_wall_heat(const Simulation& sim, std::size_t c = 0);

// The index (in beads(); its log number is beads().id of it) of a bead of this rank whose
// centre has left the drum, or -1. Not collective.
std::ptrdiff_t escaped_bead(const Simulation& sim);
// The log number of a bead (of any rank) whose centre has left the drum, or -1.
std::int64_t escaped_bead_id(const Simulation& sim);

} // namespace tumble
