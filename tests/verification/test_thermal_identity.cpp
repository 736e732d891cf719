// The counterfactual thermal identities (issue 46; physics/heat_model.h, core/pair_mixing.cpp): a
// shuffle deals the bed's thermal materials to its bead ids, each material keeping its count, the
// same for the same seed whatever else changes; a bead's m c under another material is its volume
// times that material's rho c, so a shuffle among beads of one size leaves the bed's heat capacity
// as it was; a population's thermal_material gives its beads that material's heat, its mechanics
// unchanged.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "case/case_loader.h"
#include "core/pair_mixing.h"
#include "core/run_parameters.h"
#include "core/random.h"
#include "support/paths.h"

using namespace tumble;

namespace {
Case demo(const std::vector<std::string>& overrides) { return load_case_file(test::source_path("cases/demo.toml"), overrides); }
std::size_t material_named(const Case& c, const std::string& name) {
  for (std::size_t m = 0; m < c.materials.size(); ++m)
    if (c.materials[m].name == name) return m;
  FAIL("no material " << name);
  return 0;
}
} // namespace

TEST_CASE("a shuffle deals each thermal material to as many beads as it had, keyed by bead id and seed alone",
          "[verification][heat][counterfactual]") {
  const Case c = demo({"heat.thermal_identity=shuffled"});
  const HeatModel h = heat_model_of(c);
  REQUIRE(h.dealt());
  REQUIRE(h.dealt_material.size() == 1400);
  const auto ca = material_named(c, "CA"), pp = material_named(c, "PP");
  CHECK(std::count(h.dealt_material.begin(), h.dealt_material.end(), ca) == 700);
  CHECK(std::count(h.dealt_material.begin(), h.dealt_material.end(), pp) == 700);
  // Dealt at random: the first 700 ids (the CA population's count) hold about half of each.
  const auto first_ca = std::count(h.dealt_material.begin(), h.dealt_material.begin() + 700, ca);
  CHECK(first_ca > 300);
  CHECK(first_ca < 400);
  // The same seed, the same deal, whatever the mechanics (another case seed, another drum speed);
  // another seed, another deal.
  CHECK(heat_model_of(demo({"heat.thermal_identity=shuffled", "case.seed=99", "drum.speed_rpm=5"})).dealt_material == h.dealt_material);
  CHECK(heat_model_of(demo({"heat.thermal_identity=shuffled", "heat.thermal_identity_seed=2"})).dealt_material != h.dealt_material);
  CHECK_FALSE(heat_model_of(demo({})).dealt());
}

TEST_CASE("a shuffle among beads of one size leaves the bed's heat capacity as it was", "[verification][heat][counterfactual]") {
  const Case c = demo({"heat.thermal_identity=shuffled"});
  const HeatModel own = heat_model_of(demo({})), shuffled = heat_model_of(c);
  // Any placement of the species over the ids (the run's is a seeded shuffle too).
  std::vector<std::size_t> species_of(1400);
  for (std::size_t i = 0; i < species_of.size(); ++i) species_of[i] = i < 700 ? 0 : 1;
  Random rng(5);
  for (std::size_t i = species_of.size(); i > 1; --i) std::swap(species_of[i - 1], species_of[rng.below(i)]);
  double before = 0, after = 0;
  for (std::uint32_t id = 0; id < species_of.size(); ++id) {
    before += own.thermal_mass(species_of[id], id);
    after += shuffled.thermal_mass(species_of[id], id);
  }
  INFO("sum of m c: " << before << " J/K as the species, " << after << " J/K shuffled");
  CHECK(std::abs(after - before) <= 1e-12 * before);
  // A bead's m c under the other material: its volume times that material's rho c.
  const Material& pp = c.materials[material_named(c, "PP")];
  const double r = 0.0015, volume = 4.0 / 3.0 * 3.14159265358979323846 * r * r * r;
  const std::size_t ca_bead_as_pp = 0 * shuffled.materials + material_named(c, "PP");
  CHECK(shuffled.thermal_mass_j_k[ca_bead_as_pp] == Approx(volume * pp.density_kg_m3 * pp.heat_capacity_j_kgk).epsilon(1e-14));
}

TEST_CASE("a population's thermal_material gives its beads that material's heat and nothing else", "[verification][heat][counterfactual]") {
  const Case own = demo({}), all_ca = demo({"populations.PP-3.thermal_material=CA"});
  const HeatModel h = heat_model_of(all_ca), ca = heat_model_of(own);
  CHECK_FALSE(h.dealt());
  // Both species 3 mm: the PP beads carry the CA beads' m c and conductances.
  CHECK(h.thermal_mass_j_k[1] == ca.thermal_mass_j_k[0]);
  CHECK(h.bead_bead_conductance[1 * 2 + 1] == ca.bead_bead_conductance[0]);
  CHECK(h.bead_bead_conductance[0 * 2 + 1] == ca.bead_bead_conductance[0]);
  for (std::size_t part = 0; part < wall_part_count; ++part) CHECK(h.bead_wall_conductance[wall_part_count + part] == ca.bead_wall_conductance[part]);
  // The mechanics are the run's own, bit for bit.
  const PairTables a = make_pair_tables(all_ca), b = make_pair_tables(own);
  CHECK(a.mass == b.mass);
  REQUIRE(a.bead_bead.size() == b.bead_bead.size());
  for (std::size_t k = 0; k < a.bead_bead.size(); ++k) {
    CHECK(a.bead_bead[k].hertz == b.bead_bead[k].hertz);
    CHECK(a.bead_bead[k].normal_damping == b.bead_bead[k].normal_damping);
    CHECK(a.bead_bead[k].static_friction == b.bead_bead[k].static_friction);
  }
}
