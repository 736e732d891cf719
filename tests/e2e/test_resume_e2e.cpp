// Checkpoint and resume, end to end on a small demo bed: a run killed with SIGKILL in a child
// process and resumed gives, at every frame, the positions and temperatures of the uninterrupted
// run bit for bit; finished runs, logs without checkpoints and checkpoints of another case are
// refused.
#include <catch2/catch.hpp>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include "log/checkpoint_file.h"
#include "log/log_reader.h"
#include "support/kill_run.h"
#include "support/paths.h"
#include "support/run_command.h"

using namespace tumble;
using namespace tumble::test;

namespace {
const std::string sim = bin_path("tumble-sim");
std::vector<std::string> run_args(const std::string& log) {
  return {sim, source_path("cases/demo.toml"), "--set", "populations.CA-3.count=200", "--set", "populations.PP-3.count=200",
          "--set", "checkpoint.interval_s=0.2", "--duration", "2.0", "--threads", "2", "--quiet", "--out", log};
}
std::string joined(const std::vector<std::string>& a) {
  std::string s;
  for (const auto& x : a) s += (s.empty() ? "" : " ") + x;
  return s;
}
} // namespace

TEST_CASE("a run killed with SIGKILL and resumed is the uninterrupted run, bit for bit", "[e2e][resume]") {
  TempDir dir;
  const std::string whole = dir.file("whole.h5"), cut = dir.file("cut.h5");
  REQUIRE(run_command(joined(run_args(whole))).status == 0);

  const pid_t child = spawn_silenced(run_args(cut));
  REQUIRE(child > 0);
  // Kill once two checkpoints exist (t = 0.4 s of 2 s).
  REQUIRE(WIFSIGNALED(kill_once_checkpointed(child, cut, 2)));
  {
    const LogReader killed(cut);
    CHECK_FALSE(killed.finished());
    CHECK(killed.frame_count() < 21);
  }
  const auto resumed = run_command(sim + " --resume " + cut + " --quiet");
  INFO(resumed.err);
  REQUIRE(resumed.status == 0);
  const LogReader a(whole), b(cut);
  REQUIRE(b.finished());
  REQUIRE(a.frame_count() == 21);
  REQUIRE(b.frame_count() == a.frame_count());
  std::vector<float> pa, pb, ta, tb;
  for (std::size_t f = 0; f < a.frame_count(); ++f) {
    INFO("frame " << f);
    a.read_position(f, pa), b.read_position(f, pb);
    a.read_temperature(f, ta), b.read_temperature(f, tb);
    CHECK(pa == pb);
    CHECK(ta == tb);
    CHECK(a.steps()[f] == b.steps()[f]);
    // The wall exposure is resumed bit for bit too (it is checkpointed, not recomputed).
    REQUIRE(b.has_wall_exposure());
    a.read_wall_contact_time(f, pa), b.read_wall_contact_time(f, pb);
    CHECK(pa == pb);
    a.read_wall_heat_received(f, ta), b.read_wall_heat_received(f, tb);
    CHECK(ta == tb);
    std::vector<std::uint32_t> ea, eb;
    a.read_wall_contact_episodes(f, ea), b.read_wall_contact_episodes(f, eb);
    CHECK(ea == eb);
  }
  CHECK(a.wall_heat().back() == b.wall_heat().back());
  CHECK(a.energy_residual().back() == b.energy_residual().back());

  // Finished: refused, unless --duration extends it.
  const auto again = run_command(sim + " --resume " + cut);
  CHECK(again.status == 1);
  CHECK(again.err.find("the run is finished") != std::string::npos);
  const auto longer = run_command(sim + " --resume " + cut + " --duration 2.2 --quiet");
  CHECK(longer.status == 0);
  CHECK(LogReader(cut).frame_count() == 23);

  // A checkpoint of another run (here of a different case) beside a log is passed over, and with no
  // checkpoint of its own left the log is refused.
  const std::string other = dir.file("other.h5");
  REQUIRE(run_command(sim + " " + source_path("cases/demo.toml") + " --set populations.CA-3.count=200 --set populations.PP-3.count=200 "
                      "--set drum.speed_rpm=4 --duration 0.4 --quiet --set checkpoint.interval_s=0.2 --out " + other).status == 0);
  for (const auto& c : list_checkpoints(cut)) std::filesystem::remove(c.path);
  const auto theirs = list_checkpoints(other);
  REQUIRE_FALSE(theirs.empty());
  std::filesystem::copy_file(theirs[0].path, dir.file("cut.h5.ckpt." + theirs[0].path.substr(theirs[0].path.size() - 12)));
  const auto wrong = run_command(sim + " --resume " + cut + " --duration 3");
  CHECK(wrong.status == 1);
  INFO(wrong.err);
  CHECK(wrong.err.find(": a checkpoint of another run") != std::string::npos);
  CHECK(wrong.err.find("every checkpoint beside this log is damaged or of another run") != std::string::npos);
  // No checkpoint at all.
  for (const auto& c : list_checkpoints(cut)) std::filesystem::remove(c.path);
  const auto none = run_command(sim + " --resume " + cut + " --duration 3");
  CHECK(none.status == 1);
  CHECK(none.err == "tumble-sim: " + cut + ": no checkpoint beside this log: the run stopped before its first one "
                    "(written when settling ends, at t = 0); it cannot be resumed, run it again\n");
  // analyze info lists checkpoints.
  CHECK(run_command(bin_path("tumble-analyze") + " info " + other).out.find("checkpoints: ") != std::string::npos);
}

TEST_CASE("a torn checkpoint is detected and the previous one used", "[e2e][resume]") {
  TempDir dir;
  const std::string log = dir.file("torn.h5");
  REQUIRE(run_command(joined(run_args(log))).status == 0);
  auto list = list_checkpoints(log);
  REQUIRE(list.size() == 2);
  std::filesystem::resize_file(list[0].path, std::filesystem::file_size(list[0].path) / 2); // torn write
  list = list_checkpoints(log);
  CHECK_THROWS(read_checkpoint(list[0].path, checkpoint_size_bound(1400)));
  CHECK_NOTHROW(read_checkpoint(list[1].path, checkpoint_size_bound(1400)));
  const auto r = run_command(sim + " --resume " + log + " --duration 2.1 --quiet");
  INFO(r.err);
  CHECK(r.status == 0);
  CHECK(r.err.find("checkpoint is truncated") != std::string::npos);
  CHECK(LogReader(log).frame_count() == 22);
}

TEST_CASE("SIGTERM ends a run cleanly with a checkpoint, and the run resumes to its end", "[e2e][resume]") {
  TempDir dir;
  const std::string log = dir.file("term.h5");
  const pid_t child = spawn_silenced(run_args(log));
  REQUIRE(child > 0);
  // The first checkpoint is written at t = 0 (settling is never lost); wait for the second, at 0.2 s.
  for (int i = 0; i < 60000 && list_checkpoints(log).size() < 2; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  kill(child, SIGTERM);
  int status = 0;
  waitpid(child, &status, 0);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 128 + SIGTERM);
  {
    const LogReader stopped(log);
    CHECK_FALSE(stopped.finished());
    CHECK(stopped.frame_count() >= 3);
  }
  REQUIRE(run_command(sim + " --resume " + log + " --quiet").status == 0);
  const LogReader done(log);
  CHECK(done.finished());
  CHECK(done.frame_count() == 21);
  CHECK(done.times().back() == Approx(2.0).epsilon(1e-3));
}
