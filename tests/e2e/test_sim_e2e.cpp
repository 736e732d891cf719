// tumble-sim end to end: a small drum run writes a readable log whose heat balance closes and
// whose mean temperature rises monotonically from 25 C and stays under 50 C; bad command lines
// and cases get one clear line and a non-zero exit, and write nothing.
#include <catch2/catch.hpp>

#include <filesystem>

#include "log/log_reader.h"
#include "support/paths.h"
#include "support/run_command.h"

using namespace tumble;
using namespace tumble::test;

namespace {
const std::string sim = bin_path("tumble-sim");
const std::string demo = source_path("cases/demo.toml");
const std::string small = " --set populations.CA-3.count=250 --set populations.PP-3.count=250 --quiet";
} // namespace

TEST_CASE("tumble-sim runs a small drum and logs a closed heat balance", "[e2e][sim]") {
  TempDir dir;
  const std::string log = dir.file("run.h5");
  const auto r = run_command(sim + " " + demo + small + " --duration 1.0 --threads 2 --out " + log);
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(r.err.find("particle-steps/s") != std::string::npos); // the summary line
  const LogReader l(log);
  CHECK(l.finished());
  CHECK(l.particle_count() == 500);
  CHECK(l.frame_count() == 11); // t = 0, 0.1, ..., 1.0
  CHECK(l.times().back() == Approx(1.0).epsilon(1e-3));
  CHECK(l.frame_count(LogGroup::settling) >= 2);
  const auto mean = l.mean_temperature();
  CHECK(mean.front() == Approx(298.15));
  for (std::size_t f = 1; f < mean.size(); ++f) {
    CHECK(mean[f] > mean[f - 1]);
    CHECK(mean[f] < 323.15);
  }
  const auto residual = l.energy_residual();
  const auto heat = l.wall_heat();
  double given = 0;
  for (double q : heat.back()) given += q;
  CHECK(given > 0);
  CHECK(std::abs(residual.back()) < 1e-9 * given);
  const auto angle = l.drum_angle();
  CHECK(angle.back() == Approx(3.0 * 2 * M_PI / 60 * 1.0).epsilon(1e-3));
  CHECK(std::filesystem::exists(dir.file("run.xmf")));

  // The same seed and thread count give a bitwise identical run.
  const std::string again = dir.file("again.h5");
  REQUIRE(run_command(sim + " " + demo + small + " --duration 0.3 --threads 2 --out " + again).status == 0);
  const std::string third = dir.file("third.h5");
  REQUIRE(run_command(sim + " " + demo + small + " --duration 0.3 --threads 2 --out " + third).status == 0);
  const LogReader a(again), b(third);
  std::vector<float> pa, pb, ta, tb;
  for (std::size_t f = 0; f < a.frame_count(); ++f) {
    a.read_position(f, pa), b.read_position(f, pb), a.read_temperature(f, ta), b.read_temperature(f, tb);
    CHECK(pa == pb);
    CHECK(ta == tb);
  }
}

TEST_CASE("tumble-sim refuses bad input with one line and writes nothing", "[e2e][sim]") {
  TempDir dir;
  const std::string log = dir.file("x.h5");
  struct Bad {
    std::string args, expected;
  };
  const std::vector<Bad> table{
      {demo + " --set drum.depth_m=-1 --out " + log, "tumble-sim: " + demo + ": drum.depth_m: must be positive (got -1)"},
      {demo + " --threads 0 --out " + log, "tumble-sim: --threads: Value 0 not in range"},
      {demo, "tumble-sim: --out LOG.h5 is required to run a case (or use --check)"},
      {"no-such.toml --out " + log, "tumble-sim: no-such.toml: no such file"},
      {demo + " --duration -2 --out " + log, "tumble-sim: --duration -2: must lie in 0..1e+07"},
  };
  for (const auto& b : table) {
    const auto r = run_command(sim + " " + b.args);
    INFO(b.args << " -> " << r.err);
    CHECK(r.status != 0);
    CHECK(line_count(r.err) == 1);
    CHECK(r.err.rfind(b.expected, 0) == 0);
    CHECK_FALSE(std::filesystem::exists(log));
  }
  // An existing log is not overwritten without --force.
  { std::ofstream(log) << "keep me"; }
  const auto r = run_command(sim + " " + demo + small + " --duration 0.1 --out " + log);
  CHECK(r.status == 1);
  CHECK(r.err == "tumble-sim: --out " + log + ": exists already (use --force to replace it)\n");
  std::ifstream in(log);
  std::string kept;
  std::getline(in, kept);
  CHECK(kept == "keep me");
}

TEST_CASE("tumble-sim --check prints the resolved mono case", "[e2e][sim]") {
  const auto r = run_command(sim + " " + source_path("cases/mono.toml") + " --check");
  REQUIRE(r.status == 0);
  CHECK(r.out.find("time step 7.16e-05 s") != std::string::npos);
  CHECK(r.out.find("fill 13.01 %") != std::string::npos);
  CHECK(r.out.find("softened-modulus correction of conductance (heat.softened_modulus_correction): off") != std::string::npos);
  // With the real modulus 1000 times the simulated one: c = (1/1000)^(1/3) for the bead pair, and
  // close to it against steel (whose modulus is its real one already).
  const auto on = run_command(sim + " " + source_path("cases/mono.toml") +
                              " --check --set heat.softened_modulus_correction=true --set materials.CA.real_shear_modulus_pa=1e9");
  REQUIRE(on.status == 0);
  CHECK(on.out.find("correction of conductance (heat.softened_modulus_correction): on") != std::string::npos);
  CHECK(on.out.find("CA-3-CA-3: c = 0.1\n") != std::string::npos);
  CHECK(on.out.find("CA-3-cylinder: c = 0.1") != std::string::npos);
  CHECK(on.out.find("real G 1e+09 Pa") != std::string::npos);
  for (const char* prog : {"tumble-sim", "tumble-analyze", "tumble-render"}) {
    const std::string version = run_command(bin_path(prog) + " --version").out;
    CHECK(version.find("(tumble) 0.1.0") != std::string::npos);
    CHECK(version.find("(core: x86-64") != std::string::npos); // the instruction set the core was built for
    CHECK(run_command(bin_path(prog) + " --help").status == 0);
  }
}
