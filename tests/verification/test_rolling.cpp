// A sphere launched sliding on a plane: pure rolling starts at t* = v0 / (g (3.5 mu_s - 2.5 mu_r))
// with v* = v0 - mu_s g t*, then decelerates at (5/7) mu_r g until it stops, never spinning back.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/simulation.h"
#include "support/test_case.h"

using namespace tumble;
using namespace tumble::test;

TEST_CASE("a sliding sphere starts rolling at t* and decelerates at 5/7 mu_r g", "[verification][contact]") {
  const double g = 9.81, v0 = 0.5;
  for (double mu_r : {0.0, 0.01}) {
    TestCaseSpec spec;
    spec.gravity = g;
    spec.wall_static_friction = 0.3;
    spec.wall_rolling_friction = mu_r;
    spec.restitution = 0.3;
    spec.drum_diameter_m = 20.0; // the rear plate z = 0 as a plane, far from the cylinder
    spec.depth_m = 0.05;
    spec.count = 1;
    spec.rayleigh_fraction = 0.1;
    const Case c = test_case(spec);
    Simulation sim(resolve_run(c), 1);
    const double r = c.populations[0].diameter_m / 2;
    sim.place_beads({0}, {Vec3(-5.0, 0, r)});
    sim.set_gravity(Vec3(0, 0, -g));
    // Rest on the plane first (no bounce), then launch.
    for (int s = 0; s < 4000; ++s) sim.step();
    auto& p = sim.beads();
    p.velocity[0] = Vec3(v0, 0, 0);
    p.angular_velocity[0] = Vec3::Zero();
    sim.refresh();
    const double t0 = sim.time(), mu_s = 0.3;
    const double t_star = v0 / (g * (3.5 * mu_s - 2.5 * mu_r));
    const double v_star = v0 - mu_s * g * t_star;
    double t_roll = -1, v_roll = 0;
    std::vector<std::pair<double, double>> rolling; // (t, v) after rolling starts
    double min_spin = 0;
    for (int s = 0; s < 400000; ++s) {
      sim.step();
      const double v = p.velocity[0].x(), w = p.angular_velocity[0].y(); // rolling on +x: omega_y > 0
      const double slip = v - w * r;
      if (t_roll < 0 && std::abs(slip) < 1e-3 * v0) t_roll = sim.time() - t0, v_roll = v;
      if (t_roll >= 0) {
        rolling.emplace_back(sim.time() - t0, v);
        min_spin = std::min(min_spin, w);
      }
      if (t_roll >= 0 && (mu_r == 0 ? sim.time() - t0 > 2 * t_star : v < 1e-4)) break;
    }
    INFO("mu_r = " << mu_r);
    REQUIRE(t_roll > 0);
    CHECK(t_roll == Approx(t_star).epsilon(0.03));
    CHECK(v_roll == Approx(v_star).epsilon(0.02));
    if (mu_r == 0) {
      CHECK(v_star == Approx(5.0 / 7.0 * v0).epsilon(1e-12));
      CHECK(rolling.back().second == Approx(v_roll).epsilon(0.01)); // rolls on without loss
    } else {
      // Deceleration from a fit over the middle of the rolling phase.
      const auto& a = rolling[rolling.size() / 5];
      const auto& b = rolling[rolling.size() * 3 / 5];
      const double decel = (a.second - b.second) / (b.first - a.first);
      CHECK(decel == Approx(5.0 / 7.0 * mu_r * g).epsilon(0.03));
      CHECK(std::abs(p.velocity[0].x()) < 1e-3); // it stops
      CHECK(min_spin > -1e-3 * v0 / r);           // never spins backwards
    }
  }
}

TEST_CASE("rolling friction from several contacts stops a spin without reversing it", "[verification][contact]") {
  // A bead pressed by four held neighbours: four rolling torques along -omega. Limited once per
  // bead, they bring omega to rest; limited per contact, k contacts would turn omega into (1-k) omega.
  TestCaseSpec spec;
  spec.count = 5;
  spec.rolling_friction = 0.05;
  spec.static_friction = 0; // no tangential spring: rolling friction alone acts on the spin
  const Case c = test_case(spec);
  Simulation sim(resolve_run(c), 1);
  const double r = 0.0015, d = 2 * r - 2e-5, z = 0.021;
  sim.place_beads({0, 0, 0, 0, 0}, {Vec3(0, 0, z), Vec3(d, 0, z), Vec3(-d, 0, z), Vec3(0, d, z), Vec3(0, -d, z)});
  auto& p = sim.beads();
  for (std::size_t i = 1; i < 5; ++i) p.inverse_mass[i] = p.inverse_inertia[i] = 0; // held
  p.inverse_mass[0] = 0; // the centre bead may only spin
  p.angular_velocity[0] = Vec3(0, 0, 1e-3);
  sim.refresh();
  double previous = p.angular_velocity[0].z();
  for (int s = 0; s < 50; ++s) {
    sim.step();
    const double w = p.angular_velocity[0].z();
    CHECK(w >= -1e-15);          // never spins backwards
    CHECK(w <= previous + 1e-15); // never speeds up
    previous = w;
  }
  CHECK(std::abs(previous) < 1e-12); // stopped
}
