// tumble-analyze --position-response (issue 46): on a log a test builds, each term zero where it
// must be; on a real run, the parts sum to the populations' difference within 1e-12 K on every
// frame, and the variance between them to its three parts; with --heat-variant all, a variant's
// columns beside the run's.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "log/log_writer.h"
#include "support/paths.h"
#include "support/run_command.h"
#include "support/synthetic_log.h"

using namespace tumble;
using namespace tumble::test;

namespace {
const std::string analyze = bin_path("tumble-analyze"), sim = bin_path("tumble-sim");

// The CSV's columns by name, one vector of numbers each.
std::map<std::string, std::vector<double>> columns(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line) && line.rfind('#', 0) == 0) {}
  std::vector<std::string> names;
  for (std::stringstream s(line); std::getline(s, line, ',');) names.push_back(line);
  std::map<std::string, std::vector<double>> out;
  while (std::getline(in, line)) {
    std::stringstream s(line);
    for (const auto& n : names) {
      std::string v;
      std::getline(s, v, ',');
      out[n].push_back(std::stod(v));
    }
  }
  return out;
}

// A bed in 10 mm cells: in cell k (x = 5 mm + 10 mm k) A and B each hold `a[k]`, `b[k]` beads, at
// the temperatures temperature(cell, population).
template <class Temperature>
void write_cell_log(const std::string& path, const std::vector<int>& a, const std::vector<int>& b, Temperature temperature) {
  std::size_t n = 0;
  for (std::size_t k = 0; k < a.size(); ++k) n += static_cast<std::size_t>(a[k] + b[k]);
  LogHeader h = synthetic_header(n);
  std::vector<double> x;
  std::size_t i = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    for (int pop = 0; pop < 2; ++pop)
      for (int m = 0; m < (pop ? b[k] : a[k]); ++m, ++i) h.species_of[i] = pop, x.push_back(0.005 + 0.01 * static_cast<double>(k));
  LogWriter w = LogWriter::create(path, h, true);
  for (std::size_t frame = 0; frame < 3; ++frame) {
    OwnedFrame f = synthetic_frame(n, frame);
    for (std::size_t j = 0; j < n; ++j) {
      f.position[3 * j] = x[j], f.position[3 * j + 1] = 0.005 + 0.001 * static_cast<double>(j % 5), f.position[3 * j + 2] = 0.02;
      f.temperature[j] = temperature(static_cast<std::size_t>((x[j] - 0.005) / 0.01 + 0.5), h.species_of[j], frame);
    }
    f.bind();
    w.append(LogGroup::run, f.view);
  }
  w.close(true);
}
} // namespace

TEST_CASE("tumble-analyze --position-response on built logs: no position part when spread alike, no response part when each bead is at its cell's",
          "[e2e][analyze][counterfactual]") {
  TempDir dir;
  // Spread alike, A 1 K warmer than B in every cell, the cells 5 K apart.
  write_cell_log(dir.file("alike.h5"), {6, 6, 6}, {6, 6, 6}, [](std::size_t c, int pop, std::size_t f) {
    return 300.0 + 5.0 * static_cast<double>(c) + (pop == 0 ? 1.0 : 0.0) + 0.1 * static_cast<double>(f);
  });
  // A in the warm cells, every bead at its cell's temperature.
  write_cell_log(dir.file("placed.h5"), {2, 6, 10}, {10, 6, 2}, [](std::size_t c, int, std::size_t f) {
    return 300.0 + 5.0 * static_cast<double>(c) + 0.1 * static_cast<double>(f);
  });
  for (const char* log : {"alike", "placed"}) {
    const auto r = run_command(analyze + " " + dir.file(std::string(log) + ".h5") + " --grid cartesian:10mm --min-beads 2 --digits 17 --quiet"
                               " --position-response " + dir.file(log));
    INFO(r.err);
    REQUIRE(r.status == 0);
  }
  const auto alike = columns(dir.file("alike.csv")), placed = columns(dir.file("placed.csv"));
  for (std::size_t f = 0; f < 3; ++f) {
    CHECK(alike.at("position_A_B_k")[f] == 0.0);
    CHECK(alike.at("dt_A_B_k")[f] == Approx(1.0).epsilon(1e-6));
    CHECK(std::abs(placed.at("response_A_B_k")[f]) < 1e-12);
    // sum_c (w_A,c - w_B,c) T_c = ((2 - 10) 300 K + (10 - 2) 310 K) / 18
    CHECK(placed.at("position_A_B_k")[f] == Approx(80.0 / 18).epsilon(1e-9));
  }
}

TEST_CASE("tumble-analyze --position-response on a real run: the parts sum to the difference within 1e-12 K on every frame",
          "[e2e][analyze][counterfactual]") {
  TempDir dir;
  const std::string log = dir.file("run.h5");
  const auto run = run_command(sim + " " + source_path("cases/demo.toml") + " --quiet --duration 0.6 --set settling.max_time_s=0.3"
                               " --variant shuffled:heat.thermal_identity=shuffled --out " + log);
  INFO(run.err);
  REQUIRE(run.status == 0);
  const auto r = run_command(analyze + " " + log + " --grid cartesian:8mm --digits 17 --quiet --heat-variant all --position-response " +
                             dir.file("pr"));
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto c = columns(dir.file("pr.csv"));
  REQUIRE(c.at("frame").size() == 7);
  for (const std::string v : {"", "@shuffled"}) {
    for (std::size_t f = 0; f < c.at("frame").size(); ++f) {
      const double dt = c.at("dt_CA-3_PP-3_k" + v)[f], pos = c.at("position_CA-3_PP-3_k" + v)[f], resp = c.at("response_CA-3_PP-3_k" + v)[f];
      INFO("frame " << f << v << ": dt " << dt << " = position " << pos << " + response " << resp);
      CHECK(std::abs(dt - (pos + resp)) <= 1e-12);
      const double between = c.at("var_between_k2" + v)[f];
      CHECK(std::abs(c.at("var_position_k2" + v)[f] + c.at("var_response_k2" + v)[f] + c.at("var_cross_k2" + v)[f] - between) <=
            1e-12 * (1e-6 + between));
    }
  }
  CHECK(c.count("counted_CA-3@shuffled") == 0); // the mechanics once
}
