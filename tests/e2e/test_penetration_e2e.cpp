// tumble-analyze --penetration on a real run of a small bed: the table, the figure and the time
// constants; the DEM's heat from the walls over the run is the beads' heat gain (M c times the
// mean temperature's rise by heat capacity); each row's coefficients are the model's formulas of
// its inputs; bad requests get one line and write nothing.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "penetration/penetration_model.h"
#include "support/paths.h"
#include "support/run_command.h"
#include "support/temp_dir.h"

using namespace tumble;
using namespace tumble::test;

namespace {
const std::string sim = bin_path("tumble-sim"), analyze = "env -u DISPLAY " + bin_path("tumble-analyze");

struct Table {
  std::vector<std::string> comments;
  std::vector<std::map<std::string, double>> rows;
};
Table read_table(const std::string& path) {
  std::ifstream in(path);
  Table t;
  std::vector<std::string> names;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("#", 0) == 0) {
      t.comments.push_back(line);
      continue;
    }
    std::istringstream cells(line);
    std::vector<std::string> v;
    for (std::string c; std::getline(cells, c, ',');) v.push_back(c);
    if (names.empty()) {
      names = v;
      continue;
    }
    std::map<std::string, double> row;
    for (std::size_t k = 0; k < names.size() && k < v.size(); ++k) row[names[k]] = std::strtod(v[k].c_str(), nullptr);
    t.rows.push_back(row);
  }
  return t;
}
} // namespace

TEST_CASE("tumble-analyze --penetration: the model from the log's own bed beside the DEM", "[e2e][analyze][penetration]") {
  TempDir dir;
  const std::string log = dir.file("bed.h5");
  // 400 beads of the demo case, turning at 3 rpm, heated through the cylinder and the baffles.
  auto r = run_command(sim + " " + source_path("cases/demo.toml") +
                       " --set populations.CA-3.count=200 --set populations.PP-3.count=200 --set log.mode=lossless"
                       " --set settling.max_time_s=0.3 --quiet --threads 1 --duration 1.0 --out " + log);
  INFO(r.err);
  REQUIRE(r.status == 0);
  r = run_command(analyze + " " + log + " --penetration " + dir.file("p") + " --steady-from 0.3 --quiet");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("penetration model of " + log) == 0);
  CHECK(r.out.find("time constants: model ") != std::string::npos);
  CHECK(std::filesystem::file_size(dir.file("p.png")) > 10000);
  const Table t = read_table(dir.file("p.csv"));
  REQUIRE(t.rows.size() == 11);
  double mc = 0;
  for (const auto& c : t.comments)
    if (const auto at = c.find("M c = "); at != std::string::npos) mc = std::strtod(c.c_str() + at + 6, nullptr);
  REQUIRE(mc > 0);
  // The heat the heated walls gave over the run is what the beads hold more (the front and rear
  // plates are adiabatic; the run's energy balance residual is ~1e-11 of it).
  double heat = 0;
  for (std::size_t k = 1; k < t.rows.size(); ++k)
    heat += t.rows[k].at("wall_heat_rate_w") * (t.rows[k].at("time_s") - t.rows[k - 1].at("time_s"));
  const double gain = mc * (t.rows.back().at("t_mean_c") - t.rows.front().at("t_mean_c"));
  CHECK(heat == Approx(gain).epsilon(1e-3));
  CHECK(t.rows.front().at("t_model_c") == Approx(25.0).epsilon(1e-9));
  for (const auto& row : t.rows) {
    CHECK(row.at("wall_contacts") > 10);
    CHECK(row.at("coordination") > 2);
    CHECK(row.at("solid_fraction") > 0.3);
    CHECK(row.at("solid_fraction") < 0.9);
    // The model's coefficients are its formulas of the row's own inputs.
    CHECK(row.at("alpha_bed_w_m2k") ==
          Approx(penetration_coefficient(row.at("lambda_bed_w_mk"), row.at("heat_capacity_j_m3k"), row.at("contact_time_s"))).epsilon(1e-6));
    CHECK(row.at("alpha_w_m2k") == Approx(series_coefficient(row.at("alpha_ws_w_m2k"), row.at("alpha_bed_w_m2k"))).epsilon(1e-6));
    // The wetted cylinder is 2 eps R_d L; the heated area adds the baffles under the bed.
    CHECK(row.at("cylinder_area_m2") == Approx(2 * row.at("half_angle_deg") * 3.14159265358979323846 / 180 * 0.15 * 0.042).epsilon(1e-6));
    if (row.at("frame") > 0) CHECK(row.at("heated_area_m2") >= row.at("cylinder_area_m2"));
  }

  // The summary's time constant is M c / (alpha A) of its means.
  const Table summary = read_table(dir.file("p-summary.csv"));
  REQUIRE(summary.rows.size() == 1);
  const auto& m = summary.rows[0];
  CHECK(m.at("thermal_mass_j_k") == Approx(mc).epsilon(1e-3)); // the comment's 4 digits
  CHECK(m.at("alpha_w_m2k") == Approx(series_coefficient(m.at("alpha_ws_w_m2k_mean"), m.at("alpha_bed_w_m2k_mean"))).epsilon(1e-6));
  CHECK(m.at("tau_model_s") == Approx(m.at("thermal_mass_j_k") / (m.at("alpha_w_m2k") * m.at("heated_area_m2_mean"))).epsilon(1e-6));
  CHECK(m.at("steady_frames") == 7); // t = 0.3 .. 1.0 s
  CHECK(m.at("tau_dem_s") > 0);

  // Bad requests: one line, a non-zero exit, nothing written.
  for (const auto& [args, reason] : std::vector<std::pair<std::string, std::string>>{
           {log + " " + log + " --penetration " + dir.file("q"), "--penetration takes one log (got 2)"},
           {log + " --heat-variant all --penetration " + dir.file("q"), "--penetration with --heat-variant all"},
           {log + " --steady-from 5 --penetration " + dir.file("q"), "0 frame(s) chosen at t >= 5"},
           {log + " --penetration " + dir.file("p"), "p.csv"}}) { // exists: not replaced without --force
    const auto bad = run_command(analyze + " " + args + " --quiet");
    INFO(args << "\n" << bad.err);
    CHECK(bad.status != 0);
    CHECK(bad.err.find(reason) != std::string::npos);
    CHECK(std::count(bad.err.begin(), bad.err.end(), '\n') == 1);
    CHECK_FALSE(std::filesystem::exists(dir.file("q.csv")));
    CHECK_FALSE(std::filesystem::exists(dir.file("q.png")));
  }
}
