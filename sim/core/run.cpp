// A run: insert, settle, then tumble and heat (docs/architecture.md, sim/core). Each phase steps
// the simulation through step_until with its list of outputs, each on its trigger
// (core/run_outputs.h: frames, checkpoints, the energy balance, progress); one frame output
// writes both the settling and the run frames.
#include "core/run.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>
#include <thread>

#include "core/bed_observables.h"
#include "core/checkpoint.h"
#include "core/run_outputs.h"
#include "core/run_parameters.h"
#include "core/run_phases.h"
#include "core/simulation.h"
#include "log/checkpoint_file.h"
#include "log/log_writer.h"

namespace tumble {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
bool every_step(std::int64_t) { return true; }

// A busy machine: the share of steps the threads ran as one because that was faster.
std::string busy_note(const Simulation& sim, std::uint64_t solo_steps, std::int64_t steps) {
  const double share = steps > 0 ? static_cast<double>(solo_steps) / static_cast<double>(steps) : 0.0;
  if (sim.threads() == 1 || share < 0.2) return "";
  char buf[96];
  std::snprintf(buf, sizeof buf, ", %.0f %% of steps on one thread: the machine was busy", 100 * share);
  return buf;
}

// What the closing line of a run reports.
struct RunTally {
  std::int64_t steps = 0;
  double wall_s = 0;
  std::uint64_t solo_steps = 0;
  double worst_residual = 0; // the largest |energy residual| relative to the heat the walls exchanged
  std::size_t beads = 0;     // the whole bed
  // Contacts (touching pairs, each once, and bead-wall contacts) summed over the run frames
  // written, and those frames: what a rate is of (a bed at rest has more than one that flows).
  double contacts = 0;
  std::int64_t frames = 0;
  std::size_t neighbor_builds =
      0; // in these steps (the list's own count runs from t = 0, across resumes)
  double contacts_per_bead() const {
    return frames > 0 && beads > 0
               ? contacts / static_cast<double>(frames) / static_cast<double>(beads)
               : 0.0;
  }
};

// The closing line of a run (rank 0 of a decomposed run only).
void print_summary(const Simulation& sim, const LogWriter& log, const RunOptions& o, const RunTally& t) {
  const double dt = sim.time_step(), n = static_cast<double>(t.beads);
  const std::string ranks = sim.domain() ? std::to_string(sim.domain()->ranks()) + " ranks x " : "";
  std::fprintf(stderr,
               "tumble-sim: simulated %.4g s in %lld steps of %.3g s, %.1f s wall: %.3g "
               "particle-steps/s on %s%d thread%s "
               "(%zu neighbour-list builds%s; %.2f contacts per bead); %zu frames in %s; energy "
               "balance residual %.2g (relative)\n",
               static_cast<double>(t.steps) * dt, static_cast<long long>(t.steps), dt, t.wall_s,
               n * static_cast<double>(t.steps) / std::max(t.wall_s, 1e-9), ranks.c_str(),
               sim.threads(), sim.threads() == 1 ? "" : "s", t.neighbor_builds,
               busy_note(sim, t.solo_steps, t.steps).c_str(), t.contacts_per_bead(),
               log.frame_count(LogGroup::run), o.log_path.c_str(), t.worst_residual);
  if (sim.domain()) std::fprintf(stderr, "tumble-sim: %s\n", sim.domain()->summary().c_str());
}

// Where the rotating steps' wall time went, per phase, on each rank (a collective call in a
// decomposed run; rank 0 prints): ms per step on each rank, and each phase's share of rank 0's.
void print_step_profile(const Simulation& sim) {
  const StepProfile& mine = sim.step_profile();
  const auto& s = mine.seconds();
  std::vector<std::array<double, StepProfile::phases>> ranks{s};
  if (sim.domain()) {
    const std::string bytes(reinterpret_cast<const char*>(s.data()), sizeof s);
    const std::vector<std::string> all = sim.domain()->gather_bytes(bytes);
    if (sim.domain()->rank() != 0) return;
    ranks.assign(all.size(), {});
    for (std::size_t r = 0; r < all.size(); ++r)
      if (all[r].size() == sizeof s) std::memcpy(ranks[r].data(), all[r].data(), sizeof s);
  }
  const double steps = static_cast<double>(std::max<std::uint64_t>(1, mine.steps()));
  double total0 = 0;
  for (double t : ranks[0]) total0 += t;
  std::string head = "tumble-sim: profile of " + std::to_string(mine.steps()) + " steps, ms per step";
  for (std::size_t r = 0; r < ranks.size(); ++r) head += r ? ", rank " + std::to_string(r) : sim.domain() ? " on rank 0" : "";
  std::fprintf(stderr, "%s (share of rank 0's):\n", head.c_str());
  for (std::size_t p = 0; p <= StepProfile::phases; ++p) {
    const bool total = p == StepProfile::phases;
    std::string line;
    char cell[48];
    for (const auto& r : ranks) {
      double v = 0;
      if (total) for (double t : r) v += t;
      else v = r[p];
      std::snprintf(cell, sizeof cell, " %9.4f", 1e3 * v / steps);
      line += cell;
    }
    const double v0 = total ? total0 : ranks[0][p];
    std::fprintf(stderr, "tumble-sim:   %-16s%s  (%4.1f %%)\n", total ? "whole step" : step_phase_names[p], line.c_str(),
                 total0 > 0 ? 100 * v0 / total0 : 0.0);
  }
}

// The largest |energy residual| so far relative to the heat the walls have exchanged, over every
// heat channel (the run's own and each heat variant's).
void track_residual(const Simulation& sim, double& worst) {
  for (std::size_t c = 0; c < sim.heat_channels().size(); ++c) {
    double given = 0;
    for (double q : total_wall_heat(sim, c))
      given += std::abs(q);
    const double residual = energy_residual(sim, c);
    if (given > 0) worst = std::max(worst, std::abs(residual) / given);
  }
}

// Settling: the drum still, heat off, until the bed is at rest (kinetic energy under the case's
// threshold, looked at every 50 steps once the beads have had time to fall) or the time cap; a
// settling frame every settling frame interval. Returns 0, or the stop signal that interrupted it.
int settle(Simulation& sim, const RunDriver& run) {
  const RunSchedule& s = run.parameters.schedule;
  const RunOptions& o = run.options;
  FrameOutput& frames = run.frames;
  const double highest = std::max(-1e9, highest_bead(sim));
  const double lowest = -run.parameters.drum.inner_radius_m;
  const double fall_time =
      std::sqrt(2 * std::max(0.0, highest - lowest) / std::max(run.parameters.gravity_m_s2, 1e-9));
  const std::size_t beads = bead_count(sim);
  const double threshold = s.settling_kinetic_energy_per_bead_j * static_cast<double>(beads);
  const PeriodicTrigger frame_due{std::max<std::int64_t>(1, std::llround(s.settling_frame_interval_s / sim.time_step())), -1};
  Progress progress(o.quiet, "settling", s.settling_max_time_s, 0, 0.0);
  const std::int64_t first_step = sim.step_count();
  auto settled = [&] {
    if (sim.step_count() == first_step) return false;
    if (sim.time() >= s.settling_max_time_s) {
      const double energy = kinetic_energy(sim); // on every rank (a collective call)
      if (!o.quiet)
        std::fprintf(stderr, "tumble-sim: settling stopped at its time cap %.3g s with %.3g J of kinetic energy per bead\n",
                     s.settling_max_time_s, energy / static_cast<double>(beads));
      return true;
    }
    return sim.time() > fall_time && sim.step_count() % 50 == 0 && kinetic_energy(sim) < threshold;
  };
  const std::vector<ScheduledOutput> outputs{
      {frame_due,
       [&] {
         frames.write(LogGroup::settling, sim.beads(), sim.domain(), observe(sim, sim.time()));
       }},
      {every_step, [&] { progress.update(sim.time(), sim.step_count()); }},
  };
  frames.write(LogGroup::settling, sim.beads(), sim.domain(), observe(sim, 0.0));
  if (const int sig = step_until(sim, settled, outputs)) return sig;
  progress.finish();
  frames.write(LogGroup::settling, sim.beads(), sim.domain(), observe(sim, sim.time()));
  return 0;
}

// t = 0: the clocks and the wall exposure start, the drum turns, the walls heat; the first run frame.
void begin_rotation(Simulation& sim, const RunDriver& run) {
  sim.restore(restarted(sim.counters(), 0.0, 0, 0.0));
  sim.start_wall_exposure();
  sim.set_drum_speed(run.parameters.drum_speed_rad_s);
  sim.set_heat(run.parameters.heat_enabled);
  run.frames.write(LogGroup::run, sim.beads(), sim.domain(), observe(sim, 0.0));
}

// The checkpoints of the rotating phase: on their trigger, considered at each frame step (the
// wall-clock interval as rank 0 sees it, in a decomposed run), at t = 0 of a fresh run (so that
// settling is never lost) and on a stop signal. A decomposed run's checkpoint holds every rank's
// part (core/checkpoint.h), written by rank 0 as each arrives.
class CheckpointOutput {
public:
  CheckpointOutput(Simulation& sim, const RunDriver& run, double duration,
                   const PeriodicTrigger& frame_due)
      : sim_(sim), log_(run.log), case_text_(run.parameters.header.case_text), duration_(duration),
        frame_due_(frame_due),
        due_(checkpoint_period(sim, run.parameters.schedule), frame_due.period,
             run.parameters.schedule.checkpoint_wall_interval_s, frame_due.last) {}
  bool enabled() const { return due_.enabled(); }
  void write() {
    CheckpointRecords records =
        checkpoint_records(sim_.checkpointed(), sim_.counters(), case_text_,
                           log_ ? log_->frame_count(LogGroup::run) : 0, duration_);
    if (sim_.domain())
      write_rank_checkpoint(*sim_.domain(), log_ ? log_->path() : "", log_ ? log_->run_id() : "", sim_.step_count(), std::move(records));
    else if (log_)
      write_checkpoint(log_->path(), log_->run_id(), sim_.step_count(), std::move(records));
    due_.written();
  }
  // Due at a frame step when its trigger says so (on every rank alike).
  bool due(std::int64_t step) const {
    if (!frame_due_(step)) return false;
    const bool due = due_(step);
    return sim_.domain() ? sim_.domain()->max(due ? 1.0 : 0.0) > 0 : due;
  }

private:
  static std::int64_t checkpoint_period(const Simulation& sim, const RunSchedule& schedule) {
    const double interval = schedule.checkpoint_interval_s;
    return interval > 0 ? std::max<std::int64_t>(1, std::llround(interval / sim.time_step())) : 0;
  }
  Simulation& sim_;
  LogWriter* log_;
  const std::string& case_text_; // the case as TOML after its overrides (the log header's)
  double duration_;
  PeriodicTrigger frame_due_;
  CheckpointTrigger due_;
};

// A stop signal in the rotating phase: a checkpoint, the log closed as unfinished, one line.
int stop_rotation(const Simulation& sim, CheckpointOutput& checkpoint, LogWriter* log, const RunOptions& o, int sig) {
  checkpoint.write();
  if (log) {
    log->close(false);
    std::fprintf(stderr, "tumble-sim: interrupted by signal %d at t = %.4f s; %s holds %zu frames; continue with --resume\n", sig,
                 sim.time(), o.log_path.c_str(), log->frame_count(LogGroup::run));
  }
  return 128 + sig;
}

} // namespace

std::int64_t total_steps_of(const RunSchedule& s, double duration, double dt) {
  const auto frame_steps = std::max<std::int64_t>(1, std::llround(s.frame_interval_s / dt));
  // A duration of a whole number of frame intervals ends exactly on a frame.
  const double intervals = duration / s.frame_interval_s;
  return std::abs(intervals - std::round(intervals)) < 1e-9 * std::max(1.0, intervals) ? std::llround(intervals) * frame_steps
                                                                                      : std::llround(duration / dt);
}

// The rotating, heated phase from the simulation's current step to the duration's end. Outputs:
// a frame every frame interval with the energy balance, a checkpoint on its trigger, the progress
// line; then the summary.
int tumble(Simulation& sim, const RunDriver& run, double duration) {
  const RunSchedule& s = run.parameters.schedule;
  FrameOutput& frames = run.frames;
  LogWriter* const log = run.log;
  const RunOptions& o = run.options;
  const double dt = sim.time_step();
  const std::int64_t first_step = sim.step_count(), total_steps = total_steps_of(s, duration, dt);
  const PeriodicTrigger frame_due{std::max<std::int64_t>(1, std::llround(s.frame_interval_s / dt)), total_steps};
  CheckpointOutput checkpoint(sim, run, duration, frame_due);
  if (first_step == 0 && checkpoint.enabled()) checkpoint.write();
  Progress progress(o.quiet, "tumbling", duration, first_step, sim.time());
  const auto run_start = Clock::now();
  RunTally tally;
  const std::uint64_t solo_steps_before = sim.solo_steps();
  const std::size_t builds_before = sim.neighbor_builds();
  const std::vector<ScheduledOutput> outputs{
      {frame_due,
       [&] {
         const FrameObservables observed = observe(sim, static_cast<double>(sim.step_count()) * dt);
         tally.contacts += static_cast<double>(observed.contacts), ++tally.frames;
         frames.write(LogGroup::run, sim.beads(), sim.domain(), observed);
       }},
      {frame_due, [&] { track_residual(sim, tally.worst_residual); }},
      {[&](std::int64_t step) { return checkpoint.due(step); }, [&] { checkpoint.write(); }},
      {every_step, [&] { progress.update(sim.time(), sim.step_count()); }},
  };
  catch_stop_signals();
  sim.step_profile().reset();
  if (const int sig = step_until(sim, [&] { return sim.step_count() >= total_steps; }, outputs))
    return stop_rotation(sim, checkpoint, log, o, sig);
  progress.finish();
  if (o.profile) print_step_profile(sim);
  tally.wall_s = seconds_since(run_start);
  tally.beads = bead_count(sim);
  if (!log) return 0;
  log->close(true);
  tally.steps = total_steps - first_step, tally.solo_steps = sim.solo_steps() - solo_steps_before;
  tally.neighbor_builds = sim.neighbor_builds() - builds_before;
  print_summary(sim, *log, o, tally);
  return 0;
}

int run_case(const Case& c, const RunOptions& o) {
  const RunParameters params = resolve_run(c);
  const int threads = o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  Simulation sim(params, threads);
  const double duration = o.duration_s >= 0 ? o.duration_s : params.schedule.duration_s;
  // Every rank of a decomposed run finds the same bed (seeded) and places its own beads alone.
  const std::vector<std::int32_t> species_by_id = sim.insert_beads(o.domain);
  const bool writes = !o.domain || o.domain->rank() == 0;
  // Every rank has checked the output paths (tumble-sim's main) before rank 0 creates the log: a
  // rank checking after it would find the log there, refuse, and leave the others waiting.
  if (o.domain) o.domain->barrier();
  std::optional<LogWriter> log;
  if (writes) {
    log.emplace(LogWriter::create(o.log_path, make_header(params, sim, o, species_by_id), o.overwrite));
    remove_checkpoints(o.log_path); // a new run: no checkpoint of an older one may stay beside it
  }
  if (o.domain) sim.attach_share(o.domain);
  LogWriter* const log_here = log ? &*log : nullptr;
  FrameOutput frames(params.source, log_here, params.schedule.write_velocities);
  const RunDriver run{params, frames, log_here, o};
  catch_stop_signals();
  const auto wall_start = Clock::now();
  if (const int sig = settle(sim, run)) {
    if (!log) return 128 + sig;
    log->close(false);
    std::fprintf(stderr, "tumble-sim: interrupted by signal %d during settling at t = %.4f s; %s holds no run frame yet\n",
                 sig, sim.time(), o.log_path.c_str());
    return 128 + sig;
  }
  if (!o.quiet)
    std::fprintf(stderr, "tumble-sim: settled in %lld steps (%.1f s wall)\n", static_cast<long long>(sim.step_count()),
                 seconds_since(wall_start));
  begin_rotation(sim, run);
  return tumble(sim, run, duration);
}

} // namespace tumble
