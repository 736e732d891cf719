// Heat variants in the case (case/heat_variants.h): which keys a variant may set, the command
// line's --variant, [[heat.variants]] in a case file resolved into each variant's own case, and
// the refusals, each one line naming the file, the variant and the reason.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

#include "case/case_loader.h"
#include "case/heat_variants.h"
#include "common/error.h"
#include "support/paths.h"

using namespace tumble;

namespace {
std::string demo_text() {
  std::ifstream in(test::source_path("cases/demo.toml"));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
std::string error_of(const std::string& text, const std::vector<std::string>& overrides, const std::vector<std::string>& variants) {
  try {
    load_case_text(text, "case.toml", overrides, variants);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(loaded without error)";
}
} // namespace

TEST_CASE("a heat variant may set the heat's keys and no others", "[unit][case][variants]") {
  for (const char* key : {"heat.conductance_model", "heat.softened_modulus_correction", "heat.initial_temperature_c",
                          "walls.cylinder.thermal", "walls.baffles.temperature_c", "walls.rear.thermal", "walls.front.temperature_c",
                          "materials.CA.thermal_conductivity_w_mk", "materials.PP.heat_capacity_j_kgk",
                          "materials.CA.real_shear_modulus_pa"})
    CHECK(heat_only_key(key));
  // The mechanics: density, moduli, friction, geometry, the time step; and what is not the heat.
  for (const char* key : {"materials.CA.density_kg_m3", "materials.CA.shear_modulus_pa", "materials.CA.poisson_ratio",
                          "materials.CA.rolling_friction", "materials.CA.restitution", "interactions.0.static_friction",
                          "drum.speed_rpm", "drum.baffle_thickness_m", "walls.cylinder.material", "time.rayleigh_fraction",
                          "time.duration_s", "heat.enabled", "heat.variants", "log.mode", "walls.lid.thermal", "heat", "case.seed"})
    CHECK_FALSE(heat_only_key(key));
}

TEST_CASE("the command line's --variant NAME:KEY=VALUE,... is a name and its overrides", "[unit][case][variants]") {
  const HeatVariantSpec v = parse_variant_option("cool-walls:walls.cylinder.temperature_c=40,heat.conductance_model=edem");
  CHECK(v.name == "cool-walls");
  CHECK(v.overrides == std::vector<std::string>{"walls.cylinder.temperature_c=40", "heat.conductance_model=edem"});
  auto refused = [](const std::string& text) {
    try {
      parse_variant_option(text);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  CHECK(refused("x") == "--variant x: expected NAME:KEY=VALUE[,KEY=VALUE...]");
  CHECK(refused("x:") == "--variant x:: no KEY=VALUE after the name");
  CHECK(refused(":heat.conductance_model=edem") == "--variant :heat.conductance_model=edem: an empty variant name");
  CHECK(refused("x:heat.conductance_model") == "--variant x:heat.conductance_model: 'heat.conductance_model' is not KEY=VALUE");
  CHECK(refused("all:heat.conductance_model=edem").find("'all' cannot name a variant") != std::string::npos);
  CHECK(refused("a b:heat.conductance_model=edem").find("may hold only letters, digits") != std::string::npos);
  CHECK(refused(std::string(41, 'v') + ":heat.conductance_model=edem").find("longer than 40 characters") != std::string::npos);
}

TEST_CASE("[[heat.variants]] and --variant resolve into each variant's own case", "[unit][case][variants]") {
  const std::string text = demo_text() + "\n[[heat.variants]]\nname = \"edem\"\nset = [\"heat.conductance_model=edem\"]\n";
  // ([heat] is a table above; the array of tables goes under it.)
  const Case c = load_case_text(text, "case.toml", {}, {"hot-rear:walls.rear.thermal=fixed,walls.rear.temperature_c=70"});
  REQUIRE(c.heat.variants.size() == 2);
  CHECK(c.heat.variants[0].name == "edem");
  CHECK(c.heat.variants[1].name == "hot-rear");
  CHECK(c.heat.variants[1].overrides.size() == 2);
  // Each variant's case: the run's with its overrides, its own variants left out.
  const Case edem = load_case_text(c.heat.variants[0].case_text, "edem");
  CHECK(edem.heat.conductance_model == ConductanceModel::edem);
  CHECK(edem.heat.variants.empty());
  const Case rear = load_case_text(c.heat.variants[1].case_text, "rear");
  CHECK(rear.drum.walls[static_cast<std::size_t>(WallPart::rear)].thermal == WallThermal::fixed);
  CHECK(rear.drum.walls[static_cast<std::size_t>(WallPart::rear)].temperature_k == Approx(343.15));
  CHECK(rear.heat.conductance_model == ConductanceModel::paper);
  // The run's case text keeps both (a resumed run has the same variants).
  const Case again = load_case_text(c.effective_toml, "again");
  REQUIRE(again.heat.variants.size() == 2);
  CHECK(again.heat.variants[1].case_text == c.heat.variants[1].case_text);
}

TEST_CASE("bad heat variants are refused in one line", "[unit][case][variants]") {
  const std::string text = demo_text();
  CHECK(error_of(text, {}, {"x:materials.CA.density_kg_m3=900"}).rfind("case.toml: heat.variants[0].set: materials.CA.density_kg_m3 is "
                                                                       "not a heat-only key (a variant shares the run's mechanics",
                                                                       0) == 0);
  CHECK(error_of(text, {}, {"x:heat.conductance_model=edem", "x:heat.conductance_model=liggghts"}) ==
        "case.toml: heat.variants[1].name: the variant name 'x' is used twice");
  CHECK(error_of(text, {}, {"x:heat.conductance_model=hot"}) ==
        "case.toml: heat.variants.x: heat.conductance_model: unknown value 'hot' (choose one of: paper, edem, liggghts)");
  CHECK(error_of(text, {}, {"x:materials.glass.heat_capacity_j_kgk=-5"}).rfind("case.toml: heat.variants.x: materials.glass.", 0) == 0);
  CHECK(error_of(text, {"heat.enabled=false"}, {"x:heat.conductance_model=edem"}) ==
        "case.toml: heat.variants: the run's heat is off (heat.enabled = false); variants ride on it");
  const std::string in_file = text + "\n[[heat.variants]]\nname = \"y\"\nset = []\n";
  CHECK(error_of(in_file, {}, {}) == "case.toml: heat.variants[0].set: no overrides: a variant sets at least one heat key");
  const std::string unknown = text + "\n[[heat.variants]]\nname = \"y\"\nset = [\"heat.conductance_model=edem\"]\nsett = 1\n";
  CHECK(error_of(unknown, {}, {}).rfind("case.toml: heat.variants[0].sett: unknown key", 0) == 0);
}

TEST_CASE("a wall made adiabatic by --set drops its temperature", "[unit][case][variants]") {
  const Case c = load_case_text(demo_text(), "case.toml", {"walls.baffles.thermal=adiabatic"});
  CHECK(c.drum.walls[static_cast<std::size_t>(WallPart::baffles)].thermal == WallThermal::adiabatic);
  CHECK(c.effective_toml.find("[walls.baffles]\nmaterial = \"steel\"\nthermal = \"adiabatic\"") != std::string::npos);
}
