// tumble-analyze and tumble-render end to end on a synthetic log: CSV and figures written, images
// written with DISPLAY unset, and every bad input one clear line with a non-zero exit.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "support/paths.h"
#include "support/run_command.h"
#include "support/synthetic_log.h"

using namespace tumble;
using namespace tumble::test;

namespace {
const std::string analyze = "env -u DISPLAY " + bin_path("tumble-analyze");
const std::string render = "env -u DISPLAY " + bin_path("tumble-render");
} // namespace

TEST_CASE("tumble-analyze writes a traceable CSV and the three figures", "[e2e][analyze]") {
  TempDir dir;
  const std::string log = dir.file("s.h5");
  write_synthetic_log(log, 300, 5);
  const auto r = run_command(analyze + " " + log + " " + log + " --grid cylindrical:4x8 --min-beads 2 --csv " +
                             dir.file("out.csv") + " --plot " + dir.file("fig") + " --quiet");
  INFO(r.err);
  REQUIRE(r.status == 0);
  std::ifstream in(dir.file("out.csv"));
  std::string line, header;
  int rows = 0;
  bool grid_named = false;
  while (std::getline(in, line)) {
    if (line.rfind("#", 0) == 0) grid_named |= line.find("cylindrical 4 x 8") != std::string::npos;
    else if (header.empty()) header = line;
    else ++rows;
  }
  CHECK(grid_named);
  CHECK(header.rfind("log,frame,time_s,beads,cells_used", 0) == 0);
  CHECK(header.find("msi_A") != std::string::npos);
  CHECK(header.find("tsi_B_k") != std::string::npos);
  CHECK(rows == 10);
  for (const char* f : {"fig-indices.png", "fig-populations.png", "fig-temperatures.png"})
    CHECK(std::filesystem::file_size(dir.file(f)) > 10000);
  const auto info = run_command(bin_path("tumble-analyze") + " info " + log);
  CHECK(info.status == 0);
  CHECK(info.out.find("frames: 5") != std::string::npos);
  CHECK(info.out.find("bytes per particle-frame") != std::string::npos);
}

TEST_CASE("tumble-render writes images headlessly, single and sequences", "[e2e][render]") {
  TempDir dir;
  const std::string log = dir.file("s.h5");
  write_synthetic_log(log, 200, 4);
  auto r = run_command(render + " " + log + " --frame last --color species --size 640x480 --out " + dir.file("one.png"));
  INFO(r.err);
  CHECK(r.status == 0);
  CHECK(r.err.empty());
  CHECK(std::filesystem::exists(dir.file("one.png")));
  r = run_command(render + " " + log + " --frame 1:3 --view slice --size 320x240 --out " + dir.file("f_%02d.png") + " --quiet");
  CHECK(r.status == 0);
  for (const char* f : {"f_01.png", "f_02.png", "f_03.png"}) CHECK(std::filesystem::exists(dir.file(f)));
}

TEST_CASE("bad input to tumble-analyze and tumble-render: one line each, nothing written", "[e2e][analyze][render]") {
  TempDir dir;
  const std::string log = dir.file("s.h5");
  write_synthetic_log(log, 50, 3);
  const std::string csv = dir.file("x.csv"), png = dir.file("x.png");
  struct Bad {
    std::string command, expected;
  };
  const std::vector<Bad> table{
      {analyze + " " + log + " --grid polar:3 --csv " + csv, "tumble-analyze: --grid polar:3: unknown grid kind 'polar'"},
      {analyze + " " + log + " --population 'tiny=diameter<0.1mm' --csv " + csv, "tumble-analyze: --population tiny=diameter<0.1mm: selects no beads in " + log},
      {analyze + " " + log + " --frames 7 --csv " + csv, "tumble-analyze: --frames 7: no frame 7 in " + log + " (frames 0..2)"},
      {analyze + " " + dir.file("none.h5") + " --csv " + csv, "tumble-analyze: " + dir.file("none.h5") + ": no such file"},
      {analyze + " info " + csv, "tumble-analyze: " + csv + ": no such file"},
      {render + " " + log + " --frame 9 --out " + png, "tumble-render: --frame 9: no frame 9 in " + log + " (frames 0..2)"},
      {render + " " + log + " --color rainbow --out " + png, "tumble-render: --color: rainbow not in {temperature,species,population}"},
      {render + " " + log + " --out /no/such/dir/x.png", "tumble-render: --out /no/such/dir/x.png: the folder /no/such/dir does not exist"},
      {render + " " + log + " --frame all --out " + png, "tumble-render: --out " + png + ": several frames need a pattern with %d"},
      {render + " " + log + " --size 10x10 --out " + png, "tumble-render: --size (width) 10: must lie in 16..8192"},
  };
  for (const auto& b : table) {
    const auto r = run_command(b.command);
    INFO(b.command << " -> " << r.err);
    CHECK(r.status != 0);
    CHECK(line_count(r.err) == 1);
    CHECK(r.err.rfind(b.expected, 0) == 0);
    CHECK_FALSE(std::filesystem::exists(csv));
    CHECK_FALSE(std::filesystem::exists(png));
  }
}

TEST_CASE("tumble-analyze streams its CSV to standard output, never renaming anything", "[e2e][analyze][bad-input]") {
  TempDir dir;
  const std::string log = dir.file("s.h5");
  write_synthetic_log(log, 100, 3);
  const auto r = run_command(analyze + " " + log + " --min-beads 2 --quiet");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(r.out.rfind("# tumble-analyze", 0) == 0);
  CHECK(r.out.find("log,frame,time_s") != std::string::npos);
  CHECK(!std::filesystem::exists("/dev/stdout.tmp"));
}

TEST_CASE("tumble-render refuses every --out pattern but one %d field, and never crashes on one", "[e2e][render][bad-input]") {
  TempDir dir;
  const std::string log = dir.file("s.h5");
  write_synthetic_log(log, 100, 3);
  for (const char* bad : {"x%s.png", "x%n.png", "x%%.png", "x%d%d.png", "x%5s.png", "x%123d.png", "x%.png", "x%d%.png"}) {
    for (const char* frames : {"0", "0:1", "all"}) {
      const auto r = run_command(render + " " + log + " --frame " + frames + " --out '" + dir.file(bad) + "' --quiet");
      INFO(bad << " with --frame " << frames << ": " << r.err);
      CHECK(r.status == 1);
      CHECK(r.err.find("exactly one frame-number field") != std::string::npos);
    }
  }
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) files += e.path().extension() == ".png";
  CHECK(files == 0);
  const auto ok = run_command(render + " " + log + " --frame all --size 64x48 --out '" + dir.file("f_%03d.png") + "' --quiet");
  INFO(ok.err);
  CHECK(ok.status == 0);
  CHECK(std::filesystem::exists(dir.file("f_000.png")));
  CHECK(std::filesystem::exists(dir.file("f_002.png")));
}
