#pragma once
// The phases of a run shared by a fresh run (core/run.cpp) and a resumed one (core/resume.cpp).
#include <cstdint>

#include "core/run.h"
#include "core/run_outputs.h"
#include "core/run_parameters.h"
#include "core/simulation.h"
#include "log/log_writer.h"

namespace tumble {

// The steps from t = 0 to `duration` (a whole number of frame intervals ends exactly on a frame).
std::int64_t total_steps_of(const RunSchedule& s, double duration, double dt);

// What drives a run beside its simulation: the run's parameters (the schedule and the log's
// header are read here, never from the simulation), the frame output, the log and the options.
// `log`: null on the ranks of a decomposed run that do not write (all but rank 0); `frames`
// writes there (and gathers on every rank).
struct RunDriver {
  const RunParameters& parameters;
  FrameOutput& frames;
  LogWriter* log;
  const RunOptions& options;
};

// The rotating, heated phase (core/run.cpp) from the simulation's current step to the duration's
// end: a frame every frame interval, a checkpoint on the case's schedule (and on SIGINT/SIGTERM),
// the summary line. Returns the exit status.
int tumble(Simulation& sim, const RunDriver& run, double duration);

} // namespace tumble
