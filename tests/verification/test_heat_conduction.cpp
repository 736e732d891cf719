// Contact heat conduction (paper eqs. 3-5) against analytic solutions.
#include <catch2/catch.hpp>

#include <cmath>

#include "case/case_loader.h"
#include "core/bed_observables.h"
#include "core/pair_mixing.h"
#include "core/simulation.h"
#include "physics/conductance.h"
#include "support/paths.h"
#include "support/test_case.h"

using namespace tumble;
using namespace tumble::test;

TEST_CASE("two beads at a fixed overlap: the temperature difference decays at the analytic rate", "[verification][heat]") {
  for (const char* model : {"paper", "edem", "liggghts"}) {
    TestCaseSpec spec;
    spec.conductance = model;
    spec.count = 1;
    spec.second_count = 1; // a 3 mm and a 2 mm bead
    const Case c = test_case(spec);
    Simulation sim(resolve_run(c), 1);
    const double r1 = 0.0015, r2 = 0.001, overlap = 4e-5, z = 0.02;
    sim.place_beads({0, 1}, {Vec3(0, 0, z), Vec3(r1 + r2 - overlap, 0, z)});
    auto& p = sim.beads();
    for (std::size_t i = 0; i < 2; ++i) p.inverse_mass[i] = p.inverse_inertia[i] = 0; // held in place
    p.temperature.at(0) = 330.0;
    p.temperature.at(1) = 290.0;
    sim.set_heat(true);
    sim.refresh();
    const double lambda = 0.36;
    double k = 0;
    if (std::string(model) == "paper") k = 2 * lambda * std::sqrt(2 * r1 * r2 / (r1 + r2) * overlap);
    if (std::string(model) == "edem") k = 2 * lambda * std::sqrt(r1 * r2 / (r1 + r2) * overlap);
    if (std::string(model) == "liggghts") {
      const double d = r1 + r2 - overlap, x = (d * d + r1 * r1 - r2 * r2) / (2 * d);
      k = 2 * lambda * std::sqrt(M_PI * (r1 * r1 - x * x));
    }
    const double rate = k * (1 / thermal_mass(sim, 0) + 1 / thermal_mass(sim, 1));
    const double heat0 =
        thermal_mass(sim, 0) * p.temperature.at(0) + thermal_mass(sim, 1) * p.temperature.at(1);
    const int steps = static_cast<int>(1.5 / (rate * sim.time_step())); // 1.5 decay times
    for (int s = 0; s < steps; ++s) sim.step();
    const double t = sim.time();
    INFO(model << ": K = " << k << " W/K, decay time " << 1 / rate << " s");
    CHECK((p.temperature.at(0) - p.temperature.at(1)) / 40.0 ==
          Approx(std::exp(-rate * t)).epsilon(1e-3));
    const double heat1 =
        thermal_mass(sim, 0) * p.temperature.at(0) + thermal_mass(sim, 1) * p.temperature.at(1);
    CHECK(std::abs(heat1 - heat0) / heat0 < 1e-13); // the mean is conserved (to round-off)
  }
}

TEST_CASE("a bead resting on a heated wall follows the analytic curve for its resting overlap", "[verification][heat]") {
  TestCaseSpec spec;
  spec.count = 1;
  spec.gravity = 9.81;
  spec.plate_thermal = "fixed";
  spec.conductivity = 36.0;  // fast heating, so the test covers three time constants
  spec.heat_capacity = 10.0;
  spec.drum_diameter_m = 0.3;
  spec.restitution = 0.3;
  const Case c = test_case(spec);
  Simulation sim(resolve_run(c), 1);
  const double r = 0.0015;
  sim.place_beads({0}, {Vec3(0, 0, r)});
  sim.set_gravity(Vec3(0, 0, -9.81));
  sim.refresh();
  for (int s = 0; s < 20000; ++s) sim.step(); // come to rest on the rear plate (heat off)
  auto& p = sim.beads();
  const double weight = p.mass[0] * 9.81;
  const double overlap =
      std::pow(weight / sim.parameters().tables.wall(0, WallPart::rear).hertz, 2.0 / 3.0); // Hertz
  CHECK(r - p.position[0].z() == Approx(overlap).epsilon(1e-3));
  const double lambda = harmonic_mean(36.0, 15.0);
  const double k = 2 * lambda * std::sqrt(2 * r * overlap); // paper eq. 3, R_ij = 2R on a wall
  const double tau = thermal_mass(sim, 0) / k, t_wall = 323.15, t0 = 298.15;
  sim.set_heat(true);
  sim.restore(restarted(sim.counters(), 0, sim.step_count(),
                        sim.drum_angle())); // t = 0 (heat was off: no wall heat yet)
  double worst = 0;
  while (sim.time() < 3 * tau) {
    sim.step();
    const double expected = t_wall - (t_wall - t0) * std::exp(-sim.time() / tau);
    worst = std::max(worst, std::abs(p.temperature.at(0) - expected) / (t_wall - t0));
  }
  INFO("tau = " << tau << " s, resting overlap " << overlap << " m");
  CHECK(worst < 2e-3);
  CHECK(wall_heat(sim)[static_cast<int>(WallPart::rear)] ==
        Approx(thermal_mass(sim, 0) * (p.temperature.at(0) - t0)).epsilon(1e-9));
}

TEST_CASE("a small packed bed between a hot and adiabatic walls: exact balance, maximum principle", "[verification][heat]") {
  double previous_heat = -1;
  for (const char* model : {"paper", "edem", "liggghts"}) {
    TestCaseSpec spec;
    spec.conductance = model;
    spec.gravity = 9.81;
    spec.drum_diameter_m = 0.06;
    spec.depth_m = 0.012;
    spec.count = 300;
    spec.second_count = 150;
    spec.conductivity = 30.0;
    spec.heat_capacity = 20.0;
    const Case c = test_case(spec);
    Simulation sim(resolve_run(c), 2);
    sim.insert_beads();
    for (int s = 0; s < 8000; ++s) sim.step();
    sim.set_heat(true);
    double worst_residual = 0;
    for (int s = 0; s < 6000; ++s) {
      sim.step();
      if (s % 500 == 499) {
        double given = 0;
        for (double q : wall_heat(sim))
          given += q;
        worst_residual = std::max(worst_residual, std::abs(energy_residual(sim)) / given);
      }
    }
    const std::vector<double> t = sim.beads().temperature.channel(0);
    const double lo = *std::min_element(t.begin(), t.end()), hi = *std::max_element(t.begin(), t.end());
    double given = 0;
    for (double q : wall_heat(sim))
      given += q;
    INFO(model << ": heat given " << given << " J, residual " << worst_residual << ", T in [" << lo << ", " << hi << "]");
    CHECK(given > 0);
    CHECK(worst_residual < 1e-9);
    CHECK(lo >= 298.15 - 1e-9);
    CHECK(hi <= 323.15 + 1e-9);
    CHECK(hi > 298.2);  // heat did flow in
    CHECK(wall_heat(sim)[static_cast<int>(WallPart::front)] == 0); // adiabatic plates
    CHECK(given != previous_heat); // the models differ: the selection takes effect
    previous_heat = given;
  }
}

TEST_CASE("the softened-modulus correction scales conductance by (E*_sim / E*_real)^(1/3)", "[verification][heat]") {
  // Two equal beads at a fixed overlap: each explicit step multiplies T_0 - T_1 by (1 - a dt), a
  // proportional to K, so the corrected and uncorrected runs' a differ by exactly c
  // (E*_real = 1000 E*_sim gives c = 0.1).
  auto decay_rate = [](bool corrected) {
    TestCaseSpec spec;
    spec.count = 2;
    spec.real_shear_modulus_pa = 1.0e9;
    spec.softened_modulus_correction = corrected;
    const Case c = test_case(spec);
    Simulation sim(resolve_run(c), 1);
    const double r = 0.0015, overlap = 4e-5, z = 0.02;
    sim.place_beads({0, 0}, {Vec3(0, 0, z), Vec3(2 * r - overlap, 0, z)});
    auto& p = sim.beads();
    for (std::size_t i = 0; i < 2; ++i) p.inverse_mass[i] = p.inverse_inertia[i] = 0;
    p.temperature.at(0) = 330.0, p.temperature.at(1) = 290.0;
    sim.set_heat(true);
    sim.refresh();
    const int steps = 2000;
    for (int s = 0; s < steps; ++s) sim.step();
    return (1 - std::pow((p.temperature.at(0) - p.temperature.at(1)) / 40.0, 1.0 / steps)) /
           sim.time_step();
  };
  const double plain = decay_rate(false), corrected = decay_rate(true);
  CHECK(plain > 0);
  CHECK(corrected / plain == Approx(0.1).epsilon(1e-6));
  CHECK(softened_modulus_factor(1.0, 1000.0) == Approx(0.1).epsilon(1e-15));
}

// What a wall brings to a bead-wall contact (heat.wall_conductivity, heat.wall_radius): each
// reading's coefficient against the default's, by the formulas of physics/conductance.h, on the
// mono bed (CA 0.36 W/mK, 3 mm beads, steel 15 W/mK, R_d = 0.15 m).
TEST_CASE("the wall's conductivity and radius readings scale the bead-wall coefficient as their formulas say",
          "[verification][heat]") {
  const std::string mono = source_path("cases/mono.toml");
  auto coefficient = [&](std::vector<std::string> overrides, WallPart part) {
    const Case c = load_case_file(mono, overrides);
    const HeatModel h = heat_model_of(c);
    return h.bead_wall_conductance[static_cast<std::size_t>(part)]; // species 0
  };
  const double lambda_ca = 0.36, lambda_steel = 15.0, r = 0.0015, r_d = 0.15;
  const double harmonic = 2 * lambda_ca * lambda_steel / (lambda_ca + lambda_steel);
  for (const std::string law : {"paper", "edem"}) {
    INFO("law " << law);
    const std::string l = "heat.conductance_model=" + law;
    const double base = coefficient({l}, WallPart::cylinder);
    CHECK(base > 0);
    CHECK(coefficient({l, "heat.wall_conductivity=bead"}, WallPart::cylinder) / base == Approx(lambda_ca / harmonic).epsilon(1e-12));
    CHECK(coefficient({l, "heat.wall_conductivity=wall"}, WallPart::cylinder) / base == Approx(lambda_steel / harmonic).epsilon(1e-12));
    // R_wall = R: R_ij from 2R to R (paper), R* from R to R/2 (EDEM): both sqrt(1/2).
    CHECK(coefficient({l, "heat.wall_radius=bead"}, WallPart::baffles) / coefficient({l}, WallPart::baffles) ==
          Approx(std::sqrt(0.5)).epsilon(1e-12));
    // The concave cylinder: R_ij = 2 R R_d / (R_d - R), R* = R R_d / (R_d - R); the plates stay planes.
    CHECK(coefficient({l, "heat.wall_radius=drum"}, WallPart::cylinder) / base == Approx(std::sqrt(r_d / (r_d - r))).epsilon(1e-12));
    CHECK(coefficient({l, "heat.wall_radius=drum"}, WallPart::baffles) == coefficient({l}, WallPart::baffles));
  }
  CHECK_THROWS_WITH(load_case_file(mono, {"heat.conductance_model=liggghts", "heat.wall_radius=bead"}),
                    Catch::Contains("heat.wall_radius: 'bead' applies to the paper's and EDEM's laws"));
  CHECK_THROWS_WITH(load_case_file(mono, {"heat.wall_conductivity=steel"}), Catch::Contains("heat.wall_conductivity"));
  // Heat-only: a variant may set them, riding on the run's trajectory.
  const Case v = load_case_file(mono, {}, {"wall-bead:heat.wall_conductivity=bead,heat.wall_radius=bead"});
  const RunParameters run = resolve_run(v);
  REQUIRE(run.heat_variants.size() == 1);
  CHECK(run.heat_variants[0].model == heat_model_of(load_case_file(mono, {"heat.wall_conductivity=bead", "heat.wall_radius=bead"})));
  CHECK(run.heat_variants[0].model != run.heat);
}
