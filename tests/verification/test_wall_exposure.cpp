// The beads' wall exposure (contact time, episodes and heat from the walls per bead) against
// analytic values: Hertz contact durations of a bouncing bead, a bead resting on the heated
// cylinder, and the bed's exact heat split in a small packed bed.
#include <catch2/catch.hpp>

#include <cmath>
#include <numeric>

#include "contact/contact_evaluator.h"
#include "core/bed_observables.h"
#include "core/simulation.h"
#include "support/test_case.h"

using namespace tumble;
using namespace tumble::test;

namespace {
constexpr auto cylinder = static_cast<std::size_t>(WallPart::cylinder);
constexpr auto rear = static_cast<std::size_t>(WallPart::rear);
} // namespace

TEST_CASE("wall exposure: time grows while touching, an episode starts on a new touch", "[unit][exposure]") {
  std::array<double, wall_part_count> time{};
  std::array<std::uint32_t, wall_part_count> episodes{};
  const std::uint8_t cyl = 1u << cylinder, back = 1u << rear;
  accumulate_wall_exposure(cyl, 0, 0.5, time, episodes);              // touches the cylinder
  accumulate_wall_exposure(cyl | back, cyl, 0.5, time, episodes);     // still, and the rear plate
  accumulate_wall_exposure(0, cyl | back, 0.5, time, episodes);       // leaves both
  accumulate_wall_exposure(cyl, 0, 0.5, time, episodes);              // back on the cylinder
  CHECK(time[cylinder] == 1.5);
  CHECK(time[rear] == 0.5);
  CHECK(episodes[cylinder] == 2);
  CHECK(episodes[rear] == 1);
  CHECK(time[static_cast<std::size_t>(WallPart::baffles)] == 0);
}

TEST_CASE("a bead bouncing on a heated plate: one episode per impact, each as long as Hertz's contact", "[verification][exposure]") {
  TestCaseSpec spec;
  spec.count = 1;
  spec.restitution = 1.0; // undamped: every impact at the same speed
  spec.wall_static_friction = 0;
  spec.plate_thermal = "fixed";
  spec.rayleigh_fraction = 0.01; // ~300 steps per contact
  const Case c = test_case(spec);
  Simulation sim(resolve_run(c), 1);
  const double r = 0.0015, drop = 0.02, g = 9.81;
  sim.place_beads({0}, {Vec3(0, 0, r + drop)});
  sim.set_gravity(Vec3(0, 0, -g));
  sim.set_heat(true);
  sim.refresh();
  sim.start_wall_exposure();
  std::int64_t contact_steps = 0;
  int impacts = 0;
  bool touching = false;
  while (sim.time() < 0.35) { // impacts at 0.064 s, then every 2 v/g = 0.128 s
    sim.step();
    const bool now = sim.contact_count() > 0;
    if (now && !touching) ++impacts;
    contact_steps += now;
    touching = now;
  }
  const BeadState& p = sim.beads();
  REQUIRE(impacts == 3);
  CHECK(p.wall_contact_episodes[0][rear] == 3);
  CHECK(p.wall_contact_episodes[0][cylinder] == 0);
  CHECK(p.wall_contact_time[0][rear] == Approx(static_cast<double>(contact_steps) * sim.time_step()).epsilon(1e-12));
  // Hertz, undamped: t_c = 2.87 (m*^2 / (R* E*^2 v))^(1/5) at the impact speed v = sqrt(2 g h).
  const Material& m = c.materials[c.populations[0].material];
  const Material& steel = c.materials[c.drum.walls[rear].material];
  const double e_star = effective_modulus(m.youngs_modulus_pa, m.poisson_ratio, steel.youngs_modulus_pa, steel.poisson_ratio);
  const double v = std::sqrt(2 * g * drop), mass = p.mass[0];
  const double t_c = 2.87 * std::pow(mass * mass / (r * e_star * e_star * v), 0.2);
  INFO("Hertz contact " << t_c << " s at " << v << " m/s");
  CHECK(p.wall_contact_time[0][rear] == Approx(3 * t_c).epsilon(0.02));
  // Its only heat came from the plate: the bead's own counter, the plate's, and m c (T - T0) agree.
  const double content =
      thermal_mass(sim, 0) * (p.temperature.at(0) - c.heat.initial_temperature_k);
  CHECK(content > 0);
  CHECK(p.wall_heat_received.at(0) ==
        Approx(content).epsilon(1e-9)); // T - T0: a difference of ~300 K values
  CHECK(p.wall_heat_received.at(0) == Approx(wall_heat(sim)[rear]).epsilon(1e-12));
}

TEST_CASE("a bead resting on the heated cylinder from t = 0: one episode, contact time t", "[verification][exposure]") {
  TestCaseSpec spec;
  spec.count = 1;
  spec.gravity = 9.81;
  const Case c = test_case(spec);
  Simulation sim(resolve_run(c), 1);
  const double r = 0.0015, rd = c.drum.inner_radius_m;
  sim.place_beads({0}, {Vec3(0, -rd + r, c.drum.depth_m / 2)});
  for (int s = 0; s < 20000; ++s) sim.step(); // comes to rest on the cylinder (heat off)
  sim.set_heat(true);
  sim.start_wall_exposure();
  const int steps = 5000;
  for (int s = 0; s < steps; ++s) sim.step();
  const BeadState& p = sim.beads();
  CHECK(p.wall_contact_episodes[0][cylinder] == 1); // the contact in progress at t = 0
  CHECK(p.wall_contact_time[0][cylinder] == Approx(steps * sim.time_step()).epsilon(1e-12));
  CHECK(p.wall_contact_time[0][rear] == 0);
  const double content =
      thermal_mass(sim, 0) * (p.temperature.at(0) - c.heat.initial_temperature_k);
  CHECK(content > 0);
  CHECK(p.wall_heat_received.at(0) ==
        Approx(content).epsilon(1e-9)); // T - T0 is a difference of ~300 K values
}

TEST_CASE("a small packed bed: the beads' wall heat sums to the walls', heat from beads sums to zero", "[verification][exposure]") {
  TestCaseSpec spec;
  spec.gravity = 9.81;
  spec.drum_diameter_m = 0.06;
  spec.depth_m = 0.012;
  spec.count = 300;
  spec.second_count = 150;
  spec.conductivity = 30.0;
  spec.heat_capacity = 20.0;
  spec.speed_rpm = 10; // turning: contacts begin and end
  spec.sort_interval_steps = 300; // the exposure travels with the beads when they are re-sorted
  const Case c = test_case(spec);
  Simulation sim(resolve_run(c), 2);
  sim.insert_beads();
  for (int s = 0; s < 8000; ++s) sim.step();
  sim.set_heat(true);
  sim.start_wall_exposure();
  std::size_t touching_at_start = 0;
  for (auto bits : sim.beads().wall_parts_touching)
    touching_at_start += (bits >> cylinder) & 1u;
  sim.set_drum_speed(10 * 2 * M_PI / 60);
  for (int s = 0; s < 6000; ++s) sim.step();
  const BeadState& p = sim.beads();
  const double walls = std::accumulate(wall_heat(sim).begin(), wall_heat(sim).end(), 0.0);
  double received = 0, from_beads = 0, time = 0;
  std::uint64_t episodes = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    received += p.wall_heat_received.at(i);
    // heat from beads = m c (T - T0) - heat from walls: bead-bead conduction only moves heat.
    from_beads += thermal_mass(sim, i) * (p.temperature.at(i) - c.heat.initial_temperature_k) -
                  p.wall_heat_received.at(i);
    time += p.wall_contact_time[i][cylinder];
    episodes += p.wall_contact_episodes[i][cylinder];
  }
  INFO("walls gave " << walls << " J; beads received " << received << " J; from beads " << from_beads << " J");
  CHECK(walls > 0);
  CHECK(received == Approx(walls).epsilon(1e-12));
  CHECK(std::abs(from_beads) < 1e-9 * walls);
  CHECK(episodes >= touching_at_start);
  CHECK(time > 0);
  CHECK(time <= static_cast<double>(p.size()) * 6000 * sim.time_step() * (1 + 1e-12));
}
