// The case loader: the paper's cases load with the paper's numbers; every broken file is refused
// with its own message naming the file, the key and the reason; --set overrides are checked.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

#include "case/case_loader.h"
#include "case/derived.h"
#include "common/error.h"
#include "support/paths.h"

using namespace tumble;

namespace {
std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
const Population& population(const Case& c, const std::string& name) {
  for (const auto& p : c.populations)
    if (p.name == name) return p;
  FAIL("no population " << name);
  throw;
}
std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    load_case_text(text, "broken.toml", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(loaded without error)";
}
std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  REQUIRE(pos != std::string::npos);
  return text.replace(pos, from.size(), to);
}
} // namespace

TEST_CASE("mono case loads with the paper's numbers", "[case]") {
  const Case c = load_case_file(test::source_path("cases/mono.toml"));
  REQUIRE(c.populations.size() == 1);
  CHECK(population(c, "CA-3").count == 16366);
  CHECK(population(c, "CA-3").diameter_m == Approx(0.003));
  const Material& ca = c.material_of(c.populations[0]);
  CHECK(ca.density_kg_m3 == 1280);
  CHECK(ca.youngs_modulus_pa == Approx(2.8e6)); // E = 2 G (1 + nu), design.md
  CHECK(c.drum.inner_radius_m == Approx(0.15)); // resolved once from inner_diameter_m
  CHECK(c.drum.speed_rad_s == Approx(3 * 2 * M_PI / 60)); // from speed_rpm
  CHECK(c.drum.depth_m == Approx(0.042));
  CHECK(c.drum.baffle_count == 4);
  CHECK(c.drum.walls[static_cast<int>(WallPart::cylinder)].temperature_k == Approx(323.15));
  CHECK(c.heat.initial_temperature_k == Approx(298.15));
  CHECK(c.contact.coulomb_limit == CoulombLimit::total); // design.md: the tangential force capped by Coulomb
  CHECK(load_case_file(test::source_path("cases/mono.toml"), {"contact.coulomb_limit=spring"}).contact.coulomb_limit ==
        CoulombLimit::spring);
  const DerivedCase d = derive(c);
  CHECK(d.rayleigh_time_s[0] == Approx(1.79e-4).epsilon(0.005)); // design.md
  CHECK(d.time_step_s == Approx(7.2e-5).epsilon(0.01));
  CHECK(d.fill_fraction == Approx(0.13).epsilon(0.02));
  CHECK(d.solid_volume_m3 == Approx(2.3e-4).epsilon(0.01));
}

TEST_CASE("bi-density and bi-size cases load with Table 1-3 numbers", "[case]") {
  const Case bd = load_case_file(test::source_path("cases/bi-density.toml"));
  CHECK(population(bd, "CA-3").count == 8183);
  CHECK(population(bd, "PP-3").count == 8055);
  const Population& pp = population(bd, "PP-3");
  CHECK(bd.material_of(pp).youngs_modulus_pa == Approx(2.84e6));
  const std::size_t ca = population(bd, "CA-3").material;
  CHECK(bd.pair(ca, pp.material).static_friction == Approx(0.6));
  CHECK(bd.pair(pp.material, pp.material).static_friction == Approx(0.6));
  CHECK(bd.pair(ca, ca).static_friction == Approx(0.3));
  const std::size_t glass = bd.drum.walls[static_cast<int>(WallPart::front)].material;
  CHECK(bd.materials[glass].name == "glass");
  CHECK(bd.pair(ca, glass).static_friction == Approx(0.2));
  const DerivedCase dbd = derive(bd);
  CHECK(dbd.rayleigh_time_s[1] == Approx(1.50e-4).epsilon(0.01));
  CHECK(dbd.time_step_s == Approx(6.0e-5).epsilon(0.01));

  const Case bs = load_case_file(test::source_path("cases/bi-size.toml"));
  CHECK(population(bs, "CA-2").count == 27905);
  CHECK(population(bs, "CA-3").count == 8183);
  const DerivedCase dbs = derive(bs);
  CHECK(dbs.rayleigh_time_s[0] == Approx(1.19e-4).epsilon(0.01));
  CHECK(dbs.time_step_s == Approx(4.8e-5).epsilon(0.01));
  CHECK(dbs.fill_fraction == Approx(0.13).epsilon(0.03));
  CHECK(load_case_file(test::source_path("cases/demo.toml")).bead_count() <= 2000);
}

TEST_CASE("broken case files each get their own one-line error", "[case]") {
  const std::string good = read_text(test::source_path("cases/demo.toml"));
  REQUIRE(error_of(good) == "(loaded without error)");
  struct Broken {
    std::string from, to, expected;
  };
  const std::vector<Broken> table{
      {"speed_rpm = 3.0", "sped_rpm = 3.0", "broken.toml: drum.sped_rpm: unknown key (did you mean 'speed_rpm'?)"},
      {"depth_m = 0.042", "", "broken.toml: drum.depth_m: missing key"},
      {"depth_m = 0.042", "depth_m = \"deep\"", "broken.toml: drum.depth_m: expected a number, got a string"},
      {"depth_m = 0.042", "depth_m = -0.042", "broken.toml: drum.depth_m: must be positive (got -0.042)"},
      {"diameter_m = 0.003", "diameter_m = 0.0", "broken.toml: populations[0].diameter_m: must be positive (got 0)"},
      {"poisson_ratio = 0.4", "poisson_ratio = 0.5", "broken.toml: materials.CA.poisson_ratio: must lie in (0, 0.5) (got 0.5)"},
      {"restitution = 0.3", "restitution = 1.2", "broken.toml: materials.CA.restitution: must lie in (0, 1] (got 1.2)"},
      {"static_friction = 0.3", "static_friction = -0.3", "broken.toml: interactions[0].static_friction: must not be negative (got -0.3)"},
      {"count = 700", "count = 7000000", "broken.toml: populations: the beads cannot fit in the drum"},
      {"material = \"PP\"", "material = \"PE\"", "broken.toml: populations[1].material: unknown material 'PE' (defined: CA, PP, glass, steel)"},
      {"count = 700", "count = 7.5", "broken.toml: populations[0].count: expected an integer, got a number"},
      {"conductance_model = \"paper\"", "conductance_model = \"magic\"", "broken.toml: heat.conductance_model: unknown value 'magic' (choose one of: paper, edem, liggghts)"},
      {"thermal = \"adiabatic\"         # not stated in the paper\n\n[walls.rear]", "thermal = \"adiabatic\"\ntemperature_c = 20.0\n[walls.rear]", "broken.toml: walls.front.temperature_c: given for an adiabatic wall"},
      {"thermal = \"fixed\"\ntemperature_c = 50.0\n\n[walls.baffles]", "thermal = \"fixed\"\n\n[walls.baffles]", "broken.toml: walls.cylinder.temperature_c: missing key (needed for a fixed-temperature wall)"},
      {"initial_temperature_c = 25.0", "initial_temperature_c = -300.0", "broken.toml: heat.initial_temperature_c: must be above absolute zero, -273.15 (got -300)"},
      {"heat_capacity_j_kgk = 1700.0", "", "broken.toml: materials.PP.heat_capacity_j_kgk: missing key (needed: population 'PP-3' is made of it and heat is enabled)"},
      {"position_precision_m = 1.0e-6", "position_precision_m = 3.0e-6", "broken.toml: log.position_precision_m: must be a power of ten between 1e-9 and 0.1 (got 3e-06)"},
      {"materials = [\"CA\", \"glass\"]", "materials = [\"CA\", \"PP\"]", "broken.toml: interactions[5].materials: pair CA-PP given twice"},
      {"diameter_m = 0.003", "diameter_m = 0.05", "broken.toml: populations[0].diameter_m: bead of 0.05 m does not fit between the drum's walls"},
      {"[case]\n", "[case]\nname = 1\n", "broken.toml:7:8: Error while parsing key-value pair: cannot redefine existing"},
      {"name = \"PP-3\"", "name = \"CA-3\"", "broken.toml: populations[1].name: duplicate population 'CA-3'"},
      {"initial_temperature_c = 25.0", "initial_temperature_c = 25.0\nsoftened_modulus_correction = true",
       "broken.toml: materials.CA.real_shear_modulus_pa: missing key (needed: heat.softened_modulus_correction is on and population 'CA-3' is made of it)"},
      {"initial_temperature_c = 25.0", "initial_temperature_c = 25.0\nsoftened_modulus_correction = 1",
       "broken.toml: heat.softened_modulus_correction: expected true or false, got an integer"},
      {"shear_modulus_pa = 1.0e6", "shear_modulus_pa = 1.0e6\nreal_shear_modulus_pa = -1.0", "broken.toml: materials.CA.real_shear_modulus_pa: must lie in 10000..1e+13 Pa (got -1)"},
  };
  for (const auto& b : table) {
    INFO("mutation: " << b.from << " -> " << b.to);
    const std::string msg = error_of(replace(good, b.from, b.to));
    CHECK_THAT(msg, Catch::Matchers::StartsWith(b.expected));
    CHECK(msg.find('\n') == std::string::npos);
  }
  // A pair that can meet but has no interaction entry.
  std::string no_pair = good;
  const std::string glass_pp = "[[interactions]]\nmaterials = [\"PP\", \"glass\"]\nstatic_friction = 0.2\n";
  no_pair = replace(no_pair, glass_pp, "");
  CHECK(error_of(no_pair) == "broken.toml: interactions: no entry for materials PP and glass");
}

TEST_CASE("set overrides (--set KEY=VALUE) change any key under the same checks", "[case]") {
  const std::string path = test::source_path("cases/demo.toml");
  const Case c = load_case_file(path, {"drum.speed_rpm=6", "populations.PP-3.count=10",
                                       "heat.conductance_model=edem", "populations.0.diameter_m=0.002",
                                       "log.mode=\"lossless\""});
  CHECK(c.drum.speed_rad_s == Approx(6 * 2 * M_PI / 60));
  CHECK(population(c, "PP-3").count == 10);
  CHECK(population(c, "CA-3").diameter_m == Approx(0.002));
  CHECK(c.heat.conductance_model == ConductanceModel::edem);
  CHECK(c.log.mode == LogMode::lossless);
  // The effective case text carries the overrides and reloads to the same case.
  const Case again = load_case_text(c.effective_toml, "effective");
  CHECK(again.drum.speed_rad_s == Approx(6 * 2 * M_PI / 60));
  CHECK(population(again, "PP-3").count == 10);

  auto err = [&](const std::string& o) {
    try {
      load_case_file(path, {o});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  CHECK(err("drum.speed_rpm=-1") == path + ": drum.speed_rpm: must not be negative (got -1)");
  CHECK(err("drum.sped_rpm=1") == path + ": drum.sped_rpm: unknown key (did you mean 'speed_rpm'?)");
  CHECK(err("populations.XX.count=1") == path + ": --set populations.XX.count: no element 'XX' in that array");
  CHECK(err("speed") == "--set speed: expected KEY=VALUE");
  CHECK(err("drum.depth_m=wide") == path + ": drum.depth_m: expected a number, got a string");
}

TEST_CASE("a missing case file is one clear error", "[case]") {
  CHECK_THROWS_WITH(load_case_file("no/such/case.toml"), "no/such/case.toml: no such file");
}
