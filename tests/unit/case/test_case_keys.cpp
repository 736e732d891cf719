// The case's keys as one table (case/case_keys.h): the --set paths that name them, the patterns
// the docs and messages use, each record's default within its own bounds and choices, and the
// defaults a case takes listed from its text.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "case/case_keys.h"
#include "case/case_loader.h"
#include "support/paths.h"

using namespace tumble;

TEST_CASE("a --set path names its key in the table, and no path names what is not a key",
          "[unit][case]") {
  CHECK(find_case_key("time.duration_s") == &case_keys::time_duration);
  CHECK(find_case_key("materials.CA.thermal_conductivity_w_mk") ==
        &case_keys::material_thermal_conductivity);
  CHECK(find_case_key("populations.large.thermal_material") ==
        &case_keys::population_thermal_material);
  CHECK(find_case_key("populations.0.count") == &case_keys::population_count);
  CHECK(find_case_key("walls.cylinder.temperature_c") == &case_keys::wall_temperature);
  CHECK(find_case_key("heat.variants") == &case_keys::heat_variants);
  CHECK(find_case_key("heat") == &case_keys::heat);
  for (const char* nothing :
       {"walls.lid.thermal", "materials.CA", "time.duration", "drum.speed_rpm.x", "", "heat.x"})
    CHECK(find_case_key(nothing) == nullptr);
  CHECK(key_pattern(case_keys::material_density) == "materials.NAME.density_kg_m3");
  CHECK(key_pattern(case_keys::wall_thermal) == "walls.PART.thermal");
  CHECK(key_pattern(case_keys::heat_variant_set) == "heat.variants[].set");
}

TEST_CASE("every key is declared once, each default within its own bounds and choices",
          "[unit][case]") {
  std::set<std::string> patterns;
  for (const CaseKey* k : case_keys::all) {
    INFO(key_pattern(*k));
    CHECK(patterns.insert(key_pattern(*k)).second); // no key twice
    CHECK(!k->doc.empty());
    if (k->has_default_value() && k->check != KeyCheck::none && k->check != KeyCheck::whole_range) {
      const double v = k->default_value;
      CHECK(std::isfinite(v));
      CHECK(v >= k->lo);
      CHECK(v <= k->hi);
      if (k->check == KeyCheck::positive || k->check == KeyCheck::half_open_range ||
          k->check == KeyCheck::open_range)
        CHECK(v > k->lo);
    }
    if (k->type == KeyType::choice) {
      const std::string choices = choices_of(*k);
      CHECK(!choices.empty());
      if (!k->required())
        CHECK(choices.find("`" + std::string(k->default_text) + "`") != std::string::npos);
    }
    if (k->type == KeyType::boolean)
      CHECK((k->default_text == "true" || k->default_text == "false"));
    if (k->heat_only)
      CHECK(k->parent != nullptr);
  }
  CHECK(patterns.size() == case_keys::all.size());
}

TEST_CASE("the defaults a case took are listed for tumble-sim --check, and none it gave",
          "[unit][case]") {
  const Case c = load_case_file(test::source_path("cases/demo.toml"), {"heat.wall_radius=drum"});
  const std::vector<std::string> taken = defaults_taken(c.effective_toml);
  const auto has = [&](const std::string& line) {
    return std::find(taken.begin(), taken.end(), line) != taken.end();
  };
  CHECK(has("heat.thermal_identity = species"));
  CHECK(has("contact.sort_interval_steps = 1000"));
  CHECK_FALSE(has("heat.wall_radius = plane")); // given (--set)
  for (const std::string& line : taken)
    CHECK(line.find("(needed") == std::string::npos); // conditions, not defaults
}
