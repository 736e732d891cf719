#pragma once
// Two logs' heat compared (the heat variants' tests): frame by frame, bit for bit.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "log/log_reader.h"

namespace tumble::test {

// Heat variant `variant` of log `with` (none: its own heat) is log `alone`'s heat (its own, or its
// variant `alone_variant`), frame by frame, bit for bit; the mechanics the same.
inline void check_same_heat(const std::string& with, const std::string& variant, const std::string& alone,
                            const std::string& alone_variant = "") {
  LogReader a(with), b(alone);
  if (!variant.empty()) a.select_heat_variant(variant);
  if (!alone_variant.empty()) b.select_heat_variant(alone_variant);
  REQUIRE(a.frame_count() == b.frame_count());
  REQUIRE(a.frame_count() > 3);
  std::vector<float> xa, xb;
  for (std::size_t f = 0; f < a.frame_count(); ++f) {
    INFO("variant " << variant << ", frame " << f);
    a.read_position(f, xa), b.read_position(f, xb);
    CHECK(xa == xb);
    a.read_temperature(f, xa), b.read_temperature(f, xb);
    CHECK(xa == xb);
    a.read_wall_heat_received(f, xa), b.read_wall_heat_received(f, xb);
    CHECK(xa == xb);
  }
  CHECK(a.wall_heat() == b.wall_heat());
  CHECK(a.mean_temperature() == b.mean_temperature());
  CHECK(a.energy_residual() == b.energy_residual());
  CHECK(a.header().initial_temperature_k == b.header().initial_temperature_k);
  CHECK(a.header().conductance_model == b.header().conductance_model);
}

} // namespace tumble::test
