// The whole bed's observables (core/bed_observables.h).
#include "core/bed_observables.h"

#include <algorithm>
#include <cmath>

namespace tumble {

double thermal_mass(const Simulation& sim, std::size_t i, std::size_t c) {
  const BeadState& p = sim.beads();
  return sim.heat_channels()[c].model->thermal_mass(static_cast<std::size_t>(p.species[i]),
                                                    p.id[i]);
}

const std::array<double, wall_part_count>& wall_heat(const Simulation& sim, std::size_t c) {
  return sim.heat_channels()[c].wall_heat;
}

double kinetic_energy(const Simulation& sim) {
  const BeadState& p = sim.beads();
  double e = 0;
  for (std::size_t i = 0; i < p.owned; ++i)
    e += 0.5 * p.mass[i] * p.velocity[i].squaredNorm() +
         0.5 / p.inverse_inertia[i] * p.angular_velocity[i].squaredNorm();
  return sim.domain() ? sim.domain()->sum(e) : e;
}

namespace {
// A count of this rank's, summed over the ranks of a decomposed run.
std::size_t summed_over_ranks(const Simulation& sim, std::size_t mine) {
  return sim.domain()
             ? static_cast<std::size_t>(sim.domain()->sum(static_cast<std::uint64_t>(mine)))
             : mine;
}
} // namespace

std::size_t bead_count(const Simulation& sim) {
  return summed_over_ranks(sim, sim.beads().owned);
}

double highest_bead(const Simulation& sim) {
  const BeadState& p = sim.beads();
  double y = -HUGE_VAL;
  for (std::size_t i = 0; i < p.owned; ++i)
    y = std::max(y, p.position[i].y());
  return sim.domain() ? sim.domain()->max(y) : y;
}

double mean_temperature(const Simulation& sim, std::size_t c) {
  const bead_field::Channels& t = sim.beads().temperature;
  double s = 0;
  for (std::size_t i = 0; i < sim.beads().owned; ++i)
    s += t.at(i, c);
  if (sim.domain())
    s = sim.domain()->sum(s);
  const std::size_t n = bead_count(sim);
  return n ? s / static_cast<double>(n) : 0.0;
}

double bed_heat_content(const Simulation& sim, std::size_t c) {
  const HeatChannel& h = sim.heat_channels()[c];
  const bead_field::Channels& t = sim.beads().temperature;
  const double t0 = h.model->initial_temperature_k;
  double s = 0;
  for (std::size_t i = 0; i < sim.beads().owned; ++i)
    s += thermal_mass(sim, i, c) * (t.at(i, c) - t0);
  return sim.domain() ? sim.domain()->sum(s) : s;
}

std::size_t total_contacts(const Simulation& sim) {
  return summed_over_ranks(sim, sim.contact_count());
}

std::array<double, wall_part_count> total_wall_heat(const Simulation& sim, std::size_t c) {
  std::array<double, wall_part_count> q = wall_heat(sim, c);
  if (sim.domain())
    sim.domain()->sum_in_place(q.data(), static_cast<int>(q.size()));
  return q;
}

double energy_residual(const Simulation& sim, std::size_t c) {
  double given = 0;
  for (double q : total_wall_heat(sim, c))
    given += q;
  return bed_heat_content(sim, c) - given;
}

std::ptrdiff_t escaped_bead(const Simulation& sim) {
  const BeadState& p = sim.beads();
  for (std::size_t i = 0; i < p.owned; ++i)
    if (!inside_drum(sim.parameters().drum, p.position[i], 0.0))
      return static_cast<std::ptrdiff_t>(i);
  return -1;
}

std::int64_t escaped_bead_id(const Simulation& sim) {
  const std::ptrdiff_t b = escaped_bead(sim);
  const double id =
      b >= 0 ? static_cast<double>(sim.beads().id[static_cast<std::size_t>(b)]) : -1.0;
  return static_cast<std::int64_t>(sim.domain() ? sim.domain()->max(id) : id);
}

} // namespace tumble
