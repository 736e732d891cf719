// The per-bead analyses against exact values: the statistics on textbook data, and the
// exposure statistics, radial profiles and field maps on synthetic logs whose answers are known.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include "exposure/bead_stats.h"
#include "log/log_reader.h"
#include "maps/field_map.h"
#include "pipeline/bead_analyses.h"
#include "profiles/radial_profile.h"
#include "support/paths.h"
#include "support/synthetic_log.h"
#include "support/temp_dir.h"

using namespace tumble;
using namespace tumble::test;

TEST_CASE("Pearson, Spearman (with ties), least squares and the direct wall share on known data", "[analysis][exposure]") {
  CHECK(pearson({1, 2, 3, 4, 5}, {2, 4, 5, 4, 5}) == Approx(0.7745966692414834).epsilon(1e-14));
  CHECK(pearson({1, 2, 3}, {3, 2, 1}) == Approx(-1.0).epsilon(1e-15));
  CHECK(std::isnan(pearson({1, 1, 1}, {1, 2, 3}))); // no spread: undefined, not 0
  CHECK(ranks({10, 30, 20, 30}) == std::vector<double>{1, 3.5, 2, 3.5});
  // y ranks 1, 2, 3.5, 5, 3.5: rho = 8 / sqrt(10 * 9.5).
  CHECK(spearman({1, 2, 3, 4, 5}, {5, 6, 7, 8, 7}) == Approx(8 / std::sqrt(95.0)).epsilon(1e-14));
  CHECK(spearman({1, 2, 3, 4}, {1, 8, 27, 64}) == Approx(1.0).epsilon(1e-15)); // monotone, not linear
  const LineFit fit = least_squares({0, 1, 2, 3}, {1, 4, 7, 10});
  CHECK(fit.slope == Approx(3.0).epsilon(1e-14));
  CHECK(fit.intercept == Approx(1.0).epsilon(1e-14));
  // H = 1, 2, 3 J; Q_w = 2, 1, -1 J: held directly min(1, 2) + min(2, 1) + 0 = 2 of 6.
  CHECK(direct_wall_share({1, 2, 3}, {2, 1, -1}) == Approx(2.0 / 6.0).epsilon(1e-15));
}

namespace {
// A log whose beads have known exposure: bead i has t_w = 0.1 s * (i % 10) on the cylinder and
// half of that on the front plate (adiabatic: not counted), dT = 2 K/s * t_w (species A) or
// 1 K/s * t_w + 0.5 K (species B), Q_w = 0.3 m c dT; positions on two rings about (cx, cy):
// A at 2 mm, B at 12 mm from it; the frame's temperatures rise by 1 K per frame.
constexpr double cx = 0.01, cy = -0.02;
void write_known_log(const std::string& path, std::size_t n, std::size_t frames) {
  LogHeader h = synthetic_header(n); // species alternate A, B; radius 1 mm (A), 1.5 mm (B)
  h.case_values = {"materials.CA.heat_capacity_j_kgk = 1200.0", "materials.PP.heat_capacity_j_kgk = 1700.0",
                   "walls.baffles.thermal = \"fixed\"", "walls.cylinder.thermal = \"fixed\"",
                   "walls.front.thermal = \"adiabatic\"", "walls.rear.thermal = \"adiabatic\""};
  LogWriter w = LogWriter::create(path, h, true);
  for (std::size_t f = 0; f < frames; ++f) {
    OwnedFrame fr = synthetic_frame(n, f);
    for (std::size_t i = 0; i < n; ++i) {
      const bool a = i % 2 == 0;
      const double t_w = 0.1 * static_cast<double>(i % 10);
      const double rise = a ? 2.0 * t_w : 1.0 * t_w + 0.5;
      const double angle = 2 * M_PI * static_cast<double>(i / 2) / static_cast<double>(n / 2);
      const double ring = a ? 0.002 : 0.012;
      fr.position[3 * i] = cx + ring * std::cos(angle);
      fr.position[3 * i + 1] = cy + ring * std::sin(angle);
      fr.temperature[i] = h.initial_temperature_k + rise + static_cast<double>(f);
      const double r = h.radius_m[i], mass = h.species[a ? 0 : 1].density_kg_m3 * 4.0 / 3.0 * M_PI * r * r * r;
      const double mc = mass * (a ? 1200.0 : 1700.0);
      for (std::size_t part = 0; part < 4; ++part) fr.wall_contact_time[4 * i + part] = 0, fr.wall_contact_episodes[4 * i + part] = 0;
      fr.wall_contact_time[4 * i + 0] = t_w;
      fr.wall_contact_time[4 * i + 2] = 0.5 * t_w; // the adiabatic front plate
      fr.wall_contact_episodes[4 * i + 0] = static_cast<std::uint32_t>(i % 3);
      fr.wall_contact_episodes[4 * i + 2] = 7; // not counted either
      fr.wall_heat_received[i] = 0.3 * mc * (rise + static_cast<double>(f));
    }
    fr.bind();
    w.append(LogGroup::run, fr.view);
  }
  w.close(true);
}
} // namespace

TEST_CASE("bead statistics on a log of known exposure: exact correlations, slopes, heat split", "[analysis][exposure]") {
  TempDir dir;
  const std::string log = dir.file("known.h5");
  const std::size_t n = 200;
  write_known_log(log, n, 3);
  AnalysisOptions o;
  o.frames = "0";
  BeadAnalysisRequest req;
  req.bead_stats = true;
  const BeadAnalyses a = run_bead_analyses(log, o, req);
  REQUIRE(a.bead_stats);
  const auto& b = *a.bead_stats;
  CHECK(b.heated_parts == std::vector<std::string>{"cylinder", "baffles"});
  REQUIRE(b.frames.size() == 1);
  const ExposureRow& ra = b.frames[0].populations[0];
  const ExposureRow& rb = b.frames[0].populations[1];
  CHECK(ra.count == n / 2);
  // Species A: even i, t_w = 0.1 (i % 10) takes 0, 0.2, 0.4, 0.6, 0.8 equally: mean 0.4 s.
  CHECK(ra.t_w_mean_s == Approx(0.4).epsilon(1e-6));
  CHECK(ra.pearson_r == Approx(1.0).epsilon(1e-6));
  CHECK(ra.spearman_rho == Approx(1.0).epsilon(1e-12));
  CHECK(ra.slope_k_per_s == Approx(2.0).epsilon(1e-4));  // float32 temperatures near 300 K
  CHECK(rb.slope_k_per_s == Approx(1.0).epsilon(1e-4));
  CHECK(rb.intercept_k == Approx(0.5).epsilon(1e-3));
  // Episodes: i % 3 over the even i's cycles 0, 2, 1: mean 1 (100 beads: 34 zeros, 33 twos, 33 ones).
  CHECK(ra.n_w_mean == Approx((33 * 2 + 33 * 1) / 100.0).epsilon(1e-12));
  // Q_w = 0.3 H for every bead: the populations' wall share is 0.3, heat from beads 0.7 H.
  CHECK(ra.wall_share == Approx(0.3).epsilon(1e-5));
  CHECK(rb.heat_from_beads_j == Approx(0.7 * rb.heat_content_j).epsilon(1e-5));
  CHECK(b.frames[0].direct_wall_share == Approx(0.3).epsilon(1e-5));
  // Written as CSV with the columns named per population.
  write_bead_stats_csv(dir.file("bs.csv"), a);
  CHECK(std::filesystem::file_size(dir.file("bs.csv")) > 0);
}

TEST_CASE("radial profile: two rings about an off-centre centroid land in their bins, pooled over frames", "[analysis][profile]") {
  TempDir dir;
  const std::string log = dir.file("rings.h5");
  write_known_log(log, 200, 3);
  AnalysisOptions o;
  BeadAnalysisRequest req;
  req.radial_profile = true;
  req.radial_bin_m = 0.005;
  const BeadAnalyses a = run_bead_analyses(log, o, req);
  REQUIRE(a.radial->profiles.size() == 1);
  const RadialProfile& rp = a.radial->profiles[0].profile;
  CHECK(rp.frames() == 3);
  CHECK(rp.beads_per_frame(0) == Approx(100)); // species A at 2 mm from the centroid
  CHECK(rp.fraction(0, 0) == 1.0);
  CHECK(rp.beads_per_frame(1) == 0);
  CHECK(std::isnan(rp.fraction(0, 1)));
  CHECK(rp.beads_per_frame(2) == Approx(100)); // species B at 12 mm
  CHECK(rp.fraction(1, 2) == 1.0);
  // B's rise is t_w + 0.5 K, mean 0.5 + 0.5 = 1.0 K (t_w over odd i: 0.1, 0.3, ..., 0.9); the frames add 0, 1, 2 K.
  CHECK(rp.mean_temperature_k(1, 2) - 298.15 == Approx(1.0 + 1.0).epsilon(1e-5));
  req.radial_per_frame = true;
  const BeadAnalyses per = run_bead_analyses(log, o, req);
  REQUIRE(per.radial->profiles.size() == 3);
  CHECK(per.radial->profiles[2].profile.mean_temperature_k(1, 2) - 298.15 == Approx(1.0 + 2.0).epsilon(1e-5));
}

TEST_CASE("field map: cells pool counts and temperatures over the window; sparse cells have none", "[analysis][map]") {
  FieldMap m(3, 2, 1);
  // Frame 1: cell 0 holds two A beads (300, 302 K), cell 1 an A and a B (310, 320 K), cell 2 one B;
  // the last bead is in no cell.
  m.add_frame({0, 0, 1, 1, 2, -1}, {300, 302, 310, 320, 330, 999}, {{1, 1, 1, 0, 0, 0}, {0, 0, 0, 1, 1, 1}});
  // Frame 2: cell 1 holds two B beads (312, 314 K).
  m.add_frame({1, 1}, {312, 314}, {{0, 0}, {1, 1}});
  CHECK(m.frames() == 2);
  CHECK(m.beads_per_frame(0) == 1.0);
  CHECK(m.fraction(0, 0) == 1.0);
  CHECK(m.mean_temperature_k(0) == Approx(301));
  CHECK(m.fraction(1, 1) == Approx(3.0 / 4.0)); // pooled: 3 B of 4 beads
  CHECK(m.fraction(0, 1) == Approx(1.0 / 4.0));
  CHECK(m.mean_temperature_k(1) == Approx((310 + 320 + 312 + 314) / 4.0));
  CHECK_FALSE(m.has_value(2)); // one bead in two frames: under 1 per frame
  CHECK(std::isnan(m.fraction(1, 2)));
  CHECK(std::isnan(m.mean_temperature_k(2)));
}

TEST_CASE("field map through a log: the grid's cells, fractions summing to one where a cell has a value", "[analysis][map]") {
  TempDir dir;
  const std::string log = dir.file("rings.h5");
  write_known_log(log, 200, 2);
  AnalysisOptions o;
  o.grid = "cartesian:5mm";
  o.min_beads = 1;
  BeadAnalysisRequest req;
  req.field_map = true;
  const BeadAnalyses a = run_bead_analyses(log, o, req);
  const FieldMap& m = a.field_map->map;
  CHECK(m.cells() == 60 * 60);
  std::size_t valued = 0;
  double beads = 0;
  for (std::size_t k = 0; k < m.cells(); ++k) {
    beads += m.beads_per_frame(k);
    if (!m.has_value(k)) continue;
    ++valued;
    CHECK(m.fraction(0, k) + m.fraction(1, k) == Approx(1.0).epsilon(1e-15));
  }
  CHECK(valued > 4);
  CHECK(beads == Approx(200)); // every bead in one cell
  o.grid = "cartesian:10x10x2";
  CHECK_THROWS_WITH(run_bead_analyses(log, o, req), Catch::Matchers::Contains("has cells in depth"));
}
