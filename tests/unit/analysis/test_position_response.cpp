// The position/response split (indices/position_response.h) on beds built to make each term zero
// where it must be, and exact where none is: the parts sum to each population's deviation from the
// bed's mean, the first two populations' difference and the variance between them.
#include <catch2/catch.hpp>

#include <cmath>

#include "indices/position_response.h"

using namespace tumble;

namespace {
struct Bed {
  std::vector<int> cell;
  std::vector<std::vector<char>> members{{}, {}};
  std::vector<float> temperature;
  void add(int c, int pop, float t) {
    cell.push_back(c), temperature.push_back(t);
    members[0].push_back(pop == 0), members[1].push_back(pop == 1);
  }
};
void check_exact(const PositionResponse& r) {
  for (const auto& p : r.populations) CHECK(std::abs(p.position_k + p.response_k - p.deviation_k) < 1e-12);
  CHECK(std::abs(r.var_position_k2 + r.var_response_k2 + r.var_cross_k2 - r.var_between_k2) < 1e-12 * (1 + r.var_between_k2));
}
} // namespace

TEST_CASE("populations spread alike over the cells: no position part, the difference all response", "[unit][analysis][counterfactual]") {
  Bed b;
  for (int c = 0; c < 4; ++c)
    for (int k = 0; k < 5; ++k) {
      b.add(c, 0, 300.0f + 3.0f * static_cast<float>(c) + 0.5f * static_cast<float>(k)); // A hotter in every cell
      b.add(c, 1, 299.0f + 3.0f * static_cast<float>(c) + 0.25f * static_cast<float>(k));
    }
  const PositionResponse r = position_response(b.cell, 4, b.members, b.temperature, 1);
  REQUIRE(r.populations.size() == 2);
  CHECK(r.cells_used == 4);
  CHECK(r.beads_counted == 40);
  CHECK(r.populations[0].position_k - r.populations[1].position_k == 0.0);
  CHECK(r.populations[0].deviation_k - r.populations[1].deviation_k == Approx(1.0 + 0.5 * 2 - 0.25 * 2).epsilon(1e-6));
  CHECK(r.var_position_k2 < 1e-30);
  check_exact(r);
}

TEST_CASE("populations that take their cell's temperature: no response part, the difference all position",
          "[unit][analysis][counterfactual]") {
  Bed b;
  // A mostly in the hot cells, B in the cold ones; every bead at its cell's temperature.
  const float t_cell[3] = {290.0f, 300.0f, 320.0f};
  const int a_in[3] = {2, 5, 9}, b_in[3] = {9, 5, 2};
  for (int c = 0; c < 3; ++c) {
    for (int k = 0; k < a_in[c]; ++k) b.add(c, 0, t_cell[c]);
    for (int k = 0; k < b_in[c]; ++k) b.add(c, 1, t_cell[c]);
  }
  const PositionResponse r = position_response(b.cell, 3, b.members, b.temperature, 1);
  for (const auto& p : r.populations) CHECK(std::abs(p.response_k) < 1e-12);
  const double expected = (2 * 290.0 + 5 * 300.0 + 9 * 320.0) / 16 - (9 * 290.0 + 5 * 300.0 + 2 * 320.0) / 16;
  CHECK(r.populations[0].position_k - r.populations[1].position_k == Approx(expected).epsilon(1e-12));
  CHECK(r.var_response_k2 < 1e-24);
  CHECK(r.var_position_k2 == Approx(r.var_between_k2).epsilon(1e-12));
  check_exact(r);
}

TEST_CASE("the split counts the cells with min_beads beads, and is exact with both parts present", "[unit][analysis][counterfactual]") {
  Bed b;
  for (int i = 0; i < 200; ++i) {
    const int c = i % 7;
    b.add(c, (i * 7919) % 3 == 0 ? 0 : 1, 300.0f + static_cast<float>((i * 37) % 23) * 0.1f + static_cast<float>(c));
  }
  b.add(7, 0, 400.0f); // a cell of one bead: not counted with min_beads 2
  b.add(-1, 1, 500.0f); // a bead in no cell
  const PositionResponse r = position_response(b.cell, 8, b.members, b.temperature, 2);
  CHECK(r.cells_used == 7);
  CHECK(r.beads_counted == 200);
  CHECK(r.populations[0].counted + r.populations[1].counted == 200);
  CHECK(std::abs(r.populations[0].position_k) > 1e-6);
  CHECK(std::abs(r.populations[0].response_k) > 1e-6);
  double mean = 0;
  for (int i = 0; i < 200; ++i) mean += b.temperature[static_cast<std::size_t>(i)];
  CHECK(r.t_mean_k == Approx(mean / 200).epsilon(1e-12));
  check_exact(r);
}
