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

// The rotating, heated phase (core/run.cpp) from the simulation's current step to the duration's
// end: a frame every frame interval, a checkpoint on the case's schedule (and on SIGINT/SIGTERM),
// the summary line. Returns the exit status.
// `log`: null on the ranks of a decomposed run that do not write (all but rank 0); `frames`
// writes there (and gathers on every rank).
int tumble(Simulation& sim, FrameOutput& frames, LogWriter* log, const RunOptions& o, double duration);

} // namespace tumble
