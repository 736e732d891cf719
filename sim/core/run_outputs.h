#pragma once
// What a run writes while it steps, each on its own schedule (HOOMD's Analyzer + Trigger shape):
// a trigger says whether an output is due at a step; the outputs are the log's frames, the
// checkpoints and the progress line. Also the case -> log header mapping, and the stop signals.
#include <array>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "common/progress_line.h"
#include "core/run.h"
#include "core/run_parameters.h"
#include "core/simulation.h"
#include "log/frame_chunks.h"
#include "log/log_writer.h"

namespace tumble {

// ---- triggers ----------------------------------------------------------------------------------

// Due every `period` steps and at the run's last step.
struct PeriodicTrigger {
  std::int64_t period = 1, last = 0;
  bool operator()(std::int64_t step) const { return step % period == 0 || step == last; }
};

// A checkpoint, considered at each frame step: due when the simulated interval has passed since
// the last one (the first frame step at or after each multiple of `period`), when `wall_interval_s`
// of wall-clock time has, and at the run's last step.
class CheckpointTrigger {
public:
  CheckpointTrigger(std::int64_t period, std::int64_t frame_period, double wall_interval_s, std::int64_t last)
      : period_(period), frame_period_(frame_period), wall_interval_s_(wall_interval_s), last_(last) {}
  bool operator()(std::int64_t step) const;
  void written() { last_written_ = Clock::now(); }
  bool enabled() const { return period_ > 0 || wall_interval_s_ > 0; }

private:
  using Clock = std::chrono::steady_clock;
  std::int64_t period_, frame_period_;
  double wall_interval_s_;
  std::int64_t last_;
  Clock::time_point last_written_ = Clock::now();
};

// ---- outputs -----------------------------------------------------------------------------------

// One output of the run loop with its trigger (HOOMD's Analyzer + Trigger pairs): after each
// step, each output in the list whose trigger says it is due at that step is written.
struct ScheduledOutput {
  std::function<bool(std::int64_t step)> due;
  std::function<void()> write;
};

// Steps until `done()` (asked before each step) says so, handing each step's due outputs their
// turn in list order. Returns 0, or the stop signal that ended it (every rank at the same step).
int step_until(Simulation& sim, const std::function<bool()>& done, const std::vector<ScheduledOutput>& outputs);

// The log's header: the run's parameters' (from its case), the freshly inserted beads, a new run
// identity.
// `species_by_id`: every bead's species in log order (insert_beads'), where this process holds a
// share of the bed; empty: the simulation's own beads are the bed.
LogHeader make_header(const RunParameters& r, const Simulation& sim, const RunOptions& o,
                      const std::vector<std::int32_t>& species_by_id = {});

// Frames: the simulation's arrays gathered from cell order into the log's bead order and appended:
// position, and in run frames every per-bead field the registry flags for the log
// (state/bead_fields.h: frame, frame_velocities when the case logs velocities), in its order;
// every frame also checks that no bead has left the drum (InputError naming the case). In a
// decomposed run only rank 0 has the log (`log` null elsewhere) and every rank calls write():
// no rank gathers the frame; each field goes to the ranks that own its bead-id slabs, which
// encode their chunks with the log's filters, and rank 0 stores the chunks as they come
// (log/frame_chunks.h).
// What a frame records of the whole bed beside the beads' fields: the clock, the observables
// (every heat channel's), and a bead that left the drum. Made by observe(), collectively.
struct FrameObservables {
  std::int64_t step = 0;
  double time_s = 0, drum_angle_rad = 0, kinetic_energy_j = 0;
  double clock_s = 0; // the simulation's own time, which a message about the frame names
  std::int64_t contacts = 0;
  std::vector<FrameView::HeatObservables> heat; // channel 0 the run's own, then each variant's
  std::int64_t escaped_id = -1;                 // a bead (log number) whose centre left the drum
  bool escaped_here = false;                    // ... held on this rank, at escaped_position
  Vec3 escaped_position = Vec3::Zero();
};
// The observables of the frame at `time` (collective: every rank calls it, in the same order).
FrameObservables observe(const Simulation& sim, double time);

// The frame output takes the bead store, the link of a decomposed run and the observables, never
// the simulation itself.
class FrameOutput {
public:
  FrameOutput(std::string source, LogWriter* log, bool velocities)
      : source_(std::move(source)), log_(log), velocities_(velocities) {}
  void write(LogGroup group, const BeadState& beads, DomainLink* link,
             const FrameObservables& observed);

private:
  void write_bead_values(LogGroup group, const BeadState& beads, DomainLink* link, FrameView& f);
  void write_by_slabs(LogGroup group, const BeadState& beads, DomainLink& link);
  std::string source_; // the case file, named when a bead leaves the drum
  LogWriter* log_;
  bool velocities_;
  std::vector<Vec3> position_;
  std::vector<std::vector<unsigned char>> series_; // each logged field in bead-id order, as the log takes it
  FrameChunkLayout layout_; // a decomposed run's: the log's, from rank 0
};

// The log's per-bead series of the run frames: the registry's frame fields (and its
// frame_velocities fields with `velocities`), each quantized in quantized storage to the log's
// precision for its unit (K: temperature_precision_k, s: wall_contact_time_precision_s, J:
// wall_heat_precision_j; others kept as float32).
std::vector<BeadSeries> logged_series(const BeadState& p, const LogHeader& h);

// The run's progress: simulated time, rate and time left, on one line (common/progress_line.h);
// the time left from the rate since this process started (a resumed run starts at done0).
class Progress {
public:
  Progress(bool quiet, const char* phase, double total, std::int64_t steps0, double done0)
      : line_(quiet), phase_(phase), total_(total), steps0_(steps0), done0_(done0) {}
  void update(double done, std::int64_t steps);
  void finish() { line_.finish(); }

private:
  using Clock = std::chrono::steady_clock;
  ProgressLine line_;
  const char* phase_;
  double total_;
  std::int64_t steps0_;
  double done0_;
  Clock::time_point start_ = Clock::now();
};

// ---- stop signals ------------------------------------------------------------------------------

// SIGINT and SIGTERM set a flag the step loops look at; the run then checkpoints (once it has
// begun rotating), closes the log cleanly and exits 128 + the signal.
void catch_stop_signals();
int stop_signal_caught(); // 0 while none

} // namespace tumble
