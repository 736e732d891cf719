// tumble-analyze on synthetic logs with exact expected values: MSI on segregated and alternating
// beds, TSI and TSI' under both references, population rules, cell boundaries, minimum occupancy,
// cells outside the drum, drum-frame grids, two grids on one log, fixtures of earlier formats.
#include <catch2/catch.hpp>

#include <cstdlib>

#include <cmath>
#include <fstream>

#include "common/error.h"
#include "common/vec3.h"
#include "grid/control_volumes.h"
#include "indices/segregation_indices.h"
#include "log/log_reader.h"
#include "pipeline/analyze_logs.h"
#include "selection/population_rules.h"
#include "support/paths.h"
#include "support/synthetic_log.h"
#include "support/temp_dir.h"

using namespace tumble;
using namespace tumble::test;

namespace {
// A one-frame log of beads at given places with given species and temperatures.
std::string write_bed(const TempDir& dir, const std::string& name, const std::vector<Vec3>& at,
                      const std::vector<int>& species, const std::vector<double>& kelvin, double angle = 0) {
  const std::string path = dir.file(name);
  LogHeader h = synthetic_header(at.size());
  for (std::size_t i = 0; i < at.size(); ++i) h.species_of[i] = species[i];
  LogWriter w = LogWriter::create(path, h, true);
  OwnedFrame f = synthetic_frame(at.size(), 0);
  for (std::size_t i = 0; i < at.size(); ++i) {
    f.position[3 * i] = at[i].x(), f.position[3 * i + 1] = at[i].y(), f.position[3 * i + 2] = at[i].z();
    f.temperature[i] = kelvin[i];
  }
  f.view.drum_angle_rad = angle;
  f.bind();
  w.append(LogGroup::run, f.view);
  w.close(true);
  return path;
}

// 20 A beads at x < 0 and 20 B beads at x > 0 (segregated), or alternating in both halves.
struct Bed {
  std::vector<Vec3> at;
  std::vector<int> species;
  std::vector<double> kelvin;
};
Bed two_halves(bool segregated) {
  Bed b;
  for (int i = 0; i < 40; ++i) {
    const bool left = segregated ? i < 20 : i % 4 < 2;
    b.at.emplace_back(left ? -0.05 : 0.05, -0.01 + 0.0005 * i, 0.02);
    b.species.push_back(segregated ? (i < 20 ? 0 : 1) : i % 2);
    b.kelvin.push_back(300.0 + i);
  }
  return b;
}

AnalysisOptions two_cells() {
  AnalysisOptions o;
  o.grid = "cartesian:2x1";
  o.grid_box = "-0.1:0.1,-0.05:0.05";
  o.min_beads = 1;
  return o;
}
} // namespace

TEST_CASE("a fully segregated bed gives the exact MSI and floor", "[analysis]") {
  TempDir dir;
  const Bed b = two_halves(true);
  const auto r = analyze_logs({write_bed(dir, "seg.h5", b.at, b.species, b.kelvin)}, two_cells());
  const FrameRow& row = r[0].rows[0];
  REQUIRE(row.populations.size() == 2);
  CHECK(row.cells_used == 2);
  CHECK(row.populations[0].msi == Approx(std::sqrt(0.5)).epsilon(1e-12));       // C' = 1, 0 around 0.5
  CHECK(row.populations[0].msi_floor == Approx(std::sqrt(0.25 * 0.05)).epsilon(1e-12));
  CHECK(row.populations[1].msi == Approx(std::sqrt(0.5)).epsilon(1e-12));
  CHECK(row.mean_beads_in_cell == 20);
}

TEST_CASE("a perfectly alternating bed gives MSI 0", "[analysis]") {
  TempDir dir;
  const Bed b = two_halves(false);
  const auto r = analyze_logs({write_bed(dir, "alt.h5", b.at, b.species, b.kelvin)}, two_cells());
  CHECK(r[0].rows[0].populations[0].msi == Approx(0.0).margin(1e-15));
}

TEST_CASE("TSI and TSI' under both references, and the exact variance split", "[analysis]") {
  TempDir dir;
  const Bed b = two_halves(true);
  const std::string log = write_bed(dir, "t.h5", b.at, b.species, b.kelvin);
  // Temperatures 300..339 K; A holds 300..319, B 320..339 (float32 holds them exactly).
  auto sample_std = [](double first, int n, double ref) {
    double s = 0;
    for (int i = 0; i < n; ++i) s += (first + i - ref) * (first + i - ref);
    return std::sqrt(s / (n - 1));
  };
  AnalysisOptions o = two_cells();
  const FrameRow row = analyze_logs({log}, o)[0].rows[0];
  CHECK(row.t_mean_c == Approx(319.5 - 273.15).epsilon(1e-12));
  CHECK(row.tsi_k == Approx(sample_std(300, 40, 319.5)).epsilon(1e-12));
  CHECK(row.populations[0].tsi_k == Approx(sample_std(300, 20, 319.5)).epsilon(1e-12)); // around the bed mean
  CHECK(row.populations[1].t_mean_c == Approx(329.5 - 273.15).epsilon(1e-12));
  o.tsi_around_population_mean = true;
  const FrameRow own = analyze_logs({log}, o)[0].rows[0];
  CHECK(own.populations[0].tsi_k == Approx(sample_std(300, 20, 309.5)).epsilon(1e-12));
  // sigma^2 (dividing by N) = 133.25 = within (var of 20 consecutive: 33.25) + between (10^2 = 100).
  CHECK(row.var_within_k2 == Approx(33.25).epsilon(1e-12));
  CHECK(row.var_between_k2 == Approx(100.0).epsilon(1e-12));
  CHECK(row.var_within_k2 + row.var_between_k2 == Approx(row.tsi_k * row.tsi_k * 39.0 / 40.0).epsilon(1e-12));
}

TEST_CASE("population rules select the right beads", "[analysis]") {
  const LogHeader h = synthetic_header(10); // radius 1 mm for even ids, 1.5 mm for odd; species A/B alternate
  auto count = [&](const std::string& rule) { return select_populations({rule}, h, "x.h5")[0].count; };
  CHECK(count("small=diameter<2.5mm") == 5);
  CHECK(count("big=radius>=1.5mm") == 5);
  CHECK(count("pp=material=PP") == 5);
  CHECK(count("light=density<1000") == 5);
  CHECK(count("b=species=B") == 5);
  CHECK(count("ab=species=A|B") == 10);
  CHECK(count("first=id=0..3") == 4);
  CHECK(count("mixed=diameter<2.5mm&id<6") == 3);
  const auto p = select_populations({"small=diameter<2.5mm"}, h, "x.h5")[0];
  for (std::size_t i = 0; i < 10; ++i) CHECK((p.member[i] != 0) == (i % 2 == 0));
  CHECK_THROWS_WITH(select_populations({"none=diameter>1m"}, h, "x.h5"), "--population none=diameter>1m: selects no beads in x.h5");
  CHECK_THROWS_WITH(select_populations({"q=colour=red"}, h, "x.h5"),
                    "--population q=colour=red: unknown field 'colour' (diameter, radius, density, material, species, id)");
  CHECK_THROWS_WITH(select_populations({"s=species=ZZ"}, h, "x.h5"), "--population s=species=ZZ: no species 'ZZ' in x.h5");
  CHECK_THROWS_WITH(select_populations({"s=diameter<big"}, h, "x.h5"), "--population s=diameter<big: 'big' is not a length (e.g. 2.5mm)");
  CHECK(is_partition(select_populations({}, h, "x.h5"), 10));
  CHECK_FALSE(is_partition(select_populations({"a=id<3"}, h, "x.h5"), 10));
}

TEST_CASE("cell rules: boundaries, occupancy, outside the drum, drum frame", "[analysis]") {
  const DrumGeometry drum{0.15, 0.042, 0.3, 4, 0.015, 0.002};
  const ControlVolumes g = ControlVolumes::parse("cartesian:2x1", "lab", "-0.1:0.1,-0.05:0.05", drum);
  CHECK(g.cell_of(-1e-12, 0, 0.01, 1, 0) == 0);
  CHECK(g.cell_of(0.0, 0, 0.01, 1, 0) == 1);   // on the boundary: the upper cell only
  CHECK(g.cell_of(0.1, 0, 0.01, 1, 0) == 1);   // the grid's far edge is closed
  CHECK(g.cell_of(0.1000001, 0, 0.01, 1, 0) == -1);
  // 4 x 4 over the drum's square: the corner cells' centres lie outside the drum.
  const ControlVolumes corners = ControlVolumes::parse("cartesian:4x4", "lab", "", drum);
  CHECK(corners.cell_of(0.14, 0.14, 0.01, 1, 0) == -1);
  CHECK(corners.cell_of(0.05, 0.05, 0.01, 1, 0) >= 0);
  // The drum frame follows the angle: at 90 degrees, lab (0, 0.1) is drum (0.1, 0).
  const ControlVolumes turning = ControlVolumes::parse("cartesian:2x1", "drum", "-0.2:0.2,-0.05:0.05", drum);
  CHECK(turning.cell_of(0, 0.1, 0.01, 0, 1) == 1);
  CHECK(turning.cell_of(0, -0.1, 0.01, 0, 1) == 0);
  // Cylindrical: r in [0, R], theta from +x counter-clockwise.
  const ControlVolumes cyl = ControlVolumes::parse("cylindrical:3x4", "lab", "", drum);
  CHECK(cyl.cell_count() == 12);
  CHECK(cyl.cell_of(0.12, 0.001, 0.01, 1, 0) == 2);          // outer ring, first quadrant
  CHECK(cyl.cell_of(-0.01, -0.01, 0.01, 1, 0) == 2 * 3 + 0); // inner ring, third quadrant
  // Minimum occupancy: a cell with fewer beads does not count.
  const std::vector<std::size_t> pop{5, 1, 0}, beads{10, 2, 10};
  const MixingIndex mi = mixing_index(pop, beads, 0.4, 3);
  CHECK(mi.cells_used == 2);
  CHECK(mi.min_beads == 10);
  CHECK(mi.msi == Approx(std::sqrt((0.1 * 0.1 + 0.4 * 0.4) / 1)).epsilon(1e-12));
}

TEST_CASE("explicit cells from a file, and bad grid specs", "[analysis]") {
  TempDir dir;
  const DrumGeometry drum{0.15, 0.042, 0.3, 4, 0.015, 0.002};
  {
    std::ofstream(dir.file("cells.txt")) << "# two cells\nbox -0.1 0 -0.1 0\nsector 0.0 0.15 0 90\n";
  }
  const ControlVolumes g = ControlVolumes::parse("cells:" + dir.file("cells.txt"), "lab", "", drum);
  CHECK(g.cell_count() == 2);
  CHECK(g.cell_of(-0.05, -0.05, 0.01, 1, 0) == 0);
  CHECK(g.cell_of(0.05, 0.05, 0.01, 1, 0) == 1);
  CHECK(g.cell_of(0.05, -0.05, 0.01, 1, 0) == -1);
  CHECK_THROWS_WITH(ControlVolumes::parse("hexagonal:3", "lab", "", drum), "--grid hexagonal:3: unknown grid kind 'hexagonal' (cartesian, cylindrical, cells)");
  CHECK_THROWS_WITH(ControlVolumes::parse("cartesian:0x4", "lab", "", drum), "--grid cartesian:0x4: cell count '0' must be in 1..100000");
  CHECK_THROWS_WITH(ControlVolumes::parse("cartesian:abc", "lab", "", drum),
                    "--grid cartesian:abc: 'abc' is neither a whole cell count nor a cell size with its unit (e.g. 10mm)");
  CHECK_THROWS_WITH(ControlVolumes::parse("cartesian:4x4", "sideways", "", drum), "--grid-frame sideways: expected lab or drum");
  CHECK_THROWS_WITH(ControlVolumes::parse("cartesian:4x4", "lab", "1:0,0:1", drum), "--grid-box 1:0,0:1: '1:0' is not LOW:HIGH with HIGH > LOW");
}

TEST_CASE("one log under two grids: two MSIs, one TSI; frame ranges are checked", "[analysis]") {
  TempDir dir;
  const std::string log = dir.file("multi.h5");
  write_synthetic_log(log, 400, 6);
  AnalysisOptions coarse, fine;
  coarse.grid = "cartesian:4x4", fine.grid = "cylindrical:6x12";
  coarse.min_beads = fine.min_beads = 1;
  const auto a = analyze_logs({log}, coarse)[0].rows, b = analyze_logs({log}, fine)[0].rows;
  REQUIRE(a.size() == 6);
  CHECK(a[3].tsi_k == b[3].tsi_k);
  CHECK(a[3].populations[0].msi != b[3].populations[0].msi);
  AnalysisOptions o;
  o.frames = "2:4";
  o.every = 2;
  const auto sel = analyze_logs({log}, o)[0].rows;
  REQUIRE(sel.size() == 2);
  CHECK(sel[1].frame == 4);
  o.frames = "3:9";
  CHECK_THROWS_WITH(analyze_logs({log}, o), "--frames 3:9: no frame 9 in " + log + " (frames 0..5)");
  o.frames = "last";
  o.every = 1;
  CHECK(analyze_logs({log}, o)[0].rows.at(0).frame == 5);
}

TEST_CASE("a log read as holding its first frames only (each channel of a log being written alike)", "[analysis][variants]") {
  TempDir dir;
  const std::string log = dir.file("growing.h5"), other = dir.file("other.h5");
  write_synthetic_log(log, 400, 6);
  write_synthetic_log(other, 400, 6);
  AnalysisOptions o;
  o.min_beads = 1;
  o.frames_held = {4, 9}; // the first log as if 4 frames had been written; the second's own 6 (9 is more than it holds)
  const auto r = analyze_logs({log, other}, o);
  REQUIRE(r[0].rows.size() == 4);
  CHECK(r[0].rows.back().frame == 3);
  CHECK(r[1].rows.size() == 6);
  // The same rows as the whole log's first four, and --frames counts within them.
  AnalysisOptions all = o;
  all.frames_held.clear();
  const auto whole = analyze_logs({log}, all)[0].rows;
  CHECK(r[0].rows[3].tsi_k == whole[3].tsi_k);
  o.frames = "last";
  CHECK(analyze_logs({log}, o)[0].rows.at(0).frame == 3);
  o.frames = "2:5";
  CHECK_THROWS_WITH(analyze_logs({log}, o), "--frames 2:5: no frame 5 in " + log + " (frames 0..3)");
}

TEST_CASE("logs of earlier format versions still read (kept fixtures)", "[analysis][log]") {
  // tests/fixtures/log-format-1.h5: write_synthetic_log(path, 6, 2, quantized) by format 1.
  const LogReader r(source_path("tests/fixtures/log-format-1.h5"));
  CHECK(r.format_version() == 1);
  CHECK(r.particle_count() == 6);
  CHECK(r.frame_count() == 2);
  std::vector<float> t;
  r.read_temperature(1, t);
  const OwnedFrame expect = synthetic_frame(6, 1);
  for (std::size_t i = 0; i < 6; ++i) CHECK(std::abs(t[i] - expect.temperature[i]) < 0.52e-3);
  CHECK_FALSE(r.has_wall_exposure()); // format 1.0: no wall exposure
  CHECK(r.header().format_minor_version == 0);
  CHECK_THROWS_WITH(r.read_wall_heat_received(1, t), Catch::Matchers::Contains("has no wall exposure (a log of format 1.0"));
  AnalysisOptions o;
  o.min_beads = 1;
  CHECK(analyze_logs({r.path()}, o)[0].rows.size() == 2);

  // tests/fixtures/log-format-1.1.h5: the same by format 1.1 (wall exposure added), written by the
  // hidden test "[make-fixture]" below.
  const LogReader r11(source_path("tests/fixtures/log-format-1.1.h5"));
  CHECK(r11.format_version() == 1);
  CHECK(r11.header().format_minor_version == 1);
  REQUIRE(r11.has_wall_exposure());
  std::vector<float> time, heat;
  std::vector<std::uint32_t> episodes;
  r11.read_wall_contact_time(1, time);
  r11.read_wall_contact_episodes(1, episodes);
  r11.read_wall_heat_received(1, heat);
  for (std::size_t i = 0; i < 6 * 4; ++i) {
    CHECK(std::abs(time[i] - expect.wall_contact_time[i]) <= 0.52 * r11.header().wall_contact_time_precision_s);
    CHECK(episodes[i] == expect.wall_contact_episodes[i]);
  }
  for (std::size_t i = 0; i < 6; ++i)
    CHECK(std::abs(heat[i] - expect.wall_heat_received[i]) <= 0.52 * r11.header().wall_heat_precision_j);
  CHECK(analyze_logs({r11.path()}, o)[0].rows.size() == 2);
}

TEST_CASE("write the current-format fixture (run by hand: TUMBLE_FIXTURE_OUT=PATH)", "[.][make-fixture]") {
  const char* out = std::getenv("TUMBLE_FIXTURE_OUT");
  REQUIRE(out != nullptr);
  write_synthetic_log(out, 6, 2, LogStorage::quantized);
}
