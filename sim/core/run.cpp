// A run: insert, settle, then tumble and heat (docs/architecture.md, sim/core). Each phase is one
// function of a few lines that steps the simulation and hands the outputs that are due their
// turn (core/run_outputs.h: frames, checkpoints, progress, each on its trigger).
#include "core/run.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <thread>

#include "core/checkpoint.h"
#include "core/run_outputs.h"
#include "core/run_phases.h"
#include "core/simulation.h"
#include "log/checkpoint_file.h"
#include "log/log_writer.h"

namespace tumble {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// A busy machine: the share of steps the threads ran as one because that was faster.
std::string busy_note(const Simulation& sim, std::uint64_t solo_steps, std::int64_t steps) {
  const double share = steps > 0 ? static_cast<double>(solo_steps) / static_cast<double>(steps) : 0.0;
  if (sim.threads() == 1 || share < 0.2) return "";
  char buf[96];
  std::snprintf(buf, sizeof buf, ", %.0f %% of steps on one thread: the machine was busy", 100 * share);
  return buf;
}


// The closing line of a run.
// (Rank 0 of a decomposed run only; `beads` is the whole bed.)
void print_summary(const Simulation& sim, const LogWriter& log, const RunOptions& o, std::int64_t steps, double wall_s,
                   std::uint64_t solo_steps, double worst_residual, std::size_t beads) {
  const double dt = sim.time_step(), n = static_cast<double>(beads);
  const std::string ranks = sim.domain() ? std::to_string(sim.domain()->ranks()) + " ranks x " : "";
  std::fprintf(stderr,
               "tumble-sim: simulated %.4g s in %lld steps of %.3g s, %.1f s wall: %.3g particle-steps/s on %s%d thread%s "
               "(%zu neighbour-list builds%s); %zu frames in %s; energy balance residual %.2g (relative)\n",
               static_cast<double>(steps) * dt, static_cast<long long>(steps), dt, wall_s,
               n * static_cast<double>(steps) / std::max(wall_s, 1e-9), ranks.c_str(), sim.threads(), sim.threads() == 1 ? "" : "s",
               sim.neighbor_builds(), busy_note(sim, solo_steps, steps).c_str(), log.frame_count(LogGroup::run), o.log_path.c_str(),
               worst_residual);
  if (sim.domain()) std::fprintf(stderr, "tumble-sim: %s\n", sim.domain()->summary().c_str());
}

// The largest |energy residual| so far relative to the heat the walls have exchanged.
void track_residual(const Simulation& sim, double& worst) {
  double given = 0;
  for (double q : sim.total_wall_heat()) given += std::abs(q);
  const double residual = sim.energy_residual();
  if (given > 0) worst = std::max(worst, std::abs(residual) / given);
}

// A stop signal seen by any rank stops every rank at the same step (a decomposed run asks the
// others every 16 steps; a lone run at every step).
int stop_signal_agreed(const Simulation& sim) {
  DomainLink* d = sim.domain();
  if (!d) return stop_signal_caught();
  if (sim.step_count() % 16 != 0) return 0;
  const double sig = d->max(static_cast<double>(stop_signal_caught()));
  return static_cast<int>(sig);
}


// Settling: the drum still, heat off, until the bed is at rest (kinetic energy under the case's
// threshold, looked at every 50 steps once the beads have had time to fall) or the time cap; a
// settling frame every settling.frame_interval_s.
// Returns 0, or the stop signal that interrupted it.
int settle(const Case& c, Simulation& sim, FrameOutput& frames, const RunOptions& o) {
  const double highest = std::max(-1e9, sim.highest_bead());
  const double lowest = -sim.drum().inner_radius_m;
  const double fall_time = std::sqrt(2 * std::max(0.0, highest - lowest) / std::max(c.gravity_m_s2, 1e-9));
  const std::size_t beads = sim.bead_count();
  const double threshold = c.settling.kinetic_energy_per_bead_j * static_cast<double>(beads);
  const PeriodicTrigger frame_due{std::max<std::int64_t>(1, std::llround(c.settling.frame_interval_s / sim.time_step())), -1};
  Progress progress(o.quiet, "settling", c.settling.max_time_s, 0, 0.0);
  frames.write(LogGroup::settling, sim, 0.0, false);
  while (true) {
    sim.step();
    if (const int sig = stop_signal_agreed(sim)) return sig;
    if (frame_due(sim.step_count())) frames.write(LogGroup::settling, sim, sim.time(), false);
    progress.update(sim.time(), sim.step_count());
    if (sim.time() >= c.settling.max_time_s) {
      const double energy = sim.kinetic_energy();
      if (!o.quiet)
        std::fprintf(stderr, "tumble-sim: settling stopped at its time cap %.3g s with %.3g J of kinetic energy per bead\n",
                     c.settling.max_time_s, energy / static_cast<double>(beads));
      break;
    }
    if (sim.time() > fall_time && sim.step_count() % 50 == 0 && sim.kinetic_energy() < threshold) break;
  }
  progress.finish();
  frames.write(LogGroup::settling, sim, sim.time(), false);
  return 0;
}

// t = 0: the clocks and the wall exposure start, the drum turns, the walls heat; the first run frame.
void begin_rotation(const Case& c, Simulation& sim, FrameOutput& frames) {
  sim.restore_counters(0.0, 0, 0.0, {});
  sim.start_wall_exposure();
  sim.set_drum_speed(c.drum.speed_rad_s);
  sim.set_heat(c.heat.enabled);
  frames.write(LogGroup::run, sim, 0.0, c.log.write_velocities);
}

} // namespace

std::int64_t total_steps_of(const Case& c, double duration, double dt) {
  const auto frame_steps = std::max<std::int64_t>(1, std::llround(c.time.frame_interval_s / dt));
  // A duration of a whole number of frame intervals ends exactly on a frame.
  const double intervals = duration / c.time.frame_interval_s;
  return std::abs(intervals - std::round(intervals)) < 1e-9 * std::max(1.0, intervals) ? std::llround(intervals) * frame_steps
                                                                                      : std::llround(duration / dt);
}

// The rotating, heated phase from the simulation's current step to the duration's end. Outputs:
// a frame every frame interval, a checkpoint on its trigger (and at t = 0 of a fresh run, so that
// settling is never lost, and on SIGINT/SIGTERM), the progress line, then the summary.
int tumble(const Case& c, Simulation& sim, LogWriter* log, const RunOptions& o, double duration) {
  const double dt = sim.time_step();
  const std::int64_t first_step = sim.step_count(), total_steps = total_steps_of(c, duration, dt);
  const PeriodicTrigger frame_due{std::max<std::int64_t>(1, std::llround(c.time.frame_interval_s / dt)), total_steps};
  CheckpointTrigger checkpoint_due(c.checkpoint.interval_s > 0 ? std::max<std::int64_t>(1, std::llround(c.checkpoint.interval_s / dt)) : 0,
                                   frame_due.period, c.checkpoint.wall_interval_s, total_steps);
  // A decomposed run's checkpoint holds every rank's part (core/checkpoint.h), written by rank 0.
  auto checkpoint = [&] {
    CheckpointRecords records = checkpoint_records(sim, c.effective_toml, log ? log->frame_count(LogGroup::run) : 0, duration);
    if (sim.domain()) records = gather_rank_records(*sim.domain(), records);
    if (log) write_checkpoint(log->path(), log->run_id(), sim.step_count(), records);
    checkpoint_due.written();
  };
  // Whether a checkpoint is due (its wall-clock interval as rank 0 sees it, in a decomposed run).
  auto checkpoint_agreed = [&](std::int64_t step) {
    const bool due = checkpoint_due(step);
    return sim.domain() ? sim.domain()->max(due ? 1.0 : 0.0) > 0 : due;
  };
  if (first_step == 0 && checkpoint_due.enabled()) checkpoint();
  FrameOutput frames(c, log);
  Progress progress(o.quiet, "tumbling", duration, first_step, sim.time());
  const auto run_start = Clock::now();
  const std::uint64_t solo_steps_before = sim.solo_steps();
  double worst_residual = 0;
  catch_stop_signals();
  while (sim.step_count() < total_steps) {
    sim.step();
    if (const int sig = stop_signal_agreed(sim)) {
      checkpoint();
      if (log) {
        log->close(false);
        std::fprintf(stderr, "tumble-sim: interrupted by signal %d at t = %.4f s; %s holds %zu frames; continue with --resume\n",
                     sig, sim.time(), o.log_path.c_str(), log->frame_count(LogGroup::run));
      }
      return 128 + sig;
    }
    if (frame_due(sim.step_count())) {
      frames.write(LogGroup::run, sim, static_cast<double>(sim.step_count()) * dt, c.log.write_velocities);
      track_residual(sim, worst_residual);
      if (checkpoint_agreed(sim.step_count())) checkpoint();
    }
    progress.update(sim.time(), sim.step_count());
  }
  progress.finish();
  const double run_wall = seconds_since(run_start);
  const std::size_t beads = sim.bead_count();
  if (!log) return 0;
  log->close(true);
  print_summary(sim, *log, o, total_steps - first_step, run_wall, sim.solo_steps() - solo_steps_before, worst_residual, beads);
  return 0;
}

int run_case(const Case& c, const RunOptions& o) {
  const int threads = o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  Simulation sim(c, threads);
  const double duration = o.duration_s >= 0 ? o.duration_s : c.time.duration_s;
  sim.insert_beads(); // every rank of a decomposed run inserts the whole bed (seeded), then keeps its part
  const bool writes = !o.domain || o.domain->rank() == 0;
  // Every rank has checked the output paths (tumble-sim's main) before rank 0 creates the log: a
  // rank checking after it would find the log there, refuse, and leave the others waiting.
  if (o.domain) o.domain->barrier();
  std::optional<LogWriter> log;
  if (writes) {
    log.emplace(LogWriter::create(o.log_path, make_header(c, sim, o), o.overwrite));
    remove_checkpoints(o.log_path); // a new run: no checkpoint of an older one may stay beside it
  }
  if (o.domain) sim.attach(o.domain);
  LogWriter* const log_here = log ? &*log : nullptr;
  FrameOutput frames(c, log_here);
  catch_stop_signals();
  const auto wall_start = Clock::now();
  if (const int sig = settle(c, sim, frames, o)) {
    if (!log) return 128 + sig;
    log->close(false);
    std::fprintf(stderr, "tumble-sim: interrupted by signal %d during settling at t = %.4f s; %s holds no run frame yet\n",
                 sig, sim.time(), o.log_path.c_str());
    return 128 + sig;
  }
  if (!o.quiet)
    std::fprintf(stderr, "tumble-sim: settled in %lld steps (%.1f s wall)\n", static_cast<long long>(sim.step_count()),
                 seconds_since(wall_start));
  begin_rotation(c, sim, frames);
  return tumble(c, sim, log_here, o, duration);
}

} // namespace tumble
