// tumble-sim under mpirun, as a user runs it: a 2-rank run of a small bed against the lone run
// (the same statistics, no bead lost, a log every analysis reads); a 2-rank run killed (SIGKILL)
// and resumed on 2 ranks is the unbroken 2-rank run bit for bit, a heat variant riding on it the
// 2-rank standalone run with its overrides; a 2-rank checkpoint resumes alone, and says it is not
// bit for bit.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include "log/checkpoint_file.h"
#include "log/log_reader.h"
#include "support/heat_logs.h"
#include "support/paths.h"
#include "support/run_command.h"

using namespace tumble;
using namespace tumble::test;

namespace {
const std::string sim = bin_path("tumble-sim");
// CI machines run as root; 2 cores take 2 ranks only when oversubscribing is allowed.
std::string mpirun(int ranks) {
  return "env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 " +
         std::string(TUMBLE_MPIEXEC) + " -np " + std::to_string(ranks) + " ";
}

// A small bed (700 beads), lossless, checkpoints every 0.1 s.
std::string run_args(const std::string& log, double duration) {
  return sim + " " + source_path("cases/demo.toml") +
         " --set populations.CA-3.count=350 --set populations.PP-3.count=350 --set log.mode=lossless"
         " --set log.write_velocities=true --set checkpoint.interval_s=0.1 --set settling.max_time_s=0.4"
         " --threads 1 --quiet --duration " + std::to_string(duration) + " --out " + log;
}

// The processes whose parent is `parent` (/proc): mpirun's ranks, each in a process group of its own.
std::vector<pid_t> children_of(pid_t parent) {
  std::vector<pid_t> out;
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(e.path() / "stat");
    std::string line;
    std::getline(stat, line);
    const auto close = line.rfind(')'); // "pid (comm) state ppid ..."
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 1));
    char state = 0;
    long ppid = 0;
    if (rest >> state >> ppid && ppid == parent) out.push_back(static_cast<pid_t>(std::stol(name)));
  }
  return out;
}

// Every run frame's positions, temperatures and velocities equal, bit for bit.
void require_same_frames(const std::string& a, const std::string& b) {
  const LogReader x(a), y(b);
  REQUIRE(x.frame_count() == y.frame_count());
  std::vector<float> p, q;
  for (std::size_t k = 0; k < x.frame_count(); ++k) {
    x.read_position(k, p), y.read_position(k, q);
    REQUIRE(p == q);
    x.read_temperature(k, p), y.read_temperature(k, q);
    REQUIRE(p == q);
    x.read_velocity(k, p), y.read_velocity(k, q);
    REQUIRE(p == q);
  }
}
} // namespace

TEST_CASE("a 2-rank run gives the lone run's statistics, every bead kept", "[e2e][mpi]") {
  TempDir dir;
  const std::string alone = dir.file("alone.h5"), split = dir.file("split.h5");
  REQUIRE(run_command(run_args(alone, 0.6)).status == 0);
  const auto r = run_command(mpirun(2) + run_args(split, 0.6));
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(r.err.find("on 2 ranks x 1 thread") != std::string::npos);
  CHECK(r.err.find("decomposition: 2 ranks by recursive coordinate bisection") != std::string::npos);
  const LogReader a(alone), b(split);
  REQUIRE(b.particle_count() == a.particle_count());
  REQUIRE(b.frame_count() == a.frame_count());
  const auto ta = a.mean_temperature(), tb = b.mean_temperature();
  const double rise_a = ta.back() - ta.front(), rise_b = tb.back() - tb.front();
  INFO("mean rise alone " << rise_a << " K, on 2 ranks " << rise_b << " K");
  CHECK(rise_a > 0.01);
  CHECK(std::abs(rise_b - rise_a) <= 0.01 * rise_a);
  // Every bead is in the last frame, inside the drum (a lost bead would be NaN or left behind).
  std::vector<float> x;
  b.read_position(b.frame_count() - 1, x);
  for (float v : x) REQUIRE(std::isfinite(v));
  CHECK(std::abs(b.energy_residual().back()) <= 1e-6 * std::abs(b.wall_heat().back()[0]) + 1e-12);
}

namespace {
// A heat variant (sim/case/heat_variants.h) riding on the 2-rank runs below.
// (With the thermal identities shuffled, issue 46: the dealt materials keyed by bead id, the same on
// every rank.)
const std::string variant = " --variant walls:walls.baffles.thermal=adiabatic,walls.rear.thermal=fixed,walls.rear.temperature_c=60,"
                            "heat.thermal_identity=shuffled,heat.thermal_identity_seed=3";
const std::string variant_alone = " --set walls.baffles.thermal=adiabatic --set walls.rear.thermal=fixed --set walls.rear.temperature_c=60"
                                  " --set heat.thermal_identity=shuffled --set heat.thermal_identity_seed=3";

} // namespace

TEST_CASE("a 2-rank run killed and resumed on 2 ranks is the unbroken 2-rank run, bit for bit", "[e2e][mpi][resume]") {
  TempDir dir;
  const std::string whole = dir.file("whole.h5"), cut = dir.file("cut.h5"), alone = dir.file("alone.h5");
  REQUIRE(run_command(mpirun(2) + run_args(whole, 0.6) + variant).status == 0);
  // The variant's heat is a 2-rank standalone run's with its overrides.
  REQUIRE(run_command(mpirun(2) + run_args(alone, 0.6) + variant_alone).status == 0);
  check_same_heat(whole, "walls", alone);
  // The run to cut, killed with SIGKILL once two checkpoints exist: both ranks (mpirun's children,
  // each in a process group of its own), then mpirun.
  const pid_t child = fork();
  if (child == 0) {
    const std::string command = "exec " + mpirun(2) + run_args(cut, 0.6) + variant + " </dev/null 2>/dev/null";
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  REQUIRE(child > 0);
  for (int i = 0; i < 120000 && list_checkpoints(cut).size() < 2; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  const std::vector<pid_t> ranks = children_of(child);
  for (const pid_t rank : ranks) kill(rank, SIGKILL);
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  REQUIRE(ranks.size() == 2);
  // Both ranks dead (gone, or zombies no longer running) before the log is looked at.
  auto dead = [](pid_t pid) {
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    if (!std::getline(stat, line)) return true;
    const auto close = line.rfind(')');
    return close != std::string::npos && close + 2 < line.size() && line[close + 2] == 'Z';
  };
  for (int i = 0; i < 5000 && !(dead(ranks[0]) && dead(ranks[1])); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  REQUIRE(dead(ranks[0]));
  REQUIRE(dead(ranks[1]));
  REQUIRE(list_checkpoints(cut).size() >= 2);
  {
    const LogReader partial(cut);
    REQUIRE(partial.frame_count() < LogReader(whole).frame_count());
  }
  const auto r = run_command(mpirun(2) + sim + " --resume " + cut + " --quiet");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(r.err.find("on 2 ranks x 1 thread bit for bit") != std::string::npos);
  require_same_frames(whole, cut);
  check_same_heat(cut, "walls", alone);
}

TEST_CASE("a 2-rank checkpoint resumes on one rank, and says it is not bit for bit", "[e2e][mpi][resume]") {
  TempDir dir;
  const std::string part = dir.file("part.h5"), whole = dir.file("whole.h5");
  REQUIRE(run_command(mpirun(2) + run_args(part, 0.3)).status == 0);
  REQUIRE(run_command(mpirun(2) + run_args(whole, 0.6)).status == 0);
  const auto r = run_command(sim + " --resume " + part + " --duration 0.6 --quiet");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(r.err.find("checkpointed on 2 ranks: the run goes on from the same state, not bit for bit") != std::string::npos);
  const LogReader a(part), b(whole);
  REQUIRE(a.frame_count() == b.frame_count());
  const auto ta = a.mean_temperature(), tb = b.mean_temperature();
  CHECK(std::abs((ta.back() - ta.front()) - (tb.back() - tb.front())) <= 0.02 * (tb.back() - tb.front()));
  // The energy balance carried over: the walls' heat summed from both ranks' counters.
  CHECK(std::abs(a.energy_residual().back()) <= 1e-6 * std::abs(a.wall_heat().back()[0]));
}

TEST_CASE("bad input under mpirun: one line from rank 0, exit 1, no rank left waiting", "[e2e][mpi][bad-input]") {
  TempDir dir;
  const std::string log = dir.file("bad.h5");
  auto tumble_lines = [](const std::string& err) {
    int n = 0;
    for (std::size_t at = err.find("tumble-sim:"); at != std::string::npos; at = err.find("tumble-sim:", at + 1)) ++n;
    return n;
  };
  // A bad case value, then a finished run resumed without a longer duration.
  const auto bad = run_command(mpirun(2) + run_args(log, 0.1) + " --set drum.speed_rpm=-3");
  CHECK(bad.status == 1);
  CHECK(tumble_lines(bad.err) == 1);
  CHECK(bad.err.find("drum.speed_rpm: must not be negative") != std::string::npos);
  CHECK(bad.err.find("MPI_ABORT") == std::string::npos);
  REQUIRE(run_command(mpirun(2) + run_args(log, 0.1)).status == 0);
  const auto finished = run_command(mpirun(2) + sim + " --resume " + log + " --quiet");
  CHECK(finished.status == 1);
  CHECK(tumble_lines(finished.err) == 1);
  CHECK(finished.err.find("the run is finished") != std::string::npos);
  CHECK(finished.err.find("MPI_ABORT") == std::string::npos);
}
