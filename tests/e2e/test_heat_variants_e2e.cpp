// Heat variants end to end (sim/case/heat_variants.h): a run carrying variants gives, for each
// variant, the temperatures, heat from the walls, walls' ledger, mean temperature and energy
// residual of a standalone run with the same overrides, bit for bit, on 1 and 2 threads and across
// a kill and resume; tumble-analyze and tumble-render on a variant give what they give on the
// standalone run's log; --heat-variant all puts every variant's columns in one table; bad variants
// get one line each.
#include <catch2/catch.hpp>

#include <chrono>
#include <csignal>
#include <fstream>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include "log/checkpoint_file.h"
#include "log/log_reader.h"
#include "support/heat_logs.h"
#include "support/kill_run.h"
#include "support/paths.h"
#include "support/run_command.h"

using namespace tumble;
using namespace tumble::test;

namespace {
const std::string sim = bin_path("tumble-sim"), analyze = bin_path("tumble-analyze"), render = bin_path("tumble-render");

// A small demo bed (400 beads), lossless, checkpoints every 0.2 s.
std::string bed(const std::string& log, int threads, double duration = 0.6) {
  return sim + " " + source_path("cases/demo.toml") +
         " --set populations.CA-3.count=200 --set populations.PP-3.count=200 --set log.mode=lossless"
         " --set checkpoint.interval_s=0.2 --set settling.max_time_s=0.3 --quiet --threads " + std::to_string(threads) +
         " --duration " + std::to_string(duration) + " --out " + log;
}
// The variants: another conductance law; the baffles adiabatic, the rear plate heated and the
// beads' heat capacities and conductivities changed; the counterfactuals of issue 46, the thermal
// identities shuffled (the softened-modulus correction on, so that the real moduli are dealt too)
// and the PP beads' heat taken as CA's.
const char* const variants = " --variant edem:heat.conductance_model=edem"
                             " --variant walls:walls.baffles.thermal=adiabatic,walls.rear.thermal=fixed,walls.rear.temperature_c=60,"
                             "materials.CA.heat_capacity_j_kgk=1500,materials.PP.thermal_conductivity_w_mk=0.3"
                             " --variant shuffled:heat.thermal_identity=shuffled,heat.thermal_identity_seed=7,heat.softened_modulus_correction=true,"
                             "materials.CA.real_shear_modulus_pa=1e9,materials.PP.real_shear_modulus_pa=4e8"
                             " --variant all-ca:populations.PP-3.thermal_material=CA";
const char* const shuffled_alone = " --set heat.thermal_identity=shuffled --set heat.thermal_identity_seed=7"
                                   " --set heat.softened_modulus_correction=true --set materials.CA.real_shear_modulus_pa=1e9"
                                   " --set materials.PP.real_shear_modulus_pa=4e8";
const char* const all_ca_alone = " --set populations.PP-3.thermal_material=CA";
const char* const edem_alone = " --set heat.conductance_model=edem";
const char* const walls_alone = " --set walls.baffles.thermal=adiabatic --set walls.rear.thermal=fixed --set walls.rear.temperature_c=60"
                                " --set materials.CA.heat_capacity_j_kgk=1500 --set materials.PP.thermal_conductivity_w_mk=0.3";

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
// A text with a log's path named LOG (tables name their log).
std::string with_log_named(std::string text, const std::string& path) {
  for (std::size_t at; (at = text.find(path)) != std::string::npos;) text.replace(at, path.size(), "LOG");
  return text;
}
// A command line as a program's arguments (ours hold no quoted spaces).
std::vector<std::string> words(const std::string& command) {
  std::istringstream in(command);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

} // namespace

TEST_CASE("a heat variant is the standalone run with its overrides, bit for bit, on 1 and 2 threads", "[e2e][variants]") {
  TempDir dir;
  const std::string one = dir.file("variants1.h5"), two = dir.file("variants2.h5");
  const std::string edem = dir.file("edem.h5"), walls = dir.file("walls.h5"), plain = dir.file("plain.h5");
  const std::string shuffled = dir.file("shuffled.h5"), all_ca = dir.file("all-ca.h5");
  for (const std::string& command : {bed(one, 1) + variants, bed(two, 2) + variants, bed(edem, 2) + edem_alone,
                                     bed(walls, 1) + walls_alone, bed(plain, 2), bed(shuffled, 1) + shuffled_alone,
                                     bed(all_ca, 2) + all_ca_alone}) {
    const auto r = run_command(command);
    INFO(command << "\n" << r.err);
    REQUIRE(r.status == 0);
  }
  check_same_heat(one, "edem", edem);    // variants on 1 thread, alone on 2
  check_same_heat(one, "walls", walls);  // both on 1
  check_same_heat(two, "walls", walls);  // variants on 2, alone on 1
  check_same_heat(two, "", plain);       // the run's own heat is not changed by its variants
  check_same_heat(two, "shuffled", shuffled); // the counterfactuals: variants on 2, alone on 1
  check_same_heat(one, "all-ca", all_ca);     // and on 1, alone on 2
  const LogReader log(one);
  REQUIRE(log.header().heat_variants.size() == 4);
  CHECK(log.header().heat_variants[1].overrides.size() == 5);
  CHECK(log.header().heat_variants[0].conductance_model == "edem");
  // Each variant balances its own energy (its walls' heat against its beads' heat content).
  for (const char* v : {"edem", "walls", "shuffled", "all-ca"}) {
    LogReader r(one);
    r.select_heat_variant(v);
    double given = 0;
    const auto walls = r.wall_heat();
    for (double q : walls.back()) given += std::abs(q);
    const double residual = r.energy_residual().back();
    INFO("variant " << v << ": residual " << residual << " J of " << given << " J from the walls");
    REQUIRE(given > 0);
    CHECK(std::abs(residual) < 1e-9 * given);
  }

  SECTION("tumble-analyze and tumble-render on a variant are what they are on the standalone log") {
    const std::string opts = " --bead-stats " + dir.file("bs") + " --field-map " + dir.file("fm") + " --radial-profile " +
                             dir.file("rp") + " --quiet --force";
    REQUIRE(run_command(analyze + " " + one + " --heat-variant edem --csv " + dir.file("a.csv") + opts).status == 0);
    const std::string variant_tables = file_text(dir.file("a.csv")) + file_text(dir.file("bs.csv")) + file_text(dir.file("fm.csv")) +
                                       file_text(dir.file("rp.csv"));
    REQUIRE(run_command(analyze + " " + edem + " --csv " + dir.file("a.csv") + opts).status == 0);
    const std::string alone_tables = file_text(dir.file("a.csv")) + file_text(dir.file("bs.csv")) + file_text(dir.file("fm.csv")) +
                                     file_text(dir.file("rp.csv"));
    CHECK(with_log_named(variant_tables, one) == with_log_named(alone_tables, edem));
    REQUIRE(run_command(render + " " + one + " --heat-variant walls --out " + dir.file("v.png") + " --quiet").status == 0);
    REQUIRE(run_command(render + " " + walls + " --out " + dir.file("w.png") + " --quiet").status == 0);
    CHECK(file_text(dir.file("v.png")) == file_text(dir.file("w.png")));
  }

  SECTION("--heat-variant all: one table, the run's own columns then each variant's thermal ones") {
    const auto r = run_command(analyze + " " + one + " --heat-variant all --csv " + dir.file("all.csv") + " --quiet");
    INFO(r.err);
    REQUIRE(r.status == 0);
    std::istringstream in(file_text(dir.file("all.csv")));
    std::string line;
    while (std::getline(in, line) && line.rfind('#', 0) == 0) {}
    CHECK(line.find(",tsi_k,") != std::string::npos);
    CHECK(line.find(",tsi_k@edem,") != std::string::npos);
    CHECK(line.find(",t_mean_CA-3_c@walls") != std::string::npos);
    CHECK(line.find("msi_CA-3@") == std::string::npos); // the mechanics once
    const auto own = run_command(analyze + " " + one + " --csv " + dir.file("own.csv") + " --quiet");
    REQUIRE(own.status == 0);
    std::istringstream mine(file_text(dir.file("own.csv")));
    std::string first;
    while (std::getline(mine, first) && first.rfind('#', 0) == 0) {}
    CHECK(line.rfind(first, 0) == 0); // the run's own columns first, as without variants
    const auto plot = run_command(analyze + " " + one + " --heat-variant all --plot " + dir.file("p"));
    CHECK(plot.status == 1);
    CHECK(plot.err.find("--plot with --heat-variant all") != std::string::npos);
    const auto none = run_command(analyze + " " + plain + " --heat-variant all");
    CHECK(none.status == 1);
    CHECK(none.err == "tumble-analyze: --heat-variant all: " + plain + " has no heat variants\n");
    const auto unknown = run_command(analyze + " " + one + " --heat-variant nope");
    CHECK(unknown.status == 1);
    CHECK(unknown.err == "tumble-analyze: " + one + ": has no heat variant 'nope' (it has: edem, walls, shuffled, all-ca)\n");
  }
}

TEST_CASE("a run with heat variants killed with SIGKILL and resumed is the unbroken run, variants and all", "[e2e][variants][resume]") {
  TempDir dir;
  const std::string whole = dir.file("whole.h5"), cut = dir.file("cut.h5");
  REQUIRE(run_command(bed(whole, 2, 1.0) + variants).status == 0);
  const pid_t child = spawn_silenced(words(bed(cut, 2, 1.0) + variants));
  REQUIRE(child > 0);
  // Killed once two checkpoints exist (t = 0 and 0.2 s of 1 s).
  REQUIRE(WIFSIGNALED(kill_once_checkpointed(child, cut, 2)));
  REQUIRE(LogReader(cut).frame_count() < 11);
  const auto resumed = run_command(sim + " --resume " + cut + " --quiet");
  INFO(resumed.err);
  REQUIRE(resumed.status == 0);
  // The resumed log against the unbroken one, variant by variant.
  for (const char* v : {"", "edem", "walls", "shuffled", "all-ca"}) check_same_heat(cut, v, whole, v);
  CHECK(LogReader(cut).header().heat_variants.size() == 4);
}

TEST_CASE("bad heat variants get one line each, before anything runs", "[e2e][variants][bad-input]") {
  const std::string check = sim + " " + source_path("cases/demo.toml") + " --check";
  const std::string demo = source_path("cases/demo.toml");
  const std::vector<std::pair<std::string, std::string>> rows{
      {" --variant x:materials.CA.density_kg_m3=1000", demo + ": heat.variants[0].set: materials.CA.density_kg_m3 is not a heat-only key"},
      {" --variant x:drum.speed_rpm=10", ": heat.variants[0].set: drum.speed_rpm is not a heat-only key"},
      {" --variant x:materials.CA.shear_modulus_pa=2e6", "materials.CA.shear_modulus_pa is not a heat-only key"},
      {" --variant x:heat.conductance_model=paper", demo + ": heat.variants.x: the same heat model as the run's own"},
      {" --variant x:heat.conductance_model=edem --variant y:heat.conductance_model=edem", "heat.variants.y: the same heat model as the variant x"},
      {" --variant x:heat.conductance_model=edem --variant x:heat.conductance_model=liggghts", "heat.variants[1].name: the variant name 'x' is used twice"},
      {" --variant x:heat.conductance_model=warm", demo + ": heat.variants.x: heat.conductance_model: unknown value 'warm'"},
      {" --variant x:walls.cylinder.temperature_c=-300", "heat.variants.x: walls.cylinder.temperature_c: must be above absolute zero"},
      {" --variant all:heat.conductance_model=edem", "--variant all:heat.conductance_model=edem: 'all' cannot name a variant"},
      {" --variant a/b:heat.conductance_model=edem", "may hold only letters, digits"},
      {" --variant x", "--variant x: expected NAME:KEY=VALUE[,KEY=VALUE...]"},
      {" --set heat.enabled=false --variant x:heat.conductance_model=edem", "heat.variants: the run's heat is off"},
  };
  for (const auto& [args, expected] : rows) {
    const auto r = run_command(check + args);
    INFO(args << "\n" << r.err);
    CHECK(r.status == 1);
    CHECK(line_count(r.err) == 1);
    CHECK(r.err.find(expected) != std::string::npos);
    CHECK(r.out.empty());
  }
  // Good variants: --check lists them.
  const auto ok = run_command(check + variants);
  CHECK(ok.status == 0);
  CHECK(ok.out.find("heat variant walls: walls.baffles.thermal=adiabatic walls.rear.thermal=fixed") != std::string::npos);
}

TEST_CASE("a shuffle of a one-material bed is the run's own heat, bit for bit", "[e2e][variants][counterfactual]") {
  TempDir dir;
  // The demo bed all CA (two populations of one material): dealing CA to every bead changes nothing.
  const std::string one_material = " --set populations.PP-3.material=CA";
  const std::string own = dir.file("own.h5"), shuffled = dir.file("shuffled.h5");
  for (const std::string& command :
       {bed(own, 2, 0.4) + one_material, bed(shuffled, 1, 0.4) + one_material + " --set heat.thermal_identity=shuffled"}) {
    const auto r = run_command(command);
    INFO(command << "\n" << r.err);
    REQUIRE(r.status == 0);
  }
  check_same_heat(shuffled, "", own);
}
