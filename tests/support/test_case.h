#pragma once
// Case files for verification tests: one bead material, a drum that can be made huge so that a
// plate stands in for a plane, and every model switch reachable.
#include <sstream>
#include <string>

#include "case/case_loader.h"

namespace tumble::test {

struct TestCaseSpec {
  double drum_diameter_m = 0.3, depth_m = 0.042, speed_rpm = 0;
  int baffles = 0;
  double baffle_height_m = 0.015, baffle_thickness_m = 0.002;
  double diameter_m = 0.003;
  int count = 2;
  double restitution = 0.3, static_friction = 0.3, rolling_friction = 0.0;
  double wall_static_friction = 0.3, wall_rolling_friction = 0.0;
  double gravity = 0.0;
  double rayleigh_fraction = 0.4;
  double shear_modulus_pa = 1.0e6, poisson = 0.4, density = 1280;
  double real_shear_modulus_pa = 0;       // 0: not given
  bool softened_modulus_correction = false;
  double conductivity = 0.36, heat_capacity = 1200;
  std::string conductance = "paper";
  std::string cylinder_thermal = "fixed", plate_thermal = "adiabatic";
  double wall_temperature_c = 50, initial_temperature_c = 25;
  bool clip = false;
  double skin_m = 0.0003;
  long sort_interval_steps = -1; // -1: the case's default
  int second_count = 0; // a second population (same material), "B", of diameter second_diameter_m
  double second_diameter_m = 0.002;
};

inline std::string test_case_text(const TestCaseSpec& s) {
  std::ostringstream t;
  t.precision(17);
  t << "[case]\nname = \"test\"\nseed = 7\ngravity_m_s2 = " << s.gravity << "\n"
    << "[time]\nrayleigh_fraction = " << s.rayleigh_fraction << "\nduration_s = 1.0\nframe_interval_s = 0.1\n"
    << "[drum]\ninner_diameter_m = " << s.drum_diameter_m << "\ndepth_m = " << s.depth_m << "\nspeed_rpm = " << s.speed_rpm
    << "\nbaffle_count = " << s.baffles << "\nbaffle_height_m = " << s.baffle_height_m
    << "\nbaffle_thickness_m = " << s.baffle_thickness_m << "\n";
  auto wall = [&](const char* name, const std::string& thermal) {
    t << "[walls." << name << "]\nmaterial = \"steel\"\nthermal = \"" << thermal << "\"\n";
    if (thermal == "fixed") t << "temperature_c = " << s.wall_temperature_c << "\n";
  };
  wall("cylinder", s.cylinder_thermal);
  if (s.baffles > 0) wall("baffles", s.cylinder_thermal);
  wall("front", s.plate_thermal);
  wall("rear", s.plate_thermal);
  t << "[heat]\nenabled = true\nconductance_model = \"" << s.conductance << "\"\ninitial_temperature_c = "
    << s.initial_temperature_c << "\nsoftened_modulus_correction = " << (s.softened_modulus_correction ? "true" : "false") << "\n"
    << "[contact]\nclip_attractive_normal_force = " << (s.clip ? "true" : "false") << "\nneighbor_skin_m = " << s.skin_m << "\n"
    << (s.sort_interval_steps >= 0 ? "sort_interval_steps = " + std::to_string(s.sort_interval_steps) + "\n" : std::string())
    << "[materials.bead]\ndensity_kg_m3 = " << s.density << "\npoisson_ratio = " << s.poisson
    << "\nshear_modulus_pa = " << s.shear_modulus_pa
    << (s.real_shear_modulus_pa > 0 ? "\nreal_shear_modulus_pa = " + std::to_string(s.real_shear_modulus_pa) : std::string())
    << "\nthermal_conductivity_w_mk = " << s.conductivity
    << "\nheat_capacity_j_kgk = " << s.heat_capacity << "\nrolling_friction = " << s.rolling_friction
    << "\nrestitution = " << s.restitution << "\n"
    << "[materials.steel]\ndensity_kg_m3 = 7800.0\npoisson_ratio = 0.3\nshear_modulus_pa = 70.0e9\n"
       "thermal_conductivity_w_mk = 15.0\nrolling_friction = 0.0\nrestitution = 0.3\n"
    << "[[interactions]]\nmaterials = [\"bead\", \"bead\"]\nstatic_friction = " << s.static_friction
    << "\nrolling_friction = " << s.rolling_friction << "\nrestitution = " << s.restitution << "\n"
    << "[[interactions]]\nmaterials = [\"bead\", \"steel\"]\nstatic_friction = " << s.wall_static_friction
    << "\nrolling_friction = " << s.wall_rolling_friction << "\nrestitution = " << s.restitution << "\n"
    << "[[populations]]\nname = \"A\"\nmaterial = \"bead\"\ndiameter_m = " << s.diameter_m << "\ncount = " << s.count << "\n";
  if (s.second_count > 0)
    t << "[[populations]]\nname = \"B\"\nmaterial = \"bead\"\ndiameter_m = " << s.second_diameter_m
      << "\ncount = " << s.second_count << "\n";
  return t.str();
}

inline Case test_case(const TestCaseSpec& s) { return load_case_text(test_case_text(s), "test.toml"); }

} // namespace tumble::test
